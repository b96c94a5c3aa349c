// Scenario loading: defaults, parsing of each key type, overrides, every kind
// of input error, and the resolved echo reloading to the same config.
#include <catch2/catch.hpp>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "config/scenario.hpp"
#include "fjord/error.hpp"
#include "tests/support/sweep_files.hpp"
#include "tests/support/temp_dir.hpp"

using Catch::Matchers::Contains;
using fjord::InputError;
using fjord::config::describe_keys;
using fjord::config::GlacierModel;
using fjord::config::InitialSource;
using fjord::config::load_scenario;
using fjord::config::load_scenario_text;
using fjord::config::MelangeModel;
using fjord::config::OverlapPolicy;
using fjord::config::run_kind;
using fjord::config::RunKind;
using fjord::config::ScenarioConfig;
using fjord::config::SeaIceMode;
using fjord::melange::ChannelShape;
namespace fs = std::filesystem;

using fjord::testing::TempDir;

namespace {

ScenarioConfig load_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return load_scenario_text(text, "/base/dir", overrides);
}

// Every key set to a value different from its default, and consistent across keys.
const char* const all_keys_changed = R"(
[run]
end_time_s = 7200.5
seed = 1234567
threads = 7
progress_interval_s = 0.25
[constants]
ice_density_kg_m3 = 921.5
water_density_kg_m3 = 1031.25
[melange]
model = "dem"
dt_s = 0.0013
dt_safety = 0.35
ice_density_kg_m3 = 915.5
[melange.contact]
normal_modulus_Pa = 1.1e9
tangential_modulus_Pa = 3.3e8
normal_damping_per_m_s = 0.8
tangential_damping_per_m_s = 0.4
friction = 0.45
[melange.drag]
water_density_kg_m3 = 1025.5
skin_coefficient = 0.012
form_coefficient = 0.3
current_x_m_s = 0.05
current_y_m_s = -0.01
[melange.neighbour]
skin_m = 2.5
cell_size_m = 150
[melange.bonds]
radius_factor = 0.8
length_factor = 0.02
youngs_modulus_Pa = 8.5e9
normal_to_shear_stiffness = 2.0
tensile_strength_Pa = 1.5e6
compressive_strength_Pa = 2.5e6
shear_strength_Pa = 6e5
damping_rate_per_s = 1.25
[melange.sea_ice]
mode = "seasonal"
thickness_m = 1.5
table_time_s = [0, 3600.5, 7200]
table_thickness_m = [0.5, 1.25, 0]
landfast = true
max_gap_m = 7.5
refreeze = "continuous"
refreeze_interval_s = 43200
[melange.sea_ice.seasonal]
start_day_of_year = 90.5
freeze_up_day = 320
growth_m_per_day = 0.015
max_thickness_m = 1.8
thinning_start_day = 130
thinning_m_per_day = 0.025
breakup_thickness_m = 0.25
[melange.channel]
shape = "straight"
width_m = 4800
length_m = 25000
head_x_m = -100.0
narrowing_x_m = 9000
narrowing_length_m = 1000
narrowing_m = 900
wall_radius_m = 90
wall_spacing_m = 190
[melange.terminus]
velocity_m_per_day = 37.3
[melange.initial]
liggghts_data = "data/pack.init"
terminus_distance_m = 250
overlap_policy = "shrink"
overlap_tolerance_m = 0.5
radius_min_m = 15
radius_max_m = 400
log_radius_mean = 4.2
log_radius_sd = 0.7
melange_length_m = 10000
packing_fraction = 0.72
buffer_length_m = 4000
buffer_packing_fraction = 0.4
relax_time_s = 900
[[melange.calving_events]]
start_s = 600
width_m = 500
center_y_m = -250.5
speed_m_s = 0.5
duration_s = 60
[[melange.calving_events]]
start_s = 3600.25
width_m = 1200
center_y_m = 100
speed_m_s = -1.5
duration_s = 120
[output]
path = "out/x.h5"
state_path = "out/x.state.h5"
series_interval_s = 5
profile_interval_s = 30
profile_bin_m = 200
snapshot_interval_s = 0
)";

void require_same(const ScenarioConfig& a, const ScenarioConfig& b) {
    CHECK(a.run.end_time_s == b.run.end_time_s);
    CHECK(a.run.seed == b.run.seed);
    CHECK(a.run.threads == b.run.threads);
    CHECK(a.run.progress_interval_s == b.run.progress_interval_s);
    CHECK(a.constants.ice_density_kg_m3 == b.constants.ice_density_kg_m3);
    CHECK(a.constants.water_density_kg_m3 == b.constants.water_density_kg_m3);
    const auto &ma = a.melange, &mb = b.melange;
    CHECK(ma.model == mb.model);
    CHECK(ma.dem.dt_s == mb.dem.dt_s);
    CHECK(ma.dem.dt_safety == mb.dem.dt_safety);
    CHECK(ma.ice_density_kg_m3 == mb.ice_density_kg_m3);
    CHECK(ma.dem.contact.normal_modulus_Pa == mb.dem.contact.normal_modulus_Pa);
    CHECK(ma.dem.contact.tangential_modulus_Pa == mb.dem.contact.tangential_modulus_Pa);
    CHECK(ma.dem.contact.normal_damping_per_m_s == mb.dem.contact.normal_damping_per_m_s);
    CHECK(ma.dem.contact.tangential_damping_per_m_s == mb.dem.contact.tangential_damping_per_m_s);
    CHECK(ma.dem.contact.friction == mb.dem.contact.friction);
    CHECK(ma.dem.drag.water_density_kg_m3 == mb.dem.drag.water_density_kg_m3);
    CHECK(ma.dem.drag.ice_density_kg_m3 == mb.dem.drag.ice_density_kg_m3);
    CHECK(ma.dem.drag.skin_coefficient == mb.dem.drag.skin_coefficient);
    CHECK(ma.dem.drag.form_coefficient == mb.dem.drag.form_coefficient);
    CHECK(ma.dem.drag.current_x_m_s == mb.dem.drag.current_x_m_s);
    CHECK(ma.dem.drag.current_y_m_s == mb.dem.drag.current_y_m_s);
    CHECK(ma.dem.skin_m == mb.dem.skin_m);
    CHECK(ma.dem.bond.radius_factor == mb.dem.bond.radius_factor);
    CHECK(ma.dem.bond.length_factor == mb.dem.bond.length_factor);
    CHECK(ma.dem.bond.youngs_modulus_Pa == mb.dem.bond.youngs_modulus_Pa);
    CHECK(ma.dem.bond.normal_to_shear_stiffness == mb.dem.bond.normal_to_shear_stiffness);
    CHECK(ma.dem.bond.tensile_strength_Pa == mb.dem.bond.tensile_strength_Pa);
    CHECK(ma.dem.bond.compressive_strength_Pa == mb.dem.bond.compressive_strength_Pa);
    CHECK(ma.dem.bond.shear_strength_Pa == mb.dem.bond.shear_strength_Pa);
    CHECK(ma.dem.bond.damping_rate_per_s == mb.dem.bond.damping_rate_per_s);
    CHECK(ma.dem.bond.bending_factor == mb.dem.bond.bending_factor);
    CHECK(ma.dem.bond.damping_model == mb.dem.bond.damping_model);
    CHECK(ma.dem.bond.dashpot_damping_ratio == mb.dem.bond.dashpot_damping_ratio);
    CHECK(ma.dem.sea_ice.landfast == mb.dem.sea_ice.landfast);
    CHECK(ma.dem.sea_ice.max_gap_m == mb.dem.sea_ice.max_gap_m);
    CHECK(ma.dem.sea_ice.refreeze_on_rebuild == mb.dem.sea_ice.refreeze_on_rebuild);
    CHECK(ma.dem.sea_ice.refreeze_interval_s == mb.dem.sea_ice.refreeze_interval_s);
    const auto &sa = a.forcing.sea_ice, &sb = b.forcing.sea_ice;
    CHECK(sa.mode == sb.mode);
    CHECK(sa.thickness_m == sb.thickness_m);
    CHECK(sa.table_time_s == sb.table_time_s);
    CHECK(sa.table_thickness_m == sb.table_thickness_m);
    CHECK(sa.seasonal.start_day_of_year == sb.seasonal.start_day_of_year);
    CHECK(sa.seasonal.freeze_up_day == sb.seasonal.freeze_up_day);
    CHECK(sa.seasonal.growth_m_per_day == sb.seasonal.growth_m_per_day);
    CHECK(sa.seasonal.max_thickness_m == sb.seasonal.max_thickness_m);
    CHECK(sa.seasonal.thinning_start_day == sb.seasonal.thinning_start_day);
    CHECK(sa.seasonal.thinning_m_per_day == sb.seasonal.thinning_m_per_day);
    CHECK(sa.seasonal.breakup_thickness_m == sb.seasonal.breakup_thickness_m);
    CHECK(sa.degree_days.start_day_of_year == sb.degree_days.start_day_of_year);
    CHECK(sa.degree_days.mean_air_C == sb.degree_days.mean_air_C);
    CHECK(sa.degree_days.amplitude_air_C == sb.degree_days.amplitude_air_C);
    CHECK(sa.degree_days.coldest_day == sb.degree_days.coldest_day);
    CHECK(sa.degree_days.freezing_C == sb.degree_days.freezing_C);
    CHECK(sa.degree_days.melt_m_per_degree_day == sb.degree_days.melt_m_per_degree_day);
    CHECK(sa.degree_days.breakup_thickness_m == sb.degree_days.breakup_thickness_m);
    const auto &ba = ma.sea_ice, &bb = mb.sea_ice;
    CHECK(ba.bonds.landfast == bb.bonds.landfast);
    CHECK(ba.bonds.max_gap_m == bb.bonds.max_gap_m);
    CHECK(ba.bonds.refreeze_on_rebuild == bb.bonds.refreeze_on_rebuild);
    CHECK(ba.bonds.refreeze_interval_s == bb.bonds.refreeze_interval_s);
    REQUIRE(ma.calving_events.size() == mb.calving_events.size());
    for (std::size_t i = 0; i < ma.calving_events.size(); ++i) {
        const auto &ea = ma.calving_events[i], &eb = mb.calving_events[i];
        CHECK(ea.start_s == eb.start_s);
        CHECK(ea.width_m == eb.width_m);
        CHECK(ea.center_y_m == eb.center_y_m);
        CHECK(ea.speed_m_s == eb.speed_m_s);
        CHECK(ea.duration_s == eb.duration_s);
    }
    CHECK(ma.dem.cell_size_m == mb.dem.cell_size_m);
    CHECK(ma.channel.shape == mb.channel.shape);
    CHECK(ma.channel.width_m == mb.channel.width_m);
    CHECK(ma.channel.length_m == mb.channel.length_m);
    CHECK(ma.channel.head_x_m == mb.channel.head_x_m);
    CHECK(ma.channel.narrowing_x_m == mb.channel.narrowing_x_m);
    CHECK(ma.channel.narrowing_length_m == mb.channel.narrowing_length_m);
    CHECK(ma.channel.narrowing_m == mb.channel.narrowing_m);
    CHECK(ma.channel.wall_radius_m == mb.channel.wall_radius_m);
    CHECK(ma.channel.wall_spacing_m == mb.channel.wall_spacing_m);
    CHECK(ma.terminus_velocity_m_s == mb.terminus_velocity_m_s);
    const auto &ia = ma.initial, &ib = mb.initial;
    CHECK(ia.source == ib.source);
    CHECK(ia.liggghts_data == ib.liggghts_data);
    CHECK(ia.state_file == ib.state_file);
    CHECK(ia.import.terminus_distance_m == ib.import.terminus_distance_m);
    CHECK(ia.import.overlap_policy == ib.import.overlap_policy);
    CHECK(ia.import.overlap_tolerance_m == ib.import.overlap_tolerance_m);
    CHECK(ia.sizes.radius_min_m == ib.sizes.radius_min_m);
    CHECK(ia.sizes.radius_max_m == ib.sizes.radius_max_m);
    CHECK(ia.sizes.log_radius_mean == ib.sizes.log_radius_mean);
    CHECK(ia.sizes.log_radius_sd == ib.sizes.log_radius_sd);
    CHECK(ia.melange_length_m == ib.melange_length_m);
    CHECK(ia.packing_fraction == ib.packing_fraction);
    CHECK(ia.buffer_length_m == ib.buffer_length_m);
    CHECK(ia.buffer_packing_fraction == ib.buffer_packing_fraction);
    CHECK(ia.relax_time_s == ib.relax_time_s);
    const auto &ga = a.glacier, &gb = b.glacier;
    CHECK(ga.model == gb.model);
    CHECK(ga.params.mode == gb.params.mode);
    CHECK(ga.preset == gb.preset);
    CHECK(ga.params.ice.ice_density_kg_m3 == gb.params.ice.ice_density_kg_m3);
    CHECK(ga.params.ice.water_density_kg_m3 == gb.params.ice.water_density_kg_m3);
    CHECK(ga.params.bed.slope == gb.params.bed.slope);
    CHECK(ga.params.flow.accumulation_m_s == gb.params.flow.accumulation_m_s);
    CHECK(ga.params.terminus.level0_speed_m_s == gb.params.terminus.level0_speed_m_s);
    CHECK(ga.params.calving.tilt_rad == gb.params.calving.tilt_rad);
    CHECK(ga.initial.H_m == gb.initial.H_m);
    CHECK(ga.numerics.solver == gb.numerics.solver);
    CHECK(ga.numerics.rtol == gb.numerics.rtol);
    const auto &fa = a.forcing, &fb = b.forcing;
    CHECK(fa.stand_in.kind == fb.stand_in.kind);
    CHECK(fa.stand_in.time_s == fb.stand_in.time_s);
    CHECK(fa.stand_in.force_N_m == fb.stand_in.force_N_m);
    CHECK(fa.stand_in.surrogate.open_water_force_N_m == fb.stand_in.surrogate.open_water_force_N_m);
    CHECK(fa.stand_in.surrogate.sea_ice_force_N_m == fb.stand_in.surrogate.sea_ice_force_N_m);
    CHECK(fa.stand_in.surrogate.reference_thickness_m == fb.stand_in.surrogate.reference_thickness_m);
    CHECK(fa.stand_in.surrogate.exponent == fb.stand_in.surrogate.exponent);
    CHECK(fa.melt.peak_m_per_day == fb.melt.peak_m_per_day);
    CHECK(fa.melt.start_day == fb.melt.start_day);
    CHECK(fa.melt.end_day == fb.melt.end_day);
    CHECK(fa.melt.start_day_of_year == fb.melt.start_day_of_year);
    CHECK(a.output.path == b.output.path);
    CHECK(a.output.state_path == b.output.state_path);
    CHECK(a.output.series_interval_s == b.output.series_interval_s);
    CHECK(a.output.profile_interval_s == b.output.profile_interval_s);
    CHECK(a.output.profile_bin_m == b.output.profile_bin_m);
    CHECK(a.output.snapshot_interval_s == b.output.snapshot_interval_s);
    CHECK(a.output.glacier_interval_s == b.output.glacier_interval_s);
    CHECK(a.resolved_toml == b.resolved_toml);
}

}  // namespace

