// Keys of [run] and [output].
#include "config/key_builders.hpp"

namespace fjord::config::detail {

// clang-format off
std::vector<KeySpec> run_keys() {
    return {
        real("run.end_time_s", [](auto& c) -> auto& { return c.run.end_time_s; }, {gt(0), le(1e14)},
             "simulated time at which the run stops; at most 1e14 s (3 million years) [s]"),
        integer("run.seed", [](auto& c) -> auto& { return c.run.seed; }, non_negative,
                "seed of all random draws; same seed, same melange [-]"),
        integer("run.threads", [](auto& c) -> auto& { return c.run.threads; }, {ge(1), le(256)},
                "OpenMP threads of the DEM [-]"),
        real("run.progress_interval_s", [](auto& c) -> auto& { return c.run.progress_interval_s; }, positive,
             "wall-clock time between progress lines [s]"),
    };
}

std::vector<KeySpec> constants_keys() {
    return {
        real("constants.ice_density_kg_m3", [](auto& c) -> auto& { return c.constants.ice_density_kg_m3; },
             positive, "density of ice for both models; melange.ice_density_kg_m3 and glacier.ice.ice_density_kg_m3 "
             "follow it unless set [kg/m^3]"),
        real("constants.water_density_kg_m3", [](auto& c) -> auto& { return c.constants.water_density_kg_m3; },
             positive, "density of sea water for both models; melange.drag.water_density_kg_m3 and "
             "glacier.ice.water_density_kg_m3 follow it unless set [kg/m^3]"),
    };
}

// [coupling] (config/scenario.hpp, CouplingConfig).
std::vector<KeySpec> coupling_keys() {
    return {
        real("coupling.dt_min_s", [](auto& c) -> auto& { return c.coupling.dt_min_s; }, positive,
             "coupled runs: exchange interval while the melange moves fast or after an event [s]"),
        real("coupling.dt_max_s", [](auto& c) -> auto& { return c.coupling.dt_max_s; }, positive,
             "coupled runs: longest exchange interval, reached by doubling while the melange is quiescent; "
             ">= coupling.dt_min_s [s]"),
        real("coupling.fast_speed_m_s", [](auto& c) -> auto& { return c.coupling.fast_speed_m_s; }, positive,
             "coupled runs: the melange moves fast while its fastest element exceeds this [m/s]"),
        real("coupling.after_event_s", [](auto& c) -> auto& { return c.coupling.after_event_s; }, non_negative,
             "coupled runs: the exchange interval stays at dt_min_s this long after a calving event [s]"),
        real("coupling.front_tolerance_m", [](auto& c) -> auto& { return c.coupling.front_tolerance_m; }, positive,
             "coupled runs: largest allowed difference of the DEM's terminus line and the glacier's front at an "
             "exchange [m]"),
        real("coupling.calving_speed_m_s", [](auto& c) -> auto& { return c.coupling.calving_speed_m_s; },
             non_negative, "coupled runs: down-fjord speed of a calved block as it enters the melange [m/s]"),
        real("coupling.calving_duration_s", [](auto& c) -> auto& { return c.coupling.calving_duration_s; },
             non_negative, "coupled runs: how long the calved block keeps that speed before it is released [s]"),
        boolean("coupling.surrogate_phases", [](auto& c) -> auto& { return c.coupling.surrogate_phases; },
                "coupled runs: the surrogate law (melange.surrogate.*) stands in for the DEM while the sea ice is "
                "thick (or open water) and no event is recent; straight channels only"),
        real("coupling.surrogate_above_thickness_m",
             [](auto& c) -> auto& { return c.coupling.surrogate_above_thickness_m; }, non_negative,
             "coupled runs, surrogate phases: the surrogate may stand in while the sea ice is thicker than this [m]"),
        real("coupling.surrogate_below_thickness_m",
             [](auto& c) -> auto& { return c.coupling.surrogate_below_thickness_m; }, non_negative,
             "coupled runs, surrogate phases: ... or thinner than this (open water; 0 = never) [m]"),
        real("coupling.surrogate_quiet_s", [](auto& c) -> auto& { return c.coupling.surrogate_quiet_s; },
             non_negative,
             "coupled runs, surrogate phases: ... and no calving event happened within this time; at least "
             "coupling.calving_duration_s [s]"),
    };
}

std::vector<KeySpec> output_keys() {
    return {
        path("output.path", [](auto& c) -> auto& { return c.output.path; }, PathRole::output,
             "result file (HDF5), relative to the working directory"),
        path("output.state_path", [](auto& c) -> auto& { return c.output.state_path; }, PathRole::output,
             "final state file (HDF5) to start a later run from, relative to the working directory; empty = none"),
        real("output.series_interval_s", [](auto& c) -> auto& { return c.output.series_interval_s; }, positive,
             "simulated time between time-series rows [s]"),
        real("output.profile_interval_s", [](auto& c) -> auto& { return c.output.profile_interval_s; }, positive,
             "simulated time between width-averaged velocity profiles [s]"),
        real("output.profile_bin_m", [](auto& c) -> auto& { return c.output.profile_bin_m; }, positive,
             "bin length of the profiles along the fjord [m]"),
        real("output.glacier_interval_s", [](auto& c) -> auto& { return c.output.glacier_interval_s; }, positive,
             "glacier runs: simulated time between /glacier rows [s]"),
        real("output.snapshot_interval_s", [](auto& c) -> auto& { return c.output.snapshot_interval_s; }, non_negative,
             "simulated time between element snapshots; 0 = none [s]"),
    };
}
// clang-format on

}  // namespace fjord::config::detail
