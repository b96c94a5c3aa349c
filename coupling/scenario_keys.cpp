// The scenario key table (ARCHITECTURE rule 4): every key declared once, with
// name, type, range or words, meaning with unit, and an accessor to its struct
// field. Defaults are read back from a default-constructed ScenarioConfig (and
// CalvingEvent), so the struct initialisers stay the one source of truth.
#include "coupling/scenario_keys.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "fjord/units.hpp"

namespace fjord::coupling::detail {

std::string shortest(double x) {
    std::array<char, 32> buf{};
    return std::string(buf.data(), std::to_chars(buf.data(), buf.data() + buf.size(), x).ptr);
}

std::string format_real(double x) {
    std::string s = shortest(x);
    if (s.find_first_of(".en") == std::string::npos) s += ".0";  // 'n': inf, nan
    return s;
}

namespace {

using melange::CalvingEvent;
using melange::ChannelShape;

// The value in file units that converts back to exactly `si`, the shortest
// such decimal, so the echoed scenario reloads to a bit-identical config.
double to_file_units(double si, double divisor) {
    const double guess = si * divisor;
    double best = guess;
    std::size_t best_length = std::numeric_limits<std::size_t>::max();
    double candidate = guess;
    for (int i = 0; i < 4; ++i) candidate = std::nextafter(candidate, -HUGE_VAL);
    for (int i = 0; i < 9; ++i, candidate = std::nextafter(candidate, HUGE_VAL)) {
        const std::size_t length = format_real(candidate).size();
        if (candidate / divisor == si && length < best_length) {
            best = candidate;
            best_length = length;
        }
    }
    return best;
}

// Each factory takes `field`, a generic lambda returning a reference to the
// bound member, so one accessor serves both the setter and the const getter.
// Target is the struct the field lives in: the scenario, or one calving event.
template <class Target = ScenarioConfig, class Field>
Spec<Target> real(std::string_view key, Field field, Range range, std::string_view meaning) {
    const auto set = [field](Target& c, const Value& v) { field(c) = std::get<double>(v); };
    const auto get = [field](const Target& c) { return Value{field(c)}; };
    return {{key, KeyType::real, range, meaning}, set, get};
}

// A real key given in file units: SI value = file value / divisor.
template <class Field>
KeySpec scaled_real(std::string_view key, Field field, double divisor, Range range, std::string_view meaning) {
    const auto set = [field, divisor](ScenarioConfig& c, const Value& v) { field(c) = std::get<double>(v) / divisor; };
    const auto get = [field, divisor](const ScenarioConfig& c) { return Value{to_file_units(field(c), divisor)}; };
    return {{key, KeyType::real, range, meaning}, set, get};
}

template <class Field>
KeySpec integer(std::string_view key, Field field, Range range, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) {
        field(c) = static_cast<std::remove_cvref_t<decltype(field(c))>>(std::get<std::int64_t>(v));
    };
    const auto get = [field](const ScenarioConfig& c) { return Value{static_cast<std::int64_t>(field(c))}; };
    return {{key, KeyType::integer, range, meaning}, set, get};
}

template <class Field>
KeySpec boolean(std::string_view key, Field field, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) { field(c) = std::get<bool>(v); };
    const auto get = [field](const ScenarioConfig& c) { return Value{static_cast<bool>(field(c))}; };
    return {{key, KeyType::boolean, unbounded, meaning}, set, get};
}

// An array of numbers; `range` applies to every element.
template <class Field>
KeySpec real_array(std::string_view key, Field field, Range range, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) { field(c) = std::get<std::vector<double>>(v); };
    const auto get = [field](const ScenarioConfig& c) { return Value{field(c)}; };
    return {{key, KeyType::real_array, range, meaning}, set, get};
}

template <class Field>
KeySpec path(std::string_view key, Field field, std::string_view meaning) {
    const auto set = [field](ScenarioConfig& c, const Value& v) { field(c) = std::get<std::string>(v); };
    const auto get = [field](const ScenarioConfig& c) { return Value{field(c).string()}; };
    return {{key, KeyType::path, unbounded, meaning}, set, get};
}

template <class Enum>
using Choices = std::vector<std::pair<std::string_view, Enum>>;

template <class Field, class Enum>
KeySpec word(std::string_view key, Field field, Choices<Enum> choices, std::vector<std::string_view> planned,
             std::string_view meaning) {
    const auto set = [field, choices](ScenarioConfig& c, const Value& v) {
        for (const auto& [name, e] : choices)
            if (name == std::get<std::string>(v)) field(c) = e;
    };
    const auto get = [field, choices](const ScenarioConfig& c) {
        for (const auto& [name, e] : choices)
            if (e == field(c)) return Value{std::string(name)};
        return Value{std::string()};  // unreachable: every enumerator has a word
    };
    std::vector<std::string_view> words;
    for (const auto& choice : choices) words.push_back(choice.first);
    return {{key, KeyType::word, unbounded, meaning, std::move(words), std::move(planned)}, set, get};
}