TEST_CASE("an empty scenario gives the struct defaults", "[config][scenario]") {
    ScenarioConfig expected;
    expected.melange.dem.drag.ice_density_kg_m3 = expected.melange.ice_density_kg_m3;
    expected.melange.dem.sea_ice = expected.melange.sea_ice.bonds;
    const ScenarioConfig c = load_text("");
    expected.resolved_toml = c.resolved_toml;
    require_same(c, expected);
    CHECK(c.melange.initial.source == InitialSource::builder);
    CHECK(c.melange.initial.liggghts_data.empty());
    CHECK(c.melange.terminus_velocity_m_s == 40.0 / 86400.0);
    CHECK_THAT(c.resolved_toml, Contains("velocity_m_per_day = 40.0"));
    CHECK(c.forcing.sea_ice.mode == SeaIceMode::constant);
    CHECK(c.forcing.sea_ice.thickness_m == 0.0);
    CHECK(c.melange.calving_events.empty());
    CHECK(c.output.state_path.empty());
    // The DEM with a prescribed front: the mélange-only run (glacier.model's default).
    CHECK(c.melange.model == MelangeModel::dem);
    CHECK(c.glacier.model == GlacierModel::prescribed_front);
    CHECK(run_kind(c) == RunKind::melange_only);
    CHECK(c.forcing.stand_in.kind == fjord::forcing::StandInKind::none);
    // One ice density for both models, [constants]: the DEM's is 917 now (was 910).
    CHECK(c.constants.ice_density_kg_m3 == 917.0);
    CHECK(c.constants.water_density_kg_m3 == 1028.0);
    CHECK(c.melange.ice_density_kg_m3 == 917.0);
    CHECK(c.melange.dem.drag.ice_density_kg_m3 == 917.0);
    CHECK(c.melange.dem.drag.water_density_kg_m3 == 1028.0);
}

TEST_CASE("each key type parses", "[config][scenario]") {
    const ScenarioConfig c = load_text(R"(
[run]
end_time_s = 3600        # an integer where a float is expected
seed = 7
[melange.contact]
friction = 0.55
[melange.channel]
shape = "straight"
[melange.initial]
overlap_policy = "keep"
[output]
path = "runs/a.h5"
)");
    CHECK(c.run.end_time_s == 3600.0);
    CHECK(c.run.seed == 7);
    CHECK(c.melange.dem.contact.friction == 0.55);
    CHECK(c.melange.channel.shape == ChannelShape::straight);
    CHECK(c.melange.initial.import.overlap_policy == OverlapPolicy::keep);
    CHECK(c.output.path == fs::path("runs/a.h5"));  // relative to the working directory: left as given
}

TEST_CASE("dotted keys and inline tables are the same keys", "[config][scenario]") {
    const ScenarioConfig c = load_text("melange.contact.friction = 0.2\nmelange.drag = { skin_coefficient = 0.02 }\n");
    CHECK(c.melange.dem.contact.friction == 0.2);
    CHECK(c.melange.dem.drag.skin_coefficient == 0.02);
}

TEST_CASE("terminus velocity is given in m/day and stored in m/s", "[config][scenario]") {
    CHECK(load_text("[melange.terminus]\nvelocity_m_per_day = 86.4\n").melange.terminus_velocity_m_s ==
          Approx(1e-3).epsilon(1e-14));
    CHECK(load_text("", {"melange.terminus.velocity_m_per_day=-20"}).melange.terminus_velocity_m_s ==
          Approx(-20.0 / 86400.0).epsilon(1e-14));
}

TEST_CASE("overrides take precedence over the file, the last one wins", "[config][scenario]") {
    const std::string file = "[melange.contact]\nfriction = 0.5\n[run]\nthreads = 4\n";
    CHECK(load_text(file).melange.dem.contact.friction == 0.5);
    const ScenarioConfig c = load_text(file, {"melange.contact.friction=0.3", "run.threads=8", "run.threads=16"});
    CHECK(c.melange.dem.contact.friction == 0.3);
    CHECK(c.run.threads == 16);
    CHECK_THAT(c.resolved_toml, Contains("friction = 0.3"));
}

TEST_CASE("an override value that is not TOML is a bare string", "[config][scenario]") {
    CHECK(load_text("", {"melange.channel.shape=straight"}).melange.channel.shape == ChannelShape::straight);
    CHECK(load_text("", {"melange.channel.shape=\"straight\""}).melange.channel.shape == ChannelShape::straight);
    CHECK(load_text("", {"output.path=runs/b.h5"}).output.path == fs::path("runs/b.h5"));
    REQUIRE_THROWS_WITH(
        load_text("", {"run.seed=abc"}),
        Contains("key 'run.seed' must be an integer, got string \"abc\"") && Contains("override 'run.seed=abc'"));
}

TEST_CASE("malformed overrides are errors", "[config][scenario]") {
    REQUIRE_THROWS_WITH(load_text("", {"run.seed"}), Contains("override 'run.seed' must have the form key=value"));
    REQUIRE_THROWS_WITH(load_text("", {"=3"}), Contains("must have the form key=value"));
    REQUIRE_THROWS_WITH(load_text("", {" = 3"}), Contains("must have the form key=value"));
    CHECK(load_text("", {"run.seed = 9"}).run.seed == 9);
    REQUIRE_THROWS_WITH(load_text("", {"run.sed=3"}),
                        Contains("unknown key 'run.sed' in override 'run.sed=3'; did you mean 'run.seed'?"));
}

TEST_CASE("an unknown key is an error with the nearest known key", "[config][scenario]") {
    REQUIRE_THROWS_WITH(load_text("[melange.contact]\nfrction = 0.7\n"),
                        Contains("unknown key 'melange.contact.frction' in scenario text:2; "
                                 "did you mean 'melange.contact.friction'?"));
    // A key in the wrong table is found by its last part.
    REQUIRE_THROWS_WITH(load_text("[melange]\nfriction = 0.7\n"),
                        Contains("unknown key 'melange.friction'") && Contains("'melange.contact.friction'"));
    // Nothing close: no guess.
    REQUIRE_THROWS_WITH(load_text("[run]\nbananas = 1\n"), !Contains("did you mean"));
}

