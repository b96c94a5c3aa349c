// How much room the derived stable step (Melange::max_timestep(),
// dem_step.cpp) leaves: a set step just below it runs stable, and what a
// step above it would do if it were not refused (the refusal itself:
// test_dem_problems.cpp). The limit is the safety factor (DemParams::
// dt_safety = 0.5) times a Gershgorin bound on the Verlet limit, so 1.1x
// the derived limit is still stable; the margin is measured here on a
// bonded pair, with the DEM and with the bond law alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "fjord/error.hpp"
#include "melange/dem.hpp"
#include "melange/energy.hpp"
#include "melange/laws/bond.hpp"
#include "melange/laws/energy.hpp"
#include "melange/laws/lever.hpp"

using namespace fjord::melange;

namespace {

DemParams unbreakable(DemParams p) {
    p.bond.tensile_strength_Pa = p.bond.compressive_strength_Pa = p.bond.shear_strength_Pa = 1e30;
    p.drag.skin_coefficient = 0.0;
    return p;
}

// 40 icebergs of 27-30 m (40 m thick) on a grid with 2-8 m gaps, every
// neighbour bonded in 2 m ice, the bonds unbreakable (only the integration
// can fail), jostled at 1 mm/s: no contact forms, so the stable step stays
// that of the bonds all along.
Melange bonded_pack(const DemParams& p) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Elements e;
    for (int a = 0; a < 8; ++a)
        for (int k = 0; k < 5; ++k) {
            const std::size_t i =
                e.add(62.0 * a, 62.0 * k, (a + k) % 2 ? 27.0 : 30.0, 40.0, 910.0, Kind::iceberg);
            e.vx_m_s[i] = 1e-3 * u(rng);
            e.vy_m_s[i] = 1e-3 * u(rng);
            e.omega_rad_s[i] = 1e-5 * u(rng);
        }
    Melange m(std::move(e), p, 1, {}, 2.0);
    m.refreeze();
    return m;
}

