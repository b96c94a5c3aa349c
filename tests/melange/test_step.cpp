// The DEM's step: the per-interaction stable step (laws/stability.hpp,
// dem_step.cpp), how the step follows the scene, and what the outcome of a
// run owes to the step (dt-convergence).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "fjord/error.hpp"
#include "melange/dem.hpp"
#include "melange/diagnostics.hpp"
#include "melange/laws/stability.hpp"

using namespace fjord::melange;

namespace {

// The default step scaled by `fraction` wherever the step follows the scene.
DemParams scaled_step(DemParams p, double fraction) {
    p.dt_safety *= fraction;
    p.steps_per_collision /= fraction;
    return p;
}

// Two icebergs (thickness = diameter) approaching head-on at relative speed
// v from a gap of 1 cm; returns the restitution coefficient. dt_fraction
// scales the default step.
struct Collision {
    double restitution, max_overlap_m, dt_s;
};
Collision collide(double r1, double r2, double v, double dt_fraction, DemParams p = {}) {
    p.drag.skin_coefficient = 0.0;
    Elements e;
    e.add(0.0, 0.0, r1, 2 * r1, 910.0, Kind::iceberg);
    e.add(r1 + r2 + 0.01, 0.0, r2, 2 * r2, 910.0, Kind::iceberg);
    e.update_derived();
    const double m1 = e.mass_kg[0], m2 = e.mass_kg[1];
    e.vx_m_s = {v * m2 / (m1 + m2), -v * m1 / (m1 + m2)};  // centre of mass at rest
    Melange m(std::move(e), scaled_step(p, dt_fraction), 1);
    double max_overlap = 0;
    bool touched = false;
    for (std::size_t k = 0; k < 10000000; ++k) {
        m.advance(1);
        const Elements& s = m.elements();
        const double overlap = r1 + r2 - (s.x_m[1] - s.x_m[0]);
        max_overlap = std::max(max_overlap, overlap);
        touched = touched || overlap > 0;
        if (touched && overlap < 0) break;
    }
    const Elements& s = m.elements();
    return {(s.vx_m_s[1] - s.vx_m_s[0]) / v, max_overlap, m.dt_s()};
}

// Total angular momentum about the origin [kg m^2/s].
double angular_momentum(const Elements& e) {
    double l = 0;
    for (std::size_t i = 0; i < e.size(); ++i)
        l += e.mass_kg[i] * (e.x_m[i] * e.vy_m_s[i] - e.y_m[i] * e.vx_m_s[i]) +
             0.5 * e.mass_kg[i] * e.radius_m[i] * e.radius_m[i] * e.omega_rad_s[i];
    return l;
}

// Two equal 10 m icebergs bonded by 2 m ice, 1 m apart, shearing and
// spinning; the bond made unbreakable, so that only the integration can fail.
Melange bonded_pair(DemParams p) {
    p.bond.tensile_strength_Pa = p.bond.compressive_strength_Pa = p.bond.shear_strength_Pa = 1e30;
    Elements e;
    e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.add(21.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.vy_m_s = {-1e-5, 1e-5};
    e.omega_rad_s = {2e-6, -1e-6};
    BondList b;
    b.add(0, 1);
    return Melange(std::move(e), p, 1, std::move(b), 2.0);
}

// A terminus line pushing 200 icebergs (10-25 m, area fraction 0.23) at
// 0.5 m/s along a 620 m wide strip towards a wall line 1.3 km away: it
// ploughs a loose mélange (forces of a few kN/m) until the pack reaches the
// far wall at ~500 s. The run is chaotic: trajectories that start 1e-6 m
// apart separate from ~150 s on (colliding disks have a positive Lyapunov
// exponent), so only the first window is a deterministic outcome, and the
// ploughing window is a statistical one, compared over an ensemble of
// configurations (config_seed). An ensemble of nudges of one configuration
// is not one: 150 s after the nudge its members still cluster around the
// unnudged trajectory, so its mean follows that one run (measured: the mean
// of 32 nudged members moved 9 % between dt and dt/2, 4.6 of its standard
// errors, while 48 configurations moved 0.2 %).
struct Compaction {
    double early_N_m;     // time-mean force on the terminus over 0-100 s
    double plough_N_m;    // over 150-450 s
};
Compaction compaction(double dt_fraction, double nudge_m = 0.0, unsigned nudge_seed = 1, unsigned config_seed = 7) {
    std::mt19937_64 rng(config_seed), jitter(nudge_seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Elements e;
    // The terminus (five 50 m disks) is 500 m wide and leaves 60 m, more
    // than an iceberg's diameter, to either side wall: an iceberg caught
    // between a kinematic terminus disk and a static wall disk would be
    // crushed without bound (both infinitely strong), which is no test of
    // the step. The side walls are disks 20 m apart (bumps of 1 m).
    for (int k = -2; k <= 2; ++k) e.add(-60.0, 100.0 * k, 50.0, 100.0, 910.0, Kind::terminus);
    for (int k = 0; k < 7; ++k) e.add(1260.0, -300.0 + 100.0 * k, 50.0, 100.0, 910.0, Kind::wall);
    for (int k = -5; k <= 65; ++k) {
        e.add(20.0 * k, -360.0, 50.0, 100.0, 910.0, Kind::wall);
        e.add(20.0 * k, 360.0, 50.0, 100.0, 910.0, Kind::wall);
    }
    // 200 icebergs on a jittered grid, 10 x 20, not touching.
    for (int a = 0; a < 20; ++a)
        for (int b = 0; b < 10; ++b) {
            const double r = 10.0 + 15.0 * u(rng);
            const double x = 20.0 + 60.0 * a + 3.0 * u(rng), y = -270.0 + 60.0 * b + 3.0 * u(rng);
            e.add(x + nudge_m * u(jitter), y, r, 2 * r, 910.0, Kind::iceberg);
        }
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.kind[i] == Kind::terminus) e.vx_m_s[i] = 0.5;
    MelangeState state;
    state.elements = std::move(e);
    state.terminus_width_m = 500.0;  // the force per unit width of the terminus
    Melange m(std::move(state), scaled_step(DemParams{}, dt_fraction), 1, false);
    Compaction c{};
    c.early_N_m = m.advance_to(100.0).mean_buttressing_force_N_m;
    m.advance_to(150.0);
    c.plough_N_m = m.advance_to(450.0).mean_buttressing_force_N_m;
    return c;
}

// The ploughing force of `members` configurations at dt and at dt/2: the
// mean of each and the mean and standard error of the paired difference.
struct EnsembleComparison {
    double mean_dt, mean_half, difference, standard_error;
};
EnsembleComparison ploughing_ensemble(double dt_fraction, unsigned members) {
    double sum = 0, sum_half = 0, sum_d = 0, sum_d2 = 0;
    for (unsigned k = 0; k < members; ++k) {
        const double f = compaction(dt_fraction, 0.0, 1, 1000 + k).plough_N_m;
        const double f_half = compaction(dt_fraction / 2, 0.0, 1, 1000 + k).plough_N_m;
        sum += f;
        sum_half += f_half;
        sum_d += f - f_half;
        sum_d2 += (f - f_half) * (f - f_half);
    }
    const double n = members, d = sum_d / n;
    return {sum / n, sum_half / n, d, std::sqrt((sum_d2 - n * d * d) / (n - 1) / n)};
}

}  // namespace

TEST_CASE("Verlet limit of a spring-dashpot: stable just below, unstable just above", "[melange][law][step]") {
    for (const auto& mode : {std::pair{100.0, 0.0}, {100.0, 5.0}, {1.0, 100.0}}) {
        const double w2 = mode.first, c = mode.second;  // not a structured binding: the lambda captures them
        const double limit = laws::verlet_limit_s(w2, c);
        auto grows = [&](double dt) {  // kick-drift with the dashpot on the half-step velocity
            double x = 1.0, v = 0.0;
            for (int k = 0; k < 20000; ++k) {
                v += dt * (-w2 * x - c * v);
                x += dt * v;
            }
            return !(std::abs(x) < 1e3);  // (an overflow ends in NaN)
        };
        CHECK_FALSE(grows(0.99 * limit));
        CHECK(grows(1.01 * limit));
    }
    CHECK(laws::verlet_limit_s(4.0, 0.0) == Approx(1.0));   // 2/omega
    CHECK(laws::verlet_limit_s(0.0, 4.0) == Approx(0.5));   // 2/c
    CHECK(laws::row_weight(1.0, 1.0) == 2.0);               // equal masses: exact
    CHECK(laws::row_weight(1.0, 0.0) == 1.0);               // a static partner adds only k/m
}

TEST_CASE("the bound of an isolated pair is its own two-body limit within the stated factor", "[melange][step]") {
    // A 30 m and a 90 m iceberg, 0.1 m overlap; exact omega^2 = k (1/m1 + 1/m2).
    DemParams p;
    p.dt_safety = 1.0;
    p.steps_per_collision = 1.0;  // the stability bound alone
    Elements e;
    e.add(0.0, 0.0, 30.0, 60.0, 910.0, Kind::iceberg);
    e.add(119.9, 0.0, 90.0, 180.0, 910.0, Kind::iceberg);
    Melange m(e, p, 1);
    e.update_derived();
    const double scale = laws::contact_scale_m(0.1 + p.skin_m, 30.0 * 90.0 / 120.0, 60.0);
    const double m_eff = 1.0 / (e.inv_mass_per_kg[0] + e.inv_mass_per_kg[1]);
    const double a = e.inv_mass_per_kg[0] + e.inv_mass_per_kg[1];
    const double normal = laws::verlet_limit_s(p.contact.normal_modulus_Pa * scale * a,
                                               p.contact.normal_damping_per_m_s * scale * m_eff * a);
    const double tangential = laws::verlet_limit_s(p.contact.tangential_modulus_Pa * scale * 3 * a,
                                                   p.contact.tangential_damping_per_m_s * scale * m_eff * 3 * a);
    const double exact = std::min(normal, tangential);
    const double bound = m.max_timestep().value_s;
    CHECK(bound <= exact * (1 + 1e-9));
    CHECK(bound > exact / 1.21);  // Gershgorin: omega^2 and c at most 21 % high
    CHECK(m.max_timestep().element == 0);
    CHECK(m.max_timestep().partner == 1);
}

TEST_CASE("the step bound is tight: stable at 0.95x over 1e5 steps, a two-body case blows up at 1.3x",
          "[melange][step]") {
    SECTION("a converging pack at 0.95 of its bound") {
        // Without drag its energy can only fall (no overlaps at the start);
        // an unstable step would pump energy in.
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        Elements e;
        for (int a = 0; a < 15; ++a)
            for (int b = 0; b < 15; ++b) {
                const double r = 10.0 + 40.0 * u(rng);
                const std::size_t i = e.add(101.0 * a, 101.0 * b, r, 2 * r, 910.0, Kind::iceberg);
                e.vx_m_s[i] = (7.0 - a) * 0.02;
                e.vy_m_s[i] = (7.0 - b) * 0.02;
            }
        DemParams p;
        p.dt_safety = 0.95;
        p.steps_per_collision = 1.0;  // the stability bound alone
        p.drag.skin_coefficient = 0.0;
        Melange m(std::move(e), p, 1);
        const double ke0 = kinetic_energy_J(m.elements());
        double ke_max = 0;
        std::size_t contacts_max = 0;
        for (int k = 0; k < 100; ++k) {
            m.advance(1000);
            ke_max = std::max(ke_max, kinetic_energy_J(m.elements()));
            contacts_max = std::max(contacts_max, m.counters().contacts);
        }
        CHECK(m.counters().steps >= 100000);
        CHECK(contacts_max > 20);
        CHECK(ke_max <= ke0);
    }
    SECTION("a bonded pair at 1.3x") {
        DemParams p;
        p.dt_safety = 1.3;
        Melange m = bonded_pair(p);
        CHECK_THROWS_AS(m.advance(100000), fjord::NumericalError);
    }
    SECTION("an overdamped head-on collision of 500 m icebergs gains energy at 1.3x, not at 0.95x") {
        // (Contacts cannot pull, so the unstable damper shows as a rebound
        // faster than the approach rather than as a run-away.)
        DemParams p;
        p.contact.tangential_damping_per_m_s = 0.0;  // the normal mode binds
        p.steps_per_collision = 1.0;
        p.dt_safety = 0.95;
        const Collision stable = collide(500.0, 500.0, 0.1, 1.0, p);
        p.dt_safety = 1.3;
        const Collision unstable = collide(500.0, 500.0, 0.1, 1.0, p);
        CHECK(stable.restitution < 1.0);
        CHECK(unstable.restitution > 1.0);
    }
}

TEST_CASE("angular momentum: a frictional contact pair and a bonded pair conserve it to 1e-9 over 1e5 steps",
          "[melange][step]") {
    DemParams p;
    p.drag.skin_coefficient = 0.0;
    SECTION("contact") {
        Elements e;
        e.add(0.0, 0.0, 90.0, 180.0, 910.0, Kind::iceberg);
        e.add(119.9, 5.0, 30.0, 60.0, 910.0, Kind::iceberg);  // 0.2 m overlap
        e.vx_m_s = {0.01, -0.1};                               // pressed together while
        e.vy_m_s = {-2e-3, 0.2};                               // sliding and spinning
        e.omega_rad_s = {1e-4, -3e-3};
        Melange m(std::move(e), p, 1);
        const double l0 = angular_momentum(m.elements());
        std::size_t touching = 0;
        for (int k = 0; k < 100000; ++k) {
            m.advance(1);
            touching += m.counters().contacts;
        }
        CHECK(touching > 5);  // steps in contact
        CHECK(angular_momentum(m.elements()) == Approx(l0).epsilon(1e-9));
    }
    SECTION("bond") {
        Melange m = bonded_pair(p);
        const double l0 = angular_momentum(m.elements());
        m.advance(100000);
        REQUIRE(m.bonds().size() == 1);
        CHECK(angular_momentum(m.elements()) == Approx(l0).epsilon(1e-9));
    }
}

TEST_CASE("energy of an undamped frictionless collision is conserved to 1e-6", "[melange][step]") {
    DemParams p;
    p.contact.normal_damping_per_m_s = p.contact.tangential_damping_per_m_s = p.contact.friction = 0.0;
    p.dt_s = 1e-4;  // ~1000 steps per contact: the energy error of Verlet goes as (omega dt)^2
    const Collision c = collide(30.0, 90.0, 0.1, 1.0, p);
    CHECK(c.restitution == Approx(1.0).margin(1e-6));  // energy ratio e^2 to 2e-6
    CHECK(c.max_overlap_m > 0.0);
}

TEST_CASE("dt-convergence at the default step: collision, breaking, compaction", "[melange][step][long]") {
    SECTION("a 10 m iceberg against a 500 m iceberg: restitution") {
        const Collision full = collide(10.0, 500.0, 0.1, 1.0), half = collide(10.0, 500.0, 0.1, 0.5);
        INFO("dt " << full.dt_s << " s: e = " << full.restitution << ", dt/2: e = " << half.restitution);
        CHECK(full.restitution < 0.95);  // damped: the test sees the damping
        CHECK(full.restitution == Approx(half.restitution).epsilon(0.01));
    }
    SECTION("a bonded pair pulled apart: breaking time") {
        // Both ends prescribed: the load follows from the bond law alone, so
        // this checks that its increments and its decay (a rate, not a factor
        // per step) do not depend on dt. The dynamic case, a free iceberg
        // dragged by its bond, is in test_bonds.cpp at a step that resolves
        // its 0.06 s to breaking: at the default step (71 ms) it breaks within
        // the first step.
        auto breaking_time = [](double fraction) {
            Elements e;
            e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::terminus);
            e.add(25.0, 0.0, 10.0, 20.0, 910.0, Kind::calving);
            e.vx_m_s[1] = 1e-3;
            BondList b;
            b.add(0, 1);
            Melange m(std::move(e), scaled_step(DemParams{}, fraction), 1, std::move(b), 2.0);
            while (m.bonds().size() == 1 && m.time_s() < 10.0) m.advance(1);
            // It broke within the last step (the load is checked at its
            // end): the middle of that step is the estimate, +-dt/2.
            return m.time_s() - 0.5 * m.dt_s();
        };
        const double full = breaking_time(1.0), half = breaking_time(0.5);
        INFO("breaking at " << full << " s, with dt/2 at " << half << " s");
        CHECK(full < 10.0);
        CHECK(full == Approx(half).epsilon(0.01));
    }
    SECTION("200 icebergs ploughed by the terminus: the deterministic window, 0-100 s") {
        const double full = compaction(1.0).early_N_m, half = compaction(0.5).early_N_m;
        const double nudged = compaction(1.0, 1e-3).early_N_m;
        INFO("mean force " << full << " N/m, dt/2 " << half << " N/m, nudged by 1 mm " << nudged << " N/m");
        CHECK(full > 1e3);                                  // the terminus meets the mélange
        CHECK(nudged == Approx(full).epsilon(0.005));       // still a deterministic outcome
        CHECK(full == Approx(half).epsilon(0.01));
    }
    SECTION("200 icebergs ploughed by the terminus: the chaotic window, 150-450 s, over 48 configurations") {
        // A single run says nothing here (see compaction()). The paired
        // difference's standard error (2.7 % of the mean) is the resolution
        // of this check: at 8x the default step the means differ by 10 %
        // (2.5 standard errors), at 1x by 0.2 %. The [.measure] table below
        // gives the means at 1, 1/2, 1/4 and 1/8 of the step.
        const EnsembleComparison c = ploughing_ensemble(1.0, 48);
        INFO("dt: " << c.mean_dt << " N/m, dt/2: " << c.mean_half << " N/m, paired difference " << c.difference
                    << " +- " << c.standard_error << " N/m");
        CHECK(c.standard_error < 0.04 * c.mean_dt);  // the ensemble resolves a bias of 12 % at 3 sigma
        CHECK(std::abs(c.difference) < 3 * c.standard_error);
    }
}