TEST_CASE("an unknown table is an error", "[config][scenario]") {
    REQUIRE_THROWS_WITH(
        load_text("[melange.contcat]\nfriction = 0.7\n"),
        Contains("unknown table 'melange.contcat' in scenario text:1; did you mean 'melange.contact'?"));
    // [coupling] exists, but has no keys yet.
    REQUIRE_THROWS_WITH(load_text("[coupling]\ninterval_s = 60\n"),
                        Contains("unknown key 'coupling.interval_s' in scenario text:2"));
    REQUIRE_THROWS_WITH(load_text("[couplng]\n"),
                        Contains("unknown table 'couplng' in scenario text:1; did you mean 'coupling'?"));
    REQUIRE_THROWS_WITH(load_text("[[melange.calving_event]]\nstart_s = 1\n"),
                        Contains("unknown key 'melange.calving_event' in scenario text:1; "
                                 "did you mean 'melange.calving_events'?"));
    REQUIRE_THROWS_WITH(
        load_text("[melange.sea_ice.seasonl]\nfreeze_up_day = 300\n"),
        Contains("unknown table 'melange.sea_ice.seasonl'") && Contains("did you mean 'melange.sea_ice.seasonal'?"));
}

TEST_CASE("a value of the wrong type is an error naming key and value", "[config][scenario]") {
    REQUIRE_THROWS_WITH(load_text("[run]\nseed = \"abc\"\n"),
                        Contains("key 'run.seed' must be an integer, got string \"abc\" (scenario text:2)"));
    REQUIRE_THROWS_WITH(load_text("run.threads = 2.5\n"),
                        Contains("key 'run.threads' must be an integer, got float 2.5"));
    REQUIRE_THROWS_WITH(load_text("run.end_time_s = true\n"),
                        Contains("key 'run.end_time_s' must be a number, got boolean true"));
    REQUIRE_THROWS_WITH(load_text("output.path = 3\n"), Contains("key 'output.path' must be a string, got integer 3"));
    REQUIRE_THROWS_WITH(
        load_text("melange.channel.shape = 1\n"),
        Contains("key 'melange.channel.shape' must be one of \"straight\", \"narrowed\", got integer 1"));
    REQUIRE_THROWS_WITH(load_text("melange = 3\n"), Contains("key 'melange' must be a table of keys, got integer 3"));
    REQUIRE_THROWS_WITH(load_text("[run.seed]\nx = 1\n"), Contains("key 'run.seed' must be an integer, got a table"));
}

TEST_CASE("a value out of range is an error naming the range", "[config][scenario]") {
    REQUIRE_THROWS_WITH(
        load_text("melange.initial.packing_fraction = 1.2\n"),
        Contains("key 'melange.initial.packing_fraction' = 1.2 is out of range: must be > 0 and < 0.9"));
    REQUIRE_THROWS_WITH(load_text("melange.initial.packing_fraction = 0\n"), Contains("is out of range"));
    REQUIRE_THROWS_WITH(load_text("melange.initial.packing_fraction = 0.9\n"), Contains("is out of range"));
    REQUIRE_THROWS_WITH(load_text("run.threads = 0\n"),
                        Contains("key 'run.threads' = 0 is out of range: must be >= 1 and <= 256"));
    REQUIRE_THROWS_WITH(load_text("run.threads = 257\n"), Contains("key 'run.threads' = 257 is out of range"));
    CHECK(load_text("run.threads = 256\n").run.threads == 256);
    REQUIRE_THROWS_WITH(load_text("run.seed = -1\n"), Contains("key 'run.seed' = -1 is out of range: must be >= 0"));
    REQUIRE_THROWS_WITH(load_text("run.end_time_s = 0\n"), Contains("must be > 0"));
    REQUIRE_THROWS_WITH(load_text("melange.dt_safety = 1.01\n"), Contains("must be > 0 and <= 1"));
    CHECK(load_text("melange.dt_safety = 1\n").melange.dem.dt_safety == 1.0);
    CHECK(load_text("melange.dt_s = 0\n").melange.dem.dt_s == 0.0);
    REQUIRE_THROWS_WITH(load_text("melange.dt_s = -0.001\n"), Contains("key 'melange.dt_s' = -0.001 is out of range"));
    REQUIRE_THROWS_WITH(load_text("melange.contact.friction = -0.1\n"), Contains("must be >= 0"));
    REQUIRE_THROWS_WITH(load_text("melange.drag.current_x_m_s = nan\n"), Contains("is not a finite number"));
    REQUIRE_THROWS_WITH(load_text("melange.channel.shape = \"curved\"\n"),
                        Contains("key 'melange.channel.shape' = \"curved\" is not allowed: must be one of "
                                 "\"straight\", \"narrowed\""));
}

TEST_CASE("unknown models are refused, naming the models there are", "[config][scenario]") {
    // prescribed_front was planned; it is available now (the default).
    CHECK(load_text("[glacier]\nmodel = \"prescribed_front\"\n").glacier.model == GlacierModel::prescribed_front);
    REQUIRE_THROWS_WITH(load_text("[glacier]\nmodel = \"full_stokes\"\n"),
                        Contains("key 'glacier.model' = \"full_stokes\" is not allowed: must be one of "
                                 "\"two_stage\", \"level0\", \"prescribed_front\""));
    REQUIRE_THROWS_WITH(load_text("melange.model = \"lattice\"\n"),
                        Contains("key 'melange.model' = \"lattice\" is not allowed: must be one of "
                                 "\"dem\", \"surrogate\", \"prescribed\", \"none\""));
    // The stand-ins are available: with a glacier model the glacier then runs alone.
    CHECK(run_kind(load_text("melange.model = \"surrogate\"\nglacier.model = \"two_stage\"\n")) ==
          RunKind::glacier_only);
    CHECK(run_kind(load_text("")) == RunKind::melange_only);
}

TEST_CASE("glacier.preset sets every glacier key before the file's own values", "[config][scenario][glacier]") {
    const ScenarioConfig c =
        load_text("[glacier]\npreset = \"verification-glacier-1\"\n[glacier.bed]\nslope = -3e-3\n");
    CHECK(c.glacier.params.terminus.theta_0 == 0.7);  // from the preset
    CHECK(c.glacier.params.bed.b0_m == -100.0);
    CHECK(c.glacier.params.bed.slope == -3e-3);  // the file's override
    CHECK(load_text("", {"glacier.preset=verification-glacier-2"}).glacier.params.bed.slope == 1e-3);
    REQUIRE_THROWS_WITH(load_text("[glacier]\npreset = \"jakobshavn\"\n"),
                        Contains("unknown preset \"jakobshavn\"") && Contains("\"jakobshavn-like\""));
    const std::string glacier_run = "melange.model = \"surrogate\"\nglacier.model = \"two_stage\"\n";
    REQUIRE_THROWS_WITH(load_text(glacier_run + "[glacier.terminus]\ntheta_min = 2.0\n"),
                        Contains("glacier.terminus.theta_0") && Contains("theta_min"));
    REQUIRE_THROWS_WITH(load_text(glacier_run + "[glacier.initial]\nH_m = -5.0\n"),
                        Contains("glacier.initial.H_m") && Contains(">= 0"));
    // The glacier's own checks are those of a glacier run: a mélange-only run does not use them.
    CHECK(load_text("[glacier.terminus]\ntheta_min = 2.0\n").glacier.params.terminus.theta_min == 2.0);
}

TEST_CASE("every problem is reported in one message, file problems in line order", "[config][scenario]") {
    try {
        load_text("[run]\nthreads = 0\nseed = \"x\"\n[melange]\nbogus = 1\n", {"run.end_time_s=-1"});
        FAIL("expected an InputError");
    } catch (const InputError& e) {
        const std::string m = e.what();
        CHECK_THAT(m, Contains("4 problems in the scenario:"));
        const auto threads = m.find("run.threads"), seed = m.find("run.seed"), bogus = m.find("melange.bogus"),
                   end = m.find("run.end_time_s");
        CHECK(threads < seed);
        CHECK(seed < bogus);
        CHECK(bogus < end);
    }
}

TEST_CASE("malformed TOML reports file, line and column", "[config][scenario]") {
    REQUIRE_THROWS_WITH(load_text("[run]\nseed = 1\nthreads = = 2\n"),
                        Contains("TOML syntax error in scenario text at line 3, column"));
    const TempDir dir;
    const fs::path file = dir.write("bad.toml", "[run]\nend_time_s = 10\n[melange\n");
    REQUIRE_THROWS_WITH(load_scenario(file), Contains("TOML syntax error in " + file.string() + " at line 3"));
}

TEST_CASE("a missing scenario file is an error", "[config][scenario]") {
    const TempDir dir;
    REQUIRE_THROWS_AS(load_scenario(dir.path() / "nope.toml"), InputError);
    REQUIRE_THROWS_WITH(load_scenario(dir.path() / "nope.toml"),
                        Contains("cannot read scenario file '" + (dir.path() / "nope.toml").string() + "': ") &&
                            Contains("No such file"));
    REQUIRE_THROWS_WITH(load_scenario(dir.path()), Contains("is a directory"));
}

TEST_CASE("cross-key checks name both keys", "[config][scenario]") {
    REQUIRE_THROWS_WITH(load_text("[melange.initial]\nradius_min_m = 100\nradius_max_m = 50\n"),
                        Contains("key 'melange.initial.radius_max_m' = 50.0 must be > "
                                 "key 'melange.initial.radius_min_m' = 100.0"));
    REQUIRE_THROWS_WITH(load_text("[melange.channel]\nwidth_m = 4000\nnarrowing_m = 2000\n"),
                        Contains("key 'melange.channel.narrowing_m' = 2000.0 must be < half of "
                                 "key 'melange.channel.width_m' = 4000.0"));
    // A straight channel does not use the narrowing.
    CHECK(load_text("[melange.channel]\nshape = \"straight\"\nwidth_m = 4000\nnarrowing_m = 2000\n")
              .melange.channel.narrowing_m == 2000.0);
    REQUIRE_THROWS_WITH(load_text("[melange.channel]\nwall_spacing_m = 300\n"),
                        Contains("melange.channel.wall_spacing_m") && Contains("melange.channel.wall_radius_m") &&
                            Contains("melange.initial.radius_min_m"));
    REQUIRE_THROWS_WITH(load_text("[melange.initial]\nmelange_length_m = 15000\nbuffer_length_m = 6000\n"),
                        Contains("melange.initial.buffer_length_m") && Contains("melange.channel.length_m"));
    REQUIRE_THROWS_WITH(load_text("[melange.initial]\nbuffer_length_m = 2000\nbuffer_packing_fraction = 0.8\n"),
                        Contains("key 'melange.initial.buffer_packing_fraction' = 0.8 must be < "
                                 "key 'melange.initial.packing_fraction' = 0.75"));
    REQUIRE_THROWS_WITH(load_text("melange.initial.log_radius_mean = 12\n"),
                        Contains("melange.initial.log_radius_mean") && Contains("would not finish"));
    REQUIRE_THROWS_WITH(load_text("output.path = \"\"\n"), Contains("key 'output.path' must not be empty"));
}

