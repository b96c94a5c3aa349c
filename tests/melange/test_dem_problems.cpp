// Tier 2: DEM problems with known answers.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "fjord/error.hpp"
#include "melange/dem.hpp"
#include "melange/diagnostics.hpp"
#include "melange/laws/contact.hpp"
#include "melange/laws/stability.hpp"
#include "melange/scene/liggghts_import.hpp"
#include "melange/scene/scene.hpp"
#include "tests/support/shared_data.hpp"

using namespace fjord::melange;

namespace {

DemParams frictionless_undamped() {
    DemParams p;
    p.contact.normal_damping_per_m_s = 0.0;
    p.contact.tangential_damping_per_m_s = 0.0;
    p.contact.friction = 0.0;
    p.drag.skin_coefficient = 0.0;
    return p;
}

// Random clusters start with large overlaps that throw small icebergs out
// at unphysical speeds; the tests using them check conservation laws and
// reproducibility, not realism, so the blow-up guards are lifted.
DemParams cluster_params() {
    DemParams p;
    p.speed_limit_m_s = 1e9;
    p.max_overlap_fraction = 1e9;
    p.energy_jump_factor = std::numeric_limits<double>::infinity();
    return p;
}

// Free icebergs (t = 2r) scattered with some overlap, random velocities.
Elements random_cluster(std::size_t n, std::uint64_t seed, double spread_m) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Elements e;
    for (std::size_t k = 0; k < n; ++k) {
        const double r = 10.0 + 40.0 * u(rng);
        const std::size_t i = e.add(spread_m * u(rng), spread_m * u(rng), r, 2 * r, 910.0, Kind::iceberg);
        e.vx_m_s[i] = u(rng) - 0.5;
        e.vy_m_s[i] = u(rng) - 0.5;
        e.omega_rad_s[i] = 0.01 * (u(rng) - 0.5);
    }
    e.update_derived();
    return e;
}

// Overlap history of a head-on contact from the 1-D law, integrated with RK4
// at a tiny step: m* d2(delta)/dt2 = -F_n(delta, -d(delta)/dt).
struct Collision1D {
    double duration_s, restitution;
};
Collision1D collide_1d(const laws::ContactParams& c, double r, double t, double m_eff, double v0) {
    auto accel = [&](double delta, double rate) {
        const double rstar = r / 2.0;
        return -laws::normal_force_N(c, delta, laws::contact_scale_m(delta, rstar, t), m_eff, -rate) / m_eff;
    };
    double delta = 0.0, rate = v0, time = 0.0;
    const double h = 1e-6;
    while (delta >= 0.0) {
        const double a1 = accel(delta, rate), k1 = rate;
        const double a2 = accel(delta + 0.5 * h * k1, rate + 0.5 * h * a1), k2 = rate + 0.5 * h * a1;
        const double a3 = accel(delta + 0.5 * h * k2, rate + 0.5 * h * a2), k3 = rate + 0.5 * h * a2;
        const double a4 = accel(delta + h * k3, rate + h * a3), k4 = rate + h * a3;
        delta += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        rate += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
        time += h;
    }
    return {time, -rate / v0};
}

}  // namespace

TEST_CASE("head-on collision: restitution and duration match the law's own 1-D solution", "[melange][dem]") {
    DemParams p;
    p.drag.skin_coefficient = 0.0;
    p.contact.normal_damping_per_m_s = 5.0;  // strong enough for a clearly inelastic bounce
    p.dt_s = 2e-4;  // ~1800 steps per contact (the damper's first-order error c dt/2 ~ 0.2 %): tests the law, not dt
    const double r = 20.0, v = 0.5;
    Elements e;
    e.add(0.0, 0.0, r, 2 * r, 910.0, Kind::iceberg);
    e.add(2 * r + 0.01, 0.0, r, 2 * r, 910.0, Kind::iceberg);
    e.vx_m_s = {v, -v};
    Melange m(std::move(e), p, 1);
    const double m_eff = 0.5 * disk_mass_kg(r, 2 * r, 910.0);
    const Collision1D ref = collide_1d(p.contact, r, 2 * r, m_eff, 2 * v);

    // Step until the contact ends, timing it.
    double t_start = -1, t_end = -1;
    while (t_end < 0 && m.time_s() < 100.0) {
        m.advance(1);
        const bool touching = m.counters().contacts > 0;
        if (touching && t_start < 0) t_start = m.time_s();
        if (!touching && t_start >= 0) t_end = m.time_s();
    }
    REQUIRE(t_end > 0);
    const double dt = m.dt_s();
    const double restitution = (m.elements().vx_m_s[1] - m.elements().vx_m_s[0]) / (2 * v);
    INFO("dt " << dt << " ref duration " << ref.duration_s << " e_ref " << ref.restitution);
    CHECK(ref.restitution < 0.99);  // the test would be blind if the bounce were elastic
    CHECK(restitution == Approx(ref.restitution).epsilon(0.01));
    CHECK(std::abs((t_end - t_start) - ref.duration_s) <= 2 * dt);
    // Head-on: no rotation, no sideways motion.
    CHECK(m.elements().omega_rad_s[0] == 0.0);
    CHECK(m.elements().vy_m_s[0] == 0.0);
}