TEST_CASE("the step follows the scene: thinning ice and broken bonds let it grow", "[melange][step]") {
    // 40 icebergs of 10-30 m frozen into 2 m ice on a grid with 5 m gaps.
    auto frozen = [] {
        Elements e;
        BondList b;
        for (int a = 0; a < 8; ++a)  // gaps of 2-8 m: every neighbour on the grid bonds
            for (int k = 0; k < 5; ++k) e.add(62.0 * a, 62.0 * k, (a + k) % 2 ? 27.0 : 30.0, 40.0, 910.0, Kind::iceberg);
        DemParams p;
        p.sea_ice.max_gap_m = 10.0;
        Melange m(std::move(e), p, 1, {}, 2.0);
        m.refreeze();
        return m;
    };
    SECTION("ice thins from 2 m to 0 over the run") {
        Melange m = frozen();
        REQUIRE(m.bonds().size() > 40);
        m.set_sea_ice_thickness(2.0);
        const double dt0 = m.dt_s();
        m.follow_sea_ice_thickness([](double t) { return std::max(0.0, 2.0 * (1.0 - t / 60.0)); });
        double last = dt0;
        bool grew = false;
        while (m.time_s() < 60.0) {
            m.advance_to(m.time_s() + 5.0);
            grew = grew || m.dt_s() > last;
            last = m.dt_s();
        }
        INFO("dt " << dt0 << " s at 2 m, " << m.dt_s() << " s at the end: " << m.max_timestep().reason);
        CHECK(grew);
        CHECK(m.dt_s() >= 5.0 * dt0);
    }
    SECTION("every bond breaks") {
        Melange m = frozen();
        const double dt0 = m.dt_s();
        Elements& e = m.elements();
        for (std::size_t i = 0; i < e.size(); ++i) {  // pulled apart fast: every bond breaks in tension
            e.vx_m_s[i] = 0.2 * (e.x_m[i] - 217.0) / 217.0;
            e.vy_m_s[i] = 0.2 * (e.y_m[i] - 124.0) / 124.0;
        }
        m.changed();
        m.advance_to(20.0);
        REQUIRE(m.bonds().size() == 0);
        INFO("dt " << dt0 << " s bonded, " << m.dt_s() << " s after: " << m.max_timestep().reason);
        CHECK(m.dt_s() >= 5.0 * dt0);
    }
}