// The key table is data, laid out by hand: one entry per key.
// clang-format off
std::vector<KeySpec> run_keys() {
    return {
        real("run.end_time_s", [](auto& c) -> auto& { return c.run.end_time_s; }, positive,
             "simulated time at which the run stops [s]"),
        integer("run.seed", [](auto& c) -> auto& { return c.run.seed; }, non_negative,
                "seed of all random draws; same seed, same melange [-]"),
        integer("run.threads", [](auto& c) -> auto& { return c.run.threads; }, {ge(1), le(256)},
                "OpenMP threads of the DEM [-]"),
        real("run.progress_interval_s", [](auto& c) -> auto& { return c.run.progress_interval_s; }, positive,
             "wall-clock time between progress lines [s]"),
    };
}

std::vector<KeySpec> dem_keys() {
    return {
        word("melange.model", [](auto& c) -> auto& { return c.melange.model; },
             Choices<MelangeModel>{{"dem", MelangeModel::dem}, {"surrogate", MelangeModel::surrogate},
                                   {"prescribed", MelangeModel::prescribed}, {"none", MelangeModel::none}}, {},
             "melange model: dem = discrete elements; surrogate, prescribed, none = a stand-in force, the glacier "
             "runs alone"),
        real("melange.dt_s", [](auto& c) -> auto& { return c.melange.dem.dt_s; }, non_negative,
             "DEM time step; 0 = the stable step of the scene [s]"),
        real("melange.dt_safety", [](auto& c) -> auto& { return c.melange.dem.dt_safety; }, {gt(0), le(1)},
             "fraction of the Verlet stability limit of the stiffest contact taken as the stable step [-]"),
        real("melange.speed_limit_m_s", [](auto& c) -> auto& { return c.melange.dem.speed_limit_m_s; }, positive,
             "an element faster than this stops the run as a numerical blow-up [m/s]"),
        real("melange.ice_density_kg_m3", [](auto& c) -> auto& { return c.melange.ice_density_kg_m3; }, positive,
             "ice density, for element masses and form drag [kg/m^3]"),
        real("melange.contact.normal_modulus_Pa",
             [](auto& c) -> auto& { return c.melange.dem.contact.normal_modulus_Pa; }, positive,
             "normal contact modulus K_n [Pa]"),
        real("melange.contact.tangential_modulus_Pa",
             [](auto& c) -> auto& { return c.melange.dem.contact.tangential_modulus_Pa; }, positive,
             "tangential contact modulus K_t [Pa]"),
        real("melange.contact.normal_damping_per_m_s",
             [](auto& c) -> auto& { return c.melange.dem.contact.normal_damping_per_m_s; }, non_negative,
             "normal contact damping gamma_n [1/(m s)]"),
        real("melange.contact.tangential_damping_per_m_s",
             [](auto& c) -> auto& { return c.melange.dem.contact.tangential_damping_per_m_s; }, non_negative,
             "tangential contact damping gamma_t [1/(m s)]"),
        real("melange.contact.friction",
             [](auto& c) -> auto& { return c.melange.dem.contact.friction; }, non_negative,
             "Coulomb friction coefficient mu [-]"),
        word("melange.contact.damping_scheme",
             [](auto& c) -> auto& { return c.melange.dem.contact.exact_decay_damping; },
             Choices<bool>{{"exact_decay", true}, {"explicit", false}}, {},
             "contact damping over a step: exact_decay = (1-exp(-c dt))/dt, never reverses an approach; "
             "explicit = the literal rate c, the stable step then includes it"),
        real("melange.drag.water_density_kg_m3",
             [](auto& c) -> auto& { return c.melange.dem.drag.water_density_kg_m3; }, positive,
             "sea-water density rho_w [kg/m^3]"),
        real("melange.drag.skin_coefficient",
             [](auto& c) -> auto& { return c.melange.dem.drag.skin_coefficient; }, non_negative,
             "skin drag coefficient C_s, over the base [-]"),
        real("melange.drag.form_coefficient",
             [](auto& c) -> auto& { return c.melange.dem.drag.form_coefficient; }, non_negative,
             "form drag coefficient C_f, over the submerged side [-]"),
        real("melange.drag.current_x_m_s",
             [](auto& c) -> auto& { return c.melange.dem.drag.current_x_m_s; }, unbounded,
             "ocean current along the fjord, + = down-fjord [m/s]"),
        real("melange.drag.current_y_m_s",
             [](auto& c) -> auto& { return c.melange.dem.drag.current_y_m_s; }, unbounded,
             "ocean current across the fjord [m/s]"),
        real("melange.neighbour.skin_m", [](auto& c) -> auto& { return c.melange.dem.skin_m; }, positive,
             "neighbour-list skin; rebuilt when an element moved > skin/2 [m]"),
        real("melange.neighbour.cell_size_m", [](auto& c) -> auto& { return c.melange.dem.cell_size_m; }, positive,
             "edge of the neighbour-grid cells [m]"),
    };
}

