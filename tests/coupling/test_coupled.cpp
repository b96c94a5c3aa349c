// The coupled run (glacier + DEM) and its exchange maps (coupling/exchange.hpp),
// and the fjord mouth.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "coupling/exchange.hpp"
#include "coupling/run.hpp"
#include "io/liggghts_file.hpp"
#include "tests/support/liggghts_atoms.hpp"
#include "tests/support/result_column.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace fjord::coupling;
using fjord::config::load_scenario_text;
using fjord::io::ExchangeReason;
using fjord::testing::TempDir;

namespace {

const auto column = fjord::testing::result_column;

// A 1500 m wide straight channel with ~470 small icebergs in 0.5 m of sea
// ice, and the Jakobshavn-like glacier with a 600 m extension: it calves at
// once (the DEM's force is far below F_crit) and again after the refractory
// time, 305 s here, which falls between two exchanges (every 10 s).
std::string small_coupled(const fs::path& out, double end_s, const std::string& extra = "") {
    std::ostringstream s;
    s << "[run]\nend_time_s = " << end_s << "\nthreads = 2\nprogress_interval_s = 1000\n"
      << "[glacier]\nmodel = \"two_stage\"\n[glacier.terminus]\nwidth_m = 1500\n"
      << "[glacier.initial]\nextension_length_m = 600\n[glacier.calving]\nrefractory_time_s = 305\n"
      << "[melange.channel]\nshape = \"straight\"\nwidth_m = 1500\nlength_m = 3000\n"
      << "[melange.initial]\nmelange_length_m = 1500\npacking_fraction = 0.7\nrelax_time_s = 60\n"
      << "log_radius_mean = 3.3\nlog_radius_sd = 0.4\nradius_max_m = 80\n"
      << "[melange.sea_ice]\nthickness_m = 0.5\n"
      << "[output]\npath = \"" << out.string() << "\"\nseries_interval_s = 10\nsnapshot_interval_s = " << end_s
      << "\n" << extra;
    return s.str();
}

}  // namespace

TEST_CASE("exchange: a calved block becomes a row of disks holding pi/4 of its volume, none on an iceberg",
          "[coupling]") {
    const CalvedBlock block{-100.0, 4 * 264.0, 264.0, 852.0, 917.0, 0.5};
    const CalvedIcebergs free = calved_icebergs(block, fjord::melange::Elements{}, 1.0);
    REQUIRE(free.elements.size() == 4);
    CHECK(free.block_volume_m3 == Approx(264.0 * 852.0 * 4 * 264.0));
    CHECK(free.inserted_volume_m3 == Approx(std::numbers::pi / 4 * free.block_volume_m3));
    for (const auto& e : free.elements) {
        CHECK(e.radius_m == Approx(132.0));
        CHECK(e.x_m == Approx(-100.0 + 132.0));  // in front of the stepped-back terminus front
        CHECK(e.kind == fjord::melange::Kind::calving);
        CHECK(e.vx_m_s == 0.5);
        CHECK(e.thickness_m == 852.0);
    }
    CHECK(free.elements.front().y_m == Approx(-1.5 * 264.0));
    // A width that is not a whole number of blocks: 5 disks of l_b, 300 m apart.
    const CalvedIcebergs wide = calved_icebergs({0.0, 1500.0, 264.0, 852.0, 917.0, 0.5}, fjord::melange::Elements{}, 1.0);
    CHECK(wide.elements.size() == 5);
    CHECK(wide.inserted_volume_m3 == Approx(5 * std::numbers::pi * 132.0 * 132.0 * 852.0));
    // An iceberg where a disk would go: that disk is left out and its volume not counted.
    fjord::melange::Elements scene;
    scene.add(132.0 - 100.0, -0.5 * 264.0, 20.0, 40.0, 917.0, fjord::melange::Kind::iceberg);
    const CalvedIcebergs blocked = calved_icebergs(block, scene, 1.0);
    CHECK(blocked.elements.size() == 3);
    CHECK(blocked.inserted_volume_m3 == Approx(0.75 * free.inserted_volume_m3));
}