TEST_CASE("two-body masses at the terminus weaken its contact damping by m*/m", "[melange][step]") {
    // An iceberg touching a terminus disk, approaching it at 1 cm/s: the
    // damping part of the normal force is gamma_n h f m* v.
    auto force = [](bool two_body) {
        Elements e;
        e.add(0.0, 0.0, 100.0, 200.0, 910.0, Kind::terminus);
        e.add(189.99, 0.0, 90.0, 180.0, 910.0, Kind::iceberg);
        e.vx_m_s[1] = -0.01;
        DemParams p;
        p.contact.terminus_two_body_mass = two_body;
        p.drag.skin_coefficient = 0.0;
        const Melange m(std::move(e), p, 1);
        return m.elements().fx_N[1];
    };
    const double elastic = [] {
        const double scale = laws::contact_scale_m(0.01, 100.0 * 90.0 / 190.0, 180.0);
        return laws::ContactParams{}.normal_modulus_Pa * scale * 0.01;
    }();
    const double m_berg = disk_mass_kg(90.0, 180.0, 910.0), m_term = disk_mass_kg(100.0, 200.0, 910.0);
    const double damping_free = force(false) - elastic, damping_two = force(true) - elastic;
    CHECK(damping_free > 0.0);
    CHECK(damping_two / damping_free == Approx(m_term / (m_berg + m_term)).epsilon(1e-6));
}

