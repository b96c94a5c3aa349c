// The run loop on small scenes: state files continue a run exactly,
// refreezing keeps its interval, calving events run through the loop, and
// the output cadence never changes the physics.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "io/state_file.hpp"
#include "coupling/run.hpp"
#include "config/scenario.hpp"
#include "fjord/error.hpp"
#include "tests/support/bonded_scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
namespace h5 = fjord::io::h5;
using namespace fjord::coupling;
using fjord::config::load_scenario;
using fjord::config::load_scenario_text;
using fjord::config::ScenarioConfig;
using fjord::io::read_state;
using fjord::testing::TempDir;

namespace {

const char* const k_scene = fjord::testing::k_bonded_scene;

ScenarioConfig config(const TempDir& dir, const std::string& name, double end_s, const std::string& extra,
                      double snapshot_interval_s = 0, const std::vector<std::string>& overrides = {}) {
    std::ostringstream s;
    s << "[run]\nend_time_s = " << end_s << "\nthreads = 2\nprogress_interval_s = 1000\n"
      << "[melange.initial]\nliggghts_data = \"" << (dir.path() / "scene.init").string()
      << "\"\nterminus_distance_m = 150\n[melange]\nice_density_kg_m3 = 910.0\n"
      << "[melange.terminus]\nvelocity_m_per_day = 4000\n"
      << "[melange.sea_ice]\nthickness_m = 1.0\nlandfast = true\nrefreeze_interval_s = 5\n"
      << "[output]\npath = \"" << (dir.path() / (name + ".h5")).string() << "\"\nseries_interval_s = 1\n"
      << "snapshot_interval_s = " << snapshot_interval_s << "\n"
      << extra;
    return load_scenario_text(s.str(), dir.path(), overrides);
}

std::vector<double> series(const fs::path& file, const std::string& name) {
    const h5::File f = h5::open_file_read_only(file);
    return h5::read_doubles(h5::open_dataset(f.id(), "/series/" + name).id());
}

// The final states of two runs agree bit for bit.
void check_same_state(const fjord::melange::MelangeState& a, const fjord::melange::MelangeState& b) {
    REQUIRE(a.time_s == b.time_s);
    CHECK(a.sea_ice_thickness_m == b.sea_ice_thickness_m);
    CHECK(a.elements.x_m == b.elements.x_m);
    CHECK(a.elements.y_m == b.elements.y_m);
    CHECK(a.elements.vx_m_s == b.elements.vx_m_s);
    CHECK(a.elements.omega_rad_s == b.elements.omega_rad_s);
    CHECK(a.elements.fx_N == b.elements.fx_N);
    CHECK(a.elements.kind == b.elements.kind);
    CHECK(a.elements.id == b.elements.id);
    CHECK(a.bonds.i == b.bonds.i);
    CHECK(a.bonds.normal_N == b.bonds.normal_N);
    CHECK(a.bonds.moment_N_m == b.bonds.moment_N_m);
    CHECK(a.bond_counters.formed == b.bond_counters.formed);
    CHECK(a.bond_counters.broken_tension == b.bond_counters.broken_tension);
    CHECK(a.next_refreeze_s == b.next_refreeze_s);
    CHECK(a.half_vx_m_s == b.half_vx_m_s);
}

// Runs a scenario text (no snapshots) to dir/name.h5 with a final state file, and reads that.
fjord::melange::MelangeState run_to_state(const TempDir& dir, const std::string& scene, const std::string& name,
                                          std::vector<std::string> sets) {
    const fs::path state = dir.path() / (name + ".state.h5");
    sets.push_back("output.path=\"" + (dir.path() / (name + ".h5")).string() + "\"");
    sets.push_back("output.state_path=\"" + state.string() + "\"");
    sets.push_back("output.snapshot_interval_s=0");
    run_scenario(load_scenario_text(scene, dir.path(), sets));
    return read_state(state);
}

// A pack of ~470 icebergs built in a short straight channel.
const char* const k_built =
    "[run]\nthreads = 2\nprogress_interval_s = 1000\n"
    "[melange.channel]\nshape = \"straight\"\nwidth_m = 1500\nlength_m = 3000\n"
    "[melange.initial]\nmelange_length_m = 1500\npacking_fraction = 0.7\nrelax_time_s = 60\n"
    "log_radius_mean = 3.3\nlog_radius_sd = 0.4\nradius_max_m = 80\n";

}  // namespace

