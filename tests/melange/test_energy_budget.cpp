// The energy budget (melange/energy.hpp, docs/melange.md "Energy budget"):
// the per-term laws (tier 1), a collision whose budget closes at second
// order in dt, and a jammed pack compressed by the terminus for a simulated
// day, with and without sea-ice bonds: work in = change of kinetic and
// stored energy + dissipated - created, to the bounds measured below.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <vector>

#include "melange/dem.hpp"
#include "melange/diagnostics.hpp"
#include "melange/energy.hpp"
#include "melange/laws/energy.hpp"

using namespace fjord::melange;

namespace {

// A channel 800 m wide closed 1000 m down-fjord: side walls and an end
// wall of 100 m wall disks 40 m apart (bumps of 2 m), a terminus of five
// 100 m disks, and 17 icebergs of 80-120 m radius, a quarter as thick
// (the thickness sets the contacts' damping rate and so the step: tens of
// ms here), placed at random without overlap.
constexpr double k_width_m = 800.0, k_length_m = 1000.0;

MelangeState channel_scene() {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Elements e;
    for (int k = -2; k <= 2; ++k) e.add(-100.0, 150.0 * k, 100.0, 100.0, 910.0, Kind::terminus);
    for (double x = -300.0; x <= k_length_m + 100.0; x += 40.0) {
        e.add(x, -0.5 * k_width_m - 100.0, 100.0, 100.0, 910.0, Kind::wall);
        e.add(x, 0.5 * k_width_m + 100.0, 100.0, 100.0, 910.0, Kind::wall);
    }
    for (double y = -0.5 * k_width_m + 20.0; y < 0.5 * k_width_m; y += 40.0)
        e.add(k_length_m + 100.0, y, 100.0, 100.0, 910.0, Kind::wall);
    std::vector<std::array<double, 3>> placed;
    for (int tries = 0; placed.size() < 30 && tries < 100000; ++tries) {
        const double r = 80.0 + 40.0 * u(rng);
        const double x = r + (k_length_m - 2 * r) * u(rng), y = -0.5 * k_width_m + r + (k_width_m - 2 * r) * u(rng);
        bool free = true;
        for (const auto& q : placed) free = free && std::hypot(x - q[0], y - q[1]) > r + q[2] + 2.0;
        if (!free) continue;
        placed.push_back({x, y, r});
        e.add(x, y, r, 0.25 * r, 910.0, Kind::iceberg);
    }
    MelangeState s;
    s.elements = std::move(e);
    s.terminus_width_m = k_width_m;
    return s;
}

// The pack jammed: the terminus pushes it at 5 cm/s against the end wall
// until the mean force over 50 s exceeds 1e6 N/m, then stops while the
// icebergs' velocities are quenched every 10 s for 300 s: at rest, loaded.
MelangeState jammed_pack(const DemParams& p) {
    Melange m(channel_scene(), p, 1, false);
    m.set_terminus_velocity(0.05);
    while (m.advance_to(m.time_s() + 50.0).mean_buttressing_force_N_m < 1e6) REQUIRE(m.time_s() < 2e4);
    m.set_terminus_velocity(0.0);
    for (int k = 0; k < 30; ++k) {
        Elements& e = m.elements();
        for (std::size_t i = 0; i < e.size(); ++i)
            if (is_free(e.kind[i])) e.vx_m_s[i] = e.vy_m_s[i] = e.omega_rad_s[i] = 0.0;
        m.changed();
        m.advance_to(m.time_s() + 10.0);
    }
    m.advance_to(m.time_s() + 100.0);
    return m.state();
}

struct Audit {
    double work_in_J;     // from the interval mean force on the terminus (IntervalDiagnostics) times its displacement
    double residual_J;    // budget residual with that work in
    double trapezoid_residual_J;  // with the budget's own work in (trapezoid of the terminus power)
    double dt_s, cpu_s, force_start_N_m, force_end_N_m, overlap_fraction;
    std::size_t steps, contacts, bonds_start, bonds_end;
    std::uint64_t broken;
    EnergyBudget budget;
};

// Compresses the jammed pack at terminus speed v for `duration_s` at a set
// step of `fraction` x 0.8 x the scene's derived limit, with bonds frozen in
// `ice_m` of sea ice (0: none), auditing the step that ends every `every`
// steps (with the state a step before it).
Audit compress(const MelangeState& pack, double v_m_s, double duration_s, double ice_m, double fraction,
               std::size_t every) {
    DemParams p;
    p.sea_ice.refreeze_interval_s = 1e30;  // the bonds frozen once, below
    Melange m(pack, p, 1, true);
    if (ice_m > 0.0) {
        m.set_sea_ice_thickness(ice_m);
        m.refreeze();
    }
    // A set step (no step changes within the audit) with room for the
    // stiffening of the loaded pack.
    p.dt_s = fraction * 0.8 * m.max_timestep().value_s;
    Melange a(m.state(), p, 1, true);
    a.set_terminus_velocity(v_m_s);
    a.advance(1);
    MelangeState before = a.state();
    Audit out{0, 0, 0, a.dt_s(), 0, buttressing_force_N_m(a.elements(), k_width_m), 0, 0, 0, 0, a.bonds().size(),
              0, 0, EnergyBudget(before, p)};
    const std::clock_t c0 = std::clock();
    const std::size_t steps = static_cast<std::size_t>(std::llround(duration_s / a.dt_s()));
    double impulse_N_s = 0.0;
    const auto run_to = [&](double t) {
        const IntervalDiagnostics d = a.advance_to(t);
        impulse_N_s += d.mean_buttressing_force_N_m * d.terminus_width_m * static_cast<double>(d.steps) * a.dt_s();
    };
    for (std::size_t k = 0; k < steps; k += every) {
        if (every > 1) {
            run_to(a.time_s() + static_cast<double>(every - 1) * a.dt_s());
            before = a.state();
        }
        run_to(a.time_s() + a.dt_s());
        MelangeState now = a.state();
        out.budget.add(before, now);
        before = std::move(now);
    }
    out.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    out.steps = steps;
    out.work_in_J = impulse_N_s * v_m_s;  // the terminus moves at v: force x displacement
    out.residual_J = out.budget.residual_J(out.work_in_J);
    out.trapezoid_residual_J = out.budget.residual_J(out.budget.work_in_J());
    out.force_end_N_m = buttressing_force_N_m(a.elements(), k_width_m);
    out.contacts = out.budget.last().contacts;
    out.bonds_end = a.bonds().size();
    const BondCounters b = a.bond_counters();
    out.broken = b.broken_tension + b.broken_compression + b.broken_shear;
    const Elements& e = a.elements();
    const PairList& pairs = before.contacts;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::uint32_t i = pairs.i[k], j = pairs.j[k];
        const double overlap = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[i] - e.x_m[j], e.y_m[i] - e.y_m[j]);
        out.overlap_fraction = std::max(out.overlap_fraction, overlap / std::min(e.radius_m[i], e.radius_m[j]));
    }
    return out;
}