std::vector<KeySpec> bond_keys() {
    return {
        real("melange.bonds.radius_factor", [](auto& c) -> auto& { return c.melange.dem.bond.radius_factor; },
             positive, "bond half-width over the smaller radius, lambda_R [-]"),
        real("melange.bonds.length_factor", [](auto& c) -> auto& { return c.melange.dem.bond.length_factor; },
             positive, "bond length over the sum of the radii, lambda_b [-]"),
        real("melange.bonds.youngs_modulus_Pa",
             [](auto& c) -> auto& { return c.melange.dem.bond.youngs_modulus_Pa; }, positive,
             "Young's modulus of the bonds E_b [Pa]"),
        real("melange.bonds.normal_to_shear_stiffness",
             [](auto& c) -> auto& { return c.melange.dem.bond.normal_to_shear_stiffness; }, positive,
             "normal over shear bond stiffness lambda_ns [-]"),
        real("melange.bonds.tensile_strength_Pa",
             [](auto& c) -> auto& { return c.melange.dem.bond.tensile_strength_Pa; }, positive,
             "tensile strength sigma_t: tension plus bending above it breaks a bond [Pa]"),
        real("melange.bonds.compressive_strength_Pa",
             [](auto& c) -> auto& { return c.melange.dem.bond.compressive_strength_Pa; }, positive,
             "compressive strength sigma_c: compression plus bending above it breaks a bond [Pa]"),
        real("melange.bonds.shear_strength_Pa",
             [](auto& c) -> auto& { return c.melange.dem.bond.shear_strength_Pa; }, positive,
             "shear strength tau [Pa]"),
        real("melange.bonds.damping_rate_per_s",
             [](auto& c) -> auto& { return c.melange.dem.bond.damping_rate_per_s; }, non_negative,
             "decay rate of the stored bond loads, independent of dt [1/s]"),
    };
}

std::vector<KeySpec> sea_ice_keys() {
    return {
        word("melange.sea_ice.mode", [](auto& c) -> auto& { return c.melange.sea_ice.mode; },
             Choices<SeaIceMode>{{"constant", SeaIceMode::constant}, {"table", SeaIceMode::table},
                                 {"seasonal", SeaIceMode::seasonal}, {"degree_days", SeaIceMode::degree_days}}, {},
             "sea-ice thickness over time: constant = thickness_m; table = table_time_s/table_thickness_m; "
             "seasonal = the cycle of melange.sea_ice.seasonal; degree_days = Lebedev growth, melange.sea_ice.degree_days"),
        real("melange.sea_ice.thickness_m", [](auto& c) -> auto& { return c.melange.sea_ice.thickness_m; },
             non_negative, "constant mode: sea-ice thickness, the bond thickness h_b; 0 = no sea ice, no bonds [m]"),
        real_array("melange.sea_ice.table_time_s", [](auto& c) -> auto& { return c.melange.sea_ice.table_time_s; },
                   unbounded, "table mode: simulated times of the thickness table, strictly increasing [s]"),
        real_array("melange.sea_ice.table_thickness_m",
                   [](auto& c) -> auto& { return c.melange.sea_ice.table_thickness_m; }, non_negative,
                   "table mode: thickness at each table time; linear between, held at the end values outside [m]"),
        boolean("melange.sea_ice.landfast", [](auto& c) -> auto& { return c.melange.sea_ice.bonds.landfast; },
                "landfast sea ice: icebergs also freeze to the channel walls"),
        real("melange.sea_ice.max_gap_m", [](auto& c) -> auto& { return c.melange.sea_ice.bonds.max_gap_m; },
             non_negative, "pairs with a gap (surface to surface) up to this freeze together [m]"),
        word("melange.sea_ice.refreeze",
             [](auto& c) -> auto& { return c.melange.sea_ice.bonds.refreeze_on_rebuild; },
             Choices<bool>{{"interval", false}, {"continuous", true}}, {},
             "when bonds re-form: interval = every refreeze_interval_s; continuous = at every neighbour-list build"),
        real("melange.sea_ice.refreeze_interval_s",
             [](auto& c) -> auto& { return c.melange.sea_ice.refreeze_interval_s; }, positive,
             "interval refreeze: simulated time between refreezes [s]"),
        real("melange.sea_ice.seasonal.start_day_of_year",
             [](auto& c) -> auto& { return c.melange.sea_ice.seasonal.start_day_of_year; }, {ge(0), lt(365)},
             "seasonal mode: day of the (365-day) year at t = 0 [day]"),
        real("melange.sea_ice.seasonal.freeze_up_day",
             [](auto& c) -> auto& { return c.melange.sea_ice.seasonal.freeze_up_day; }, {ge(0), lt(365)},
             "seasonal mode: day of the year the sea ice starts to grow [day]"),
        real("melange.sea_ice.seasonal.growth_m_per_day",
             [](auto& c) -> auto& { return c.melange.sea_ice.seasonal.growth_m_per_day; }, positive,
             "seasonal mode: growth rate from freeze-up [m/day]"),
        real("melange.sea_ice.seasonal.max_thickness_m",
             [](auto& c) -> auto& { return c.melange.sea_ice.seasonal.max_thickness_m; }, positive,
             "seasonal mode: growth stops at this thickness [m]"),
        real("melange.sea_ice.seasonal.thinning_start_day",
             [](auto& c) -> auto& { return c.melange.sea_ice.seasonal.thinning_start_day; }, {ge(0), lt(365)},
             "seasonal mode: day of the year the sea ice starts to thin; != freeze_up_day [day]"),
        real("melange.sea_ice.seasonal.thinning_m_per_day",
             [](auto& c) -> auto& { return c.melange.sea_ice.seasonal.thinning_m_per_day; }, positive,
             "seasonal mode: thinning rate from thinning_start_day [m/day]"),
        real("melange.sea_ice.seasonal.breakup_thickness_m",
             [](auto& c) -> auto& { return c.melange.sea_ice.seasonal.breakup_thickness_m; }, non_negative,
             "seasonal mode: thinner than this the ice breaks up (0 until freeze-up); < max_thickness_m [m]"),
    };
}

