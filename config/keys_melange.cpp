// Keys of [melange]: the DEM, bonds, channel, initial scene, prescribed calving events.
#include "config/key_builders.hpp"

namespace fjord::config::detail {

// clang-format off
std::vector<KeySpec> dem_keys() {
    return {
        word("melange.model", [](auto& c) -> auto& { return c.melange.model; },
             Choices<MelangeModel>{{"dem", MelangeModel::dem}, {"surrogate", MelangeModel::surrogate},
                                   {"prescribed", MelangeModel::prescribed}, {"none", MelangeModel::none}},
             "melange model: dem = discrete elements; surrogate, prescribed, none = a stand-in force, the glacier "
             "runs alone"),
        real("melange.dt_s", [](auto& c) -> auto& { return c.melange.dem.dt_s; }, non_negative,
             "DEM time step; 0 = the step follows the stable step of the scene as it changes [s]"),
        real("melange.dt_safety", [](auto& c) -> auto& { return c.melange.dem.dt_safety; }, {gt(0), le(1)},
             "fraction of the Verlet stability limit (per contact and bond, with their damping) taken as "
             "the stable step [-]"),
        real("melange.steps_per_collision",
             [](auto& c) -> auto& { return c.melange.dem.steps_per_collision; }, {ge(1), le(1000)},
             "steps that resolve the shortest contact (its duration pi/omega); collision outcomes then "
             "change by < 1 % between dt and dt/2 [-]"),
        real("melange.speed_limit_m_s", [](auto& c) -> auto& { return c.melange.dem.speed_limit_m_s; }, positive,
             "an element faster than this stops the run as a numerical blow-up [m/s]"),
        real("melange.max_overlap_fraction", [](auto& c) -> auto& { return c.melange.dem.max_overlap_fraction; },
             {gt(0), le(2)},
             "a contact overlapping by more than this fraction of its smaller radius stops the run as a numerical "
             "blow-up [-]"),
        real("melange.max_bond_stretch_fraction",
             [](auto& c) -> auto& { return c.melange.dem.max_bond_stretch_fraction; }, {gt(0), le(10)},
             "an intact bond stretched since it formed by more than this fraction of its smaller radius stops the "
             "run as a numerical blow-up [-]"),
        real("melange.energy_jump_factor", [](auto& c) -> auto& { return c.melange.dem.energy_jump_factor; },
             {gt(1), le(1e12)},
             "the free elements' kinetic energy growing by more than this factor within one piece of steps (above "
             "what the fastest prescribed motion, or 10 cm/s, gives them) stops the run as a numerical blow-up [-]"),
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
        word("melange.contact.terminus_mass",
             [](auto& c) -> auto& { return c.melange.dem.contact.terminus_two_body_mass; },
             Choices<bool>{{"free_element", false}, {"two_body", true}},
             "reduced mass of contacts with terminus and calving elements: free_element = the iceberg's mass "
             "(MODEL.md, an infinitely heavy terminus); two_body = with the terminus disk's own mass, as in the "
             "study's LIGGGHTS runs (weaker damping at the terminus)"),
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
        real("melange.bonds.bending_factor", [](auto& c) -> auto& { return c.melange.dem.bond.bending_factor; },
             {ge(0), le(1)},
             "factor on the bending stiffness k_n I_b, on omega_i - omega_j (objective); 1 = the plate's E I_b/L_b, "
             "0.5 = DESIgn's for equal disks (its (r_i w_i - r_j w_j)/d is half that) [-]"),
        word("melange.bonds.damping_model", [](auto& c) -> auto& { return c.melange.dem.bond.damping_model; },
             Choices<melange::laws::BondDamping>{{"maxwell", melange::laws::BondDamping::maxwell},
                                                 {"kelvin_voigt", melange::laws::BondDamping::kelvin_voigt}},
             "maxwell = stored bond loads decay at damping_rate_per_s (no static load held); kelvin_voigt = loads "
             "kept, plus dashpots at dashpot_damping_ratio; breaking sees the stored loads only"),
        real("melange.bonds.damping_rate_per_s",
             [](auto& c) -> auto& { return c.melange.dem.bond.damping_rate_per_s; }, non_negative,
             "maxwell: decay rate of the stored bond loads, independent of dt [1/s]"),
        real("melange.bonds.dashpot_damping_ratio",
             [](auto& c) -> auto& { return c.melange.dem.bond.dashpot_damping_ratio; }, {ge(0), le(1)},
             "kelvin_voigt: each bond mode's dashpot (normal, shear, bending) as a fraction of the critical damping "
             "of the bonded pair's mode [-]"),
    };
}

std::vector<KeySpec> channel_keys() {
    return {
        word("melange.channel.shape", [](auto& c) -> auto& { return c.melange.channel.shape; },
             Choices<ChannelShape>{{"straight", ChannelShape::straight}, {"narrowed", ChannelShape::narrowed}},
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
        real("melange.channel.head_room_m", [](auto& c) -> auto& { return c.melange.channel.head_room_m; },
             non_negative,
             "the walls reach this far up-fjord of the head, at least one wall spacing: room for a terminus that "
             "retreats at calving events (coupled runs) [m]"),
        boolean("melange.outflow.enabled", [](auto& c) -> auto& { return c.melange.outflow; },
                "icebergs that pass melange.outflow.x_m leave the scene (the fjord mouth)"),
        real("melange.outflow.x_m", [](auto& c) -> auto& { return c.melange.outflow_x_m; }, unbounded,
             "along-fjord position of the fjord mouth; 0 = the channel's end, head + length [m]"),
        real("melange.outflow.interval_s", [](auto& c) -> auto& { return c.melange.outflow_interval_s; }, positive,
             "simulated time between outflow checks [s]"),
        scaled_real("melange.terminus.velocity_m_per_day",
                    [](auto& c) -> auto& { return c.melange.terminus_velocity_m_s; }, units::seconds_per_day, unbounded,
                    "prescribed terminus velocity, + = advance, - = retreat [m/day]"),
    };
}

std::vector<KeySpec> initial_keys() {
    return {
        path("melange.initial.liggghts_data", [](auto& c) -> auto& { return c.melange.initial.liggghts_data; },
             PathRole::input, "LIGGGHTS data file to import, relative to the scenario file; must exist; empty = build "
             "the scene"),
        path("melange.initial.state_file", [](auto& c) -> auto& { return c.melange.initial.state_file; },
             PathRole::input, "state file of an earlier run (its output.state_path) to continue from, relative to "
             "the scenario file; must exist; empty = none"),
        word("melange.initial.terminus_group",
             [](auto& c) -> auto& { return c.melange.initial.import.terminus_group; },
             Choices<melange::TerminusGroup>{{"distance", melange::TerminusGroup::distance},
                                             {"region", melange::TerminusGroup::region},
                                             {"front_row", melange::TerminusGroup::front_row}},
             "import: which type-1 elements are the terminus: distance (x < xlo + terminus_distance_m), region "
             "(the block from terminus_x_m), front_row (the block from the up-fjord-most element)"),
        real("melange.initial.terminus_distance_m",
             [](auto& c) -> auto& { return c.melange.initial.import.terminus_distance_m; }, positive,
             "import, distance: type-1 elements with x < xlo + this are terminus [m]"),
        real("melange.initial.terminus_x_m", [](auto& c) -> auto& { return c.melange.initial.import.terminus_x_m; },
             unbounded, "import, region: up-fjord end of the terminus block (the decks' xtbot) [m]"),
        real("melange.initial.terminus_length_m",
             [](auto& c) -> auto& { return c.melange.initial.import.terminus_length_m; }, positive,
             "import, region and front_row: along-fjord length of the terminus block (xtermbot - xtbot) [m]"),
        real("melange.initial.side_margin_m", [](auto& c) -> auto& { return c.melange.initial.import.side_margin_m; },
             non_negative,
             "import, region, front_row and corners: the terminus block lies this far inside the box's side "
             "bounds, the corner blocks within it [m]"),
        boolean("melange.initial.freeze_corners",
                [](auto& c) -> auto& { return c.melange.initial.import.freeze_corners; },
                "import: type-1 elements in the four corner blocks become walls (the decks' extrabits)"),
        real("melange.initial.corner_length_m",
             [](auto& c) -> auto& { return c.melange.initial.import.corner_length_m; }, non_negative,
             "import, corners: the down-fjord corner blocks reach this far up-fjord from xhi (the up-fjord ones "
             "run from xlo to the terminus block's end) [m]"),
        word("melange.initial.overlap_policy",
             [](auto& c) -> auto& { return c.melange.initial.import.overlap_policy; },
             Choices<OverlapPolicy>{{"remove", OverlapPolicy::remove}, {"shrink", OverlapPolicy::shrink},
                                    {"keep", OverlapPolicy::keep}},
             "import: what to do with a free element overlapping more than the tolerance"),
        real("melange.initial.overlap_tolerance_m",
             [](auto& c) -> auto& { return c.melange.initial.import.overlap_tolerance_m; }, non_negative,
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
// clang-format on

}  // namespace fjord::config::detail