TEST_CASE("liggghts_data is resolved against the scenario file's directory", "[config][scenario]") {
    const TempDir dir;
    const fs::path file = dir.write("scenarios/s.toml", "[melange.initial]\nliggghts_data = \"../data/pack.init\"\n");
    // An input file must exist at load, found where the path resolves to.
    REQUIRE_THROWS_WITH(load_scenario(file),
                        Contains("key 'melange.initial.liggghts_data' = \"" +
                                 (dir.path() / "data/pack.init").lexically_normal().string() + "\" does not exist"));
    dir.write("data/pack.init", "not read at load\n");
    const ScenarioConfig c = load_scenario(file);
    CHECK(c.melange.initial.source == InitialSource::liggghts);
    CHECK(c.melange.initial.liggghts_data == (dir.path() / "data/pack.init").lexically_normal());
    const fs::path absolute = dir.write("abs/x.init", "not read at load\n");
    CHECK(load_text("melange.initial.liggghts_data = " + fjord::config::toml_string(absolute.string()) + "\n")
              .melange.initial.liggghts_data == absolute);
    CHECK(load_scenario_text("melange.initial.liggghts_data = \"x.init\"\n", dir.path() / "abs")
              .melange.initial.liggghts_data == absolute);
    // Empty means: build the scene.
    CHECK(load_text("melange.initial.liggghts_data = \"\"\n").melange.initial.source == InitialSource::builder);
}

TEST_CASE("resolved_toml reloads to the identical config", "[config][scenario]") {
    const TempDir dir;  // the input files the scenarios name exist (their contents are not read at load)
    dir.write("data/pack.init", "not read at load\n");
    dir.write("spun_up.h5", "not read at load\n");
    const auto load_text = [&](const std::string& text) { return load_scenario_text(text, dir.path()); };
    const ScenarioConfig first = load_text(all_keys_changed);
    const ScenarioConfig again = load_scenario_text(first.resolved_toml, "/elsewhere");
    require_same(first, again);
    // The file really changed every key: nothing equals the default's echo line.
    const ScenarioConfig defaults = load_text("");
    CHECK(first.melange.initial.source == InitialSource::liggghts);
    CHECK(first.melange.channel.shape != defaults.melange.channel.shape);
    CHECK(first.run.seed != defaults.run.seed);
    CHECK(first.forcing.sea_ice.mode != defaults.forcing.sea_ice.mode);
    CHECK(first.melange.sea_ice.bonds.landfast != defaults.melange.sea_ice.bonds.landfast);
    CHECK(first.melange.calving_events.size() == 2);
    CHECK(first.constants.ice_density_kg_m3 != defaults.constants.ice_density_kg_m3);
    CHECK(first.constants.water_density_kg_m3 != defaults.constants.water_density_kg_m3);
    CHECK(first.melange.ice_density_kg_m3 == 915.5);             // the model's own key wins
    CHECK(first.glacier.params.ice.ice_density_kg_m3 == 921.5);  // follows [constants]
    CHECK(first.glacier.params.ice.water_density_kg_m3 == 1031.25);
    CHECK_THAT(first.resolved_toml, Contains("table_time_s = [0.0, 3600.5, 7200.0]"));
    CHECK_THAT(first.resolved_toml, Contains("[[melange.calving_events]]\nstart_s = 600.0 "));
    // A run continued from a state file round-trips too.
    const ScenarioConfig continued = load_text("melange.initial.state_file = \"spun_up.h5\"\n");
    CHECK(continued.melange.initial.source == InitialSource::state);
    require_same(continued, load_scenario_text(continued.resolved_toml, "/elsewhere"));
    // Defaults round-trip too, and so does awkward text.
    require_same(defaults, load_scenario_text(defaults.resolved_toml, "/elsewhere"));
    const ScenarioConfig odd = load_text("output.path = 'a \"quoted\" \\ path\t.h5'\n");
    require_same(odd, load_scenario_text(odd.resolved_toml, "/elsewhere"));
}

TEST_CASE("converted velocities reload bit-identically", "[config][scenario]") {
    for (double v = -97.3; v < 500.0; v += 3.71) {
        const ScenarioConfig c = load_text("", {"melange.terminus.velocity_m_per_day=" + std::to_string(v)});
        const ScenarioConfig again = load_scenario_text(c.resolved_toml, "/elsewhere");
        REQUIRE(again.melange.terminus_velocity_m_s == c.melange.terminus_velocity_m_s);
    }
}

TEST_CASE("describe_keys lists every key with type, default and range", "[config][scenario]") {
    const std::string d = describe_keys();
    CHECK_THAT(d, Contains("| key "));
    CHECK_THAT(d, Contains("melange.contact.friction"));
    CHECK_THAT(d, Contains("| melange.initial.packing_fraction "));
    CHECK_THAT(d, Contains("> 0 and < 0.9"));
    CHECK_THAT(d, Contains("| two_stage, level0, prescribed_front "));
    CHECK_THAT(d, Contains("| dem, surrogate, prescribed, none "));
    CHECK_THAT(d, Contains("| constants.ice_density_kg_m3 ") && Contains("| constants.water_density_kg_m3 "));
    CHECK_THAT(d, !Contains("planned"));
    CHECK_THAT(d, Contains("| straight, narrowed "));
    CHECK_THAT(d, Contains("| melange.calving_events[].start_s "));
    CHECK_THAT(d, Contains("| melange.sea_ice.table_time_s ") && Contains("| array of float "));
    CHECK_THAT(d, Contains("| melange.sea_ice.landfast ") && Contains("| bool "));
    // Every key of the echo is described, each event key once (the keys that
    // follow a constant are echoed as comments: "# name = value  # follows ...").
    const ScenarioConfig c = load_text("[[melange.calving_events]]\n");
    std::size_t keys = 0;
    std::istringstream lines(c.resolved_toml);
    for (std::string line; std::getline(lines, line);)
        if (!line.empty() && line[0] != '[' && (line[0] != '#' || line.find("# follows constants.") != std::string::npos))
            ++keys;
    std::size_t rows = 0;
    for (std::size_t at = d.find("\n| "); at != std::string::npos; at = d.find("\n| ", at + 1)) ++rows;
    CHECK(rows == keys);
}

// ---- sea ice, bonds, calving events, state files

TEST_CASE("sea-ice keys parse into the forcing and the bond settings, which reach the DEM", "[config][scenario]") {
    const ScenarioConfig c = load_text(R"(
[melange.sea_ice]
mode = "constant"
thickness_m = 2
landfast = true
max_gap_m = 5
refreeze = "continuous"
refreeze_interval_s = 3600
)");
    // The thickness is forcing (forcing/sea_ice.hpp); the bonds are the mélange's.
    CHECK(c.forcing.sea_ice.mode == SeaIceMode::constant);
    CHECK(c.forcing.sea_ice.thickness_m == 2.0);
    const auto& s = c.melange.sea_ice;
    CHECK(s.bonds.landfast);
    CHECK(s.bonds.max_gap_m == 5.0);
    CHECK(s.bonds.refreeze_on_rebuild);
    CHECK(s.bonds.refreeze_interval_s == 3600.0);
    // The DEM sees the bond settings through DemParams.
    CHECK(c.melange.dem.sea_ice.landfast);
    CHECK(c.melange.dem.sea_ice.max_gap_m == 5.0);
    CHECK(c.melange.dem.sea_ice.refreeze_on_rebuild);
    CHECK_FALSE(load_text("melange.sea_ice.refreeze = \"interval\"\n").melange.dem.sea_ice.refreeze_on_rebuild);
    CHECK(load_text("", {"melange.sea_ice.max_gap_m=0"}).melange.dem.sea_ice.max_gap_m == 0.0);
    CHECK(load_text("melange.sea_ice.thickness_m = 0\n").forcing.sea_ice.thickness_m == 0.0);
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.thickness_m = -0.1\n"),
                        Contains("key 'melange.sea_ice.thickness_m' = -0.1 is out of range: must be >= 0"));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.max_gap_m = -1\n"), Contains("must be >= 0"));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.refreeze_interval_s = 0\n"), Contains("must be > 0"));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.mode = \"monthly\"\n"),
                        Contains("key 'melange.sea_ice.mode' = \"monthly\" is not allowed: must be one of "
                                 "\"constant\", \"table\", \"seasonal\", \"degree_days\""));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.refreeze = \"daily\"\n"),
                        Contains("must be one of \"interval\", \"continuous\""));
}

TEST_CASE("a bool key takes TOML true and false, and true/false from --set", "[config][scenario]") {
    CHECK(load_text("melange.sea_ice.landfast = true\n").melange.sea_ice.bonds.landfast);
    CHECK_FALSE(load_text("melange.sea_ice.landfast = false\n").melange.sea_ice.bonds.landfast);
    CHECK(load_text("", {"melange.sea_ice.landfast=true"}).melange.sea_ice.bonds.landfast);
    CHECK_FALSE(load_text("melange.sea_ice.landfast = true\n", {"melange.sea_ice.landfast=false"})
                    .melange.sea_ice.bonds.landfast);
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.landfast = \"true\"\n"),
                        Contains("key 'melange.sea_ice.landfast' must be true or false, got string \"true\""));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.landfast = 1\n"), Contains("must be true or false, got integer 1"));
    REQUIRE_THROWS_WITH(load_text("", {"melange.sea_ice.landfast=yes"}),
                        Contains("must be true or false, got string \"yes\""));
    CHECK_THAT(load_text("melange.sea_ice.landfast = true\n").resolved_toml, Contains("landfast = true "));
}

TEST_CASE("array keys take numbers, integers included", "[config][scenario]") {
    const ScenarioConfig c = load_text(R"(
[melange.sea_ice]
mode = "table"
table_time_s = [0, 1800.5, 7200]
table_thickness_m = [0.0, 1, 2.5]
)");
    CHECK(c.forcing.sea_ice.mode == SeaIceMode::table);
    CHECK(c.forcing.sea_ice.table_time_s == std::vector<double>{0.0, 1800.5, 7200.0});
    CHECK(c.forcing.sea_ice.table_thickness_m == std::vector<double>{0.0, 1.0, 2.5});
    const ScenarioConfig o = load_text("", {"melange.sea_ice.mode=table", "melange.sea_ice.table_time_s=[0, 60]",
                                            "melange.sea_ice.table_thickness_m=[1,2]"});
    CHECK(o.forcing.sea_ice.table_time_s == std::vector<double>{0.0, 60.0});
    CHECK(o.forcing.sea_ice.table_thickness_m == std::vector<double>{1.0, 2.0});
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.table_time_s = 5\n"),
                        Contains("key 'melange.sea_ice.table_time_s' must be an array of numbers, got integer 5"));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.table_time_s = [0, \"1 h\"]\n"),
                        Contains("must be an array of numbers, got an array holding string \"1 h\""));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.table_time_s = [0, true]\n"),
                        Contains("got an array holding boolean true"));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.table_thickness_m = [1, -0.5]\n"),
                        Contains("key 'melange.sea_ice.table_thickness_m' = [1.0, -0.5] is out of range: "
                                 "every element must be >= 0"));
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.table_time_s = [0, inf]\n"),
                        Contains("holds a number that is not finite"));
}

