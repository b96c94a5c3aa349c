// Quasi-static time scaling (Melange::set_time_scale): the scene's clock and
// its slow forcing run S times faster per DEM step, the icebergs' velocities
// follow a change of S, a state keeps S, and a slowly compressed mélange in
// Maxwell-bonded sea ice pushes on the terminus with the force of the
// unscaled run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "melange/dem.hpp"
#include "melange/diagnostics.hpp"
#include "tests/support/small_scene.hpp"

using namespace fjord::melange;
using fjord::testing::params;
using fjord::testing::small_scene;

TEST_CASE("time scale: each step advances the clock and the terminus by S dt", "[melange][time_scale]") {
    const double v = 10.0 / 3600.0;  // the scene's terminus speed [m/s]
    for (const double S : {1.0, 8.0}) {
        INFO("S = " << S);
        Melange m(small_scene(), params(), 1, false);
        m.set_terminus_velocity(v);
        m.set_time_scale(S);
        CHECK(m.time_scale() == S);
        CHECK(m.clock_step_s() == S * m.dt_s());
        const double x0 = terminus_x_m(m.elements());
        const std::uint64_t steps0 = m.counters().steps;
        m.advance_to(60.0);
        // The clock is on the grid step nearest 60 s; the terminus went v t in it.
        CHECK(std::fabs(m.time_s() - 60.0) <= 0.5 * m.clock_step_s());
        CHECK(terminus_x_m(m.elements()) - x0 == Approx(v * m.time_s()).epsilon(1e-9));
        // (dt follows the scene: the step count is 60 s over S dt within the step's changes.)
        const double steps = static_cast<double>(m.counters().steps - steps0);
        CHECK(steps <= 1.0 + 60.0 / (S * 0.5 * m.max_timestep().value_s));
        CHECK(steps >= 60.0 / (S * m.dt_s() * 1.25) - 1.0);
    }
}

