// Sea-ice thickness forcing: constant, table interpolation and hold, the
// seasonal cycle at hand-computed days, its continuity and periodicity, and
// the exact maximum over an interval against fine sampling.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "forcing/sea_ice.hpp"

using fjord::forcing::max_sea_ice_thickness_m;
using fjord::forcing::sea_ice_thickness_m;
using SeaIceConfig = fjord::forcing::SeaIceThickness;
using fjord::forcing::SeaIceMode;
using fjord::forcing::SeasonalSeaIce;

namespace {

constexpr double day = 86400.0;
constexpr double year = 365.0 * day;

SeaIceConfig seasonal(const SeasonalSeaIce& s) {
    SeaIceConfig c;
    c.mode = SeaIceMode::seasonal;
    c.seasonal = s;
    return c;
}

// The SeasonalSeaIce defaults: freeze-up on day 335, growth 0.02 m/day to
// 2 m, thinning from day 120 at 0.03 m/day, break-up below 0.3 m.
SeaIceConfig default_seasonal() { return seasonal(SeasonalSeaIce{}); }

// Perennial: the ice is still 1.1 m thick at freeze-up (2 - 0.005 * 180).
SeaIceConfig perennial() {
    SeasonalSeaIce s;
    s.freeze_up_day = 300;
    s.thinning_start_day = 120;
    s.growth_m_per_day = 0.02;
    s.max_thickness_m = 2.0;
    s.thinning_m_per_day = 0.005;
    s.breakup_thickness_m = 0.3;
    return seasonal(s);
}

double h_at_day(const SeaIceConfig& c, double d) { return sea_ice_thickness_m(c, d * day); }

double largest_rate_m_per_s(const SeaIceConfig& c) {
    return std::max(c.seasonal.growth_m_per_day, c.seasonal.thinning_m_per_day) / day;
}

}  // namespace

TEST_CASE("constant sea ice is the same at every time", "[glacier][forcing]") {
    SeaIceConfig c;
    c.thickness_m = 1.5;
    for (const double t : {-1e6, 0.0, 3600.0, 1e9}) CHECK(sea_ice_thickness_m(c, t) == 1.5);
    CHECK(max_sea_ice_thickness_m(c, 0.0, 1e7) == 1.5);
    CHECK(sea_ice_thickness_m(SeaIceConfig{}, 100.0) == 0.0);  // default: no sea ice
}

TEST_CASE("constant sea ice with a freeze time is absent before it and there from it on", "[glacier][forcing]") {
    SeaIceConfig c;
    c.thickness_m = 2.0;
    c.freeze_time_s = 1.08e6;
    CHECK(sea_ice_thickness_m(c, 0.0) == 0.0);
    CHECK(sea_ice_thickness_m(c, 1.08e6 - 1.0) == 0.0);
    CHECK(sea_ice_thickness_m(c, 1.08e6) == 2.0);
    CHECK(sea_ice_thickness_m(c, 5e6) == 2.0);
    CHECK(max_sea_ice_thickness_m(c, 0.0, 1e6) == 0.0);
    CHECK(max_sea_ice_thickness_m(c, 0.0, 2e6) == 2.0);  // the run's stable step must cover the ice to come
    CHECK(next_sea_ice_change_s(c, 0.0) == 1.08e6);       // the schedule applies the ice then
    CHECK(std::isinf(next_sea_ice_change_s(c, 1.08e6)));
    CHECK_FALSE(sea_ice_varies_after(c, 0.0));             // a jump, not a ramp: applied once
}