void print(const char* what, const Audit& a) {
    const EnergyBudget& b = a.budget;
    std::printf("%s: dt %.5g s, %zu steps, audit cpu %.2f s; force %.4g -> %.4g N/m, %zu contacts, largest overlap "
                "%.3g of r, bonds %zu -> %zu (%llu broken)\n  W_in %.6e J, dKE %.3e, dStored %.6e, dashpots %.4e, "
                "drag %.3e, friction %.4e, opened %.3e, relaxation %.4e, broken %.3e, created %.4e J\n  residual "
                "%.3e J = %.3e of W_in (with the trapezoid's W_in: %.3e)\n",
                what, a.dt_s, a.steps, a.cpu_s, a.force_start_N_m, a.force_end_N_m, a.contacts, a.overlap_fraction,
                a.bonds_start, a.bonds_end, static_cast<unsigned long long>(a.broken), a.work_in_J,
                b.delta_kinetic_J(), b.delta_stored_J(), b.contact_damping_J(), b.drag_J(), b.step_sums().friction_J,
                b.step_sums().opened_J, b.step_sums().bond_relaxation_J, b.step_sums().bond_broken_J, b.created_J(),
                a.residual_J, a.residual_J / a.work_in_J, a.trapezoid_residual_J / a.work_in_J);
}

// An iceberg (thickness `th`) striking a wall disk off-centre at 0.1 m/s
// and sliding along it (friction mu), at `fraction` of the default step;
// no drag, no work in: dKE + dStored + dissipated - created = 0.
double collision_residual(double fraction, double th, double mu, EnergyBudget* out = nullptr) {
    Elements e;
    e.add(0, 0, 100, th, 910, Kind::iceberg);
    e.add(200.01, 30, 100, 100, 910, Kind::wall);
    e.vx_m_s = {0.1, 0};
    e.vy_m_s = {0.08, 0.0};
    DemParams p;
    p.drag.skin_coefficient = 0;
    p.contact.friction = mu;
    p.dt_safety *= fraction;
    p.steps_per_collision /= fraction;
    Melange m(std::move(e), p, 1);
    MelangeState before = m.state();
    EnergyBudget b(before, p);
    while (m.time_s() < 200) {
        m.advance(1);
        MelangeState now = m.state();
        b.add(before, now);
        before = std::move(now);
    }
    if (out) *out = b;
    return b.residual_J(0.0) / b.start().kinetic_J;
}

}  // namespace