TEST_CASE("a run continued from a state file equals the uninterrupted run bit for bit", "[coupling][state][threads]") {
    TempDir dir;
    dir.write("scene.init", k_scene);
    const fs::path first = dir.path() / "first.state.h5", second = dir.path() / "second.state.h5",
                   whole = dir.path() / "whole.state.h5";
    auto state_path = [](const fs::path& p) { return "output.state_path=\"" + p.string() + "\""; };
    run_scenario(config(dir, "a", 20.0, "", 0, {state_path(first)}));
    run_scenario(config(dir, "b", 40.0, "", 0, {state_path(second), "melange.initial.liggghts_data=\"\"",
                                                 "melange.initial.state_file=\"" + first.string() + "\""}));
    run_scenario(config(dir, "c", 40.0, "", 0, {state_path(whole)}));
    const fjord::melange::MelangeState a = read_state(second), b = read_state(whole);
    REQUIRE(b.bonds.size() > 0);
    check_same_state(a, b);
}

TEST_CASE("refreezing runs on its interval, imported bonds act from the start", "[coupling][bond][threads]") {
    TempDir dir;
    dir.write("scene.init", k_scene);
    run_scenario(config(dir, "r", 12.0, ""));
    const fs::path out = dir.path() / "r.h5";
    const std::vector<double> t = series(out, "time_s"), formed = series(out, "bonds_formed"),
                              count = series(out, "bond_count");
    REQUIRE(t.size() >= 13);
    CHECK(count[0] == 2);  // the file's bonds
    for (std::size_t k = 0; k < t.size(); ++k) {
        INFO("t = " << t[k]);
        if (t[k] < 5.0) CHECK(formed[k] == 0);    // imported bonds: the first refreeze is one interval on
        if (t[k] >= 5.0) CHECK(formed[k] >= 1);   // #5-#6 (9 m) and the landfast pairs freeze at t = 5 s
        if (k > 0 && t[k - 1] >= 5.0 && t[k] < 10.0) CHECK(formed[k] == formed[k - 1]);  // nothing in between
    }
}

TEST_CASE("a calving event runs through the loop and the block leaves the buttressing force",
          "[coupling][calving][threads]") {
    TempDir dir;
    dir.write("scene.init", k_scene);
    const std::string event = "[[melange.calving_events]]\nstart_s = 2\nwidth_m = 450\ncenter_y_m = 0\n"
                              "speed_m_s = 0.5\nduration_s = 4\n";
    run_scenario(config(dir, "k", 10.0, event, 1.0));
    const fs::path out = dir.path() / "k.h5";
    const h5::File f = h5::open_file_read_only(out);
    auto kinds = [&](const char* snap) { return h5::read_uint8s(h5::open_dataset(f.id(), snap).id()); };
    auto xs = [&](const char* snap) { return h5::read_doubles(h5::open_dataset(f.id(), snap).id()); };
    const auto before = kinds("/snapshots/000001/kind"), during = kinds("/snapshots/000004/kind"),
               after = kinds("/snapshots/000008/kind");
    std::size_t calving = 0, terminus_during = 0;
    for (std::size_t i = 0; i < during.size(); ++i) {
        calving += during[i] == 3;
        terminus_during += during[i] == 2;
        if (during[i] == 3) {
            CHECK(before[i] == 2);  // it was terminus
            CHECK(after[i] == 0);   // and is a free iceberg after
        }
    }
    CHECK(calving == 2);  // both terminus disks within |y| <= 225 m
    CHECK(terminus_during == 0);
    // The block moved 0.5 m/s for 2 s between t = 2 s and t = 4 s.
    const auto x1 = xs("/snapshots/000002/x_m"), x3 = xs("/snapshots/000004/x_m");
    for (std::size_t i = 0; i < during.size(); ++i)
        if (during[i] == 3) CHECK(x3[i] - x1[i] == Approx(1.0).margin(0.01));
}