TEST_CASE("a thickness table is linear between knots and held outside", "[glacier][forcing]") {
    SeaIceConfig c;
    c.mode = SeaIceMode::table;
    c.table_time_s = {0.0, 100.0, 300.0};
    c.table_thickness_m = {1.0, 3.0, 0.0};
    CHECK(sea_ice_thickness_m(c, -50.0) == 1.0);
    CHECK(sea_ice_thickness_m(c, 0.0) == 1.0);
    CHECK(sea_ice_thickness_m(c, 50.0) == Approx(2.0));
    CHECK(sea_ice_thickness_m(c, 100.0) == 3.0);
    CHECK(sea_ice_thickness_m(c, 200.0) == Approx(1.5));
    CHECK(sea_ice_thickness_m(c, 250.0) == Approx(0.75));
    CHECK(sea_ice_thickness_m(c, 300.0) == 0.0);
    CHECK(sea_ice_thickness_m(c, 1e6) == 0.0);
    // One knot: constant.
    c.table_time_s = {10.0};
    c.table_thickness_m = {0.7};
    CHECK(sea_ice_thickness_m(c, -1e3) == 0.7);
    CHECK(sea_ice_thickness_m(c, 1e3) == 0.7);
}

TEST_CASE("the largest table thickness over an interval is at an end or a knot inside", "[glacier][forcing]") {
    SeaIceConfig c;
    c.mode = SeaIceMode::table;
    c.table_time_s = {0.0, 100.0, 300.0};
    c.table_thickness_m = {1.0, 3.0, 0.0};
    CHECK(max_sea_ice_thickness_m(c, 0.0, 50.0) == Approx(2.0));
    CHECK(max_sea_ice_thickness_m(c, 50.0, 250.0) == 3.0);  // the knot at 100 s
    CHECK(max_sea_ice_thickness_m(c, 250.0, 50.0) == 3.0);  // either order
    CHECK(max_sea_ice_thickness_m(c, 150.0, 400.0) == Approx(2.25));
    CHECK(max_sea_ice_thickness_m(c, -100.0, -10.0) == 1.0);
    CHECK(max_sea_ice_thickness_m(c, 500.0, 900.0) == 0.0);
    CHECK(max_sea_ice_thickness_m(c, -1e9, 1e9) == 3.0);
}

TEST_CASE("the seasonal cycle at hand-computed days", "[glacier][forcing]") {
    // Defaults, t = 0 on day 0. Growth season: day 335 to day 120, G = 150 days;
    // 0.02 m/day reaches the 2 m cap after 100 days (day 70). Thinning from
    // day 120 at 0.03 m/day; thinner than 0.3 m after (2 - 0.3)/0.03 = 56.67
    // days, on day 176.67; open water until day 335.
    const SeaIceConfig c = default_seasonal();
    CHECK(h_at_day(c, 0) == Approx(0.6));   // 30 days of growth
    CHECK(h_at_day(c, 50) == Approx(1.6));  // 80 days
    CHECK(h_at_day(c, 70) == Approx(2.0));  // the cap
    CHECK(h_at_day(c, 100) == Approx(2.0));
    CHECK(h_at_day(c, 120) == Approx(2.0));   // thinning starts
    CHECK(h_at_day(c, 150) == Approx(1.1));   // 2 - 30 * 0.03
    CHECK(h_at_day(c, 176) == Approx(0.32));  // 2 - 56 * 0.03, still above break-up
    CHECK(h_at_day(c, 177) == 0.0);           // 0.29 < 0.3: broken up
    CHECK(h_at_day(c, 300) == 0.0);
    CHECK(h_at_day(c, 335) == 0.0);          // freeze-up: from open water
    CHECK(h_at_day(c, 340) == Approx(0.1));  // 5 days of growth
    CHECK(h_at_day(c, 364) == Approx(0.58));
    // start_day_of_year shifts t = 0: day 300 at t = 0, day 340 at t = 40 days.
    SeaIceConfig shifted = c;
    shifted.seasonal.start_day_of_year = 300;
    CHECK(h_at_day(shifted, 0) == 0.0);
    CHECK(h_at_day(shifted, 40) == Approx(0.1));
    CHECK(h_at_day(shifted, 65) == Approx(0.6));  // day 0 of the next year
}

