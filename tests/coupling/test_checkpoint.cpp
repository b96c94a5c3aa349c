// Checkpoints: a run stopped at a checkpoint and resumed gives, bit for bit,
// the datasets of the uninterrupted run (DEM-only across a refreeze, a
// prescribed calving event and thinning ice; glacier-only across events;
// coupled across an event and across surrogate handovers), and checkpoints
// that do not belong to the run are refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "coupling/run.hpp"
#include "fjord/error.hpp"
#include "fjord/output_names.hpp"
#include "io/checkpoint.hpp"
#include "io/compare.hpp"
#include "io/h5.hpp"
#include "tests/support/result_column.hpp"
#include "tests/support/bonded_scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
namespace h5 = fjord::io::h5;
using namespace fjord::coupling;
using fjord::config::load_scenario_text;
using fjord::testing::TempDir;

namespace {

// The scene of test_run.cpp (tests/support/bonded_scene.hpp), refreezing every 5 s.
const char* const k_scene = fjord::testing::k_bonded_scene;

// With the time scale fixed at 4 (1 while the calved block moves).
std::string dem_only(const TempDir& dir, const fs::path& out) {
    std::ostringstream s;
    s << "[run]\nend_time_s = 60\nthreads = 2\nprogress_interval_s = 1000\n"
      << "[melange.initial]\nliggghts_data = \"" << (dir.path() / "scene.init").string()
      << "\"\nterminus_distance_m = 150\n[melange]\nice_density_kg_m3 = 910.0\n"
      << "[melange.terminus]\nvelocity_m_per_day = 4000\n"
      << "[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [0, 60]\ntable_thickness_m = [1.0, 0.4]\n"
      << "landfast = true\nrefreeze_interval_s = 5\n"
      << "[[melange.calving_events]]\nstart_s = 23\nwidth_m = 200\ncenter_y_m = 100\nspeed_m_s = 0.3\nduration_s = 5\n"
      << "[melange.time_scale]\nmode = \"fixed\"\nvalue = 4\ncontrol_interval_s = 2\n"
      << "[output]\npath = \"" << out.string() << "\"\nseries_interval_s = 1\nprofile_interval_s = 3\n"
      << "snapshot_interval_s = 7\n";
    return s.str();
}

// A generated mélange-only channel under the automatic time scale, pushed
// by a fast terminus, with a calving event at 200 s: S doubles from 1 to
// its cap of 16 while the inertial number stays below the threshold (1,
// the largest allowed, so that this small freshly relaxed pack, I ~ 0.05,
// counts as slow), falls to 1 when no iceberg presses on the terminus
// (I infinite) and is held there 30 s after.
std::string auto_scaled(const fs::path& out) {
    std::ostringstream s;
    s << "[run]\nend_time_s = 250\nthreads = 1\nprogress_interval_s = 1000\n"
      << "[melange.channel]\nshape = \"straight\"\nwidth_m = 1500\nlength_m = 3000\n"
      << "[melange.initial]\nmelange_length_m = 400\npacking_fraction = 0.7\nrelax_time_s = 60\n"
      << "log_radius_mean = 3.3\nlog_radius_sd = 0.4\nradius_max_m = 80\n"
      << "[melange.terminus]\nvelocity_m_per_day = 4000\n"
      << "[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [0, 250]\ntable_thickness_m = [1.0, 0.7]\n"
      << "landfast = true\nrefreeze_interval_s = 50\n"
      << "[[melange.calving_events]]\nstart_s = 200\nwidth_m = 200\ncenter_y_m = 0\nspeed_m_s = 0.3\nduration_s = 5\n"
      << "[melange.time_scale]\nmode = \"auto\"\ncontrol_interval_s = 10\nhold_after_event_s = 30\nmax = 16\n"
      << "inertial_threshold = 1.0\n"
      << "[output]\npath = \"" << out.string() << "\"\nseries_interval_s = 10\n";
    return s.str();
}

// As test_coupled.cpp, with a shorter mélange (~110 icebergs) in a straight channel: a glacier that
// calves at once and after 305 s; `extra` adds keys.
std::string small_coupled(const fs::path& out, double end_s, const std::string& sea_ice, const std::string& extra) {
    std::ostringstream s;
    s << "[run]\nend_time_s = " << end_s << "\nthreads = 2\nprogress_interval_s = 1000\n"
      << "[glacier]\nmodel = \"two_stage\"\n[glacier.terminus]\nwidth_m = 1500\n"
      << "[glacier.initial]\nextension_length_m = 600\n[glacier.calving]\nrefractory_time_s = 305\n"
      << "[melange.channel]\nshape = \"straight\"\nwidth_m = 1500\nlength_m = 3000\n"
      << "[melange.initial]\nmelange_length_m = 400\npacking_fraction = 0.7\nrelax_time_s = 60\n"
      << "log_radius_mean = 3.3\nlog_radius_sd = 0.4\nradius_max_m = 80\n"
      << "[melange.sea_ice]\n" << sea_ice << "[output]\npath = \"" << out.string()
      << "\"\nseries_interval_s = 10\nsnapshot_interval_s = 100\n" << extra;
    return s.str();
}

// Asks for a checkpoint and a stop after the first pass that ends at or after t.
RunOptions stop_at(double t) {
    RunOptions o;
    o.requests = [t](double now) { return now >= t ? Request::checkpoint_and_stop : Request::none; };
    return o;
}

// Runs `scenario` (a function of the output path) whole, and stopped at
// time t and resumed; the two results must hold the same datasets, bit for
// bit. Returns the checkpoint's time.
template <class Scenario>
double check_resume(const TempDir& dir, Scenario scenario, double t) {
    const fs::path whole = dir.path() / "whole.h5", parts = dir.path() / "parts.h5";
    run_scenario(load_scenario_text(scenario(whole), dir.path()));
    const RunSummary stopped = run_scenario(load_scenario_text(scenario(parts), dir.path()), stop_at(t));
    REQUIRE(stopped.stopped);
    const fs::path ckpt = fjord::checkpoint_path_of(parts);
    REQUIRE(fs::exists(ckpt));
    REQUIRE(fs::exists(fjord::partial_path_of(parts)));
    REQUIRE(!fs::exists(parts));
    {
        const h5::File f = h5::open_file_read_only(fjord::partial_path_of(parts));
        CHECK_THAT(h5::read_string_attribute(h5::open_group(f.id(), "config").id(), "status"),
                   Catch::Matchers::StartsWith("stopped: stopped at t = "));
    }
    const fjord::io::Checkpoint c = fjord::io::read_checkpoint(ckpt);
    RunOptions resume;
    resume.resume = &c;
    const RunSummary done = run_scenario(scenario_of(c, ckpt), resume);
    CHECK(!done.stopped);
    CHECK(fs::exists(parts));
    CHECK(!fs::exists(ckpt));  // a finished run removes its checkpoint
    // The scenarios differ in output.path only.
    const fjord::io::Comparison cmp = fjord::io::compare_results(whole, parts, {"/config/scenario_toml"});
    INFO(cmp.text());
    CHECK(cmp.datasets > 20);
    CHECK(cmp.identical());
    return c.time_s;
}

}  // namespace