TEST_CASE("a glacier-only run writes its series and events with units", "[coupling][run][glacier]") {
    const TempDir dir;
    const fs::path out = dir.path() / "glacier.h5";
    const ScenarioConfig cfg = load_scenario(FJORD_SOURCE_DIR "/scenarios/glacier_seasonal.toml",
                                             {"run.end_time_s=31536000.0", "output.path=\"" + out.string() + "\""});
    const RunSummary summary = run_scenario(cfg);
    CHECK_THAT(summary.text, Catch::Matchers::Contains("events per year"));
    REQUIRE(fs::exists(out));
    const h5::File f = h5::open_file_read_only(out);
    for (const char* name : {"time_s", "H_m", "L_m", "front_x_m", "extension_m", "theta", "F_filtered_N_m", "u_g_m_s"}) {
        INFO(name);
        const h5::Dataset d = h5::open_dataset(f.id(), std::string("glacier/") + name);
        CHECK(h5::shape(d.id()) == std::vector<hsize_t>{366});  // t = 0 and one row per day
        CHECK(!h5::read_string_attribute(d.id(), "units").empty());
    }
    const h5::Dataset event_times = h5::open_dataset(f.id(), "events/time_s");
    const std::vector<double> t = h5::read_doubles(event_times.id());
    CHECK(t.size() > 20);
    CHECK(std::is_sorted(t.begin(), t.end()));
    for (const char* name : {"width_m", "length_m", "thickness_m"}) {
        const h5::Dataset d = h5::open_dataset(f.id(), std::string("events/") + name);
        CHECK(h5::shape(d.id()) == std::vector<hsize_t>{t.size()});
        CHECK(h5::read_string_attribute(d.id(), "units") == "m");
    }
    const h5::Group config = h5::open_group(f.id(), "config");
    CHECK(h5::read_uint64_attribute(config.id(), "complete") == 1);
}

// Sea ice thinning through the run (a table: the DEM follows it at every
// step) with refreezing and a calving event: the same run with series every
// 10 s and every 37 s (and other profile and snapshot settings) ends in the
// same state, bit for bit.
TEST_CASE("the output cadence does not change the physics", "[coupling][run][threads][long]") {
    TempDir dir;
    dir.write("scene.init", k_scene);
    const std::string extra =
        "[[melange.calving_events]]\nstart_s = 23\nwidth_m = 200\ncenter_y_m = 100\nspeed_m_s = 0.3\nduration_s = 5\n";
    const std::vector<std::string> thinning = {"melange.sea_ice.mode=\"table\"", "melange.sea_ice.table_time_s=[0, 60]",
                                               "melange.sea_ice.table_thickness_m=[1.0, 0.4]"};
    auto run = [&](const std::string& name, std::vector<std::string> sets) {
        for (const auto& t : thinning) sets.push_back(t);
        sets.push_back("output.state_path=\"" + (dir.path() / (name + ".state.h5")).string() + "\"");
        run_scenario(config(dir, name, 60.0, extra, 0, sets));
        return read_state(dir.path() / (name + ".state.h5"));
    };
    const auto a = run("every10", {"output.series_interval_s=10", "output.snapshot_interval_s=20"});
    const auto b = run("every37", {"output.series_interval_s=37", "output.profile_interval_s=7",
                                   "output.snapshot_interval_s=13"});
    CHECK(a.sea_ice_thickness_m < 0.45);  // it thinned
    check_same_state(a, b);
}

