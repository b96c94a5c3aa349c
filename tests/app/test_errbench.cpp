// fjord errbench dynamic and coupled on small scenes: the table's rows and
// reference, that a finer setting changes what it should, that finished
// points are kept only when run with the same settings, and that an option
// of another study is refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_fjord.hpp"
#include "tests/support/temp_dir.hpp"

using fjord::testing::run_fjord;
using fjord::testing::TempDir;

namespace {

// A CSV table as one map per row, column name to text.
std::vector<std::map<std::string, std::string>> read_csv(const std::filesystem::path& path) {
    std::ifstream in(path);
    REQUIRE(in);
    const auto split = [](const std::string& line) {
        std::vector<std::string> cells;
        std::stringstream s(line);
        for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
        return cells;
    };
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        const std::vector<std::string> cells = split(line);
        REQUIRE(cells.size() == header.size());
        std::map<std::string, std::string> row;
        for (std::size_t k = 0; k < cells.size(); ++k) row[header[k]] = cells[k];
        rows.push_back(row);
    }
    return rows;
}

double num(const std::map<std::string, std::string>& row, const std::string& column) {
    return std::stod(row.at(column));
}

// A 1.5 km mélange with a 600 m buffer in a 1.5 km wide channel; a 600 m
// block pushes at 2.5 m/s for 40 s.
constexpr const char* small_summer = R"(
[run]
end_time_s = 240
threads = 1
[glacier]
model = "prescribed_front"
[melange.channel]
shape = "straight"
width_m = 1500
length_m = 4000
[melange.initial]
melange_length_m = 1500
radius_max_m = 120
packing_fraction = 0.75
buffer_length_m = 600
buffer_packing_fraction = 0.45
relax_time_s = 60
[[melange.calving_events]]
start_s = 40
width_m = 600
speed_m_s = 2.5
duration_s = 40
[output]
path = "summer.h5"
profile_bin_m = 100
)";

}  // namespace

TEST_CASE(
    "fjord errbench dynamic: the finest step is the reference, a 0.1 % finer one the floor, "
    "finished points kept only for the same settings",
    "[app][errbench]") {
    TempDir dir;
    const auto scenario = dir.write("summer.toml", small_summer);
    const std::string args = "errbench dynamic --scenario '" + scenario.string() + "' --threads 1 --no-plot --out '" +
                             (dir.path() / "eb").string() + "' --steps-per-collision 16 32";
    const auto first = run_fjord(args);
    INFO(first.output);
    REQUIRE(first.exit_code == 0);
    const auto rows = read_csv(dir.path() / "eb" / "dynamic.csv");
    REQUIRE(rows.size() == 3);
    CHECK(rows[0].at("setting") == "spc32");  // the most steps per collision first
    CHECK(rows[1].at("setting") == "spc16");
    CHECK(rows[2].at("setting") == "spc32_floor");
    for (const char* e : {"rel_error_peak", "rel_error_fastest", "rel_error_front", "rel_error_min_area"})
        CHECK(num(rows[0], e) == 0.0);
    CHECK(num(rows[1], "dt_mean_s") > 1.2 * num(rows[0], "dt_mean_s"));
    CHECK(num(rows[1], "dem_steps") < num(rows[0], "dem_steps"));
    for (const auto& r : rows) {
        CHECK(num(r, "peak_speed_m_s") > 0.5);  // the block pushes at 2.5 m/s
        CHECK(std::isfinite(num(r, "front_speed_m_s")));
        CHECK(num(r, "min_area") > 0.5);
        CHECK(num(r, "min_area") <= 1.0);
    }

    const auto again = run_fjord(args);
    CHECK(again.exit_code == 0);
    CHECK(again.output.find("running") == std::string::npos);
    CHECK(again.output.find("kept " + (dir.path() / "eb" / "summer_spc16.h5").string()) != std::string::npos);
    const auto other = run_fjord(args + " --dt-safety 0.5");
    CHECK(other.exit_code == 0);
    CHECK(other.output.find("not kept " + (dir.path() / "eb" / "summer_spc16.h5").string()) != std::string::npos);
}

TEST_CASE("fjord errbench coupled: exchange intervals and time scales of a cascade from its spin-up",
          "[app][errbench][long]") {
    TempDir dir;
    dir.write("spring_cascade_spinup.toml", R"(
[run]
end_time_s = 60
threads = 1
[glacier]
model = "prescribed_front"
[melange.channel]
shape = "straight"
width_m = 1500
length_m = 4000
head_room_m = 600
[melange.initial]
melange_length_m = 1500
radius_max_m = 120
packing_fraction = 0.75
relax_time_s = 60
[melange.sea_ice]
thickness_m = 1.0
landfast = true
[output]
path = "spinup.h5"
)");
    // The state file it names is the spin-up's own, not there yet: errbench gives its own.
    const auto scenario = dir.write("cascade.toml", R"(
[run]
end_time_s = 1500
threads = 1
[glacier]
model = "two_stage"
[glacier.terminus]
width_m = 1500
[glacier.initial]
extension_length_m = 500
[glacier.calving]
critical_force = "direct"
critical_force_N_m = 4.8e6
[melange.channel]
shape = "straight"
width_m = 1500
length_m = 4000
head_room_m = 600
[melange.initial]
state_file = "missing.state.h5"
[melange.sea_ice]
thickness_m = 1.0
landfast = true
[output]
path = "cascade.h5"
glacier_interval_s = 60
)");
    const auto run = run_fjord("errbench coupled --scenario '" + scenario.string() +
                               "' --threads 1 --no-plot --exchange-factors 2 1 --scales 10 --out '" +
                               (dir.path() / "eb").string() + "'");
    INFO(run.output);
    REQUIRE(run.exit_code == 0);
    const auto rows = read_csv(dir.path() / "eb" / "coupled.csv");
    REQUIRE(rows.size() == 4);
    CHECK(rows[0].at("setting") == "dtc1");  // the smallest factor first
    CHECK(rows[1].at("setting") == "dtc2");
    CHECK(rows[2].at("setting") == "S10");
    CHECK(rows[3].at("setting") == "auto");
    CHECK(num(rows[0], "error_first_event_s") == 0.0);
    CHECK(num(rows[0], "error_events_24h") == 0.0);
    // F_crit is far above this mélange's force: the glacier calves at once.
    for (const auto& r : rows) {
        CHECK(num(r, "first_event_s") >= 0.0);
        CHECK(num(r, "first_event_s") < 60.0);
        CHECK(num(r, "events_24h") >= 1.0);
    }
    CHECK(num(rows[0], "time_scale") == 1.0);
    CHECK(num(rows[2], "time_scale") > 5.0);  // 1 only while a block moves
    CHECK(num(rows[2], "dem_steps") < 0.5 * num(rows[0], "dem_steps"));
}

TEST_CASE("fjord errbench refuses an option of another study, naming it", "[app][errbench]") {
    const auto a = run_fjord("errbench dynamic --channels straight --no-plot --out /nonexistent/eb");
    CHECK(a.exit_code == 2);
    CHECK(a.output.find("--channels") != std::string::npos);
    const auto b = run_fjord("errbench quasi-static --exchange-factors 2 --no-plot --out /nonexistent/eb");
    CHECK(b.exit_code == 2);
    CHECK(b.output.find("--exchange-factors") != std::string::npos);
    const auto c = run_fjord("errbench dynamic --scales 3 --no-plot --out /nonexistent/eb");
    CHECK(c.exit_code == 2);
    CHECK(c.output.find("--scales") != std::string::npos);
}