TEST_CASE("Newton's third law: net internal force vanishes over many elements", "[melange][dem][threads]") {
    DemParams p = cluster_params();
    p.drag.skin_coefficient = 0.0;
    Melange m(random_cluster(400, 7, 800.0), p, 2);
    m.advance(50);
    const Elements& e = m.elements();
    double sx = 0, sy = 0, scale = 0, px = 0, py = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        sx += e.fx_N[i];
        sy += e.fy_N[i];
        scale += std::hypot(e.fx_N[i], e.fy_N[i]);
        px += e.mass_kg[i] * e.vx_m_s[i];
        py += e.mass_kg[i] * e.vy_m_s[i];
    }
    REQUIRE(m.counters().contacts > 100);
    CHECK(std::hypot(sx, sy) < 1e-12 * scale);
    // and so momentum is conserved
    Elements start = random_cluster(400, 7, 800.0);
    double px0 = 0, py0 = 0;
    for (std::size_t i = 0; i < start.size(); ++i) {
        px0 += start.mass_kg[i] * start.vx_m_s[i];
        py0 += start.mass_kg[i] * start.vy_m_s[i];
    }
    CHECK(px == Approx(px0).epsilon(1e-9));
    CHECK(py == Approx(py0).epsilon(1e-9));
}

TEST_CASE("energy is conserved without damping, friction and drag", "[melange][dem]") {
    // A dilute cluster: KE is compared at times when no contacts exist, so no
    // potential energy is stored. Stated bound: 1e-3 relative at the stable step.
    Elements e = random_cluster(60, 11, 3000.0);
    for (std::size_t i = 0; i < e.size(); ++i) e.omega_rad_s[i] = 0.0;
    Melange m(std::move(e), frictionless_undamped(), 1);
    const double ke0 = kinetic_energy_J(m.elements());
    std::size_t checked = 0, collisions_seen = 0;
    for (int k = 0; k < 400; ++k) {
        m.advance(250);
        if (m.counters().contacts > 0) {
            ++collisions_seen;
            continue;
        }
        CHECK(kinetic_energy_J(m.elements()) == Approx(ke0).epsilon(1e-3));
        ++checked;
    }
    CHECK(collisions_seen > 0);
    CHECK(checked > 100);
}

TEST_CASE("a disk decelerating under quadratic drag follows v0/(1 + c v0 t/m)", "[melange][dem]") {
    DemParams p;
    p.dt_s = 0.01;
    const double r = 50.0, v0 = 1.0;
    Elements e;
    e.add(0.0, 0.0, r, 2 * r, 910.0, Kind::iceberg);
    e.vx_m_s[0] = v0;
    Melange m(std::move(e), p, 1);
    const double c = laws::drag_coefficient_kg_m(p.drag, r, 2 * r);
    const double mass = m.elements().mass_kg[0];
    for (double t_end : {600.0, 3600.0}) {
        m.advance(static_cast<std::size_t>(std::llround((t_end - m.time_s()) / m.dt_s())));
        const double exact = v0 / (1.0 + c * v0 * t_end / mass);
        CHECK(m.elements().vx_m_s[0] == Approx(exact).epsilon(1e-6));
    }
    CHECK(m.elements().vx_m_s[0] < 0.8 * v0);  // drag has acted noticeably
}

TEST_CASE("a time step above the stable step is refused with the limit in the message", "[melange][dem]") {
    Elements e = random_cluster(20, 3, 500.0);
    const fjord::MaxTimestep limit = Melange(e, DemParams{}, 1).max_timestep();
    REQUIRE(std::isfinite(limit.value_s));
    // Refused at 1.1x as at 2x, the message naming the limit as the value to
    // set (0.9x runs: tests/melange/test_step_limit_margin.cpp).
    for (const double factor : {1.1, 2.0}) {
        DemParams p;
        p.dt_s = factor * limit.value_s;
        std::ostringstream value;
        value << "set melange.dt_s <= " << limit.value_s;
        try {
            Melange m(e, p, 1);
            FAIL("no error at " << factor << "x the limit");
        } catch (const fjord::InputError& err) {
            const std::string what = err.what();
            INFO(what);
            CHECK(what.find("melange.dt_s") != std::string::npos);
            CHECK(what.find("stable time step") != std::string::npos);
            CHECK(what.find(value.str()) != std::string::npos);
        }
    }
    DemParams below;
    below.dt_s = 0.9 * limit.value_s;
    CHECK(Melange(e, below, 1).dt_s() == below.dt_s);
    // A lone 10 m iceberg without sea ice: limited as if it touched its own
    // size (tangential mode: omega^2 = 2 k_t 3/m at 1 m overlap), tens of ms.
    Elements small;
    small.add(0, 0, 10.0, 20.0, 910.0, Kind::iceberg);
    DemParams one;
    one.dt_safety = 1.0;
    const fjord::MaxTimestep s = Melange(std::move(small), one, 1).max_timestep();
    const double m10 = disk_mass_kg(10.0, 20.0, 910.0);
    const double scale = laws::contact_scale_m(one.skin_m, 5.0, 20.0);
    const double w2 = 2.7e8 * scale * 6.0 / m10, c = 0.5 * scale * 3.0;  // tangential: stiffness and damping
    CHECK(s.value_s == Approx(laws::verlet_limit_s(w2, c)));
    CHECK(s.value_s > 0.05);
    CHECK(s.value_s < 0.1);
    CHECK(s.reason.find("its own size") != std::string::npos);
}