TEST_CASE("exchange: a partial-width event enters as a block f_w l_b long over the whole width, of its volume",
          "[coupling]") {
    fjord::glacier::CalvingEventRecord ev;
    ev.width_m = 0.25 * 4000.0;  // f_w = 0.25 of W_t = 4000 m
    ev.length_m = 264.0;
    ev.thickness_m = 852.0;
    const CalvedBlock b = calved_block(ev, -50.0, 4000.0, 917.0, 0.5);
    CHECK(b.width_m == 4000.0);
    CHECK(b.length_m == Approx(66.0));
    CHECK(b.front_x_m == -50.0);
    // The volume the glacier lost, f_w l_b h_g W_t, is the block's.
    CHECK(b.length_m * b.width_m * b.thickness_m == Approx(ev.width_m * ev.length_m * ev.thickness_m));
    ev.width_m = 4000.0;
    CHECK(calved_block(ev, 0.0, 4000.0, 917.0, 0.5).length_m == 264.0);  // the whole width: the block itself
}

TEST_CASE("exchange: the interval is short after an event and while the mélange moves, doubles otherwise",
          "[coupling]") {
    fjord::config::CouplingConfig c;  // 10 s to 600 s, fast above 0.05 m/s, 3600 s after an event
    CHECK(next_exchange_interval(c, 80.0, 100.0, 0.0).dt_c_s == 10.0);
    CHECK(next_exchange_interval(c, 80.0, 100.0, 0.0).reason == ExchangeReason::after_event);
    CHECK(next_exchange_interval(c, 80.0, 1e5, 0.2).reason == ExchangeReason::fast);
    CHECK(next_exchange_interval(c, 80.0, 1e5, 0.2).dt_c_s == 10.0);
    CHECK(next_exchange_interval(c, 80.0, 1e5, 0.01).dt_c_s == 160.0);
    CHECK(next_exchange_interval(c, 80.0, 1e5, 0.01).reason == ExchangeReason::quiescent);
    CHECK(next_exchange_interval(c, 500.0, 1e5, 0.01).dt_c_s == 600.0);
    // glacier -> mélange: the front's displacement over the piece, as a velocity.
    CHECK(terminus_velocity_m_s(100.0, 103.0, 6.0) == 0.5);
    CHECK(terminus_velocity_m_s(100.0, 100.0, 0.0) == 0.0);
    // mélange -> glacier: the mean force as F_m, in N/m, whatever the time.
    const fjord::glacier::Drivers d = force_driver(2.5e6, {});
    CHECK(d.melange_force_N_m(0.0) == 2.5e6);
    CHECK(d.melange_force_N_m(1e6) == 2.5e6);
}

TEST_CASE("a coupled run applies an event in the DEM at the event's time, and the terminus follows the front",
          "[coupling][long]") {
    TempDir dir;
    const fs::path out = dir.path() / "coupled.h5";
    const RunSummary s = run_scenario(load_scenario_text(small_coupled(out, 400.0), dir.path()));
    INFO(s.text);
    const std::vector<double> events = column(out, "/events/time_s");
    REQUIRE(events.size() == 2);
    CHECK(events[0] == 0.0);
    CHECK(events[1] == Approx(305.0).margin(1e-6));
    // The exchange that ended at the event ended at t*, not at the next multiple of 10 s.
    const std::vector<double> t = column(out, "/coupling/time_s"), reason = column(out, "/coupling/dt_c_reason");
    std::vector<double> at_events;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (reason[k] == static_cast<double>(ExchangeReason::event)) at_events.push_back(t[k]);
    REQUIRE(at_events.size() == 2);
    CHECK(at_events[1] == Approx(305.0).margin(0.01));  // the DEM's grid step nearest t*
    // The terminus line stepped back by l_b at each event (the series rows bracket the second).
    const std::vector<double> ts = column(out, "/series/time_s"), front = column(out, "/series/terminus_x_m");
    const auto at = [&](double time) {
        return front[static_cast<std::size_t>(std::find_if(ts.begin(), ts.end(), [&](double x) { return x > time - 1; }) -
                                              ts.begin())];
    };
    const std::vector<double> length = column(out, "/events/length_m");
    CHECK(at(300.0) - at(310.0) == Approx(length[1]).epsilon(0.01));
    // The DEM's terminus and the glacier's front agree at every exchange.
    const std::vector<double> offset = column(out, "/coupling/front_offset_m");
    for (double o : offset) CHECK(std::abs(o) < 1e-3);
    // The block's volume: what was inserted is at most the block's, as disks.
    const std::vector<double> inserted = column(out, "/events/volume_inserted_m3"),
                              count = column(out, "/events/icebergs_inserted"),
                              thickness = column(out, "/events/thickness_m"), width = column(out, "/events/width_m");
    for (std::size_t k = 0; k < 2; ++k) {
        const double block = length[k] * thickness[k] * width[k];
        CHECK(count[k] >= 1);
        CHECK(inserted[k] == Approx(count[k] * std::numbers::pi * 0.25 * length[k] * length[k] * thickness[k]));
        CHECK(inserted[k] <= block);
    }
    // The first event's force an hour later is beyond the run: NaN.
    CHECK(std::isnan(column(out, "/events/force_after_1h_N_m")[0]));
    CHECK(column(out, "/events/bonds_before")[0] > 100);
}