TEST_CASE("energy laws: the Hertz potential is the integral of the elastic force, the per-step terms vanish "
          "where they should", "[melange][law][energy]") {
    const laws::ContactParams c;
    for (const double overlap : {1e-3, 0.3, 5.0, 40.0}) {  // s from 9e-6 to 0.36: one to eighteen panels
        const double rstar = 45.0, h = 50.0, du = 1e-6 * overlap;
        const double force = c.normal_modulus_Pa * laws::contact_scale_m(overlap, rstar, h) * overlap;
        const double slope = (laws::contact_normal_energy_J(c, overlap + du, rstar, h) -
                              laws::contact_normal_energy_J(c, overlap - du, rstar, h)) / (2 * du);
        CHECK(slope == Approx(force).epsilon(1e-7));
    }
    CHECK(laws::contact_normal_energy_J(c, 0.0, 45.0, 50.0) == 0.0);
    CHECK(laws::contact_normal_energy_J(c, -1.0, 45.0, 50.0) == 0.0);
    // A spring that sticks (trial = kept) has no friction; a full slip back to 0 releases the spring.
    CHECK(laws::friction_step_J(2.0, 0.3, 2.0, 0.5, 0.5) == 0.0);
    CHECK(laws::friction_step_J(2.0, 0.0, 2.0, 0.5, 0.0) == 0.0);  // (nothing held before or after)
    CHECK(laws::friction_step_J(2.0, 0.5, 2.0, 0.5, 0.5 - 0.1) == Approx(0.5 * 0.1 * (2.0 * 0.4 + 2.0 * 0.5)));
    CHECK(laws::stiffness_change_J(2.0, 0.5, 3.0, 0.5) == Approx(0.5 * 0.25));
    // Bond energy: each mode's load over its stiffness; relaxation at decay 1 is 0.
    const laws::BondStiffness k{4.0, 2.0, 8.0, 1.0, 1.0};
    CHECK(laws::bond_energy_J(k, {2.0, 1.0, 4.0}) == Approx(0.5 * (4.0 / 4.0 + 1.0 / 2.0 + 16.0 / 8.0)));
    CHECK(laws::bond_relaxation_step_J(k, {2.0, 1.0, 4.0}, {2.0, 1.0, 4.0}, 1.0) == 0.0);
    // maxwell over a step with no motion: exactly the stored energy the decay removed.
    const double decay = 0.9;
    const laws::BondLoad f0{2.0, 1.0, 4.0}, f1{2.0 * decay, 1.0 * decay, 4.0 * decay};
    CHECK(laws::bond_relaxation_step_J(k, f0, f1, decay) ==
          Approx(laws::bond_energy_J(k, f0) - laws::bond_energy_J(k, f1)));
}

TEST_CASE("the budget of an iceberg sliding along a wall disk closes at second order in dt", "[melange][energy]") {
    // A collision dissipates most of its energy in the contact's dashpots, and
    // slides (mu = 0.05: 9 sliding steps at the default step, 86 at 1/8).
    // Measured (residual over the initial kinetic energy): 3.4e-3 at the
    // default step (95 ms), 1.0e-3 at 1/2, 1.2e-4 at 1/4, 5.2e-5 at 1/8, the
    // same with mu = 0.7 (sticking): the friction terms are exact per step
    // and the residual is velocity Verlet's.
    EnergyBudget b(MelangeState{}, DemParams{});
    const double full = collision_residual(1.0, 50.0, 0.05, &b), quarter = collision_residual(0.25, 50.0, 0.05);
    INFO("residual " << full << " at dt, " << quarter << " at dt/4; friction " << b.step_sums().friction_J
                     << " J, dashpots " << b.contact_damping_J() << " J of " << b.start().kinetic_J << " J");
    CHECK(b.step_sums().friction_J > 0.02 * b.start().kinetic_J);  // it slid
    CHECK(b.delta_kinetic_J() < -0.7 * b.start().kinetic_J);        // and was damped
    CHECK(std::abs(full) < 5e-3);
    CHECK(std::abs(quarter) < std::abs(full) / 8.0);  // >= second order (measured 27x)
    CHECK(collision_residual(1.0, 50.0, 0.7) == Approx(full).epsilon(0.01));
}