// Two 10 m icebergs (20 m thick) 1 m apart, bonded in 2 m ice, moving apart,
// shearing and spinning.
Elements pair_elements() {
    Elements e;
    e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.add(21.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.vx_m_s = {-1e-4, 1e-4};
    e.vy_m_s = {-1e-4, 1e-4};
    e.omega_rad_s = {2e-5, -1e-5};
    e.update_derived();
    return e;
}

// The pair's derived stable step at the default safety factor.
double derived_pair_limit_s(const DemParams& p) {
    BondList b;
    b.add(0, 1);
    return Melange(pair_elements(), p, 1, std::move(b), 2.0).max_timestep().value_s;
}

// Whether the bonded pair, stepped at dt by the DEM (dt_s = 0, the safety
// factor scaled so that its own step is dt: no refusal), gains energy over
// `steps` steps: a blow-up, or kinetic plus stored energy above 10x the start.
bool dem_pair_grows(DemParams p, double dt_s, std::size_t steps) {
    p.dt_safety *= dt_s / derived_pair_limit_s(p);
    BondList b;
    b.add(0, 1);
    Melange m(pair_elements(), p, 1, std::move(b), 2.0);
    REQUIRE(m.dt_s() == Approx(dt_s).epsilon(1e-9));
    const EnergyTerms start = energy_terms(m.state(), p);
    try {
        m.advance(steps);
    } catch (const fjord::NumericalError&) {
        return true;
    }
    const EnergyTerms end = energy_terms(m.state(), p);
    return !(end.kinetic_J + end.stored_J() < 10.0 * (start.kinetic_J + start.stored_J()));
}

// The same pair stepped by a loop of the bond law alone (laws/bond.hpp), the
// DEM's scheme: kick-drift-kick, the bond's loads incremented and decayed on
// the half-step velocities, its dashpots (kelvin_voigt) on them too.
bool law_pair_grows(const laws::BondParams& bp, double dt_s, std::size_t steps) {
    Elements e = pair_elements();
    const double h = 2.0;
    const laws::BondStiffness k = laws::bond_stiffness(bp, laws::bond_geometry(bp, 10.0, 10.0, h));
    const laws::BondDashpot c = laws::bond_dashpot(
        bp, k, {e.inv_mass_per_kg[0], e.inv_inertia_per_kg_m2[0], e.inv_mass_per_kg[1], e.inv_inertia_per_kg_m2[1]},
        laws::lever_arms(20.0, 10.0, 10.0));
    const double decay = laws::bond_decay(bp, dt_s);
    laws::BondLoad load;
    double fx[2] = {0, 0}, fy[2] = {0, 0}, tq[2] = {0, 0};
    const auto forces = [&] {
        const double dx = e.x_m[1] - e.x_m[0], dy = e.y_m[1] - e.y_m[0];
        const double d = std::hypot(dx, dy), nx = dx / d, ny = dy / d;
        const laws::LeverArms l = laws::lever_arms(d, 10.0, 10.0);
        const double dvx = e.vx_m_s[1] - e.vx_m_s[0], dvy = e.vy_m_s[1] - e.vy_m_s[0];
        const double vn = dvx * nx + dvy * ny;
        const double vs = laws::bond_shear_speed_m_s(dvy * nx - dvx * ny, e.omega_rad_s[0], e.omega_rad_s[1], l);
        const double spin = e.omega_rad_s[0] - e.omega_rad_s[1];
        load = laws::bond_increment(k, load, vn, vs, spin, dt_s, decay);
        const laws::BondLoad act = laws::bond_acting_load(c, load, vn, vs, spin);
        fx[0] = -act.normal_N * nx + act.shear_N * ny;
        fy[0] = -act.normal_N * ny - act.shear_N * nx;
        fx[1] = -fx[0];
        fy[1] = -fy[0];
        tq[0] = -l.i_m * act.shear_N + act.moment_N_m;
        tq[1] = -l.j_m * act.shear_N - act.moment_N_m;
    };
    const auto energy = [&] {
        double sum = laws::bond_energy_J(k, load);
        for (int i = 0; i < 2; ++i)
            sum += 0.5 * e.mass_kg[i] * (e.vx_m_s[i] * e.vx_m_s[i] + e.vy_m_s[i] * e.vy_m_s[i]) +
                   0.5 / e.inv_inertia_per_kg_m2[i] * e.omega_rad_s[i] * e.omega_rad_s[i];
        return sum;
    };
    const double start = energy();
    for (std::size_t s = 0; s < steps; ++s) {
        for (int i = 0; i < 2; ++i) {  // (the first half kick has no force yet: unloaded bond)
            e.vx_m_s[i] += (s == 0 ? 0.5 : 1.0) * dt_s * fx[i] * e.inv_mass_per_kg[i];
            e.vy_m_s[i] += (s == 0 ? 0.5 : 1.0) * dt_s * fy[i] * e.inv_mass_per_kg[i];
            e.omega_rad_s[i] += (s == 0 ? 0.5 : 1.0) * dt_s * tq[i] * e.inv_inertia_per_kg_m2[i];
            e.x_m[i] += dt_s * e.vx_m_s[i];
            e.y_m[i] += dt_s * e.vy_m_s[i];
        }
        forces();
    }
    return !(energy() < 10.0 * start);
}

// The smallest dt (to 0.1 %) in [lo, hi] at which `grows` holds, lo stable and hi not.
template <class F>
double onset_s(F&& grows, double lo, double hi) {
    REQUIRE_FALSE(grows(lo));
    REQUIRE(grows(hi));
    while (hi - lo > 1e-3 * lo) {
        const double mid = 0.5 * (lo + hi);
        (grows(mid) ? hi : lo) = mid;
    }
    return hi;
}

}  // namespace