TEST_CASE("a level-0 glacier at a constant speed moves the DEM's terminus as the DEM's own prescribed terminus does",
          "[coupling][long]") {
    // Level 0 without calving or melt: the front advances at
    // glacier.level0.speed_m_per_day exactly, whatever the mélange's force.
    // The coupled loop moves the DEM's line towards the glacier's front at
    // each piece's end, from where the DEM stopped (within half a step of
    // it); the prescribed run moves the line at the speed by itself. The
    // lines differ by far less than a micrometre, and the mélange's
    // histories by what such a difference grows to in a contact network in
    // 60 s (chaotic: over 300 s the force's spikes differ by tens of %).
    TempDir dir;
    const fs::path coupled = dir.path() / "level0.h5", alone = dir.path() / "prescribed.h5";
    const std::string speed = "speed_m_per_day = 400\n";
    std::string a = small_coupled(coupled, 60.0, "[glacier.calving]\nvariant = \"none\"\n");
    a.replace(a.find("model = \"two_stage\""), 19, "model = \"level0\"\n[glacier.level0]\n" + speed);
    const std::string refractory = "[glacier.calving]\nrefractory_time_s = 305\n";
    a.erase(a.find(refractory), refractory.size());
    std::string b = small_coupled(alone, 60.0, "[melange.terminus]\nvelocity_m_per_day = 400\n");
    b.replace(b.find("model = \"two_stage\""), 19, "model = \"prescribed_front\"");
    b.erase(b.find(refractory), refractory.size());
    const RunSummary sa = run_scenario(load_scenario_text(a, dir.path()));
    run_scenario(load_scenario_text(b, dir.path()));
    INFO(sa.text);
    CHECK(column(coupled, "/events/time_s").empty());
    const std::vector<double> ta = column(coupled, "/series/time_s"), tb = column(alone, "/series/time_s");
    REQUIRE(ta.size() == tb.size());
    const std::vector<double> xa = column(coupled, "/series/terminus_x_m"), xb = column(alone, "/series/terminus_x_m");
    const std::vector<double> fa = column(coupled, "/series/buttressing_force_N_m"),
                              fb = column(alone, "/series/buttressing_force_N_m");
    const std::vector<double> ka = column(coupled, "/series/kinetic_energy_J"), kb = column(alone, "/series/kinetic_energy_J");
    double peak = 0.0;
    for (double f : fb) peak = std::max(peak, f);
    REQUIRE(peak > 0.0);  // the terminus pushes the mélange
    CHECK(xa.back() - xa.front() == Approx(400.0 / 86400.0 * (ta.back() - ta.front())).epsilon(1e-6));
    for (std::size_t k = 0; k < ta.size(); ++k) {
        INFO("t = " << ta[k] << " s");
        CHECK(ta[k] == Approx(tb[k]).margin(1e-9));
        CHECK(xa[k] == Approx(xb[k]).margin(1e-6));
        CHECK(fa[k] == Approx(fb[k]).margin(1e-6 * peak));
        CHECK(ka[k] == Approx(kb[k]).epsilon(1e-6));
    }
}