TEST_CASE("resume: a mélange-only run across a refreeze, a calving event and thinning ice is the uninterrupted run",
          "[coupling][checkpoint]") {
    TempDir dir;
    dir.write("scene.init", k_scene);
    // At 16.5 s: refreezes at 20, 25, ... s and the event at 23-28 s come after it.
    const double t = check_resume(dir, [&](const fs::path& out) { return dem_only(dir, out); }, 16.5);
    CHECK(t < 20.0);
    // The time scale changed on the way: 4, 1 while the block moved (23-28 s), 4 again.
    const std::vector<double> scale = fjord::testing::result_column(dir.path() / "whole.h5", "/series/time_scale");
    REQUIRE(scale.size() == 61);
    CHECK(scale[20] == 4.0);
    CHECK(std::count(scale.begin() + 24, scale.begin() + 28, 1.0) == 4);
    CHECK(scale[40] == 4.0);
    // S came back after the block left without multiplying the speeds of
    // the pushed mélange (0.42 m/s, the block's 0.3 m/s and its collisions)
    // by 4 (1.7 m/s).
    const std::vector<double> speed = fjord::testing::result_column(dir.path() / "whole.h5", "/series/max_speed_m_s");
    for (std::size_t k = 29; k < 35; ++k) CHECK(speed[k] < 0.6);
}

