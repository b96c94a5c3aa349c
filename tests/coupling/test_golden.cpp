// Regressions against results of the program before the one-loop
// restructuring (tests/coupling/golden/, regenerate.sh writes them anew):
//  - a mélange-only run (imported bonded scene, refreezing, a calving event)
//    ends where it ended before, to 1e-9 relative (positions) / 1e-9 m/s:
//    the loop now stops on the DEM's time grid nearest each asked-for time,
//    where it counted steps before; on this scene every stop falls on the
//    same step, so the difference is round-off in the time sums
//    (dem_only.csv regenerated for issue 9, when bonds took their lever arms
//    from the middle of the gap instead of the full radii: up to 2.4 cm and
//    1.3 mm/s at the end of the 40 s; and again when a fresh start's force
//    evaluation stopped loading bonds by one step's increment: < 1e-6 m);
//  - a glacier-only run (glacier_seasonal.toml, two years) calves at the
//    same times, exactly against the glacier driven as the old loop drove
//    it (stops every output day), and to 1e-9 relative against the stored
//    times (written on another build of the same code).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "coupling/models.hpp"
#include "coupling/run.hpp"
#include "fjord/units.hpp"
#include "io/h5.hpp"
#include "io/state_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace h5 = fjord::io::h5;
using fjord::testing::TempDir;

namespace {

const std::string golden = FJORD_SOURCE_DIR "/tests/coupling/golden/";

std::vector<std::vector<double>> read_csv(const std::string& path, bool header) {
    std::ifstream in(path);
    REQUIRE(in);
    std::vector<std::vector<double>> rows;
    std::string line;
    if (header) std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::stringstream cells(line);
        for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

}  // namespace

TEST_CASE("a mélange-only run ends where it ended before the restructuring", "[coupling][golden][threads]") {
    const TempDir dir;
    const std::string state = (dir.path() / "dem_only.state.h5").string();
    const fjord::config::ScenarioConfig cfg = fjord::config::load_scenario(
        golden + "dem_only.toml",
        {"output.path=\"" + (dir.path() / "dem_only.h5").string() + "\"", "output.state_path=\"" + state + "\""});
    fjord::coupling::run_scenario(cfg);
    const fjord::melange::MelangeState s = fjord::io::read_state(state);
    const auto rows = read_csv(golden + "dem_only.csv", true);
    REQUIRE(rows.size() == s.elements.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        INFO("element " << i);
        CHECK(s.elements.x_m[i] == Approx(rows[i][1]).epsilon(1e-9).margin(1e-9));
        CHECK(s.elements.y_m[i] == Approx(rows[i][2]).epsilon(1e-9).margin(1e-9));
        CHECK(s.elements.vx_m_s[i] == Approx(rows[i][3]).margin(1e-9));
        CHECK(s.elements.vy_m_s[i] == Approx(rows[i][4]).margin(1e-9));
        CHECK(s.elements.omega_rad_s[i] == Approx(rows[i][5]).margin(1e-9));
    }
}

TEST_CASE("a glacier-only run calves when it calved before the restructuring", "[coupling][golden]") {
    const TempDir dir;
    const fjord::config::ScenarioConfig cfg = fjord::config::load_scenario(
        FJORD_SOURCE_DIR "/scenarios/glacier_seasonal.toml",
        {"run.end_time_s=63072000.0", "output.path=\"" + (dir.path() / "g.h5").string() + "\""});
    fjord::coupling::run_scenario(cfg);
    const h5::File f = h5::open_file_read_only(dir.path() / "g.h5");
    const std::vector<double> t = h5::read_doubles(h5::open_dataset(f.id(), "events/time_s").id());
    // The old loop: advance to every output day, events fired inside.
    auto g = fjord::coupling::make_glacier(cfg);
    const fjord::glacier::Drivers d = fjord::coupling::stand_in_drivers(cfg.forcing);
    for (std::size_t k = 1; g->time_s() < cfg.run.end_time_s; ++k)
        g->advance(std::min(cfg.run.end_time_s, static_cast<double>(k) * cfg.output.glacier_interval_s), d);
    REQUIRE(t.size() == g->events().size());
    for (std::size_t k = 0; k < t.size(); ++k) CHECK(t[k] == g->events()[k].time_s);
    const auto stored = read_csv(golden + "glacier_events.csv", false);
    REQUIRE(stored.size() == t.size());
    for (std::size_t k = 0; k < t.size(); ++k) CHECK(t[k] == Approx(stored[k][0]).epsilon(1e-9));
}

// The stand-ins of a glacier-only run: the surrogate law builds no DEM (no
// particle groups in the file), and a prescribed force table runs in the
// loop exactly as the glacier driven alone by the same table.
TEST_CASE("stand-in mélanges: a surrogate builds no particles, a prescribed force gives the glacier-only result",
          "[coupling][golden]") {
    const TempDir dir;
    const std::string year = "run.end_time_s=31536000.0";
    const fjord::config::ScenarioConfig surrogate = fjord::config::load_scenario(
        FJORD_SOURCE_DIR "/scenarios/glacier_seasonal.toml", {year, "output.path=\"" + (dir.path() / "s.h5").string() + "\""});
    const fjord::coupling::RunSummary s = fjord::coupling::run_scenario(surrogate);
    CHECK_THAT(s.text, !Catch::Matchers::Contains("elements"));
    {
        const h5::File f = h5::open_file_read_only(dir.path() / "s.h5");
        for (const char* group : {"series", "profiles", "snapshots", "coupling"}) {
            INFO(group);
            CHECK(!h5::link_exists(f.id(), group));
        }
        CHECK(h5::link_exists(f.id(), "glacier"));
    }
    // F_m falls from 2e7 N/m to 0 over the spring and rises again in autumn.
    const fjord::config::ScenarioConfig cfg = fjord::config::load_scenario(
        FJORD_SOURCE_DIR "/scenarios/glacier_seasonal.toml",
        {year, "output.path=\"" + (dir.path() / "p.h5").string() + "\"", "melange.model=\"prescribed\"",
         "melange.prescribed.time_s=[0.0, 1.0e7, 1.2e7, 2.8e7, 3.0e7]",
         "melange.prescribed.force_N_m=[2.0e7, 2.0e7, 0.0, 0.0, 2.0e7]"});
    fjord::coupling::run_scenario(cfg);
    const h5::File f = h5::open_file_read_only(dir.path() / "p.h5");
    const std::vector<double> t = h5::read_doubles(h5::open_dataset(f.id(), "events/time_s").id());
    const std::vector<double> front = h5::read_doubles(h5::open_dataset(f.id(), "glacier/front_x_m").id());
    auto g = fjord::coupling::make_glacier(cfg);
    const fjord::glacier::Drivers d = fjord::coupling::stand_in_drivers(cfg.forcing);
    std::vector<double> alone{g->diagnostics().front_x_m};
    for (std::size_t k = 1; g->time_s() < cfg.run.end_time_s; ++k) {
        g->advance(std::min(cfg.run.end_time_s, static_cast<double>(k) * cfg.output.glacier_interval_s), d);
        alone.push_back(g->diagnostics().front_x_m);
    }
    REQUIRE(t.size() > 5);
    REQUIRE(t.size() == g->events().size());
    for (std::size_t k = 0; k < t.size(); ++k) CHECK(t[k] == g->events()[k].time_s);
    REQUIRE(front.size() == alone.size());
    for (std::size_t k = 0; k < front.size(); ++k) CHECK(front[k] == alone[k]);
}