TEST_CASE("the seasonal cycle without a year wrap, and a peak below break-up", "[glacier][forcing]") {
    SeasonalSeaIce s;
    s.freeze_up_day = 10;
    s.thinning_start_day = 100;  // G = 90 days
    s.growth_m_per_day = 0.01;   // 0.9 m at day 100, below the cap
    s.max_thickness_m = 2.0;
    s.thinning_m_per_day = 0.02;
    s.breakup_thickness_m = 0.1;  // thinner after (0.9 - 0.1)/0.02 = 40 days: day 140
    const SeaIceConfig c = seasonal(s);
    CHECK(h_at_day(c, 5) == 0.0);
    CHECK(h_at_day(c, 50) == Approx(0.4));
    CHECK(h_at_day(c, 100) == Approx(0.9));
    CHECK(h_at_day(c, 120) == Approx(0.5));
    CHECK(h_at_day(c, 139) == Approx(0.12));
    CHECK(h_at_day(c, 141) == 0.0);
    CHECK(h_at_day(c, 200) == 0.0);
    // Ice that never reaches the break-up thickness breaks up when thinning starts.
    s.freeze_up_day = 335;
    s.thinning_start_day = 10;   // G = 40 days
    s.growth_m_per_day = 0.005;  // 0.2 m at day 10
    s.breakup_thickness_m = 0.3;
    const SeaIceConfig thin = seasonal(s);
    CHECK(h_at_day(thin, 5) == Approx(0.175));
    CHECK(h_at_day(thin, 9.99) == Approx(0.19995));
    CHECK(h_at_day(thin, 10) == 0.0);
    CHECK(h_at_day(thin, 100) == 0.0);
}

TEST_CASE("ice that outlasts the summer follows the perennial cycle", "[glacier][forcing]") {
    // Growth 185 days (day 300 to 120), thinning 180 days at 0.005 m/day:
    // 2 m thins to 1.1 m by freeze-up, and regrows from there.
    const SeaIceConfig c = perennial();
    CHECK(h_at_day(c, 300) == Approx(1.1));
    CHECK(h_at_day(c, 310) == Approx(1.3));
    CHECK(h_at_day(c, 345) == Approx(2.0));  // 1.1 + 45 * 0.02: the cap
    CHECK(h_at_day(c, 50) == Approx(2.0));
    CHECK(h_at_day(c, 120) == Approx(2.0));
    CHECK(h_at_day(c, 200) == Approx(1.6));
    CHECK(h_at_day(c, 299.5) == Approx(1.1025));
}

TEST_CASE("the seasonal thickness is periodic in a 365-day year", "[glacier][forcing]") {
    for (const SeaIceConfig& c : {default_seasonal(), perennial()})
        for (double t = -2.0 * year; t < 2.0 * year; t += 3.7 * day) {
            INFO("t = " << t / day << " days");
            CHECK(sea_ice_thickness_m(c, t) == Approx(sea_ice_thickness_m(c, t + year)).margin(1e-9));
        }
}

TEST_CASE("the seasonal thickness jumps only at break-up", "[glacier][forcing]") {
    SeasonalSeaIce no_wrap;
    no_wrap.freeze_up_day = 10;
    no_wrap.thinning_start_day = 100;
    no_wrap.start_day_of_year = 200;
    struct Case {
        SeaIceConfig config;
        int breakups;  // in two years
    };
    for (const auto& [c, expected_breakups] :
         {Case{default_seasonal(), 2}, Case{perennial(), 0}, Case{seasonal(no_wrap), 2}}) {
        const double dt = 600.0;
        const double step_bound = largest_rate_m_per_s(c) * dt + 1e-9;
        int breakups = 0;
        double before = sea_ice_thickness_m(c, 0.0);
        for (double t = dt; t <= 2.0 * year; t += dt) {
            const double now = sea_ice_thickness_m(c, t);
            if (std::fabs(now - before) > step_bound) {
                // The only jump: from just above the break-up thickness to open water.
                INFO("t = " << t / day << " days: " << before << " -> " << now);
                CHECK(now == 0.0);
                CHECK(before <= c.seasonal.breakup_thickness_m + step_bound);
                ++breakups;
            }
            before = now;
        }
        CHECK(breakups == expected_breakups);
    }
}