TEST_CASE("halving the exchange interval's bounds moves a small coupled run's event by less than a DEM step",
          "[coupling][long]") {
    // The extension starts 0.17 m short of one block (l_b = 264.12 m), so
    // the event waits for the glacier's advance (~388 s at 38 m/day), in
    // the middle of an exchange interval of either schedule. The DEM's
    // force on this terminus is ~0 (the mélange does not touch it), far
    // below F_crit, so the event's time is the glacier's; what this tests
    // is that the exchange schedule does not move it: the event is located
    // by CVODE inside an interval and applied there, whatever dt_c. (A
    // scene whose force decides the event time needs a mélange at F_crit,
    // meganewtons per metre, which no small scene here reaches.)
    TempDir dir;
    const auto run = [&](double dt_min, double dt_max, const std::string& name) {
        const fs::path out = dir.path() / name;
        std::ostringstream extra;
        extra << "[coupling]\ndt_min_s = " << dt_min << "\ndt_max_s = " << dt_max << "\n";
        std::string text = small_coupled(out, 450.0, extra.str());
        text.replace(text.find("extension_length_m = 600"), 24, "extension_length_m = 263.95");
        run_scenario(load_scenario_text(text, dir.path()));
        return std::make_pair(column(out, "/events/time_s"), column(out, "/coupling/dt_c_s"));
    };
    const auto [coarse, dt_coarse] = run(20.0, 1200.0, "coarse.h5");
    const auto [fine, dt_fine] = run(10.0, 600.0, "fine.h5");
    REQUIRE(coarse.size() == 1);
    CHECK(fine.size() == 1);
    CHECK(coarse[0] > 100.0);  // the event waited for the extension
    CHECK(std::abs(coarse[0] - fine[0]) < 0.01);  // below the DEM's step, far below dt_c
    CHECK(*std::max_element(dt_coarse.begin(), dt_coarse.end()) > 20.0);  // the coarse run exchanged less often
    CHECK(dt_fine.size() > dt_coarse.size());
}

TEST_CASE("a coupled event over half the width steps the line back by half a block and inserts its volume",
          "[coupling][long]") {
    TempDir dir;
    const fs::path out = dir.path() / "half.h5";
    std::string text = small_coupled(out, 60.0);
    text.replace(text.find("refractory_time_s = 305"), 23, "refractory_time_s = 305\nwidth_fraction = 0.5");
    const RunSummary s = run_scenario(load_scenario_text(text, dir.path()));
    INFO(s.text);
    const std::vector<double> t = column(out, "/events/time_s");
    REQUIRE(t.size() == 1);
    const double l_b = column(out, "/events/length_m")[0], h_g = column(out, "/events/thickness_m")[0];
    CHECK(column(out, "/events/width_m")[0] == Approx(750.0));
    // The row: up to 11 disks of diameter f_w l_b = 132 m across the 1500 m, as many as find no
    // iceberg in their place (9 here), each of pi/4 of its share of the block.
    const double count = column(out, "/events/icebergs_inserted")[0];
    CHECK(count >= 1.0);
    CHECK(count <= 11.0);
    CHECK(column(out, "/events/volume_inserted_m3")[0] ==
          Approx(count * std::numbers::pi * 0.25 * (0.5 * l_b) * (0.5 * l_b) * h_g));
    // The line stepped back by f_w l_b from the built terminus front (head + wall radius, x = 100 m):
    // the first row is after the event at t = 0; then the line advances at the glacier's speed.
    const std::vector<double> front = column(out, "/series/terminus_x_m");
    REQUIRE(front.size() > 2);
    CHECK(front[0] == Approx(100.0 - 0.5 * l_b).margin(1e-3));
    CHECK(front.back() - front[0] == Approx(0.0).margin(0.05));
    const std::vector<double> offset = column(out, "/coupling/front_offset_m");
    for (double o : offset) CHECK(std::abs(o) < 1e-3);
}