TEST_CASE("table mode needs two non-empty arrays of equal length, times increasing", "[config][scenario]") {
    REQUIRE_THROWS_WITH(load_text("melange.sea_ice.mode = \"table\"\n"),
                        Contains("key 'melange.sea_ice.mode' = \"table\" needs key 'melange.sea_ice.table_time_s' "
                                 "and key 'melange.sea_ice.table_thickness_m', both non-empty"));
    REQUIRE_THROWS_WITH(
        load_text("[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [0, 10]\n"),
        Contains("needs key 'melange.sea_ice.table_time_s' and key 'melange.sea_ice.table_thickness_m'"));
    REQUIRE_THROWS_WITH(
        load_text("[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [0, 10]\ntable_thickness_m = [1, 2, 3]\n"),
        Contains("key 'melange.sea_ice.table_time_s' has 2 values but key 'melange.sea_ice.table_thickness_m' has 3"));
    REQUIRE_THROWS_WITH(
        load_text("[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [0, 10, 10]\ntable_thickness_m = [1, 2, 3]\n"),
        Contains("key 'melange.sea_ice.table_time_s' must be strictly increasing") &&
            Contains("melange.sea_ice.table_thickness_m") && Contains("element 2 = 10.0 follows 10.0"));
    REQUIRE_THROWS_WITH(
        load_text("[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [5, 0]\ntable_thickness_m = [1, 2]\n"),
        Contains("strictly increasing"));
    // One knot is a valid (constant) table.
    CHECK(load_text("[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [0]\ntable_thickness_m = [1]\n")
              .forcing.sea_ice.table_thickness_m.size() == 1);
    // The table rules apply when the table is used, like the narrowing of a narrowed channel.
    CHECK(load_text("[melange.sea_ice]\ntable_time_s = [5, 0]\ntable_thickness_m = [1]\n").forcing.sea_ice.mode ==
          SeaIceMode::constant);
}

TEST_CASE("seasonal keys parse and are checked", "[config][scenario]") {
    const ScenarioConfig c = load_text(R"(
[melange.sea_ice]
mode = "seasonal"
[melange.sea_ice.seasonal]
start_day_of_year = 100
freeze_up_day = 300.5
growth_m_per_day = 0.01
max_thickness_m = 1.5
thinning_start_day = 140
thinning_m_per_day = 0.02
breakup_thickness_m = 0
)");
    const auto& s = c.forcing.sea_ice.seasonal;
    CHECK(c.forcing.sea_ice.mode == SeaIceMode::seasonal);
    CHECK(s.start_day_of_year == 100.0);
    CHECK(s.freeze_up_day == 300.5);
    CHECK(s.growth_m_per_day == 0.01);
    CHECK(s.max_thickness_m == 1.5);
    CHECK(s.thinning_start_day == 140.0);
    CHECK(s.thinning_m_per_day == 0.02);
    CHECK(s.breakup_thickness_m == 0.0);
    for (const char* day : {"start_day_of_year", "freeze_up_day", "thinning_start_day"}) {
        const std::string key = std::string("melange.sea_ice.seasonal.") + day;
        REQUIRE_THROWS_WITH(load_text("", {key + "=365"}),
                            Contains("key '" + key + "' = 365.0 is out of range: must be >= 0 and < 365"));
        REQUIRE_THROWS_WITH(load_text("", {key + "=-1"}), Contains("is out of range"));
        CHECK_NOTHROW(load_text("", {key + "=364.5"}));
    }
    for (const char* rate : {"growth_m_per_day", "max_thickness_m", "thinning_m_per_day"})
        REQUIRE_THROWS_WITH(load_text("", {std::string("melange.sea_ice.seasonal.") + rate + "=0"}),
                            Contains("must be > 0"));
    REQUIRE_THROWS_WITH(load_text("", {"melange.sea_ice.seasonal.breakup_thickness_m=-0.1"}), Contains("must be >= 0"));
    REQUIRE_THROWS_WITH(
        load_text(
            "[melange.sea_ice]\nmode = \"seasonal\"\nseasonal = { max_thickness_m = 1, breakup_thickness_m = 1 }\n"),
        Contains("key 'melange.sea_ice.seasonal.breakup_thickness_m' = 1.0 must be < "
                 "key 'melange.sea_ice.seasonal.max_thickness_m' = 1.0"));
    REQUIRE_THROWS_WITH(
        load_text(
            "[melange.sea_ice]\nmode = \"seasonal\"\nseasonal = { freeze_up_day = 100, thinning_start_day = 100 }\n"),
        Contains("key 'melange.sea_ice.seasonal.thinning_start_day' = 100.0 must differ from "
                 "key 'melange.sea_ice.seasonal.freeze_up_day' = 100.0"));
}

TEST_CASE("bond keys parse into DemParams::bond", "[config][scenario]") {
    const ScenarioConfig c = load_text(R"(
[melange.bonds]
radius_factor = 0.5
length_factor = 0.05
youngs_modulus_Pa = 1e9
normal_to_shear_stiffness = 3
tensile_strength_Pa = 2e6
compressive_strength_Pa = 4e6
shear_strength_Pa = 1e6
damping_rate_per_s = 0
bending_factor = 0.5
damping_model = "kelvin_voigt"
dashpot_damping_ratio = 0.3
)");
    const auto& b = c.melange.dem.bond;
    CHECK(b.radius_factor == 0.5);
    CHECK(b.length_factor == 0.05);
    CHECK(b.youngs_modulus_Pa == 1e9);
    CHECK(b.normal_to_shear_stiffness == 3.0);
    CHECK(b.tensile_strength_Pa == 2e6);
    CHECK(b.compressive_strength_Pa == 4e6);
    CHECK(b.shear_strength_Pa == 1e6);
    CHECK(b.damping_rate_per_s == 0.0);
    CHECK(b.bending_factor == 0.5);
    CHECK(b.damping_model == fjord::melange::laws::BondDamping::kelvin_voigt);
    CHECK(b.dashpot_damping_ratio == 0.3);
    for (const char* key : {"radius_factor", "length_factor", "youngs_modulus_Pa", "normal_to_shear_stiffness",
                            "tensile_strength_Pa", "compressive_strength_Pa", "shear_strength_Pa"})
        REQUIRE_THROWS_WITH(
            load_text("", {std::string("melange.bonds.") + key + "=0"}),
            Contains(std::string("key 'melange.bonds.") + key + "' = 0.0 is out of range: must be > 0"));
    REQUIRE_THROWS_WITH(load_text("", {"melange.bonds.damping_rate_per_s=-1"}), Contains("must be >= 0"));
    REQUIRE_THROWS_WITH(load_text("", {"melange.bonds.bending_factor=1.5"}), Contains("must be >= 0 and <= 1"));
    CHECK(load_text("", {"melange.bonds.bending_factor=0"}).melange.dem.bond.bending_factor == 0.0);
    REQUIRE_THROWS_WITH(load_text("", {"melange.bonds.dashpot_damping_ratio=1.1"}), Contains("must be >= 0 and <= 1"));
    REQUIRE_THROWS_WITH(load_text("", {"melange.bonds.damping_model=\"voigt\""}),
                        Contains("must be one of \"maxwell\", \"kelvin_voigt\""));
    CHECK(load_text("").melange.dem.bond.damping_model == fjord::melange::laws::BondDamping::maxwell);
    // The default is the original 0.995 per step at 2 ms as a rate, echoed exactly.
    const ScenarioConfig d = load_text("");
    CHECK(load_scenario_text(d.resolved_toml, "/x").melange.dem.bond.damping_rate_per_s ==
          fjord::melange::laws::BondParams{}.damping_rate_per_s);
}

TEST_CASE("calving events are read from [[melange.calving_events]] tables", "[config][scenario]") {
    const ScenarioConfig c = load_text(R"(
[[melange.calving_events]]
start_s = 3600
width_m = 500
center_y_m = -200
speed_m_s = 0.5
duration_s = 60
[[melange.calving_events]]
start_s = 7200
)");
    REQUIRE(c.melange.calving_events.size() == 2);
    const auto& a = c.melange.calving_events[0];
    CHECK(a.start_s == 3600.0);
    CHECK(a.width_m == 500.0);
    CHECK(a.center_y_m == -200.0);
    CHECK(a.speed_m_s == 0.5);
    CHECK(a.duration_s == 60.0);
    // Keys left out take the CalvingEvent defaults.
    const auto& b = c.melange.calving_events[1];
    const fjord::melange::CalvingEvent defaults;
    CHECK(b.start_s == 7200.0);
    CHECK(b.width_m == defaults.width_m);
    CHECK(b.center_y_m == defaults.center_y_m);
    CHECK(b.speed_m_s == defaults.speed_m_s);
    CHECK(b.duration_s == defaults.duration_s);
    // Inline form and an empty list.
    CHECK(load_text("melange.calving_events = [{ start_s = 1 }, { start_s = 1 }]\n").melange.calving_events.size() ==
          2);
    CHECK(load_text("melange.calving_events = []\n").melange.calving_events.empty());
}

TEST_CASE("calving event errors name the event", "[config][scenario]") {
    REQUIRE_THROWS_WITH(
        load_text("[[melange.calving_events]]\nstart_s = 1\n[[melange.calving_events]]\nsped_m_s = 2\n"),
        Contains("unknown key 'melange.calving_events[1].sped_m_s' in scenario text:4; "
                 "did you mean 'melange.calving_events[1].speed_m_s'?"));
    REQUIRE_THROWS_WITH(load_text("[[melange.calving_events]]\nwidth_m = 0\n"),
                        Contains("key 'melange.calving_events[0].width_m' = 0.0 is out of range: must be > 0 "
                                 "(scenario text:2)"));
    REQUIRE_THROWS_WITH(load_text("[[melange.calving_events]]\nstart_s = -1\n"), Contains("must be >= 0"));
    REQUIRE_THROWS_WITH(load_text("[[melange.calving_events]]\nduration_s = 0\n"), Contains("must be > 0"));
    REQUIRE_THROWS_WITH(load_text("[[melange.calving_events]]\nspeed_m_s = \"fast\"\n"),
                        Contains("key 'melange.calving_events[0].speed_m_s' must be a number, got string \"fast\""));
    REQUIRE_THROWS_WITH(load_text("[melange.calving_events]\nstart_s = 1\n"),
                        Contains("key 'melange.calving_events' must be an array of tables "
                                 "([[melange.calving_events]]), got a table"));
    REQUIRE_THROWS_WITH(load_text("melange.calving_events = [1]\n"),
                        Contains("key 'melange.calving_events[0]' must be a table of keys, got integer 1"));
    REQUIRE_THROWS_WITH(load_text("[[melange.calving_events]]\n[melange.calving_events.extra]\nx = 1\n"),
                        Contains("unknown table 'melange.calving_events[0].extra'"));
}