// The keys of one [[melange.calving_events]] table (names within the event).
std::vector<EventKeySpec> calving_event_keys() {
    return {
        real<CalvingEvent>("start_s", [](auto& e) -> auto& { return e.start_s; }, non_negative,
                           "simulated time the calving block starts to move; events in order of start_s [s]"),
        real<CalvingEvent>("width_m", [](auto& e) -> auto& { return e.width_m; }, positive,
                           "width across the channel of the terminus taken into the block [m]"),
        real<CalvingEvent>("center_y_m", [](auto& e) -> auto& { return e.center_y_m; }, unbounded,
                           "centre of the block across the channel [m]"),
        real<CalvingEvent>("speed_m_s", [](auto& e) -> auto& { return e.speed_m_s; }, unbounded,
                           "prescribed speed of the block, + = down-fjord [m/s]"),
        real<CalvingEvent>("duration_s", [](auto& e) -> auto& { return e.duration_s; }, positive,
                           "time the block moves before it is released as free icebergs [s]"),
    };
}

std::vector<KeySpec> channel_keys() {
    return {
        word("melange.channel.shape", [](auto& c) -> auto& { return c.melange.channel.shape; },
             Choices<ChannelShape>{{"straight", ChannelShape::straight}, {"narrowed", ChannelShape::narrowed}}, {},
             "channel plan: straight, or narrowed by a Gaussian constriction"),
        real("melange.channel.width_m", [](auto& c) -> auto& { return c.melange.channel.width_m; }, positive,
             "width between the wall faces of the straight part [m]"),
        real("melange.channel.length_m", [](auto& c) -> auto& { return c.melange.channel.length_m; }, positive,
             "length of the walls, from the fjord head down-fjord [m]"),
        real("melange.channel.head_x_m", [](auto& c) -> auto& { return c.melange.channel.head_x_m; }, unbounded,
             "x of the initial terminus (the fjord head) [m]"),
        real("melange.channel.narrowing_x_m",
             [](auto& c) -> auto& { return c.melange.channel.narrowing_x_m; }, unbounded,
             "distance of the narrowing's centre down-fjord of the head [m]"),
        real("melange.channel.narrowing_length_m",
             [](auto& c) -> auto& { return c.melange.channel.narrowing_length_m; }, positive,
             "length scale L_n of the Gaussian narrowing [m]"),
        real("melange.channel.narrowing_m",
             [](auto& c) -> auto& { return c.melange.channel.narrowing_m; }, non_negative,
             "inward shift of each side at the narrowing; < width_m/2 [m]"),
        real("melange.channel.wall_radius_m",
             [](auto& c) -> auto& { return c.melange.channel.wall_radius_m; }, positive,
             "radius of the static wall disks [m]"),
        real("melange.channel.wall_spacing_m",
             [](auto& c) -> auto& { return c.melange.channel.wall_spacing_m; }, positive,
             "spacing of the wall disks along the fjord [m]"),
        scaled_real("melange.terminus.velocity_m_per_day",
                    [](auto& c) -> auto& { return c.melange.terminus_velocity_m_s; }, units::seconds_per_day, unbounded,
                    "prescribed terminus velocity, + = advance, - = retreat [m/day]"),
    };
}

