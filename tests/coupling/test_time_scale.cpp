// The time-scale controller (coupling/time_scale.hpp): its rules one by one.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "coupling/time_scale.hpp"

using fjord::config::TimeScaleConfig;
using fjord::config::TimeScaleMode;
using fjord::coupling::TimeScaleControl;

namespace {
TimeScaleConfig automatic() {
    TimeScaleConfig c;
    c.mode = TimeScaleMode::automatic;
    c.max = 10.0;
    c.inertial_threshold = 1e-4;
    c.growth_factor = 2.0;
    c.hold_after_event_s = 100.0;
    return c;
}
}  // namespace

TEST_CASE("time scale control: off is 1, fixed is its value except while a block moves", "[coupling][time_scale]") {
    TimeScaleControl off(TimeScaleConfig{});
    CHECK(off.scale() == 1.0);
    CHECK(off.evaluate(0.0, 0.0, false) == 1.0);
    TimeScaleConfig c;
    c.mode = TimeScaleMode::fixed;
    c.value = 25.0;
    TimeScaleControl fixed(c);
    CHECK(fixed.scale() == 25.0);
    CHECK(fixed.evaluate(0.0, 1.0, false) == 25.0);  // whatever the mélange does
    fixed.event(10.0);
    CHECK(fixed.scale() == 1.0);
    CHECK(fixed.evaluate(11.0, 0.0, true) == 1.0);
    CHECK(fixed.evaluate(12.0, 0.0, false) == 25.0);
}

TEST_CASE("time scale control: auto grows while quasi-static, holds in the band, drops and waits when fast",
          "[coupling][time_scale]") {
    TimeScaleControl c(automatic());
    CHECK(c.scale() == 1.0);
    CHECK(c.evaluate(0.0, 1e-6, false) == 2.0);
    CHECK(c.evaluate(1.0, 1e-6, false) == 4.0);
    CHECK(c.evaluate(2.0, 1e-6, false) == 8.0);
    CHECK(c.evaluate(3.0, 1e-6, false) == 10.0);  // the max
    CHECK(c.evaluate(4.0, 1e-6, false) == 10.0);
    // In the band (threshold / growth, threshold]: S stays.
    CHECK(c.evaluate(5.0, 0.7e-4, false) == 10.0);
    // Above the threshold: 1, held for 100 s even if quiet again.
    CHECK(c.evaluate(6.0, 2e-4, false) == 1.0);
    CHECK(c.hold_until_s() == 106.0);
    CHECK(c.evaluate(50.0, 1e-6, false) == 1.0);
    CHECK(c.evaluate(106.0, 1e-6, false) == 2.0);
    // A measure that cannot be taken (NaN) or an unconfined mélange (inf) counts as fast.
    CHECK(c.evaluate(107.0, std::numeric_limits<double>::quiet_NaN(), false) == 1.0);
    CHECK(c.evaluate(300.0, std::numeric_limits<double>::infinity(), false) == 1.0);
    // An event: 1 at once, held.
    CHECK(c.evaluate(500.0, 1e-6, false) == 2.0);
    c.event(501.0);
    CHECK(c.scale() == 1.0);
    CHECK(c.evaluate(550.0, 1e-6, false) == 1.0);
    CHECK(c.evaluate(601.0, 1e-6, true) == 1.0);  // a block still moving restarts the hold
    CHECK(c.evaluate(702.0, 1e-6, false) == 2.0);
    // A checkpoint's state comes back.
    TimeScaleControl d(automatic());
    d.restore(c.scale(), c.hold_until_s());
    CHECK(d.evaluate(800.0, 1e-6, false) == c.evaluate(800.0, 1e-6, false));
}