TEST_CASE("dt-convergence table: collisions at fractions of the default step", "[.measure]") {
    for (const auto& [r1, r2] : {std::pair{10.0, 10.0}, {10.0, 500.0}, {500.0, 500.0}, {90.0, 90.0}}) {
        for (double f : {1.0, 0.5, 0.25, 0.125, 0.0625}) {
            const Collision c = collide(r1, r2, 0.1, f);
            std::printf("r %g/%g  dt %.4g s (x%g)  restitution %.6f  max overlap %.4g m\n", r1, r2, c.dt_s, f,
                        c.restitution, c.max_overlap_m);
        }
    }
}

TEST_CASE("dt-convergence table: the 200-iceberg compaction against a nudge", "[.measure]") {
    for (double f : {1.0, 0.5, 0.25})
        for (double nudge : {0.0, 1e-6, 1e-3}) {
            const Compaction c = compaction(f, nudge);
            std::printf("compaction: dt x%g, nudge %g m: 0-100 s %.6g N/m, 150-450 s %.5g N/m\n", f, nudge,
                        c.early_N_m, c.plough_N_m);
        }
    for (double f : {1.0, 0.5, 0.25}) {
        const EnsembleComparison c = ploughing_ensemble(f, 48);
        std::printf("ploughing, 48 configurations: dt x%g %.5g N/m, x%g %.5g N/m, difference %.3g +- %.2g N/m\n", f,
                    c.mean_dt, f / 2, c.mean_half, c.difference, c.standard_error);
    }
}