std::vector<KeySpec> initial_keys() {
    return {
        path("melange.initial.liggghts_data", [](auto& c) -> auto& { return c.melange.initial.liggghts_data; },
             "LIGGGHTS data file to import, relative to the scenario file; empty = build the scene"),
        path("melange.initial.state_file", [](auto& c) -> auto& { return c.melange.initial.state_file; },
             "state file of an earlier run (its output.state_path) to continue from, relative to the scenario "
             "file; empty = none"),
        real("melange.initial.terminus_distance_m",
             [](auto& c) -> auto& { return c.melange.initial.terminus_distance_m; }, positive,
             "import: type-1 elements with x < xlo + this are terminus [m]"),
        word("melange.initial.overlap_policy", [](auto& c) -> auto& { return c.melange.initial.overlap_policy; },
             Choices<OverlapPolicy>{{"remove", OverlapPolicy::remove}, {"shrink", OverlapPolicy::shrink},
                                    {"keep", OverlapPolicy::keep}}, {},
             "import: what to do with a free element overlapping more than the tolerance"),
        real("melange.initial.overlap_tolerance_m",
             [](auto& c) -> auto& { return c.melange.initial.overlap_tolerance_m; }, non_negative,
             "import: initial overlaps up to this are left alone [m]"),
        real("melange.initial.radius_min_m",
             [](auto& c) -> auto& { return c.melange.initial.sizes.radius_min_m; }, positive,
             "build: smallest iceberg radius; smaller ice is sea ice [m]"),
        real("melange.initial.radius_max_m",
             [](auto& c) -> auto& { return c.melange.initial.sizes.radius_max_m; }, positive,
             "build: largest iceberg radius; > radius_min_m [m]"),
        real("melange.initial.log_radius_mean",
             [](auto& c) -> auto& { return c.melange.initial.sizes.log_radius_mean; }, unbounded,
             "build: mean of ln(radius / 1 m) of the log-normal [-]"),
        real("melange.initial.log_radius_sd",
             [](auto& c) -> auto& { return c.melange.initial.sizes.log_radius_sd; }, positive,
             "build: standard deviation of ln(radius / 1 m) [-]"),
        real("melange.initial.melange_length_m",
             [](auto& c) -> auto& { return c.melange.initial.melange_length_m; }, positive,
             "build: the melange reaches this far down-fjord of the terminus [m]"),
        real("melange.initial.packing_fraction",
             [](auto& c) -> auto& { return c.melange.initial.packing_fraction; }, {gt(0), lt(0.9)},
             "build: target area fraction of the melange [-]"),
        real("melange.initial.buffer_length_m",
             [](auto& c) -> auto& { return c.melange.initial.buffer_length_m; }, non_negative,
             "build: loosely packed zone beyond the melange; 0 = none [m]"),
        real("melange.initial.buffer_packing_fraction",
             [](auto& c) -> auto& { return c.melange.initial.buffer_packing_fraction; }, {gt(0), lt(0.9)},
             "build: area fraction of the buffer zone; < packing_fraction [-]"),
        real("melange.initial.relax_time_s",
             [](auto& c) -> auto& { return c.melange.initial.relax_time_s; }, non_negative,
             "build: relaxation under drag after growing the icebergs to full size [s]"),
    };
}