TEST_CASE("the largest seasonal thickness over an interval", "[glacier][forcing]") {
    const SeaIceConfig c = default_seasonal();
    CHECK(max_sea_ice_thickness_m(c, 0.0, 50 * day) == Approx(1.6));         // growing: the end
    CHECK(max_sea_ice_thickness_m(c, 130 * day, 200 * day) == Approx(1.7));  // thinning: the start
    CHECK(max_sea_ice_thickness_m(c, 200 * day, 340 * day) == Approx(0.1));  // open water, then freeze-up
    CHECK(max_sea_ice_thickness_m(c, 340 * day, 100 * day) == 2.0);          // either order; holds day 120
    CHECK(max_sea_ice_thickness_m(c, 150 * day, 150 * day + year) == 2.0);
    CHECK(max_sea_ice_thickness_m(c, 0.0, 0.0) == Approx(0.6));
    // A peak below break-up is approached just before thinning starts.
    SeasonalSeaIce s;
    s.freeze_up_day = 335;
    s.thinning_start_day = 10;
    s.growth_m_per_day = 0.005;
    s.breakup_thickness_m = 0.3;
    const SeaIceConfig thin = seasonal(s);
    CHECK(max_sea_ice_thickness_m(thin, 0.0, 20 * day) == Approx(0.2));
    CHECK(max_sea_ice_thickness_m(thin, 10 * day, 20 * day) == 0.0);  // from the break-up on
    // Against fine sampling on many intervals: never below a sample, and at most
    // one sampling step of change above the largest.
    for (const SeaIceConfig& cfg : {default_seasonal(), perennial(), thin}) {
        const double dt = 900.0;
        for (double t0 = -40 * day; t0 < year; t0 += 17.3 * day)
            for (const double length : {0.5 * day, 9.0 * day, 61.0 * day, 200.0 * day}) {
                double sampled = 0.0;
                for (double t = t0; t <= t0 + length; t += dt) sampled = std::max(sampled, sea_ice_thickness_m(cfg, t));
                sampled = std::max(sampled, sea_ice_thickness_m(cfg, t0 + length));
                const double exact = max_sea_ice_thickness_m(cfg, t0, t0 + length);
                INFO("t0 = " << t0 / day << " days, length " << length / day << " days");
                CHECK(exact >= sampled - 1e-12);
                CHECK(exact <= sampled + largest_rate_m_per_s(cfg) * dt + 1e-9);
            }
    }
}

namespace {

SeaIceConfig degree_days(const fjord::forcing::DegreeDaySeaIce& d = {}) {
    SeaIceConfig c;
    c.mode = SeaIceMode::degree_days;
    c.degree_days = d;
    return c;
}

// Freeze onset and thaw onset of the default climate: T = T_f where
// cos(2 pi (d - 45) / 365) = (-5 + 1.8) / 12.
double default_half_season_days() { return std::acos((-5.0 + 1.8) / 12.0) * 365.0 / (2.0 * M_PI); }

}  // namespace

