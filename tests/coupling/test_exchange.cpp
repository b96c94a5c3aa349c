// The exchange maps and the schedules of the run loop, on their own.
#include <catch2/catch.hpp>

#include "coupling/exchange.hpp"
#include "coupling/schedule.hpp"
#include "fjord/error.hpp"
#include "melange/elements.hpp"

using namespace fjord::coupling;

TEST_CASE("the frame puts the DEM's terminus on the glacier's front", "[coupling][exchange]") {
    const Frame f = frame_at_start(300.0e3, 350.0);
    CHECK(f.to_glacier_x_m(350.0) == 300.0e3);
    CHECK(f.to_dem_x_m(300.5e3) == Approx(850.0));
    CHECK(f.to_dem_x_m(f.to_glacier_x_m(-1234.5)) == Approx(-1234.5));
}

TEST_CASE("the glacier feels the interval's mean force, held over the next interval", "[coupling][exchange]") {
    fjord::melange::IntervalDiagnostics d;
    d.mean_buttressing_force_N_m = 4.2e6;
    fjord::glacier::Drivers others;
    others.frontal_melt_m_s = [](double) { return 1e-5; };
    const fjord::glacier::Drivers g = force_driver(d, others);
    CHECK(g.melange_force_N_m(0.0) == 4.2e6);
    CHECK(g.melange_force_N_m(1e6) == 4.2e6);
    CHECK(g.frontal_melt_m_s(3.0) == 1e-5);  // the other drivers pass through
}

TEST_CASE("a prescribed front advances at its speed", "[coupling][exchange]") {
    const PrescribedFront front{100.0, 40.0 / 86400.0, 0.0};
    CHECK(front.x_m(86400.0) == Approx(140.0));
}

TEST_CASE("the sea ice allows a surrogate phase when thick or open water, not while it forms or breaks",
          "[coupling][exchange]") {
    fjord::config::CouplingConfig c;
    c.surrogate_above_thickness_m = 0.5;
    CHECK(sea_ice_allows_surrogate(c, 0.6));
    CHECK(!sea_ice_allows_surrogate(c, 0.5));
    CHECK(!sea_ice_allows_surrogate(c, 0.0));  // below = 0: open water runs the DEM
    c.surrogate_below_thickness_m = 0.05;
    CHECK(sea_ice_allows_surrogate(c, 0.0));
    CHECK(sea_ice_allows_surrogate(c, 0.049));
    CHECK(!sea_ice_allows_surrogate(c, 0.05));
    CHECK(!sea_ice_allows_surrogate(c, 0.3));
}

TEST_CASE("a cadence is due at every multiple of its interval, within its tolerance", "[coupling][schedule]") {
    Cadence c(0.0, 10.0);
    CHECK(c.due(0.0, 0.01));
    c.done(0.0, 0.01);
    CHECK(c.next_s() == 10.0);
    CHECK(!c.due(9.98, 0.01));
    CHECK(c.due(9.995, 0.01));  // the DEM's grid step nearest 10 s
    CHECK(!c.due(9.995, 0.001));  // with a finer step it is not the nearest
    c.done(9.995, 0.01);
    CHECK(c.next_s() == 20.0);
    c.done(45.0, 0.01);  // several intervals at once: the next is the first later multiple
    CHECK(c.next_s() == 50.0);
    Cadence off(0.0, 0.0);  // interval 0: never
    CHECK(!off.due(1e9, 0.01));
}

TEST_CASE("a calved block that would enter as more icebergs than the limit is refused", "[coupling][exchange]") {
    // 5 km across, 1 mm long (a tiny glacier.calving.aspect_ratio): 5e6 icebergs.
    const CalvedBlock sliver{0.0, 5000.0, 1e-3, 852.0, 917.0, 0.5};
    CHECK_THROWS_AS(calved_icebergs(sliver, fjord::melange::Elements{}, 1.0), fjord::InputError);
    CHECK_THROWS_WITH(calved_icebergs(sliver, fjord::melange::Elements{}, 1.0),
                      Catch::Contains("5e+06 icebergs; the limit is 1e+05") &&
                          Catch::Contains("glacier.calving.aspect_ratio"));
    CHECK(calved_icebergs({0.0, 5000.0, 0.1, 852.0, 917.0, 0.5}, fjord::melange::Elements{}, 1.0).elements.size() ==
          50000);
}
