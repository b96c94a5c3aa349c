// Keys of the forcing: sea-ice thickness (melange.sea_ice.*) and the mélange stand-ins (melange.surrogate.*, melange.prescribed.*).
#include "config/key_builders.hpp"

namespace fjord::config::detail {

// clang-format off
std::vector<KeySpec> sea_ice_keys() {
    return {
        word("melange.sea_ice.mode", [](auto& c) -> auto& { return c.forcing.sea_ice.mode; },
             Choices<SeaIceMode>{{"constant", SeaIceMode::constant}, {"table", SeaIceMode::table},
                                 {"seasonal", SeaIceMode::seasonal}, {"degree_days", SeaIceMode::degree_days}},
             "sea-ice thickness over time: constant = thickness_m; table = table_time_s/table_thickness_m; "
             "seasonal = the cycle of melange.sea_ice.seasonal; degree_days = Lebedev growth, melange.sea_ice.degree_days"),
        real("melange.sea_ice.thickness_m", [](auto& c) -> auto& { return c.forcing.sea_ice.thickness_m; },
             non_negative, "constant mode: sea-ice thickness, the bond thickness h_b; 0 = no sea ice, no bonds [m]"),
        real("melange.sea_ice.freeze_time_s", [](auto& c) -> auto& { return c.forcing.sea_ice.freeze_time_s; },
             non_negative,
             "constant mode: the ice appears at this simulated time, none before (an ice-free spin-up; bonds form "
             "at the next refreeze) [s]"),
        real_array("melange.sea_ice.table_time_s", [](auto& c) -> auto& { return c.forcing.sea_ice.table_time_s; },
                   unbounded, "table mode: simulated times of the thickness table, strictly increasing [s]"),
        real_array("melange.sea_ice.table_thickness_m",
                   [](auto& c) -> auto& { return c.forcing.sea_ice.table_thickness_m; }, non_negative,
                   "table mode: thickness at each table time; linear between, held at the end values outside [m]"),
        boolean("melange.sea_ice.landfast", [](auto& c) -> auto& { return c.melange.sea_ice.bonds.landfast; },
                "landfast sea ice: icebergs also freeze to the channel walls"),
        real("melange.sea_ice.max_gap_m", [](auto& c) -> auto& { return c.melange.sea_ice.bonds.max_gap_m; },
             non_negative, "pairs with a gap (surface to surface) up to this freeze together [m]"),
        word("melange.sea_ice.refreeze",
             [](auto& c) -> auto& { return c.melange.sea_ice.bonds.refreeze_on_rebuild; },
             Choices<bool>{{"interval", false}, {"continuous", true}},
             "when bonds re-form: interval = every refreeze_interval_s; continuous = at every neighbour-list build"),
        real("melange.sea_ice.refreeze_interval_s",
             [](auto& c) -> auto& { return c.melange.sea_ice.bonds.refreeze_interval_s; }, positive,
             "interval refreeze: simulated time between refreezes [s]"),
        real("melange.sea_ice.seasonal.start_day_of_year",
             [](auto& c) -> auto& { return c.forcing.sea_ice.seasonal.start_day_of_year; }, {ge(0), lt(365)},
             "seasonal mode: day of the (365-day) year at t = 0 [day]"),
        real("melange.sea_ice.seasonal.freeze_up_day",
             [](auto& c) -> auto& { return c.forcing.sea_ice.seasonal.freeze_up_day; }, {ge(0), lt(365)},
             "seasonal mode: day of the year the sea ice starts to grow [day]"),
        real("melange.sea_ice.seasonal.growth_m_per_day",
             [](auto& c) -> auto& { return c.forcing.sea_ice.seasonal.growth_m_per_day; }, positive,
             "seasonal mode: growth rate from freeze-up [m/day]"),
        real("melange.sea_ice.seasonal.max_thickness_m",
             [](auto& c) -> auto& { return c.forcing.sea_ice.seasonal.max_thickness_m; }, positive,
             "seasonal mode: growth stops at this thickness [m]"),
        real("melange.sea_ice.seasonal.thinning_start_day",
             [](auto& c) -> auto& { return c.forcing.sea_ice.seasonal.thinning_start_day; }, {ge(0), lt(365)},
             "seasonal mode: day of the year the sea ice starts to thin; != freeze_up_day [day]"),
        real("melange.sea_ice.seasonal.thinning_m_per_day",
             [](auto& c) -> auto& { return c.forcing.sea_ice.seasonal.thinning_m_per_day; }, positive,
             "seasonal mode: thinning rate from thinning_start_day [m/day]"),
        real("melange.sea_ice.seasonal.breakup_thickness_m",
             [](auto& c) -> auto& { return c.forcing.sea_ice.seasonal.breakup_thickness_m; }, non_negative,
             "seasonal mode: thinner than this the ice breaks up (0 until freeze-up); < max_thickness_m [m]"),
    };
}

std::vector<KeySpec> degree_day_keys() {
    return {
        real("melange.sea_ice.degree_days.start_day_of_year",
             [](auto& c) -> auto& { return c.forcing.sea_ice.degree_days.start_day_of_year; }, {ge(0), lt(365)},
             "degree_days mode: day of the (365-day) year at t = 0 [day]"),
        real("melange.sea_ice.degree_days.mean_air_C",
             [](auto& c) -> auto& { return c.forcing.sea_ice.degree_days.mean_air_C; }, unbounded,
             "degree_days mode: yearly mean air temperature [C]"),
        real("melange.sea_ice.degree_days.amplitude_air_C",
             [](auto& c) -> auto& { return c.forcing.sea_ice.degree_days.amplitude_air_C; }, positive,
             "degree_days mode: amplitude of the sinusoidal yearly cycle [C]"),
        real("melange.sea_ice.degree_days.coldest_day",
             [](auto& c) -> auto& { return c.forcing.sea_ice.degree_days.coldest_day; }, {ge(0), lt(365)},
             "degree_days mode: day of the year of the coldest air [day]"),
        real("melange.sea_ice.degree_days.freezing_C",
             [](auto& c) -> auto& { return c.forcing.sea_ice.degree_days.freezing_C; }, unbounded,
             "degree_days mode: freezing point of the fjord water [C]"),
        real("melange.sea_ice.degree_days.melt_m_per_degree_day",
             [](auto& c) -> auto& { return c.forcing.sea_ice.degree_days.melt_m_per_degree_day; }, positive,
             "degree_days mode: thinning per positive degree-day [m/(C day)]"),
        real("melange.sea_ice.degree_days.breakup_thickness_m",
             [](auto& c) -> auto& { return c.forcing.sea_ice.degree_days.breakup_thickness_m; }, non_negative,
             "degree_days mode: thinner than this the ice breaks up [m]"),
    };
}

std::vector<KeySpec> stand_in_keys() {
    return {
        real("melange.surrogate.open_water_force_N_m",
             [](auto& c) -> auto& { return c.forcing.stand_in.surrogate.open_water_force_N_m; }, non_negative,
             "surrogate: F_open in F_m = F_open + F_ice (h_si / h_ref)^p [N/m]"),
        real("melange.surrogate.sea_ice_force_N_m",
             [](auto& c) -> auto& { return c.forcing.stand_in.surrogate.sea_ice_force_N_m; }, non_negative,
             "surrogate: F_ice, the added force at h_si = h_ref [N/m]"),
        real("melange.surrogate.reference_thickness_m",
             [](auto& c) -> auto& { return c.forcing.stand_in.surrogate.reference_thickness_m; }, positive,
             "surrogate: h_ref [m]"),
        real("melange.surrogate.exponent", [](auto& c) -> auto& { return c.forcing.stand_in.surrogate.exponent; }, positive,
             "surrogate: p [-]"),
        real_array("melange.prescribed.time_s", [](auto& c) -> auto& { return c.forcing.stand_in.time_s; },
                   unbounded, "prescribed: times of the F_m table, strictly increasing [s]"),
        real_array("melange.prescribed.force_N_m", [](auto& c) -> auto& { return c.forcing.stand_in.force_N_m; },
                   non_negative, "prescribed: F_m at each time; linear between, held outside [N/m]"),
    };
}
// clang-format on

}  // namespace fjord::config::detail