TEST_CASE("calving events must be in order of start_s", "[config][scenario]") {
    REQUIRE_THROWS_WITH(
        load_text("[[melange.calving_events]]\nstart_s = 200\n[[melange.calving_events]]\nstart_s = 100\n"),
        Contains("key 'melange.calving_events[1].start_s' = 100.0 is before "
                 "key 'melange.calving_events[0].start_s' = 200.0: list the calving events in order of start_s"));
    // Two blocks at the same time are fine.
    CHECK(load_text("[[melange.calving_events]]\nstart_s = 100\n[[melange.calving_events]]\nstart_s = 100\n")
              .melange.calving_events.size() == 2);
}

TEST_CASE("calving events cannot be set by --set", "[config][scenario]") {
    for (const char* o : {"melange.calving_events=[]", "melange.calving_events=[{start_s=1}]",
                          "melange.calving_events[0].start_s=5", "melange={calving_events=[{start_s=1}]}"})
        REQUIRE_THROWS_WITH(load_text("[[melange.calving_events]]\n", {o}),
                            Contains("melange.calving_events cannot be set by --set") &&
                                Contains("[[melange.calving_events]] tables in the scenario file"));
}

TEST_CASE("state_file is resolved against the scenario file and excludes liggghts_data", "[config][scenario]") {
    const TempDir dir;
    const fs::path scenario = dir.write("scenarios/s.toml", "[melange.initial]\nstate_file = \"../runs/spin.h5\"\n");
    REQUIRE_THROWS_WITH(load_scenario(scenario), Contains("key 'melange.initial.state_file' = \"" +
                                                          (dir.path() / "runs/spin.h5").lexically_normal().string() +
                                                          "\" does not exist"));
    dir.write("runs/spin.h5", "not read at load\n");
    const ScenarioConfig c = load_scenario(scenario);
    CHECK(c.melange.initial.source == InitialSource::state);
    CHECK(c.melange.initial.state_file == (dir.path() / "runs/spin.h5").lexically_normal());
    CHECK(load_scenario_text("", dir.path() / "runs", {"melange.initial.state_file=spin.h5"}).melange.initial.state_file ==
          dir.path() / "runs/spin.h5");
    CHECK(load_text("melange.initial.state_file = \"\"\n").melange.initial.source == InitialSource::builder);
    dir.write("a.init", "not read at load\n");
    dir.write("b.h5", "not read at load\n");
    const std::string d = dir.path().string();
    REQUIRE_THROWS_WITH(
        load_scenario_text("[melange.initial]\nliggghts_data = \"a.init\"\nstate_file = \"b.h5\"\n", dir.path()),
        Contains("key 'melange.initial.liggghts_data' = \"" + d + "/a.init\" and key 'melange.initial.state_file' = \"" +
                 d + "/b.h5\" are both set"));
}

TEST_CASE("output.state_path is kept relative to the working directory", "[config][scenario]") {
    CHECK(load_text("output.state_path = \"runs/s.h5\"\n").output.state_path == fs::path("runs/s.h5"));
    CHECK(load_text("").output.state_path.empty());
    REQUIRE_THROWS_WITH(load_text("[output]\npath = \"r.h5\"\nstate_path = \"r.h5\"\n"),
                        Contains("key 'output.path' and key 'output.state_path' are one file (\"r.h5\")"));
}

TEST_CASE("no output of a run is one of its inputs or another of its outputs", "[config][scenario]") {
    const TempDir dir;
    const fs::path scenario = dir.path() / "s.toml";
    {
        std::ofstream(scenario) << "[run]\nend_time_s = 10\n";
        std::ofstream(dir.path() / "scene.init") << "not read at load\n";
        std::ofstream(dir.path() / "spin.state.h5") << "not read at load\n";
    }
    const auto refused = [&](const std::vector<std::string>& sets, const std::string& message) {
        INFO(message);
        REQUIRE_THROWS_WITH(load_scenario(scenario, sets), Contains(message));
    };
    const std::string d = dir.path().string();
    // The result over the scenario, through "..": refused before any work.
    refused({"output.path=\"" + d + "/sub/../s.toml\""},
            "key 'output.path' (\"" + d + "/sub/../s.toml\") is the scenario file");
    // The state over the data file the run imports, and the result's sidecar over it too.
    refused({"melange.initial.liggghts_data=\"scene.init\"", "output.state_path=\"" + d + "/scene.init\""},
            "key 'output.state_path' (\"" + d + "/scene.init\") is key 'melange.initial.liggghts_data'");
    refused({"melange.initial.liggghts_data=\"scene.xdmf\"", "output.path=\"" + d + "/scene.h5\""},
            "the XDMF sidecar of key 'output.path' (\"" + d + "/scene.xdmf\") is key 'melange.initial.liggghts_data'");
    // The result over the state file the run continues, through a link.
    fs::create_symlink(dir.path() / "spin.state.h5", dir.path() / "link.h5");
    refused({"melange.initial.state_file=\"spin.state.h5\"", "output.path=\"" + d + "/link.h5\""},
            "key 'output.path' (\"" + d + "/link.h5\") is key 'melange.initial.state_file'");
    // One output over another: the state over the result's sidecar or .partial.
    refused({"output.path=\"" + d + "/r.h5\"", "output.state_path=\"" + d + "/r.xdmf\""},
            "the XDMF sidecar of key 'output.path' and key 'output.state_path' are one file");
    refused({"output.path=\"" + d + "/r.h5\"", "output.state_path=\"" + d + "/r.h5.partial\""},
            "the .partial of key 'output.path' and key 'output.state_path' are one file");
    // A result named .xdmf would be its own sidecar.
    refused({"output.path=\"" + d + "/r.xdmf\""}, "key 'output.path' and the XDMF sidecar of key 'output.path'");
    CHECK(load_scenario(scenario, {"output.path=\"" + d + "/r.h5\"", "output.state_path=\"" + d + "/r.state.h5\""})
              .output.state_path == fs::path(d + "/r.state.h5"));
}

TEST_CASE("the refreeze interval reaches the DEM", "[config][scenario]") {
    // The DEM schedules every refreeze after the first from DemParams::sea_ice
    // (melange/bonds.hpp); the first comes from the scenario's bond settings.
    // Both must hold the key's value.
    const ScenarioConfig c = load_text("melange.sea_ice.refreeze_interval_s = 3600\n");
    CHECK(c.melange.sea_ice.bonds.refreeze_interval_s == 3600.0);
    CHECK(c.melange.dem.sea_ice.refreeze_interval_s == 3600.0);
}

// ---- [constants], the run kinds, [coupling]

TEST_CASE("[constants] set the densities of both models unless a model key is given", "[config][scenario]") {
    SECTION("defaults follow the constants") {
        const ScenarioConfig c = load_text("[constants]\nice_density_kg_m3 = 900\nwater_density_kg_m3 = 1020\n");
        CHECK(c.constants.ice_density_kg_m3 == 900.0);
        CHECK(c.constants.water_density_kg_m3 == 1020.0);
        CHECK(c.melange.ice_density_kg_m3 == 900.0);
        CHECK(c.melange.dem.drag.ice_density_kg_m3 == 900.0);  // form drag uses the element density
        CHECK(c.melange.dem.drag.water_density_kg_m3 == 1020.0);
        CHECK(c.glacier.params.ice.ice_density_kg_m3 == 900.0);
        CHECK(c.glacier.params.ice.water_density_kg_m3 == 1020.0);
        // From --set as from the file.
        const ScenarioConfig o = load_text("", {"constants.ice_density_kg_m3=905"});
        CHECK(o.melange.ice_density_kg_m3 == 905.0);
        CHECK(o.glacier.params.ice.ice_density_kg_m3 == 905.0);
        CHECK(o.glacier.params.ice.water_density_kg_m3 == 1028.0);
    }
    SECTION("a model key given overrides, wherever it stands") {
        // The model key before the constant in the file, and one equal to the
        // default: given is given, whatever the value.
        const ScenarioConfig c = load_text(
            "[melange]\nice_density_kg_m3 = 917\n[constants]\nice_density_kg_m3 = 900\nwater_density_kg_m3 = 1020\n"
            "[glacier.ice]\nwater_density_kg_m3 = 1025\n");
        CHECK(c.melange.ice_density_kg_m3 == 917.0);
        CHECK(c.melange.dem.drag.ice_density_kg_m3 == 917.0);
        CHECK(c.glacier.params.ice.ice_density_kg_m3 == 900.0);
        CHECK(c.melange.dem.drag.water_density_kg_m3 == 1020.0);
        CHECK(c.glacier.params.ice.water_density_kg_m3 == 1025.0);
        const ScenarioConfig o =
            load_text("constants.water_density_kg_m3 = 1020\n",
                      {"melange.drag.water_density_kg_m3=1030", "constants.ice_density_kg_m3=880"});
        CHECK(o.melange.dem.drag.water_density_kg_m3 == 1030.0);
        CHECK(o.glacier.params.ice.water_density_kg_m3 == 1020.0);
        CHECK(o.melange.ice_density_kg_m3 == 880.0);
    }
    SECTION("the glacier preset does not override the constants") {
        const ScenarioConfig c =
            load_text("[glacier]\npreset = \"verification-glacier-1\"\n[constants]\nice_density_kg_m3 = 900\n");
        CHECK(c.glacier.params.ice.ice_density_kg_m3 == 900.0);
        CHECK(c.glacier.params.terminus.theta_0 == 0.7);  // the preset's own value
    }
    SECTION("the resolved echo reloads identically") {
        for (const char* text : {"", "[constants]\nice_density_kg_m3 = 900\nwater_density_kg_m3 = 1020.5\n",
                                 "constants.ice_density_kg_m3 = 900\nmelange.ice_density_kg_m3 = 910\n"
                                 "glacier.ice.water_density_kg_m3 = 1025\n"}) {
            INFO(text);
            const ScenarioConfig c = load_text(text);
            CHECK_THAT(c.resolved_toml, Contains("\n[constants]\nice_density_kg_m3 = "));
            const ScenarioConfig again = load_scenario_text(c.resolved_toml, "/elsewhere");
            require_same(c, again);
            CHECK(again.melange.dem.drag.ice_density_kg_m3 == c.melange.dem.drag.ice_density_kg_m3);
            CHECK(again.melange.dem.drag.water_density_kg_m3 == c.melange.dem.drag.water_density_kg_m3);
        }
    }
    SECTION("the constants are checked like any key") {
        REQUIRE_THROWS_WITH(load_text("constants.ice_density_kg_m3 = 0\n"),
                            Contains("key 'constants.ice_density_kg_m3' = 0.0 is out of range: must be > 0"));
        REQUIRE_THROWS_WITH(load_text("[constants]\nwater_densty_kg_m3 = 1000\n"),
                            Contains("did you mean 'constants.water_density_kg_m3'?"));
    }
}