TEST_CASE("time scale: a change of S rescales the icebergs' velocities and the terminus, not the walls",
          "[melange][time_scale]") {
    Melange m(small_scene(), params(), 1, false);
    const double v = 10.0 / 3600.0;
    m.set_terminus_velocity(v);
    m.advance_to(5.0);
    const Elements before = m.elements();
    m.set_time_scale(4.0);
    const Elements& e = m.elements();
    for (std::size_t i = 0; i < e.size(); ++i) {
        INFO("element " << i);
        switch (e.kind[i]) {
            case Kind::iceberg:
                CHECK(e.vx_m_s[i] == 4.0 * before.vx_m_s[i]);
                CHECK(e.omega_rad_s[i] == 4.0 * before.omega_rad_s[i]);
                break;
            case Kind::terminus: CHECK(e.vx_m_s[i] == 4.0 * v); break;
            default: CHECK(e.vx_m_s[i] == before.vx_m_s[i]);
        }
    }
    // Back to 1: the velocities are those before (x 4 then / 4 is exact).
    m.set_time_scale(1.0);
    for (std::size_t i = 0; i < e.size(); ++i) CHECK(e.vx_m_s[i] == before.vx_m_s[i]);
    CHECK_THROWS_AS(m.set_time_scale(0.5), std::invalid_argument);
    CHECK_THROWS_AS(m.set_time_scale(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
    CHECK_THROWS_AS(m.set_time_scale(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST_CASE("time scale: a state keeps S and a resumed scene continues bit for bit", "[melange][time_scale]") {
    Melange whole(small_scene(), params(), 1, false);
    whole.set_time_scale(5.0);
    whole.advance_to(30.0);
    Melange resumed(whole.state(), params(), 1, true);
    CHECK(resumed.time_scale() == 5.0);
    whole.advance_to(90.0);
    resumed.advance_to(90.0);
    CHECK(resumed.time_s() == whole.time_s());
    for (std::size_t i = 0; i < whole.elements().size(); ++i) {
        CHECK(resumed.elements().x_m[i] == whole.elements().x_m[i]);
        CHECK(resumed.elements().vx_m_s[i] == whole.elements().vx_m_s[i]);
    }
    MelangeState bad = whole.state();
    bad.time_scale = 0.0;
    CHECK_THROWS_AS(Melange(bad, params(), 1, true), fjord::InputError);
}

namespace {
// An iceberg between the terminus (front at x = 100 m) and a wall disk, touching both.
MelangeState squeeze() {
    MelangeState s;
    s.elements.add(0.0, 0.0, 100.0, 100.0, 917.0, Kind::terminus);
    s.elements.add(150.0, 0.0, 50.0, 100.0, 917.0, Kind::iceberg);
    s.elements.add(300.0, 0.0, 100.0, 100.0, 917.0, Kind::wall);
    s.elements.update_derived();
    s.channel.width_m = 1000.0;
    s.channel.length_m = 2000.0;
    s.terminus_width_m = 200.0;
    return s;
}
}  // namespace

// The reason for the feature, on its simplest case: an iceberg squeezed
// between the terminus and a wall disk, pushed at 10 m/h for 10 min of the
// scene's clock (1.7 m of Hertz overlap). The elastic force depends on the
// overlap only, so S = 10 (100 m/h per DEM second) must give the force of
// S = 1; what differs is the contact damping, proportional to the overlap
// rate and so to S: 1.7 % at S = 10 and 19 % at S = 100 when this was
// written. The bound: 3 % at S = 10, and a larger difference at S = 100.
TEST_CASE("time scale: a slowly squeezed contact gives the unscaled force, damping sets the error",
          "[melange][time_scale]") {
    const auto force = [](double S) {
        Melange m(squeeze(), DemParams{}, 1, false);
        m.set_terminus_velocity(10.0 / 3600.0);
        m.set_time_scale(S);
        m.advance_to(540.0);
        return m.advance_to(600.0).mean_buttressing_force_N_m;
    };
    const double reference = force(1.0), at10 = force(10.0), at100 = force(100.0);
    INFO("mean force over 540-600 s: S = 1 " << reference << ", S = 10 " << at10 << ", S = 100 " << at100 << " N/m");
    REQUIRE(reference > 1e6);
    CHECK(at10 == Approx(reference).epsilon(0.03));
    CHECK(std::fabs(at100 - reference) > std::fabs(at10 - reference));
}

// S falling from 10 to 1 at once (a calving event during acceleration): the
// force of the squeezed contact goes on from where it was; it loses only the
// part of its damping that S had multiplied (9/10 of the 1.7 % above), not
// the jump that an iceberg still carrying the scaled velocity would give.
TEST_CASE("time scale: an abrupt drop of S gives no jump in force beyond the damping's share",
          "[melange][time_scale]") {
    Melange m(squeeze(), DemParams{}, 1, false);
    m.set_terminus_velocity(10.0 / 3600.0);
    m.set_time_scale(10.0);
    m.advance_to(560.0);
    const double before = m.advance_to(600.0).mean_buttressing_force_N_m;
    m.set_time_scale(1.0);
    const double after = m.advance_to(601.0).mean_buttressing_force_N_m;
    INFO("force over the 40 s before the drop " << before << " N/m, over the 1 s after " << after << " N/m");
    REQUIRE(before > 1e6);
    // (Over 40 s the elastic force grows by ~7 %: the mean before lags the force at 600 s by half that.)
    CHECK(after == Approx(before).epsilon(0.06));
    CHECK(after > 0.98 * before);
}

TEST_CASE("inertial number: I = shear rate x diameter x sqrt(density / pressure), infinite without pressure",
          "[melange][time_scale]") {
    CHECK(inertial_number(1e-6, 100.0, 900.0, 1e4) == Approx(1e-6 * 100.0 * 0.3));
    CHECK(std::isinf(inertial_number(1e-6, 100.0, 900.0, 0.0)));
    // A scene at rest has only the agitation of its initial velocities; with
    // them doubled the measured inertial number doubles.
    MelangeState s = small_scene();
    const ProfileBins bins = profile_bins_for(s.channel, 250.0);
    const InertialNumber a = inertial_number(s.elements, bins, 1e5);
    for (std::size_t i = 0; i < s.elements.size(); ++i)
        if (s.elements.kind[i] == Kind::iceberg) {
            s.elements.vx_m_s[i] *= 2.0;
            s.elements.vy_m_s[i] *= 2.0;
        }
    const InertialNumber b = inertial_number(s.elements, bins, 1e5);
    CHECK(a.value > 0.0);
    CHECK(b.value == Approx(2.0 * a.value).epsilon(1e-12));
    // The pressure: the force per width over the icebergs' area-weighted thickness (2 r here).
    double area = 0, thickness = 0;
    for (std::size_t i = 0; i < s.elements.size(); ++i)
        if (s.elements.kind[i] == Kind::iceberg) {
            const double r = s.elements.radius_m[i];
            area += r * r;
            thickness += r * r * 2.0 * r;
        }
    CHECK(a.pressure_Pa == Approx(1e5 * area / thickness).epsilon(1e-12));
    CHECK(std::isinf(inertial_number(s.elements, bins, -1.0).value));
}