TEST_CASE("a set step at 0.9 of the derived limit runs a bonded pack stably, its energy bounded", "[melange][step]") {
    for (const laws::BondDamping model : {laws::BondDamping::maxwell, laws::BondDamping::kelvin_voigt}) {
        DemParams defaults = unbreakable(DemParams{});
        defaults.bond.damping_model = model;
        const double limit = bonded_pack(defaults).max_timestep().value_s;
        DemParams p = defaults;
        p.dt_s = 0.9 * limit;
        Melange m = bonded_pack(p);
        REQUIRE(m.bonds().size() > 60);
        REQUIRE(m.dt_s() == p.dt_s);
        // Nothing works on the pack (no terminus, no drag): its energy can
        // only fall, through the bonds' relaxation or dashpots, and the
        // budget closes on it.
        MelangeState before = m.state();
        EnergyBudget budget(before, p);
        const double e0 = budget.start().kinetic_J + budget.start().stored_J();
        double e_max = e0;
        for (int k = 0; k < 50000; ++k) {
            m.advance(1);
            MelangeState now = m.state();
            budget.add(before, now);
            before = std::move(now);
            e_max = std::max(e_max, budget.last().kinetic_J + budget.last().stored_J());
        }
        const double e_end = budget.last().kinetic_J + budget.last().stored_J();
        INFO((model == laws::BondDamping::maxwell ? "maxwell" : "kelvin_voigt")
             << ": dt " << m.dt_s() << " s (limit " << limit << " s, " << m.max_timestep().reason << "); energy "
             << e0 << " J -> " << e_end << " J, largest " << e_max << " J; dissipated " << budget.dissipated_J()
             << " J; residual " << budget.residual_J(0.0) << " J");
        CHECK(m.max_timestep().value_s == Approx(limit).epsilon(1e-9));  // the limit did not move
        CHECK(budget.dissipated_J() > 0.5 * e0);                          // the bonds did work
        // Bounded: velocity Verlet's energy at synchronous velocities
        // oscillates by O((omega dt)^2) about the energy its scheme conserves
        // (at most 1.2 % above the start here, omega dt ~ 0.9); growth would
        // exceed that by orders within the 50000 steps. It decays to 5 %.
        CHECK(e_max <= 1.05 * e0);
        CHECK(e_end < 0.1 * e0);
        // maxwell: the bonds' loads are linear in their increments and decays,
        // and the budget is exact per step but for round-off (measured 2.4e-9
        // of the start). kelvin_voigt: the dashpots ring the bond modes down
        // within ~1.6 periods, and what they dissipate carries velocity
        // Verlet's O((omega dt)^2) error of the synchronous energy, large at
        // omega dt ~ 0.9 (measured -4.6 % of the start; a lone bonded pair
        // at omega dt ~ 0.8, 0.32 and 0.16: 4.0e-3, -9.1e-5, -5.3e-5).
        const bool maxwell = model == laws::BondDamping::maxwell;
        CHECK(std::abs(budget.residual_J(0.0)) < (maxwell ? 1e-7 : 0.1) * e0);
    }
}

TEST_CASE("1.1x the derived limit, were it not refused, is still stable: the safety factor's margin",
          "[melange][step]") {
    // dt_s = 0 and dt_safety = 0.55: the DEM steps at 1.1x the limit it
    // derives with the default 0.5, without the refusal a set dt_s meets.
    DemParams p = unbreakable(DemParams{});
    const double limit = bonded_pack(p).max_timestep().value_s;
    p.dt_safety *= 1.1;
    Melange m = bonded_pack(p);
    CHECK(m.dt_s() == Approx(1.1 * limit).epsilon(1e-9));
    const EnergyTerms start = energy_terms(m.state(), p);
    m.advance(50000);  // throws on a blow-up
    const EnergyTerms end = energy_terms(m.state(), p);
    CHECK(end.kinetic_J + end.stored_J() < start.kinetic_J + start.stored_J());
}

TEST_CASE("the actual stability limit of a bonded pair against the derived limit", "[melange][step]") {
    // The onset of growth over 20000 steps, found by bisection, with the DEM
    // (its own step scaled past the limit) and with the bond law alone in
    // the DEM's scheme; both against the pair's derived limit.
    for (const laws::BondDamping model : {laws::BondDamping::maxwell, laws::BondDamping::kelvin_voigt}) {
        DemParams p = unbreakable(DemParams{});
        p.bond.damping_model = model;
        const double limit = derived_pair_limit_s(p);
        const double dem = onset_s([&](double dt) { return dem_pair_grows(p, dt, 20000); }, limit, 4.0 * limit);
        const double law = onset_s([&](double dt) { return law_pair_grows(p.bond, dt, 20000); }, limit, 4.0 * limit);
        INFO((model == laws::BondDamping::maxwell ? "maxwell" : "kelvin_voigt")
             << ": derived limit " << limit << " s; growth from " << dem << " s (DEM, " << dem / limit
             << "x), " << law << " s (law alone, " << law / limit << "x)");
        // The DEM is the law's scheme; near the onset growth is slow, and its
        // blow-up checks (bond stretch, speed) stop a run at another size
        // than the 10x energy here: measured within 0.3 % (maxwell), 1.8 %
        // (kelvin_voigt).
        CHECK(dem == Approx(law).epsilon(0.03));
        // Measured: growth from 2.42x (maxwell) and 2.56x (kelvin_voigt) the
        // derived limit: the safety factor's 2x, times the actual limit over
        // the Verlet limit of the bound (shear and bending summed in one
        // Gershgorin row, laws/stability.hpp), 1.21 and 1.28. So 1.1x is
        // stable by a wide margin.
        CHECK(law / limit > 2.0);
        CHECK(law / limit < 3.0);
    }
}