TEST_CASE("melange.model and glacier.model together choose the run", "[config][scenario]") {
    using fjord::forcing::StandInKind;
    SECTION("the DEM with a prescribed front is a melange-only run") {
        for (const char* text : {"", "melange.model = \"dem\"\n", "glacier.model = \"prescribed_front\"\n",
                                 "[melange]\nmodel = \"dem\"\n[glacier]\nmodel = \"prescribed_front\"\n"}) {
            INFO(text);
            const ScenarioConfig c = load_text(text);
            CHECK(c.glacier.model == GlacierModel::prescribed_front);
            CHECK(run_kind(c) == RunKind::melange_only);
        }
    }
    SECTION("a stand-in with a glacier model is a glacier-only run") {
        const std::vector<std::pair<std::string, StandInKind>> stand_ins{{"surrogate", StandInKind::surrogate},
                                                                         {"prescribed", StandInKind::prescribed},
                                                                         {"none", StandInKind::none}};
        for (const auto& [melange, kind] : stand_ins)
            for (const auto& [glacier, model, mode] :
                 {std::tuple{std::string("two_stage"), GlacierModel::two_stage, fjord::glacier::GlacierMode::two_stage},
                  std::tuple{std::string("level0"), GlacierModel::level0, fjord::glacier::GlacierMode::level0}}) {
                const std::string text = "melange.model = \"" + melange + "\"\nglacier.model = \"" + glacier +
                                         "\"\nmelange.prescribed = { time_s = [0, 60], force_N_m = [1e7, 2e7] }\n";
                INFO(text);
                const ScenarioConfig c = load_text(text);
                CHECK(run_kind(c) == RunKind::glacier_only);
                CHECK(c.glacier.model == model);
                CHECK(c.glacier.params.mode == mode);  // derived from glacier.model
                CHECK(c.forcing.stand_in.kind == kind);
                // The same from --set.
                CHECK(run_kind(load_text("melange.prescribed = { time_s = [0], force_N_m = [0] }\n",
                                         {"melange.model=" + melange, "glacier.model=" + glacier})) ==
                      RunKind::glacier_only);
            }
    }
    SECTION("the DEM with a glacier model is a coupled run, once the two agree") {
        for (const char* glacier : {"two_stage", "level0"}) {
            // The glacier's terminus as wide as the channel, the one thing they must agree on.
            const std::string text =
                std::string("glacier.model = \"") + glacier + "\"\nglacier.terminus.width_m = 5000.0\n";
            INFO(text);
            CHECK(run_kind(load_text(text)) == RunKind::coupled);
            REQUIRE_THROWS_WITH(load_text("", {std::string("glacier.model=") + glacier}),
                                Contains("key 'glacier.terminus.width_m' = 4000.0 contradicts the channel's width "
                                         "at the terminus, 5000.0 m"));
            CHECK(load_text(text + "glacier.calving.width_fraction = 0.5\n").glacier.params.calving.width_fraction ==
                  0.5);  // a partial-width event steps the whole line back by f_w l_b (coupling/exchange.hpp)
            REQUIRE_THROWS_WITH(load_text(text + "coupling.dt_min_s = 100\ncoupling.dt_max_s = 50\n"),
                                Contains("set dt_max_s >= dt_min_s"));
            // Surrogate phases move the waiting mélange along a straight channel.
            REQUIRE_THROWS_WITH(load_text(text + "coupling.surrogate_phases = true\n"),
                                Contains("needs a built straight channel"));
            const std::string straight = text + "coupling.surrogate_phases = true\nmelange.channel.shape = \"straight\"\n";
            CHECK(load_text(straight).coupling.surrogate_phases);
            REQUIRE_THROWS_WITH(load_text(straight + "coupling.surrogate_quiet_s = 10\n"),
                                Contains("a calved block must be released before the DEM waits"));
            REQUIRE_THROWS_WITH(load_text(straight + "coupling.surrogate_below_thickness_m = 1.5\n"),
                                Contains("set below <= above"));
            REQUIRE_THROWS_WITH(load_text(straight + "[[melange.calving_events]]\nstart_s = 10\n"),
                                Contains("do not go together"));
        }
    }
    SECTION("a stand-in with a prescribed front is refused: nothing to simulate") {
        for (const char* melange : {"surrogate", "prescribed", "none"}) {
            const std::string text = std::string("melange.model = \"") + melange + "\"\n";
            INFO(text);
            REQUIRE_THROWS_WITH(
                load_text(text),
                Contains("melange.model = a stand-in with glacier.model = \"prescribed_front\" leaves nothing to "
                         "simulate: set glacier.model = \"two_stage\" or \"level0\" for a glacier run, or "
                         "melange.model = \"dem\" for a mélange run"));
            REQUIRE_THROWS_WITH(load_text(text + "glacier.model = \"prescribed_front\"\n"),
                                Contains("leaves nothing to simulate"));
        }
    }
    SECTION("the pair is checked only once every key is valid") {
        REQUIRE_THROWS_WITH(load_text("melange.model = \"surrogate\"\nrun.seed = -1\n"),
                            Contains("key 'run.seed' = -1 is out of range") && !Contains("nothing to simulate"));
    }
}