TEST_CASE("the step at the stable limit stays stable in a dense pack", "[melange][dem][long]") {
    // Random overlaps of tens of metres throw icebergs out at up to ~150 m/s
    // (their elastic energy); the step follows the scene through it.
    Melange m(random_cluster(300, 5, 600.0), cluster_params(), 1);
    const double ke0 = kinetic_energy_J(m.elements());
    m.advance(20000);
    CHECK(std::isfinite(kinetic_energy_J(m.elements())));
    CHECK(max_speed_m_s(m.elements()) < 300.0);
    CHECK(ke0 > 0);
}

TEST_CASE("same scene and thread count give the same result bit for bit", "[melange][dem][threads]") {
    for (int threads : {1, 2}) {
        Melange a(random_cluster(500, 9, 900.0), cluster_params(), threads);
        Melange b(random_cluster(500, 9, 900.0), cluster_params(), threads);
        a.advance(3000);
        b.advance(3000);
        REQUIRE(a.counters().rebuilds > 1);
        CHECK(a.elements().x_m == b.elements().x_m);
        CHECK(a.elements().vy_m_s == b.elements().vy_m_s);
        CHECK(a.elements().omega_rad_s == b.elements().omega_rad_s);
        CHECK(a.elements().fx_N == b.elements().fx_N);
    }
}

TEST_CASE("prescribed elements move at their set velocity, walls stay, buttressing balances", "[melange][dem]") {
    // A terminus squeezes an iceberg slowly against a wall disk down-fjord:
    // quasi-static, so the force on the terminus balances the force on the wall.
    Elements e;
    e.add(0, 0, 100, 200, 910, Kind::terminus);
    e.add(200.5, 0, 100, 200, 910, Kind::iceberg);
    e.add(401, 0, 100, 200, 910, Kind::wall);
    e.vx_m_s[0] = 0.01;
    Melange m(std::move(e), DemParams{}, 1);
    m.advance(static_cast<std::size_t>(std::llround(300.0 / m.dt_s())));
    const Elements& s = m.elements();
    CHECK(s.x_m[0] == Approx(m.time_s() * 0.01).epsilon(1e-9));
    CHECK(s.vx_m_s[0] == 0.01);
    CHECK(s.x_m[2] == 401.0);
    const double width = 1000.0;
    const double b = buttressing_force_N_m(s, width);
    CHECK(b > 0.0);
    CHECK(b * width == Approx(s.fx_N[2]).epsilon(0.02));
}

TEST_CASE("the shared state imports as the original deck's scene", "[melange][import]") {
    const auto p = fjord::testing::shared_data_file("fjordbond_lgberg_mbtr0_dmax10.init");
    if (!p) return;
    const Scene s = scene_from_liggghts(read_liggghts_data(*p), ImportParams{});
    std::size_t walls = 0, terminus = 0, icebergs = 0;
    for (Kind k : s.elements.kind) {
        walls += k == Kind::wall;
        terminus += k == Kind::terminus;
        icebergs += k == Kind::iceberg;
    }
    // One iceberg overlaps a wall disk by ~9 m and is removed (with its bonds).
    CHECK(walls == 202);
    CHECK(terminus == 50);
    CHECK(icebergs == 1110);
    CHECK(s.bonds.size() < 2275);
    CHECK(s.bonds.size() > 2265);
    CHECK(s.channel.width_m == Approx(5000.0).margin(1.0));
    CHECK(s.terminus_width_m == s.channel.width_m);
    // and the stable step of the scene without sea ice: contacts of the 10 m icebergs
    const fjord::MaxTimestep dt = Melange(s.elements, DemParams{}, 1).max_timestep();
    CHECK(dt.value_s > 0.002);
    CHECK(dt.value_s < 0.02);
}

TEST_CASE("advance(a) then advance(b) equals advance(a + b) bit for bit", "[melange][dem][threads]") {
    for (int threads : {1, 2}) {
        Melange whole(random_cluster(300, 4, 700.0), cluster_params(), threads);
        Melange split(random_cluster(300, 4, 700.0), cluster_params(), threads);
        whole.advance(1000);
        split.advance(377);
        split.advance(1);
        split.advance(622);
        CHECK(whole.elements().x_m == split.elements().x_m);
        CHECK(whole.elements().vx_m_s == split.elements().vx_m_s);
        CHECK(whole.elements().omega_rad_s == split.elements().omega_rad_s);
        // and through a saved state
        Melange resumed(split.state(), cluster_params(), threads);
        whole.advance(500);
        resumed.advance(500);
        CHECK(whole.elements().x_m == resumed.elements().x_m);
        CHECK(whole.elements().vy_m_s == resumed.elements().vy_m_s);
    }
}