TEST_CASE("degree-day sea ice follows Lebedev's law to its peak at the thaw onset", "[glacier][forcing]") {
    const SeaIceConfig c = degree_days();
    const double fdd = fjord::forcing::freezing_degree_days_per_season(c.degree_days);
    // The season's integral by the trapezoid rule on 0.01-day steps.
    double sampled = 0.0;
    const double d0 = default_half_season_days();
    for (double d = 45.0 - d0; d < 45.0 + d0; d += 0.01) {
        auto below = [](double x) { return -1.8 - (-5.0 - 12.0 * std::cos(2.0 * M_PI * (x - 45.0) / 365.0)); };
        sampled += 0.005 * (std::max(below(d), 0.0) + std::max(below(d + 0.01), 0.0));
    }
    CHECK(fdd == Approx(sampled).epsilon(1e-4));
    CHECK(fdd == Approx(2029).epsilon(2e-3));
    // 1.33 cm FDD^0.58 just before the thaw onset: about 1.10 m.
    const double thaw_s = (45.0 + d0) * day;
    CHECK(sea_ice_thickness_m(c, thaw_s - 1.0) == Approx(0.0133 * std::pow(fdd, 0.58)).epsilon(1e-6));
    CHECK(sea_ice_thickness_m(c, thaw_s - 1.0) == Approx(1.10).epsilon(5e-3));
    CHECK(max_sea_ice_thickness_m(c, 0.0, year) == Approx(0.0133 * std::pow(fdd, 0.58)));
    // Open water in mid-summer, growing in winter, periodic.
    CHECK(sea_ice_thickness_m(c, 225.0 * day) == 0.0);
    CHECK(sea_ice_thickness_m(c, 30.0 * day) < sea_ice_thickness_m(c, 60.0 * day));
    for (double t = 0.0; t < year; t += 5.3 * day)
        CHECK(sea_ice_thickness_m(c, t) == Approx(sea_ice_thickness_m(c, t + 3.0 * year)).margin(1e-9));
}

TEST_CASE("the next change of the forcing is each kink or jump in turn", "[glacier][forcing]") {
    using fjord::forcing::next_sea_ice_change_s;
    // Seasonal defaults from day 0: reaches 2 m on day 335 + 100 = 70, thins from day 120,
    // breaks up (2 - 0.3) / 0.03 = 56.67 days later, freezes up on day 335.
    const SeaIceConfig c = default_seasonal();
    std::vector<double> days;
    for (double t = 0.0; t < year;) {
        t = next_sea_ice_change_s(c, t);
        days.push_back(t / day);
    }
    REQUIRE(days.size() == 5);
    CHECK(days[0] == Approx(70.0));
    CHECK(days[1] == Approx(120.0));
    CHECK(days[2] == Approx(120.0 + 1.7 / 0.03));
    CHECK(days[3] == Approx(335.0));
    CHECK(days[4] == Approx(365.0 + 70.0));
    // A table: its knots; constant: none.
    SeaIceConfig table;
    table.mode = SeaIceMode::table;
    table.table_time_s = {0.0, 100.0, 200.0};
    table.table_thickness_m = {1.0, 2.0, 0.0};
    CHECK(next_sea_ice_change_s(table, 0.0) == 100.0);
    CHECK(next_sea_ice_change_s(table, 150.0) == 200.0);
    CHECK(std::isinf(next_sea_ice_change_s(table, 200.0)));
    CHECK(std::isinf(next_sea_ice_change_s(SeaIceConfig{}, 0.0)));
    // Degree days: the break-up is a change, and the thickness drops to 0 there.
    const SeaIceConfig dd = degree_days();
    const double thaw = next_sea_ice_change_s(dd, 0.0);
    CHECK(thaw / day == Approx(45.0 + default_half_season_days()));
    const double breakup = next_sea_ice_change_s(dd, thaw);
    CHECK(sea_ice_thickness_m(dd, breakup - 10.0) == Approx(0.3).margin(1e-4));
    CHECK(sea_ice_thickness_m(dd, breakup + 10.0) == 0.0);
}

TEST_CASE("sea ice varies between its change points only where it grows or thins", "[forcing][sea_ice]") {
    fjord::forcing::SeaIceThickness c;
    CHECK(!fjord::forcing::sea_ice_varies_after(c, 0.0));  // constant
    c.mode = fjord::forcing::SeaIceMode::table;
    c.table_time_s = {0.0, 100.0, 200.0};
    c.table_thickness_m = {1.0, 1.0, 0.5};
    CHECK(!fjord::forcing::sea_ice_varies_after(c, 0.0));   // flat segment
    CHECK(fjord::forcing::sea_ice_varies_after(c, 100.0));  // thinning
    CHECK(!fjord::forcing::sea_ice_varies_after(c, 200.0)); // held after the table
}