TEST_CASE("a coupled run refuses per-model densities that differ", "[config][scenario]") {
    // Every problem is in one message.
    const auto problems = [](const std::string& text) {
        try {
            load_text(text);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        FAIL("expected an InputError for:\n" << text);
        return std::string();
    };
    const std::string coupled = "glacier.model = \"two_stage\"\nglacier.terminus.width_m = 5000.0\n";
    const std::string ice = problems(coupled + "melange.ice_density_kg_m3 = 910\n");
    CHECK_THAT(ice, Contains("key 'melange.ice_density_kg_m3' = 910.0 contradicts key "
                             "'glacier.ice.ice_density_kg_m3' = 917.0: both models must use one value; set "
                             "constants.* instead of the per-model keys"));
    const std::string water = problems(coupled + "[glacier.ice]\nwater_density_kg_m3 = 1025\n");
    CHECK_THAT(water, Contains("key 'melange.drag.water_density_kg_m3' = 1028.0 contradicts key "
                               "'glacier.ice.water_density_kg_m3' = 1025.0"));
    const std::string both =
        problems(coupled + "melange.ice_density_kg_m3 = 910\nmelange.drag.water_density_kg_m3 = 1020\n");
    CHECK_THAT(both, Contains("2 problems in the scenario:"));
    // Set through [constants] they agree.
    CHECK(load_text(coupled + "[constants]\nice_density_kg_m3 = 910\nwater_density_kg_m3 = 1020\n")
              .melange.ice_density_kg_m3 == 910.0);
    // Per-model keys that agree are not a contradiction either.
    CHECK(load_text(coupled + "melange.ice_density_kg_m3 = 910\nglacier.ice.ice_density_kg_m3 = 910\n")
              .glacier.params.ice.ice_density_kg_m3 == 910.0);
    // A run with one model may set them apart.
    CHECK(load_text("melange.ice_density_kg_m3 = 910\n").melange.ice_density_kg_m3 == 910.0);
    CHECK(load_text("melange.model = \"none\"\nglacier.model = \"two_stage\"\nmelange.ice_density_kg_m3 = 910\n")
              .glacier.params.ice.ice_density_kg_m3 == 917.0);
}

TEST_CASE("[coupling] is accepted empty", "[config][scenario]") {
    CHECK(run_kind(load_text("[coupling]\n")) == RunKind::melange_only);
    CHECK_NOTHROW(load_text("coupling = {}\n"));
    CHECK_NOTHROW(load_text("[run]\nseed = 3\n[coupling]\n[output]\nseries_interval_s = 5\n"));
    // No keys yet: any key in it is unknown, and it is a table.
    REQUIRE_THROWS_WITH(load_text("", {"coupling.interval_s=60"}),
                        Contains("unknown key 'coupling.interval_s' in override 'coupling.interval_s=60'"));
    REQUIRE_THROWS_WITH(load_text("coupling = 3\n"), Contains("key 'coupling' must be a table of keys, got integer 3"));
}

TEST_CASE("a glacier run's keys round-trip through the resolved echo", "[config][scenario][glacier]") {
    const ScenarioConfig first = load_text(R"(
[constants]
ice_density_kg_m3 = 915
[melange]
model = "prescribed"
[melange.prescribed]
time_s = [0, 86400.5, 172800]
force_N_m = [1e7, 2.5e7, 0]
[melange.surrogate]
open_water_force_N_m = 1e5
sea_ice_force_N_m = 3e7
reference_thickness_m = 1.5
exponent = 1.25
[melange.sea_ice]
mode = "degree_days"
[melange.sea_ice.degree_days]
start_day_of_year = 200
mean_air_C = -8
amplitude_air_C = 14
coldest_day = 50
freezing_C = -1.9
melt_m_per_degree_day = 0.012
breakup_thickness_m = 0.2
[glacier]
model = "level0"
preset = "verification-glacier-1"
[glacier.bed]
slope = -2.5e-3
[glacier.flow]
accumulation_m_per_year = 0.37
[glacier.level0]
speed_m_per_day = 12.3
[glacier.frontal_melt]
peak_m_per_day = 1.5
start_day = 160
end_day = 250
[glacier.numerics]
solver = "rosenbrock4"
rtol = 1e-7
[output]
glacier_interval_s = 3600
)");
    CHECK(run_kind(first) == RunKind::glacier_only);
    CHECK(first.forcing.stand_in.kind == fjord::forcing::StandInKind::prescribed);
    CHECK(first.forcing.melt.start_day_of_year == 200.0);  // follows the degree-day cycle in use
    CHECK(first.glacier.params.ice.ice_density_kg_m3 == 915.0);
    const ScenarioConfig again = load_scenario_text(first.resolved_toml, "/elsewhere");
    require_same(first, again);
}

TEST_CASE("describe_keys filters by prefix and writes the Markdown page", "[config][scenario]") {
    const std::string all = describe_keys();
    const std::string constants = describe_keys("constants");
    CHECK_THAT(constants, Contains("| constants.ice_density_kg_m3 ") && Contains("| constants.water_density_kg_m3 "));
    std::istringstream lines(constants);
    std::vector<std::string> rows;
    for (std::string line; std::getline(lines, line);) rows.push_back(line);
    REQUIRE(rows.size() == 4);  // header, rule, two keys
    CHECK(rows[0].starts_with("| key "));
    CHECK(rows[1].starts_with("|---"));
    for (std::size_t i = 2; i < rows.size(); ++i) CHECK(rows[i].starts_with("| constants."));
    CHECK_THAT(describe_keys("melange.calving_events"), Contains("| melange.calving_events[].start_s "));
    CHECK_THAT(describe_keys("glacier.model"), Contains("prescribed_front") && !Contains("glacier.preset"));
    REQUIRE_THROWS_AS(describe_keys("bogus"), InputError);
    REQUIRE_THROWS_WITH(describe_keys("bogus"), Contains("no scenario key starts with 'bogus'"));
    // The Markdown page: a title and an introduction before the same table.
    const std::string page = describe_keys({}, true);
    CHECK(page.starts_with("# Scenario keys\n\n"));
    CHECK_THAT(page, Contains("fjord keys --markdown"));
    // The same table, unless a cell held a '|' (escaped in Markdown, which widens its column).
    if (page.find("\\|") == std::string::npos) CHECK_THAT(page, Contains("\n\n" + all + "\n## Resource limits\n"));
    // ... and after it the resource limits, each with its figure.
    CHECK_THAT(page, Contains("| DEM steps | ") && Contains("| 1e+12 |") && Contains("| series rows | "));
}

TEST_CASE("an echoed scenario still follows a constant set later", "[config][scenario]") {
    const ScenarioConfig echoed = load_text("");
    const ScenarioConfig again = load_text(echoed.resolved_toml, {"constants.ice_density_kg_m3=900"});
    CHECK(again.melange.ice_density_kg_m3 == 900.0);
    CHECK(again.glacier.params.ice.ice_density_kg_m3 == 900.0);
    const ScenarioConfig given = load_text("[melange]\nice_density_kg_m3 = 910\n");
    const ScenarioConfig kept = load_text(given.resolved_toml, {"constants.ice_density_kg_m3=900"});
    CHECK(kept.melange.ice_density_kg_m3 == 910.0);  // given: it stays
    CHECK(kept.glacier.params.ice.ice_density_kg_m3 == 900.0);
}

TEST_CASE("a run with both models refuses a terminus width or speed the models would disagree on",
          "[config][scenario]") {
    using Catch::Matchers::Contains;
    const std::string coupled = "glacier.model = \"two_stage\"\n";
    // The default glacier width (4 km) is not the default channel's 5 km.
    REQUIRE_THROWS_WITH(load_text(coupled), Contains("glacier.terminus.width_m' = 4000.0 contradicts the channel's "
                                                     "width at the terminus, 5000.0 m"));
    REQUIRE_THROWS_WITH(load_text(coupled + "[glacier.terminus]\nwidth_m = 5000\n[melange.terminus]\n"
                                            "velocity_m_per_day = 40\n"),
                        Contains("melange.terminus.velocity_m_per_day' is the speed of a prescribed front") &&
                            !Contains("contradicts the channel"));
    // A mélange-only run keeps both keys as they are.
    CHECK_NOTHROW(load_text("[melange.terminus]\nvelocity_m_per_day = 40\n"));
}

// Found by fuzz/fuzz_scenario.cpp on its seed quickstart.toml: the echo of a
// coupled run gave melange.terminus.velocity_m_per_day a value, which a run
// with the glacier refuses, so `fjord check` output and the /config of every
// coupled result file did not load as a scenario.
TEST_CASE("the echo of every shipped scenario reloads to the same config, coupled runs included",
          "[config][scenario]") {
    const std::string coupled = "glacier.model = \"two_stage\"\n[glacier.terminus]\nwidth_m = 5000\n";
    const ScenarioConfig first = load_text(coupled);
    REQUIRE(run_kind(first) == RunKind::coupled);
    CHECK_THAT(first.resolved_toml, Contains("# velocity_m_per_day = 40.0") && Contains("the glacier moves the terminus"));
    const ScenarioConfig again = load_scenario_text(first.resolved_toml, "/elsewhere");
    require_same(first, again);
    CHECK(again.resolved_toml == first.resolved_toml);
    // A mélange-only run still echoes the speed as a value.
    CHECK_THAT(load_text("").resolved_toml, Contains("\nvelocity_m_per_day = 40.0"));
    for (const auto& entry : fs::directory_iterator(fs::path(FJORD_SOURCE_DIR) / "scenarios")) {
        if (entry.path().extension() != ".toml") continue;
        if (fjord::testing::is_sweep_file(entry.path())) continue;  // tests/ensemble loads those
        INFO(entry.path());
        // A scenario whose input file is not here (spring_cascade.toml before
        // its spin-up, an import of ../shared/data in a user's clone) loads
        // only once that file exists: without it, it is checked as a built scene.
        std::vector<std::string> sets;
        try {
            (void)fjord::config::load_scenario(entry.path());
        } catch (const InputError& e) {
            const std::string what = e.what();
            bool missing_input = false;
            for (const char* key : {"melange.initial.state_file", "melange.initial.liggghts_data"})
                if (what.find(std::string("key '") + key + "'") != std::string::npos) {
                    sets.push_back(std::string(key) + "=\"\"");
                    missing_input = true;
                }
            if (!missing_input) throw;
        }
        const ScenarioConfig shipped = fjord::config::load_scenario(entry.path(), sets);
        const ScenarioConfig reloaded = load_scenario_text(shipped.resolved_toml, "/elsewhere");
        require_same(shipped, reloaded);
        CHECK(reloaded.resolved_toml == shipped.resolved_toml);
    }
}

// Found by fuzz/fuzz_scenario.cpp: toml++ 3.3.0 reaches undefined behaviour
// (TOML_UNREACHABLE) when it asks whether some non-ASCII characters are
// whitespace (common/fjord/toml_guard.hpp); such text is refused before it parses.
TEST_CASE("non-ASCII text where toml++ 3.3 would misread it is refused before parsing", "[config][scenario]") {
    const auto error_of = [](const std::string& text) -> std::string {
        try {
            load_text(text);
        } catch (const InputError& e) {
            return e.what();
        }
        return "no InputError";
    };
    // Never valid TOML: outside strings and comments, at a key, after a value, in an array, in a table name.
    CHECK_THAT(error_of("[run]\n\xc3\xa9 = 1\n"),
               Contains("TOML syntax error in scenario text at line 2, column 1: '\xc3\xa9' (\\u00E9) outside a "
                        "string or comment: TOML allows only ASCII there"));
    CHECK_THAT(error_of("run.seed = 1\xc3\xa9\n"), Contains("line 1, column 13: '\xc3\xa9' (\\u00E9) outside"));
    CHECK_THAT(error_of("run.seed = 1 \xc2\xa7\n"), Contains("line 1, column 14") && Contains("outside"));
    CHECK_THAT(error_of("a = [1, \xe3\x80\x81]\n"), Contains("(\\u3001) outside"));
    CHECK_THAT(error_of("[m\xc3\xa9lange]\n"), Contains("line 1, column 3") && Contains("outside"));
    CHECK_THAT(error_of("run.seed = 1\n\xff\n"), Contains("line 2, column 1: the byte 0xFF outside"));
    // After a backslash in a multi-line basic string: invalid as an escape,
    // valid after a line-ending backslash, refused either way with how to write it.
    CHECK_THAT(error_of("output.path = \"\"\"\\\xc3\xa9\"\"\"\n"), Contains("right after a backslash"));
    CHECK_THAT(error_of("output.path = \"\"\"a\\\n\n   \xc3\xa9.h5\"\"\"\n"),
               Contains("line 3, column 4: '\xc3\xa9' (\\u00E9) starts the text after a line-ending backslash") &&
                   Contains("write it as that \\u escape"));
    // Non-ASCII text in strings and comments is read as ever, quotes and escapes included.
    const ScenarioConfig ok = load_text("# m\xc3\xa9lange\n[output] # \xc3\xa9\n"
                                        "path = \"r\xc3\xa9sultats/\\\"\xc3\xa9\\\".h5\"\n"
                                        "state_path = \"\"\"\\\n  t\xc3\xa9t\xc3\xa9.h5\"\"\"\n");
    CHECK(ok.output.path == "r\xc3\xa9sultats/\"\xc3\xa9\".h5");
    CHECK(ok.output.state_path == "t\xc3\xa9t\xc3\xa9.h5");
    CHECK(load_text("[output]\nstate_path = '''\n\xc3\xa9t\xc3\xa9'''''\n").output.state_path == "\xc3\xa9t\xc3\xa9''");
    // A --set value that is not TOML toml++ can read is a bare string, as any other non-TOML value.
    CHECK(load_text("", {"output.path=r\xc3\xa9sultats/run.h5"}).output.path == "r\xc3\xa9sultats/run.h5");
    CHECK(load_text("", {"output.path=\"\xc3\xa9.h5\""}).output.path == "\xc3\xa9.h5");
}

// Found by fuzz/fuzz_scenario.cpp: the suggestion for an unknown key
// compared it with every known name however long it was.
TEST_CASE("an unknown key far longer than any known one gets no suggestion", "[config][scenario]") {
    const std::string key(100000, 'x');
    REQUIRE_THROWS_WITH(load_text(key + " = 1\n"), Contains("unknown key 'xxx") && !Contains("did you mean"));
    REQUIRE_THROWS_WITH(load_text("[run]\nsed = 1\n"), Contains("did you mean 'run.seed'?"));
}

// Found by fuzz/fuzz_scenario.cpp: a --set value with bytes that are not
// UTF-8 was taken as a bare string, and the echo then held bytes no TOML
// string may hold, so it did not load.
TEST_CASE("an override value that is not UTF-8 text is refused", "[config][scenario]") {
    for (const std::string bad : {"r\xc3", "\xed\xa0\x80", "\xc0\xaf", "\xf4\x90\x80\x80", "a\xff", "\x80"}) {
        INFO(bad);
        REQUIRE_THROWS_WITH(load_text("", {"output.path=" + bad}),
                            Contains("override 'output.path=") && Contains("the value is not UTF-8 text"));
    }
    for (const std::string good : {"r\xc3\xa9sultats.h5", "\xf0\x9f\x98\x80.h5", "\xe4\xb8\x80/\xef\xbf\xbd.h5"}) {
        const ScenarioConfig c = load_text("", {"output.path=" + good});
        CHECK(c.output.path == good);
        CHECK(load_scenario_text(c.resolved_toml, "/elsewhere").output.path == good);
    }
}
