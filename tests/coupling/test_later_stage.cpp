// A later-stage file of the study's workflow, written by the exporter and
// run through the program: the importer finds the advanced terminus and the
// frozen corners, the imported state starts at rest, and the terminus
// buttresses once it advances into the mélange.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "coupling/run.hpp"
#include "io/export_liggghts.hpp"
#include "io/liggghts_file.hpp"
#include "io/state_file.hpp"
#include "melange/scene/scene.hpp"
#include "tests/support/later_stage_scene.hpp"
#include "tests/support/result_column.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using fjord::config::load_scenario_text;
using fjord::testing::LaterStageCounts;
using fjord::testing::TempDir;

namespace {

std::vector<double> series(const fs::path& file, const std::string& name) {
    return fjord::testing::result_column(file, "/series/" + name);
}

// A mélange-only run to `out` (with a state file beside it) from `initial`'s keys.
std::string scenario(const fs::path& out, double end_s, double velocity_m_per_day, const std::string& initial) {
    std::ostringstream s;
    s << "[run]\nend_time_s = " << end_s << "\nthreads = 2\nprogress_interval_s = 1000\n"
      << "[glacier]\nmodel = \"prescribed_front\"\n"
      << "[melange]\nice_density_kg_m3 = 910.0\n"
      << "[melange.initial]\n" << initial << "\n"
      << "[melange.terminus]\nvelocity_m_per_day = " << velocity_m_per_day << "\n"
      << "[melange.sea_ice]\nthickness_m = 1.0\n"
      << "[output]\npath = \"" << out.string() << "\"\nseries_interval_s = 1\nsnapshot_interval_s = 0\n"
      << "state_path = \"" << (out.string() + ".state.h5") << "\"\n";
    return s.str();
}

}  // namespace

TEST_CASE("a later-stage file: terminus found, steady start, buttressing once the terminus advances",
          "[coupling][import][long]") {
    TempDir dir;
    const fs::path data = dir.path() / "later_stage.data";
    fjord::io::write_liggghts_data(data, fjord::testing::later_stage_scene(), "synthetic later-stage file");
    const std::string import = "liggghts_data = \"" + data.string() +
                               "\"\nterminus_group = \"front_row\"\nfreeze_corners = true";

    // Ten simulated minutes with no change of forcing (terminus at rest).
    const fs::path rest = dir.path() / "rest.h5";
    const auto summary = fjord::coupling::run_scenario(load_scenario_text(scenario(rest, 600, 0, import), dir.path()));
    INFO(summary.text);
    const std::vector<double> bonds = series(rest, "bond_count"), speed = series(rest, "max_speed_m_s");
    REQUIRE(bonds.size() > 500);
    CHECK(bonds.front() == LaterStageCounts::bonds);
    for (double b : bonds) CHECK(std::abs(b - bonds.front()) < 0.01 * bonds.front());
    CHECK(*std::max_element(speed.begin(), speed.end()) < 0.05);

    // Then the terminus advances at 0.5 m/s: it closes the 12 m gap in 24 s.
    const fs::path push = dir.path() / "push.h5";
    const std::string resume = "state_file = \"" + rest.string() + ".state.h5\"";
    fjord::coupling::run_scenario(load_scenario_text(scenario(push, 660, 43200, resume), dir.path()));
    const std::vector<double> force = series(push, "buttressing_force_N_m"), t = series(push, "time_s");
    double before = 0, after = 0;
    for (std::size_t k = 0; k < force.size(); ++k) {
        double& largest = t[k] < 620 ? before : after;
        largest = std::max(largest, force[k]);
    }
    CHECK(before == 0.0);
    CHECK(after > 1e3);

    // The chain goes on through LIGGGHTS: the pushed state exported and
    // imported again has the same groups (the frozen corners now type 2).
    const fs::path next = dir.path() / "next.data";
    fjord::io::export_liggghts(push.string() + ".state.h5", next, std::nullopt);
    fjord::melange::ImportParams groups;
    groups.terminus_group = fjord::melange::TerminusGroup::front_row;
    groups.freeze_corners = true;
    const auto scene = fjord::melange::scene_from_liggghts(fjord::melange::read_liggghts_data(next), groups);
    std::size_t terminus = 0, walls = 0;
    for (auto k : scene.elements.kind) {
        terminus += k == fjord::melange::Kind::terminus;
        walls += k == fjord::melange::Kind::wall;
    }
    CHECK(terminus == LaterStageCounts::terminus);
    CHECK(walls == LaterStageCounts::walls + LaterStageCounts::corners);
    CHECK(scene.bonds.size() == fjord::io::read_state(push.string() + ".state.h5").bonds.size());
}