TEST_CASE("surrogate phases: the DEM waits while the ice is thick and takes over at an event and at thinning",
          "[coupling][long]") {
    TempDir dir;
    const fs::path out = dir.path() / "phases.h5";
    // 2 m of ice until 1500 s, none from 1600 s; the surrogate may stand in
    // above 1 m once 100 s have passed without an event.
    const std::string phases =
        "[coupling]\nsurrogate_phases = true\nsurrogate_above_thickness_m = 1.0\nsurrogate_quiet_s = 100\n"
        "dt_max_s = 300\n";
    std::string text = small_coupled(out, 1800.0, phases);
    const std::string constant = "[melange.sea_ice]\nthickness_m = 0.5\n";
    text.replace(text.find(constant), constant.size(),
                 "[melange.sea_ice]\nmode = \"table\"\ntable_time_s = [0, 1500, 1600]\n"
                 "table_thickness_m = [2.0, 2.0, 0.0]\n");
    const RunSummary s = run_scenario(load_scenario_text(text, dir.path()));
    INFO(s.text);
    const std::vector<double> t = column(out, "/coupling/time_s"), model = column(out, "/coupling/melange_model"),
                              offset = column(out, "/coupling/front_offset_m");
    // The phases: DEM from the start, the surrogate after 100 quiet seconds,
    // the DEM at the event at 305 s, the surrogate again, the DEM once the ice is below 1 m (1550 s).
    std::vector<std::pair<double, double>> switches;  // (time, model) at each change
    for (std::size_t k = 1; k < t.size(); ++k)
        if (model[k] != model[k - 1]) switches.push_back({t[k - 1], model[k]});
    REQUIRE(switches.size() == 4);
    CHECK(switches[0].second == 1.0);
    CHECK(switches[0].first == Approx(100.0).margin(11.0));
    CHECK(switches[1].second == 0.0);
    CHECK(switches[1].first == Approx(305.0).margin(0.01));
    CHECK(switches[2].second == 1.0);
    CHECK(switches[3].second == 0.0);
    CHECK(switches[3].first > 1550.0);
    CHECK(switches[3].first < 1550.0 + 301.0);
    // The event ended a surrogate interval and was applied by the DEM at t*.
    const std::vector<double> events = column(out, "/events/time_s");
    REQUIRE(events.size() == 2);
    CHECK(events[1] == Approx(305.0).margin(1e-6));
    CHECK(column(out, "/events/icebergs_inserted")[1] >= 1);
    // The DEM wrote no series rows while it waited, and its terminus met the
    // glacier's front after each handover.
    for (double ts : column(out, "/series/time_s")) CHECK(!(ts > switches[2].first + 1 && ts < switches[3].first - 1));
    for (std::size_t k = 0; k < t.size(); ++k)
        if (model[k] == 0.0) CHECK(std::abs(offset[k]) < 1e-3);
}

TEST_CASE("icebergs that pass the fjord mouth leave the scene and are counted with their volume", "[coupling]") {
    TempDir dir;
    // Two walls, a terminus disk far up-fjord, and two icebergs drifting
    // down-fjord at 1 m/s, their rear edges 95 m and 295 m from the mouth at x = 1000 m.
    fjord::melange::LiggghtsData d = fjord::testing::empty_data(-1000, 2000, -600, 600);
    const auto add = [&](int type, double x, double y, double r, double vx) {
        fjord::testing::add_atom(d, type, x, y, r, 917.0);
        d.vx_m_s.push_back(vx);
        d.vy_m_s.push_back(0);
        d.omega_z_rad_s.push_back(0);
    };
    add(2, 0.0, 500.0, 100.0, 0.0);
    add(2, 0.0, -500.0, 100.0, 0.0);
    add(1, -900.0, 0.0, 100.0, 0.0);
    add(1, 925.0, 0.0, 20.0, 1.0);
    add(1, 725.0, 200.0, 20.0, 1.0);
    const fs::path data = dir.path() / "mouth.data";
    fjord::io::write_liggghts_data(data, d, "fjord mouth test");
    const fs::path out = dir.path() / "mouth.h5";
    std::ostringstream s;
    s << "[run]\nend_time_s = 200\nthreads = 1\nprogress_interval_s = 1000\n"
      << "[glacier]\nmodel = \"prescribed_front\"\n"
      << "[melange.drag]\nskin_coefficient = 0.0\nform_coefficient = 0.0\n"
      << "[melange.initial]\nliggghts_data = \"" << data.string() << "\"\nterminus_distance_m = 200\n"
      << "[melange.terminus]\nvelocity_m_per_day = 0\n"
      << "[melange.outflow]\nenabled = true\nx_m = 1000\ninterval_s = 10\n"
      << "[output]\npath = \"" << out.string() << "\"\nseries_interval_s = 10\nsnapshot_interval_s = 0\n";
    run_scenario(load_scenario_text(s.str(), dir.path()));
    const std::vector<double> t = column(out, "/series/time_s"), n = column(out, "/series/icebergs_exported"),
                              v = column(out, "/series/volume_exported_m3");
    const double volume = std::numbers::pi * 20.0 * 20.0 * 40.0;
    // The first passes x = 1000 m wholly at t = 95 s (found at the check at 100 s), the second at 295 s:
    // after the run.
    REQUIRE(t.size() > 15);
    for (std::size_t k = 0; k < t.size(); ++k) {
        CHECK(n[k] == (t[k] < 99.0 ? 0.0 : 1.0));
        CHECK(v[k] == Approx(t[k] < 99.0 ? 0.0 : volume));
    }
}