std::vector<KeySpec> output_keys() {
    return {
        path("output.path", [](auto& c) -> auto& { return c.output.path; },
             "result file (HDF5), relative to the working directory"),
        path("output.state_path", [](auto& c) -> auto& { return c.output.state_path; },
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

std::vector<KeySpec> degree_day_keys() {
    return {
        real("melange.sea_ice.degree_days.start_day_of_year",
             [](auto& c) -> auto& { return c.melange.sea_ice.degree_days.start_day_of_year; }, {ge(0), lt(365)},
             "degree_days mode: day of the (365-day) year at t = 0 [day]"),
        real("melange.sea_ice.degree_days.mean_air_C",
             [](auto& c) -> auto& { return c.melange.sea_ice.degree_days.mean_air_C; }, unbounded,
             "degree_days mode: yearly mean air temperature [C]"),
        real("melange.sea_ice.degree_days.amplitude_air_C",
             [](auto& c) -> auto& { return c.melange.sea_ice.degree_days.amplitude_air_C; }, positive,
             "degree_days mode: amplitude of the sinusoidal yearly cycle [C]"),
        real("melange.sea_ice.degree_days.coldest_day",
             [](auto& c) -> auto& { return c.melange.sea_ice.degree_days.coldest_day; }, {ge(0), lt(365)},
             "degree_days mode: day of the year of the coldest air [day]"),
        real("melange.sea_ice.degree_days.freezing_C",
             [](auto& c) -> auto& { return c.melange.sea_ice.degree_days.freezing_C; }, unbounded,
             "degree_days mode: freezing point of the fjord water [C]"),
        real("melange.sea_ice.degree_days.melt_m_per_degree_day",
             [](auto& c) -> auto& { return c.melange.sea_ice.degree_days.melt_m_per_degree_day; }, positive,
             "degree_days mode: thinning per positive degree-day [m/(C day)]"),
        real("melange.sea_ice.degree_days.breakup_thickness_m",
             [](auto& c) -> auto& { return c.melange.sea_ice.degree_days.breakup_thickness_m; }, non_negative,
             "degree_days mode: thinner than this the ice breaks up [m]"),
    };
}

std::vector<KeySpec> stand_in_keys() {
    return {
        real("melange.surrogate.open_water_force_N_m",
             [](auto& c) -> auto& { return c.melange.surrogate.open_water_force_N_m; }, non_negative,
             "surrogate: F_open in F_m = F_open + F_ice (h_si / h_ref)^p [N/m]"),
        real("melange.surrogate.sea_ice_force_N_m",
             [](auto& c) -> auto& { return c.melange.surrogate.sea_ice_force_N_m; }, non_negative,
             "surrogate: F_ice, the added force at h_si = h_ref [N/m]"),
        real("melange.surrogate.reference_thickness_m",
             [](auto& c) -> auto& { return c.melange.surrogate.reference_thickness_m; }, positive,
             "surrogate: h_ref [m]"),
        real("melange.surrogate.exponent", [](auto& c) -> auto& { return c.melange.surrogate.exponent; }, positive,
             "surrogate: p [-]"),
        real_array("melange.prescribed.time_s", [](auto& c) -> auto& { return c.melange.prescribed_time_s; },
                   unbounded, "prescribed: times of the F_m table, strictly increasing [s]"),
        real_array("melange.prescribed.force_N_m", [](auto& c) -> auto& { return c.melange.prescribed_force_N_m; },
                   non_negative, "prescribed: F_m at each time; linear between, held outside [N/m]"),
    };
}

constexpr double per_day = units::seconds_per_day;
constexpr double per_year = 365.0 * units::seconds_per_day;
constexpr double per_degree = 180.0 / 3.14159265358979323846;

std::vector<KeySpec> glacier_keys() {
    using glacier::CalvingVariant;
    using glacier::CriticalForce;
    using glacier::GlacierMode;
    using glacier::SolverKind;
    return {
        word("glacier.model", [](auto& c) -> auto& { return c.glacier.params.mode; },
             Choices<GlacierMode>{{"two_stage", GlacierMode::two_stage}, {"level0", GlacierMode::level0}},
             {"prescribed_front"}, "two_stage = the (H, L) core evolves; level0 = H, L frozen, speed prescribed"),
        {{"glacier.preset", KeyType::word, unbounded,
          "parameter set every glacier.* key starts from (see glacier_preset_names)",
          {"verification-glacier-1", "verification-glacier-2", "verification-glacier-3", "jakobshavn-like"}},
         [](ScenarioConfig& c, const Value& v) { c.glacier.preset = std::get<std::string>(v); },
         [](const ScenarioConfig& c) { return Value{c.glacier.preset}; }},
        real("glacier.ice.n", [](auto& c) -> auto& { return c.glacier.params.ice.n; }, positive, "Glen exponent [-]"),
        real("glacier.ice.m", [](auto& c) -> auto& { return c.glacier.params.ice.m; }, positive,
             "sliding exponent [-]"),
        real("glacier.ice.ice_density_kg_m3", [](auto& c) -> auto& { return c.glacier.params.ice.ice_density_kg_m3; },
             positive, "glacier ice density [kg/m^3]"),
        real("glacier.ice.water_density_kg_m3",
             [](auto& c) -> auto& { return c.glacier.params.ice.water_density_kg_m3; }, positive,
             "sea-water density [kg/m^3]"),
        real("glacier.ice.gravity_m_s2", [](auto& c) -> auto& { return c.glacier.params.ice.gravity_m_s2; }, positive,
             "gravity [m/s^2]"),
        real("glacier.bed.b0_m", [](auto& c) -> auto& { return c.glacier.params.bed.b0_m; }, unbounded,
             "bed elevation at the divide, b0 (below sea level < 0) [m]"),
        real("glacier.bed.slope", [](auto& c) -> auto& { return c.glacier.params.bed.slope; }, unbounded,
             "bed slope b_x (< 0: deepening seaward) [-]"),
        real("glacier.bed.overdeepening_depth_m",
             [](auto& c) -> auto& { return c.glacier.params.bed.overdeepening_depth_m; }, unbounded,
             "Gaussian over-deepening A_od; 0 = none [m]"),
        real("glacier.bed.overdeepening_x_m", [](auto& c) -> auto& { return c.glacier.params.bed.overdeepening_x_m; },
             unbounded, "centre x_od of the over-deepening [m]"),
        real("glacier.bed.overdeepening_width_m",
             [](auto& c) -> auto& { return c.glacier.params.bed.overdeepening_width_m; }, positive,
             "width w_od of the over-deepening [m]"),
        real("glacier.flow.nu", [](auto& c) -> auto& { return c.glacier.params.flow.nu; }, positive,
             "interior flux coefficient nu, Q = nu H^(2n+1) / L^n [SI]"),
        real("glacier.flow.omega", [](auto& c) -> auto& { return c.glacier.params.flow.omega_unbuttressed; }, positive,
             "Schoof coefficient at theta = 1, Q_g = omega theta^(n/(m+1)) h_g^beta [SI]"),
        scaled_real("glacier.flow.accumulation_m_per_year",
                    [](auto& c) -> auto& { return c.glacier.params.flow.accumulation_m_s; }, per_year, non_negative,
                    "accumulation P over the glacier (365-day year) [m/yr]"),
        real("glacier.terminus.width_m", [](auto& c) -> auto& { return c.glacier.params.terminus.width_m; }, positive,
             "effective terminus width W_t [m]"),
        real("glacier.terminus.theta_0", [](auto& c) -> auto& { return c.glacier.params.terminus.theta_0; }, positive,
             "buttressing factor without melange or side drag [-]"),
        real("glacier.terminus.theta_min", [](auto& c) -> auto& { return c.glacier.params.terminus.theta_min; },
             positive, "smooth floor of theta; < theta_0 [-]"),
        real("glacier.terminus.theta_floor_width",
             [](auto& c) -> auto& { return c.glacier.params.terminus.theta_floor_width; }, positive,
             "softness of the floor (softplus width); <= theta_min [-]"),
        boolean("glacier.terminus.side_drag", [](auto& c) -> auto& { return c.glacier.params.terminus.side_drag; },
                "side drag 2 tau_w l h_g / W_t on the extension enters theta"),
        real("glacier.terminus.side_drag_Pa", [](auto& c) -> auto& { return c.glacier.params.terminus.side_drag_Pa; },
             non_negative, "side shear stress tau_w [Pa]"),
        real("glacier.terminus.force_filter_time_s",
             [](auto& c) -> auto& { return c.glacier.params.terminus.force_filter_time_s; }, non_negative,
             "filter time tau_F of the melange force; 0 = unfiltered [s]"),
        scaled_real("glacier.level0.speed_m_per_day",
                    [](auto& c) -> auto& { return c.glacier.params.terminus.level0_speed_m_s; }, per_day, positive,
                    "level0: prescribed ice speed at the grounding line [m/day]"),
        real("glacier.level0.H_m", [](auto& c) -> auto& { return c.glacier.params.terminus.frozen_H_m; }, non_negative,
             "level0: frozen thickness; 0 = the steady state [m]"),
        real("glacier.level0.L_m", [](auto& c) -> auto& { return c.glacier.params.terminus.frozen_L_m; }, non_negative,
             "level0: frozen grounding-line position; 0 = the steady state [m]"),
        word("glacier.calving.variant", [](auto& c) -> auto& { return c.glacier.params.calving.variant; },
             Choices<CalvingVariant>{{"event", CalvingVariant::event}, {"continuous", CalvingVariant::continuous},
                                     {"none", CalvingVariant::none}}, {},
             "event = roots and the AND rule; continuous = smooth rate; none = no calving"),
        real("glacier.calving.aspect_ratio", [](auto& c) -> auto& { return c.glacier.params.calving.aspect_ratio; },
             positive, "iceberg length over thickness E, l_b = E h_g [-]"),
        real("glacier.calving.width_fraction",
             [](auto& c) -> auto& { return c.glacier.params.calving.width_fraction; }, {gt(0), le(1)},
             "fraction f_w of the terminus width one event removes [-]"),
        real("glacier.calving.refractory_time_s",
             [](auto& c) -> auto& { return c.glacier.params.calving.refractory_time_s; }, positive,
             "least time between events tau_r [s]"),
        word("glacier.calving.critical_force", [](auto& c) -> auto& { return c.glacier.params.calving.critical_force; },
             Choices<CriticalForce>{{"small_angle", CriticalForce::small_angle}, {"exact", CriticalForce::exact},
                                    {"direct", CriticalForce::direct}}, {},
             "F_crit from the torque balance (small_angle, exact) or critical_force_N_m (direct)"),
        scaled_real("glacier.calving.tilt_deg", [](auto& c) -> auto& { return c.glacier.params.calving.tilt_rad; },
                    per_degree, {gt(0), lt(28.6)}, "tilt theta_r of the detached block [deg]"),
        real("glacier.calving.critical_force_N_m",
             [](auto& c) -> auto& { return c.glacier.params.calving.critical_force_N_m; }, positive,
             "F_crit when critical_force = direct [N/m]"),
        real("glacier.calving.kappa",
             [](auto& c) -> auto& { return c.glacier.params.calving.continuous_rate_factor; }, non_negative,
             "continuous variant: c = kappa u_g S_F S_l [-]"),
        real("glacier.calving.max_events_per_day",
             [](auto& c) -> auto& { return c.glacier.params.calving.max_events_per_day; }, positive,
             "runaway guard: more events within one day stop the run [1/day]"),
        real("glacier.initial.H_m", [](auto& c) -> auto& { return c.glacier.initial.H_m; }, non_negative,
             "initial thickness; 0 = the steady state [m]"),
        real("glacier.initial.L_m", [](auto& c) -> auto& { return c.glacier.initial.L_m; }, non_negative,
             "initial grounding-line position; 0 = the steady state [m]"),
        real("glacier.initial.extension_length_m",
             [](auto& c) -> auto& { return c.glacier.initial.extension_length_m; }, non_negative,
             "initial length of the floating extension [m]"),
        real("glacier.frontal_melt.peak_m_per_day", [](auto& c) -> auto& { return c.glacier.melt.peak_m_per_day; },
             non_negative, "summer peak of the frontal melt rate; 0 = none [m/day]"),
        real("glacier.frontal_melt.start_day", [](auto& c) -> auto& { return c.glacier.melt.start_day; },
             {ge(0), lt(365)}, "day of the year the melt season starts [day]"),
        real("glacier.frontal_melt.end_day", [](auto& c) -> auto& { return c.glacier.melt.end_day; },
             {ge(0), le(365)}, "day of the year the melt season ends; > start_day [day]"),
        word("glacier.numerics.solver", [](auto& c) -> auto& { return c.glacier.numerics.solver; },
             Choices<SolverKind>{{"cvode", SolverKind::cvode}, {"rosenbrock4", SolverKind::rosenbrock4},
                                 {"dopri5", SolverKind::dopri5}}, {},
             "integrator: cvode (BDF), rosenbrock4 or dopri5 (Boost.Odeint)"),
        real("glacier.numerics.rtol", [](auto& c) -> auto& { return c.glacier.numerics.rtol; }, {gt(0), lt(0.1)},
             "relative tolerance; atol = rtol times each state's scale [-]"),
        boolean("glacier.numerics.analytic_jacobian",
                [](auto& c) -> auto& { return c.glacier.numerics.analytic_jacobian; },
                "exact Jacobian (automatic differentiation); false = difference quotients"),
        real("glacier.numerics.max_step_s", [](auto& c) -> auto& { return c.glacier.numerics.max_step_s; }, positive,
             "largest solver step: calving roots are seen as sign changes over a step [s]"),
    };
}
// clang-format on

}  // namespace

std::string_view table_of(std::string_view key) { return key.substr(0, key.rfind('.')); }

KeyTable key_table() {
    KeyTable t;
    for (auto section :
         {run_keys(), dem_keys(), bond_keys(), sea_ice_keys(), degree_day_keys(), stand_in_keys(), channel_keys(),
          initial_keys(), glacier_keys(), output_keys()})
        for (auto& k : section) t.keys.push_back(std::move(k));
    for (const KeySpec& k : t.keys)
        for (std::size_t dot = k.key.find('.'); dot != std::string_view::npos; dot = k.key.find('.', dot + 1)) {
            const std::string table(k.key.substr(0, dot));
            if (std::find(t.tables.begin(), t.tables.end(), table) == t.tables.end()) t.tables.push_back(table);
        }
    t.event_keys = calving_event_keys();
    return t;
}

const KeySpec* find_key(const KeyTable& t, std::string_view key) {
    const auto it = std::find_if(t.keys.begin(), t.keys.end(), [&](const KeySpec& k) { return k.key == key; });
    return it == t.keys.end() ? nullptr : &*it;
}

const EventKeySpec* find_event_key(const KeyTable& t, std::string_view name) {
    const auto it =
        std::find_if(t.event_keys.begin(), t.event_keys.end(), [&](const EventKeySpec& k) { return k.key == name; });
    return it == t.event_keys.end() ? nullptr : &*it;
}

}  // namespace fjord::coupling::detail