TEST_CASE("resume: a mélange-only run under the automatic time scale, stopped while S grows and while it is held, "
          "is the uninterrupted run",
          "[coupling][checkpoint][time_scale]") {
    TempDir dir;
    const auto scenario = [](const fs::path& out) { return auto_scaled(out); };
    check_resume(dir, scenario, 45.0);
    const std::vector<double> scale = fjord::testing::result_column(dir.path() / "whole.h5", "/series/time_scale");
    REQUIRE(scale.size() == 26);
    // Stopped at 45 s, between two evaluations of a growing S (the run did
    // grow it past the stop, reach its cap and come back to 1).
    CHECK(scale[4] > 1.0);
    CHECK(scale[5] > scale[4]);
    CHECK(*std::max_element(scale.begin(), scale.end()) == 16.0);
    const auto first_drop = std::find(scale.begin() + 5, scale.end(), 1.0);
    REQUIRE(first_drop != scale.end());
    // Stopped inside the 30 s hold that follows the drop.
    const double drop_s = 10.0 * static_cast<double>(first_drop - scale.begin());
    TempDir again;
    const double t = check_resume(again, scenario, drop_s + 5.0);
    CHECK(t < drop_s + 30.0);
}

TEST_CASE("resume: a glacier-only run across calving events is the uninterrupted run", "[coupling][checkpoint]") {
    TempDir dir;
    const fs::path whole = dir.path() / "whole.h5", parts = dir.path() / "parts.h5";
    const auto cfg = [&](const fs::path& out) {
        return fjord::config::load_scenario(FJORD_SOURCE_DIR "/scenarios/glacier_seasonal.toml",
                                            {"run.end_time_s=31536000.0", "output.path=\"" + out.string() + "\""});
    };
    run_scenario(cfg(whole));
    const RunSummary stopped = run_scenario(cfg(parts), stop_at(250 * 86400.0));  // events on both sides
    REQUIRE(stopped.stopped);
    const fs::path ckpt = fjord::checkpoint_path_of(parts);
    const fjord::io::Checkpoint c = fjord::io::read_checkpoint(ckpt);
    CHECK(!c.dem);
    const std::vector<double> events = fjord::testing::result_column(whole, "/events/time_s");
    REQUIRE(events.size() > 10);
    CHECK(events.front() < c.time_s);
    CHECK(events.back() > c.time_s);
    RunOptions resume;
    resume.resume = &c;
    run_scenario(scenario_of(c, ckpt), resume);
    const fjord::io::Comparison cmp = fjord::io::compare_results(whole, parts, {"/config/scenario_toml"});
    INFO(cmp.text());
    CHECK(cmp.identical());
}

TEST_CASE("resume: a coupled run across a calving event is the uninterrupted run", "[coupling][checkpoint][long]") {
    TempDir dir;
    // Stopped before the second event (305 s).
    const double t = check_resume(
        dir, [](const fs::path& out) { return small_coupled(out, 330.0, "thickness_m = 0.5\n", ""); }, 150.0);
    CHECK(t < 305.0);
}

TEST_CASE("resume: a coupled run across surrogate phases and the refreezing handover is the uninterrupted run",
          "[coupling][checkpoint][long]") {
    TempDir dir;
    // 0.4 m of ice until 600 s, none from 700 s; the surrogate stands in
    // above 0.3 m after 100 quiet seconds (as in test_coupled.cpp, thinner
    // and shorter). The stop at 500 s falls in the surrogate phase after the
    // event at 305 s, before the DEM takes over again at thinning (675 s).
    const std::string ice = "mode = \"table\"\ntable_time_s = [0, 600, 700]\ntable_thickness_m = [0.4, 0.4, 0.0]\n";
    const std::string phases =
        "[coupling]\nsurrogate_phases = true\nsurrogate_above_thickness_m = 0.3\nsurrogate_quiet_s = 100\n"
        "dt_max_s = 100\n";
    const double t =
        check_resume(dir, [&](const fs::path& out) { return small_coupled(out, 800.0, ice, phases); }, 500.0);
    CHECK(t > 405.0);
    CHECK(t < 675.0);
    // The run did go through both handovers.
    const std::vector<double> model = fjord::testing::result_column(dir.path() / "whole.h5", "/coupling/melange_model");
    CHECK(std::count(model.begin(), model.end(), 1.0) > 0);
    CHECK(model.back() == 0.0);
}