// The same on a built pack of ~470 icebergs in 0.5 m of landfast ice rammed
// by the terminus and a calving block, on two threads: hundreds of bonds
// break, and the broken ones are dropped from the list at the end of every
// advance, i.e. at times set by the output.
TEST_CASE("the output cadence does not change the physics while bonds break", "[coupling][run][threads][long]") {
    TempDir dir;
    const std::string scene = std::string(k_built) +
                              "[melange.terminus]\nvelocity_m_per_day = 40000\n"
                              "[melange.sea_ice]\nthickness_m = 0.5\nlandfast = true\n"
                              "[[melange.calving_events]]\nstart_s = 60\nwidth_m = 600\ncenter_y_m = 0\n"
                              "speed_m_s = 2.0\nduration_s = 60\n";
    const auto a = run_to_state(dir, scene, "every10", {"run.end_time_s=200", "output.series_interval_s=10"});
    const auto b = run_to_state(dir, scene, "every37", {"run.end_time_s=200", "output.series_interval_s=37"});
    const auto& c = a.bond_counters;
    INFO(c.formed << " bonds formed, " << c.broken_tension + c.broken_compression + c.broken_shear << " broken");
    CHECK(c.broken_tension + c.broken_compression + c.broken_shear > 100);
    check_same_state(a, b);
}

// Ice forms on open water, thickens, thins and goes (a table): the DEM's
// step follows the bonds' thickness, so it is long on open water, shortest
// under the thickest ice and grows again as the ice thins; bonds go with
// the ice; and the output cadence still changes nothing.
TEST_CASE("the DEM's step follows the sea ice, on the forcing's schedule", "[coupling][run][long]") {
    TempDir dir;
    const std::string scene = std::string(k_built) +
                              "[melange.sea_ice]\nmode = \"table\"\n"
                              "table_time_s = [0, 300, 600, 900]\ntable_thickness_m = [0.0, 0.0, 1.0, 0.0]\n"
                              "refreeze_interval_s = 100\n";
    const auto a = run_to_state(dir, scene, "every50", {"run.end_time_s=1000", "output.series_interval_s=50"});
    const auto b = run_to_state(dir, scene, "every37", {"run.end_time_s=1000", "output.series_interval_s=37"});
    const fs::path out = dir.path() / "every50.h5";
    const std::vector<double> t = series(out, "time_s"), dt = series(out, "dt_s"), h = series(out, "sea_ice_thickness_m"),
                              bonds = series(out, "bond_count");
    REQUIRE(t.size() == 21);
    CHECK(dt[17] > 1.25 * dt[12]);  // 850 s: thinner ice, longer step
    for (std::size_t k = 0; k < t.size(); ++k) {
        INFO("t = " << t[k] << " s, dt = " << dt[k] << " s, h = " << h[k] << " m, " << bonds[k] << " bonds");
        if (t[k] < 290.0 || t[k] > 910.0) CHECK(dt[k] > 5.0 * dt[12]);  // open water; t[12] = 600 s: 1 m of ice
        if (t[k] > 310.0 && t[k] < 890.0) CHECK(dt[k] >= dt[12]);       // ice
        if (t[k] > 310.0 && t[k] < 890.0) CHECK(dt[k] < 0.5 * dt[0]);
        if (t[k] > 450.0 && t[k] < 890.0) CHECK(bonds[k] > 100);
        if (t[k] > 910.0) CHECK(bonds[k] == 0);
    }
    check_same_state(a, b);
}

TEST_CASE("a scene whose stable step needs more DEM steps than the limit is refused before the result file",
          "[coupling][limits]") {
    TempDir dir;
    dir.write("scene.init", k_scene);
    // Rows, profiles and refreezes within their limits at load; the step is known only once the scene is read.
    const ScenarioConfig cfg = config(dir, "long", 1e13, "", 0,
                                      {"output.series_interval_s=1e6", "output.profile_interval_s=1e6",
                                       "melange.sea_ice.refreeze_interval_s=1e6"});
    REQUIRE_THROWS_AS(run_scenario(cfg), fjord::InputError);
    REQUIRE_THROWS_WITH(run_scenario(cfg), Catch::Contains("DEM steps; the limit is 1e+12") &&
                                               Catch::Contains("shorten run.end_time_s"));
    CHECK_FALSE(fs::exists(dir.path() / "long.h5.partial"));
    CHECK_FALSE(fs::exists(dir.path() / "long.h5"));
}