// The pack below: 17 icebergs jammed between the terminus and the end wall
// at 2.2e6 N/m, compressed at 1e-5 m/s (0.86 m in the day) to 2.5e6 N/m,
// the largest overlap 1.1 % of the smaller radius; no contact breaks loose
// and no bond breaks. Compression stores nearly all of the work in; the
// tangential springs' stiffness change creates 1.5 % of it (E_k), which the
// budget must carry to close at all.
//
// Cost: a day is 3.1e6 steps at the set step (0.8 x the derived limit,
// 28 ms; 18 ms with the bonds). Auditing every step costs ~18 us a step (the
// state copy, the terms and an advance() call per step): 48 s for the day
// without ice. So the step ending every 100th is audited, with the state
// a step before it (11 s without ice, 18 s with): the per-step terms then
// enter as rates sampled every 100 steps, and with the rounding of the
// summed energies that, not the integration, sets the closure here:
// measured residual / W_in over the day -2.9e-8 (dt) and -1.5e-7 (dt/2)
// without ice, -2.2e-7 and 9.4e-8 with (no trend with dt; the per-step
// audit of an hour, below, closes to 3e-8). Bound: 1e-6.
TEST_CASE("a jammed pack compressed by the terminus for a day: the budget closes, without sea ice",
          "[melange][energy][long]") {
    const MelangeState pack = jammed_pack(DemParams{});
    const Audit a = compress(pack, 1e-5, 86400.0, 0.0, 1.0, 100);
    print("no sea ice", a);
    CHECK(a.force_start_N_m > 1e6);                // jammed and loaded
    CHECK(a.force_end_N_m > 1.1 * a.force_start_N_m);
    CHECK(a.overlap_fraction < 0.05);
    CHECK(a.budget.delta_stored_J() > 0.95 * a.work_in_J);
    CHECK(a.budget.created_J() > 0.005 * a.work_in_J);  // E_k matters
    CHECK(std::abs(a.residual_J) < 1e-6 * a.work_in_J);
    CHECK(std::abs(a.residual_J) < 1e-3 * a.budget.created_J());
}

TEST_CASE("a jammed pack compressed by the terminus for a day: the budget closes, with sea-ice bonds",
          "[melange][energy][long]") {
    // The same pack frozen into 2 cm of new ice (22 bonds; thicker ice
    // shortens the step as its square root, and the test's cost with it).
    // Maxwell bonds carry load in proportion to their deformation rate, so
    // under this slow compression they relax 1.1e5 J, 7e-5 of the work in.
    const MelangeState pack = jammed_pack(DemParams{});
    const Audit a = compress(pack, 1e-5, 86400.0, 0.02, 1.0, 100);
    print("2 cm sea ice", a);
    CHECK(a.bonds_start > 15);
    CHECK(a.broken == 0);  // not broken apart (the budget counts a break's energy only on an audited step)
    CHECK(a.bonds_end == a.bonds_start);
    CHECK(a.force_end_N_m > 1.1 * a.force_start_N_m);
    CHECK(a.budget.step_sums().bond_relaxation_J > 1e-5 * a.work_in_J);
    CHECK(std::abs(a.residual_J) < 1e-6 * a.work_in_J);
    CHECK(std::abs(a.residual_J) < 1e-2 * a.budget.step_sums().bond_relaxation_J);
}

TEST_CASE("the pack audited at every step for an hour, at dt and dt/2", "[melange][energy]") {
    // Every step audited: the budget's own work in (trapezoid of the
    // terminus power) closes to 2.9e-8 (dt) and 2.2e-8 (dt/2) at 1e-5 m/s;
    // the interval mean force's work differs from it by exactly its
    // rectangle rule's boundary term dt (P_end - P_start)/2, first order in dt.
    const MelangeState pack = jammed_pack(DemParams{});
    for (const double fraction : {1.0, 0.5}) {
        const Audit a = compress(pack, 1e-5, 3600.0, 0.0, fraction, 1);
        print(fraction == 1.0 ? "every step, dt" : "every step, dt/2", a);
        const EnergyBudget& b = a.budget;
        const double boundary = 0.5 * a.dt_s * (b.last().prescribed_W - b.start().prescribed_W);
        CHECK(a.work_in_J - b.work_in_J() == Approx(boundary).epsilon(0.01));
        CHECK(std::abs(a.trapezoid_residual_J) < 1e-7 * a.work_in_J);
    }
}

TEST_CASE("energy budget of the pack for a day at dt and dt/2, with and without bonds", "[.measure]") {
    const MelangeState pack = jammed_pack(DemParams{});
    for (const double ice : {0.0, 0.02})
        for (const double fraction : {1.0, 0.5}) {
            const Audit a = compress(pack, 1e-5, 86400.0, ice, fraction, 100);
            print(ice > 0 ? (fraction == 1.0 ? "2 cm ice, dt" : "2 cm ice, dt/2")
                          : (fraction == 1.0 ? "no ice, dt" : "no ice, dt/2"),
                  a);
        }
    const Audit every = compress(pack, 1e-5, 86400.0, 0.0, 1.0, 1);
    print("no ice, dt, every step", every);
}
