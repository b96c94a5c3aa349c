// Sea-ice bonds: the law on its own (tier 1) and bonded problems with known
// answers (tier 2).
#include <catch2/catch.hpp>

#include <cmath>

#include "melange/calving.hpp"
#include "melange/dem.hpp"
#include "melange/laws/bond.hpp"

using namespace fjord::melange;
using namespace fjord::melange::laws;

namespace {

// Two 10 m icebergs bonded by 2 m ice: b = 10 m, A = 40 m^2, I_b = A b^2/3,
// L_b = 0.01 * 20 m, k_n = 9e9/0.2 = 4.5e10 Pa/m, k_s = 3e10 Pa/m.
constexpr double k_area = 40.0, k_inertia = 40.0 * 100.0 / 3.0, k_kn = 4.5e10, k_ks = 3e10;

BondGeometry ten_metre_bond() { return bond_geometry(BondParams{}, 10.0, 10.0, 2.0); }

// An isolated bonded pair: a 90 m and a 30 m iceberg (thickness = diameter,
// density 910) 5 m apart along x, frozen into 2 m of ice, in still water
// without drag.
constexpr double k_big_m = 90.0, k_small_m = 30.0, k_gap_m = 5.0;

Elements unequal_pair() {
    Elements e;
    e.add(0.0, 0.0, k_big_m, 2.0 * k_big_m, 910.0, Kind::iceberg);
    e.add(k_big_m + k_small_m + k_gap_m, 0.0, k_small_m, 2.0 * k_small_m, 910.0, Kind::iceberg);
    e.update_derived();
    return e;
}

DemParams no_drag(double dt_s) {
    DemParams p;
    p.drag.skin_coefficient = 0.0;
    p.drag.form_coefficient = 0.0;
    p.dt_s = dt_s;
    return p;
}

// Gives the elements a rigid rotation at omega about their centre of mass.
void rotate_rigidly(Elements& e, double omega_rad_s) {
    double m = 0, mx = 0, my = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        m += e.mass_kg[i];
        mx += e.mass_kg[i] * e.x_m[i];
        my += e.mass_kg[i] * e.y_m[i];
    }
    for (std::size_t i = 0; i < e.size(); ++i) {
        e.vx_m_s[i] += -omega_rad_s * (e.y_m[i] - my / m);
        e.vy_m_s[i] += omega_rad_s * (e.x_m[i] - mx / m);
        e.omega_rad_s[i] += omega_rad_s;
    }
}

// Sum of m (x v_y - y v_x) + I omega about the origin [kg m^2/s].
double angular_momentum(const Elements& e) {
    double l = 0;
    for (std::size_t i = 0; i < e.size(); ++i)
        l += e.mass_kg[i] * (e.x_m[i] * e.vy_m_s[i] - e.y_m[i] * e.vx_m_s[i]) +
             disk_inertia_kg_m2(e.mass_kg[i], e.radius_m[i]) * e.omega_rad_s[i];
    return l;
}

}  // namespace

TEST_CASE("bond law: geometry and increments against hand-computed values", "[melange][law][bond]") {
    const BondGeometry g = ten_metre_bond();
    CHECK(g.half_width_m == 10.0);
    CHECK(g.area_m2 == Approx(k_area));
    CHECK(g.second_moment_m4 == Approx(k_inertia));
    CHECK(g.normal_stiffness_Pa_m == Approx(k_kn));
    CHECK(g.shear_stiffness_Pa_m == Approx(k_ks));
    const BondStiffness k = bond_stiffness(BondParams{}, g);
    CHECK(k.normal_N_m == Approx(k_kn * k_area));
    CHECK(k.bending_N_m == Approx(k_kn * k_inertia));
    CHECK(k.fibre_per_m3 == Approx(10.0 / k_inertia));
    BondParams undamped;
    undamped.damping_rate_per_s = 0.0;
    const double dt = 0.002;
    const BondLoad l = bond_increment(bond_stiffness(BondParams{}, g), {}, 1e-3, 2e-3, 1e-4, dt, bond_decay(undamped, dt));
    CHECK(l.normal_N == Approx(-k_kn * k_area * 1e-3 * dt));  // separating: tension (negative)
    CHECK(l.shear_N == Approx(-k_ks * k_area * 2e-3 * dt));
    CHECK(l.moment_N_m == Approx(-k_kn * k_inertia * 1e-4 * dt));
    // The default damping is the original 0.995 per step at dt = 0.002 s.
    const BondLoad d = bond_increment(bond_stiffness(BondParams{}, g), {1e6, 0, 0}, 0, 0, 0, 0.002, bond_decay(BondParams{}, 0.002));
    CHECK(d.normal_N == Approx(0.995e6).epsilon(1e-12));
}

TEST_CASE("bond law: the bending factor scales the bending stiffness alone", "[melange][law][bond]") {
    BondParams half;
    half.bending_factor = 0.5;
    const BondStiffness one = bond_stiffness(BondParams{}, ten_metre_bond());
    const BondStiffness k = bond_stiffness(half, ten_metre_bond());
    CHECK(k.bending_N_m == Approx(0.5 * k_kn * k_inertia));
    CHECK(k.normal_N_m == one.normal_N_m);
    CHECK(k.shear_N_m == one.shear_N_m);
    // The strength is the plate's: the same moment breaks it whatever beta.
    CHECK(k.fibre_per_m3 == one.fibre_per_m3);
    // DESIgn's bending rate (r_i omega_i - r_j omega_j)/d of equal touching
    // disks spun apart is half omega_rel: its moment is that of beta = 0.5.
    const double omega = 1e-4, r = 10.0, d = 2.0 * r;
    const double design_rate = (r * omega - r * -omega) / d;
    CHECK(design_rate == Approx(0.5 * (omega - -omega)));
    const BondLoad objective = bond_increment(k, {}, 0, 0, omega - -omega, 0.002, 1.0);
    const BondLoad design = bond_increment(one, {}, 0, 0, design_rate, 0.002, 1.0);
    CHECK(objective.moment_N_m == Approx(design.moment_N_m));
}

TEST_CASE("bond law: the lever arms meet in the middle of the gap", "[melange][law][bond]") {
    const double d = 125.0;  // 90 m and 30 m disks, 5 m apart
    const LeverArms l = lever_arms(d, 90.0, 30.0);
    CHECK(l.i_m == 92.5);  // r_i + g/2
    CHECK(l.j_m == 32.5);
    CHECK(l.i_m + l.j_m == d);
    CHECK(lever_arms(d, 30.0, 90.0).i_m == 32.5);
    // Touching disks: the lever arms are the radii.
    CHECK(lever_arms(120.0, 90.0, 30.0).i_m == 90.0);
    // A rigid rotation (relative velocity omega d along t, both spins omega) does not shear the bond.
    const double omega = 1e-3;
    CHECK(bond_shear_speed_m_s(omega * d, omega, omega, l) == Approx(0.0).margin(1e-18));
    // Opposite spins of equal disks roll them on each other: no shear either.
    CHECK(bond_shear_speed_m_s(0.0, omega, -omega, lever_arms(25.0, 10.0, 10.0)) == 0.0);
    // A pure sliding velocity is all shear.
    CHECK(bond_shear_speed_m_s(2e-3, 0.0, 0.0, l) == 2e-3);
}

TEST_CASE("bond law: damping decays at the same rate whatever the step", "[melange][law][bond]") {
    const BondGeometry g = ten_metre_bond();
    const BondParams p;
    for (double dt : {0.002, 0.0005}) {
        BondLoad l{1e6, 2e5, 3e4};
        for (int k = 0; k < static_cast<int>(std::lround(1.0 / dt)); ++k) l = bond_increment(bond_stiffness(BondParams{}, g), l, 0, 0, 0, dt, bond_decay(p, dt));
        CHECK(l.normal_N == Approx(1e6 * std::exp(-p.damping_rate_per_s)).epsilon(1e-9));
        CHECK(l.moment_N_m == Approx(3e4 * std::exp(-p.damping_rate_per_s)).epsilon(1e-9));
    }
}

TEST_CASE("bond law: kelvin_voigt dashpots against hand-computed coefficients", "[melange][law][bond]") {
    // Two 10 m icebergs 20 m thick, 5 m apart (lever arms 12.5 m), in 2 m ice:
    // m = 910 pi 10^2 20 = 5.7177e6 kg, I = m r^2/2 = 2.8588e8 kg m^2,
    // k_n A = 1.8e12 N/m, k_s A = 1.2e12 N/m, k_n I_b = 6e13 N m; zeta = 0.1.
    BondParams kv;
    kv.damping_model = BondDamping::kelvin_voigt;
    const BondStiffness k = bond_stiffness(kv, ten_metre_bond());
    const double m = 5717698.6295, inertia = 285884931.48;
    const LeverArms l = lever_arms(25.0, 10.0, 10.0);
    const BondDashpot c = bond_dashpot(kv, k, {1.0 / m, 1.0 / inertia, 1.0 / m, 1.0 / inertia}, l);
    // normal: m_eff = m/2; shear: 1/(2 (1/m + 12.5^2/I)) = m/8.25; bending: I/2
    CHECK(c.normal_N_s_m == Approx(0.2 * std::sqrt(1.8e12 * m / 2.0)).epsilon(1e-9));
    CHECK(c.normal_N_s_m == Approx(4.53693e8).epsilon(1e-5));
    CHECK(c.shear_N_s_m == Approx(1.82391e8).epsilon(1e-5));
    CHECK(c.bending_N_m_s == Approx(1.85219e10).epsilon(1e-5));
    // Bonded to a wall (inverse mass and inertia 0): the iceberg alone responds.
    const BondDashpot w = bond_dashpot(kv, k, {1.0 / m, 1.0 / inertia, 0.0, 0.0}, l);
    CHECK(w.normal_N_s_m == Approx(6.41619e8).epsilon(1e-5));
    CHECK(w.shear_N_s_m == Approx(2.57940e8).epsilon(1e-5));
    CHECK(w.bending_N_m_s == Approx(2.61940e10).epsilon(1e-5));
    // Nothing free: no mode, no dashpot. Under maxwell: no dashpots at all.
    const BondDashpot none = bond_dashpot(kv, k, {0.0, 0.0, 0.0, 0.0}, l);
    CHECK((none.normal_N_s_m == 0.0 && none.shear_N_s_m == 0.0 && none.bending_N_m_s == 0.0));
    const BondDashpot mx = bond_dashpot(BondParams{}, k, {1.0 / m, 1.0 / inertia, 1.0 / m, 1.0 / inertia}, l);
    CHECK((mx.normal_N_s_m == 0.0 && mx.shear_N_s_m == 0.0 && mx.bending_N_m_s == 0.0));
    // The coefficient scales with zeta and with sqrt(k): half the bending
    // stiffness, 1/sqrt(2) of the bending dashpot.
    kv.dashpot_damping_ratio = 0.05;
    kv.bending_factor = 0.5;
    const BondDashpot h = bond_dashpot(kv, bond_stiffness(kv, ten_metre_bond()),
                                       {1.0 / m, 1.0 / inertia, 1.0 / m, 1.0 / inertia}, l);
    CHECK(h.normal_N_s_m == Approx(0.5 * c.normal_N_s_m));
    CHECK(h.bending_N_m_s == Approx(0.5 * c.bending_N_m_s / std::sqrt(2.0)));
}

TEST_CASE("bond law: kelvin_voigt keeps the stored loads, and its dashpots act without being stored",
          "[melange][law][bond]") {
    BondParams kv;
    kv.damping_model = BondDamping::kelvin_voigt;
    CHECK(bond_decay(kv, 0.002) == 1.0);  // whatever damping_rate_per_s says
    const BondStiffness k = bond_stiffness(kv, ten_metre_bond());
    const BondLoad stored = bond_increment(k, {1e6, 2e5, 3e4}, 1e-3, 2e-3, 1e-4, 0.002, bond_decay(kv, 0.002));
    CHECK(stored.normal_N == Approx(1e6 - k_kn * k_area * 1e-3 * 0.002));
    const BondDashpot c{1e8, 2e8, 3e9};
    const BondLoad act = bond_acting_load(c, stored, 1e-3, 2e-3, 1e-4);
    // Opposing the motion: separating adds tension (compression positive).
    CHECK(act.normal_N == Approx(stored.normal_N - 1e5));
    CHECK(act.shear_N == Approx(stored.shear_N - 4e5));
    CHECK(act.moment_N_m == Approx(stored.moment_N_m - 3e5));
}

TEST_CASE("bond law: breaks exactly at each strength", "[melange][law][bond]") {
    const BondGeometry g = ten_metre_bond();
    const BondParams p;
    const double below = 1.0 - 1e-9, above = 1.0 + 1e-9;
    SECTION("pure tension") {
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {-p.tensile_strength_Pa * k_area * below, 0, 0}) == BondBreak::intact);
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {-p.tensile_strength_Pa * k_area * above, 0, 0}) == BondBreak::tension);
    }
    SECTION("pure compression") {
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {p.compressive_strength_Pa * k_area * below, 0, 0}) == BondBreak::intact);
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {p.compressive_strength_Pa * k_area * above, 0, 0}) == BondBreak::compression);
    }
    SECTION("pure shear") {
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {0, p.shear_strength_Pa * k_area * below, 0}) == BondBreak::intact);
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {0, -p.shear_strength_Pa * k_area * above, 0}) == BondBreak::shear);
    }
    SECTION("pure bending: the tensile side fails first") {
        const double m_t = p.tensile_strength_Pa * k_inertia / 10.0;
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {0, 0, m_t * below}) == BondBreak::intact);
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {0, 0, -m_t * above}) == BondBreak::tension);
    }
    SECTION("bending adds to compression") {
        const double half = 0.5 * p.compressive_strength_Pa;
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {half * k_area, 0, half * k_inertia / 10.0 * below}) == BondBreak::intact);
        CHECK(bond_break(p, bond_stiffness(BondParams{}, g), {half * k_area, 0, half * k_inertia / 10.0 * above}) == BondBreak::compression);
    }
}

TEST_CASE("a bond pulled apart at constant speed breaks at the predicted elongation", "[melange][bond]") {
    // One end held (terminus kind, at rest), the other pulled (calving kind):
    // the tension obeys dF/dt = k_n A v - rate F, so it reaches sigma_t A after
    // t* = -ln(1 - sigma_t rate / (k_n v)) / rate.
    Elements e;
    e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::terminus);
    e.add(25.0, 0.0, 10.0, 20.0, 910.0, Kind::calving);  // 5 m gap
    const double v = 1e-3;
    e.vx_m_s[1] = v;
    BondList bonds;
    bonds.add(0, 1);
    DemParams p;
    p.dt_s = 1e-4;
    Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
    const BondParams& bp = p.bond;
    const double rate = bp.damping_rate_per_s;
    const double t_break = -std::log(1.0 - bp.tensile_strength_Pa * rate / (k_kn * v)) / rate;
    while (m.bonds().size() == 1 && m.time_s() < 1.0) m.advance(1);
    REQUIRE(m.bonds().size() == 0);
    CHECK(m.bond_counters().broken_tension == 1);
    CHECK(m.time_s() == Approx(t_break).margin(2 * p.dt_s));
    CHECK(v * m.time_s() == Approx(v * t_break).epsilon(0.01));  // the elongation at break
}

TEST_CASE("a bonded pair with a gap conserves angular momentum", "[melange][bond]") {
    // A rigid rotation plus a relative shear and normal velocity: the bond
    // rings in all its modes (loads below ~1/10 of the strengths). Velocity
    // Verlet conserves angular momentum exactly (to round-off) when every
    // force and torque balances; the bond's does only with lever arms that
    // add up to the centre distance (kelvin_voigt's dashpots act at the same
    // lever arms). Measured worst relative drift over the 1e5 steps: 5e-12
    // (maxwell), 3e-12 (kelvin_voigt); with the full radii as lever arms
    // (before issue 9, maxwell) 2.1e-4.
    for (const BondDamping model : {BondDamping::maxwell, BondDamping::kelvin_voigt}) {
        Elements e = unequal_pair();
        rotate_rigidly(e, 1e-3);
        e.vy_m_s[1] += 1e-3;  // shear
        e.vx_m_s[1] += 5e-4;  // stretch
        e.omega_rad_s[0] += 1e-5;
        BondList bonds;
        bonds.add(0, 1);
        DemParams p = no_drag(1e-3);  // about 1/5 of the stable step, omega_max dt ~ 0.12
        p.bond.damping_model = model;
        Melange m(e, p, 1, std::move(bonds), 2.0);
        const double l0 = angular_momentum(m.elements());
        double worst = 0;
        for (int k = 0; k < 100; ++k) {
            m.advance(1000);
            worst = std::max(worst, std::fabs(angular_momentum(m.elements()) / l0 - 1.0));
        }
        INFO("model " << static_cast<int>(model) << ", worst drift " << worst);
        REQUIRE(m.bonds().size() == 1);  // intact throughout: the bond loaded the pair all along
        CHECK(m.time_s() == Approx(100.0));
        CHECK(worst < 1e-9);
    }
}

TEST_CASE("a rigidly rotating bonded pair with a gap does not load its bond in shear", "[melange][bond]") {
    // Measured: |F_s| = 0.009 N after 2 s (the centrifugal stretch turns the
    // line of centres a little slower than the disks). With the full radii
    // as lever arms the rotation sheared the bond at omega g = 5 mm/s, and
    // it still carried 1.6e6 N after 2 s.
    for (const BondDamping model : {BondDamping::maxwell, BondDamping::kelvin_voigt}) {
        Elements e = unequal_pair();
        const double omega = 1e-3;
        rotate_rigidly(e, omega);
        BondList bonds;
        bonds.add(0, 1);
        DemParams p = no_drag(1e-3);
        p.bond.damping_model = model;
        Melange m(e, p, 1, std::move(bonds), 2.0);
        m.advance(2000);  // 2 s, 0.1 % of a revolution
        INFO("model " << static_cast<int>(model));
        REQUIRE(m.bonds().size() == 1);
        const BondStiffness k = bond_stiffness(p.bond, bond_geometry(p.bond, k_big_m, k_small_m, 2.0));
        const double shear_strength_N = p.bond.shear_strength_Pa / k.inv_area_per_m2;
        CHECK(std::fabs(m.bonds().shear_N[0]) < 1e-6 * shear_strength_N);
        // The pair still turns as one: both spins and the line of centres at omega.
        const Elements& s = m.elements();
        CHECK(s.omega_rad_s[0] == Approx(omega).epsilon(1e-6));
        CHECK(s.omega_rad_s[1] == Approx(omega).epsilon(1e-6));
        CHECK(std::atan2(s.y_m[1] - s.y_m[0], s.x_m[1] - s.x_m[0]) == Approx(omega * m.time_s()).epsilon(1e-6));
    }
}

TEST_CASE("an undamped bonded pair in its normal mode keeps Verlet's bounded energy", "[melange][bond]") {
    // Released from a stretch (tension 0.5 sigma_t A) at rest, the pair
    // oscillates in the normal mode u'' = -omega^2 u, omega^2 = k_n A (1/m_i
    // + 1/m_j), and velocity Verlet on a linear spring conserves exactly
    //   H~ = m* v^2/2 + k u^2/2 (1 - eps),  eps = omega^2 dt^2/4
    // (the step map [[a, dt], [c, a]], a = 1 - omega^2 dt^2/2, c = -omega^2
    // dt (1 - eps), has det 1 and leaves -c u^2 + dt v^2 invariant). So the
    // energy E = kinetic + F_n^2/(2 k_n A) stays between H~ (at u = 0) and
    // H~/(1 - eps) (at the turning points): a relative band eps/(1 - eps),
    // 1.5e-3 here, reached but never left, with no drift. Undamped: maxwell
    // at rate 0, or kelvin_voigt with zeta = 0 (the same elastic bond).
    BondParams maxwell0, kelvin0;
    maxwell0.damping_rate_per_s = 0.0;
    kelvin0.damping_model = BondDamping::kelvin_voigt;
    kelvin0.dashpot_damping_ratio = 0.0;
    for (const BondParams& undamped : {maxwell0, kelvin0}) {
        Elements e = unequal_pair();
        DemParams p = no_drag(1e-3);
        p.bond = undamped;
        const BondStiffness k = bond_stiffness(undamped, bond_geometry(undamped, k_big_m, k_small_m, 2.0));
        BondList bonds;
        bonds.add(0, 1);
        bonds.normal_N[0] = -0.5 * undamped.tensile_strength_Pa / k.inv_area_per_m2;
        const double omega2 = k.normal_N_m * (e.inv_mass_per_kg[0] + e.inv_mass_per_kg[1]);
        const double eps = omega2 * p.dt_s * p.dt_s / 4.0;
        Melange m(e, p, 1, std::move(bonds), 2.0);
        const auto energy = [&] {
            const Elements& s = m.elements();
            double kinetic = 0;
            for (std::size_t i = 0; i < s.size(); ++i)
                kinetic += 0.5 * s.mass_kg[i] * (s.vx_m_s[i] * s.vx_m_s[i] + s.vy_m_s[i] * s.vy_m_s[i]);
            const double f = m.bonds().normal_N[0];
            return kinetic + f * f / (2.0 * k.normal_N_m);
        };
        double lo = energy(), hi = lo;
        for (int n = 0; n < 20000; ++n) {  // 250 periods
            m.advance(1);
            lo = std::min(lo, energy());
            hi = std::max(hi, energy());
        }
        INFO("model " << static_cast<int>(undamped.damping_model));
        REQUIRE(m.bonds().size() == 1);
        CHECK(hi / lo - 1.0 <= eps / (1.0 - eps) * (1.0 + 1e-6));
        CHECK(hi / lo - 1.0 >= 0.9 * eps);  // the band is Verlet's, not a looser one
    }
}

TEST_CASE("a bond bent at a constant relative spin breaks later with half the bending factor", "[melange][bond]") {
    // Equal 90 m disks, 5 m apart in 2 m ice, spun at +omega/2 and -omega/2
    // (both prescribed, so the spin is held; with equal lever arms the bond
    // is not sheared): the moment obeys dM/dt = -beta k_n I_b omega - rate M,
    // so it reaches the bending strength M* = sigma_t I_b/b after
    //   t* = -ln(1 - M* rate/(beta k_n I_b omega))/rate.
    // Measured at omega = 1e-4 rad/s (maxwell, rate 2.506 /s): beta = 1 breaks
    // after 0.0229 s, beta = 0.5 after 0.0471 s, 2.06 times later (the decay
    // costs the softer bond more than twice). Without decay it would be 2x
    // (0.0222 s and 0.0444 s). At omega = 1e-5 rad/s beta = 1 breaks after
    // 0.325 s and beta = 0.5 never: its steady moment beta k_n I_b omega/rate
    // is 0.90 M*. Under kelvin_voigt (no decay; no dashpot, as neither end is
    // free) it is exactly 2x: 0.02222 s and 0.04444 s at 1e-4 rad/s.
    const auto time_to_break = [](double beta, double omega, double dt, double until_s,
                                  BondDamping model = BondDamping::maxwell) {
        Elements e;
        e.add(0.0, 0.0, 90.0, 180.0, 910.0, Kind::terminus);
        e.add(185.0, 0.0, 90.0, 180.0, 910.0, Kind::calving);
        e.omega_rad_s[0] = 0.5 * omega;
        e.omega_rad_s[1] = -0.5 * omega;
        BondList bonds;
        bonds.add(0, 1);
        DemParams p = no_drag(dt);
        p.bond.bending_factor = beta;
        p.bond.damping_model = model;
        Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
        while (m.bonds().size() == 1 && m.time_s() < until_s) m.advance(1);
        if (m.bonds().size() == 1) return HUGE_VAL;
        CHECK(m.bond_counters().broken_tension == 1);  // the tensile fibre of the bent plate
        return m.time_s();
    };
    const BondParams bp;
    const BondGeometry g = bond_geometry(bp, 90.0, 90.0, 2.0);
    const double strength_N_m = bp.tensile_strength_Pa * g.second_moment_m4 / g.half_width_m;
    const double rate = bp.damping_rate_per_s;
    const auto predicted = [&](double beta, double omega) {
        return -std::log(1.0 - strength_N_m * rate / (beta * bond_stiffness(bp, g).bending_N_m * omega)) / rate;
    };
    const double dt = 1e-5;
    const double t1 = time_to_break(1.0, 1e-4, dt, 1.0), t_half = time_to_break(0.5, 1e-4, dt, 1.0);
    CHECK(t1 == Approx(predicted(1.0, 1e-4)).margin(2 * dt));
    CHECK(t_half == Approx(predicted(0.5, 1e-4)).margin(2 * dt));
    CHECK(t1 == Approx(0.0229).margin(1e-4));
    CHECK(t_half == Approx(0.0471).margin(1e-4));
    CHECK(t_half / t1 == Approx(2.06).margin(0.01));
    // Slowly: the softer bond relaxes faster than it is bent.
    CHECK(time_to_break(1.0, 1e-5, 1e-4, 2.0) == Approx(predicted(1.0, 1e-5)).margin(2e-4));
    CHECK(time_to_break(0.5, 1e-5, 1e-4, 2.0) == HUGE_VAL);
    // Without decay the moment is beta k_n I_b omega t: twice the time at half beta.
    const double elastic = strength_N_m / (bond_stiffness(bp, g).bending_N_m * 1e-4);
    const double kv1 = time_to_break(1.0, 1e-4, dt, 1.0, BondDamping::kelvin_voigt);
    const double kv_half = time_to_break(0.5, 1e-4, dt, 1.0, BondDamping::kelvin_voigt);
    CHECK(kv1 == Approx(elastic).margin(2 * dt));
    CHECK(kv_half == Approx(2.0 * elastic).margin(2 * dt));
    CHECK(kv1 == Approx(0.02222).margin(1e-4));
}

TEST_CASE("a bond held at a fixed extension keeps its load under kelvin_voigt and relaxes under maxwell",
          "[melange][bond]") {
    for (const BondDamping model : {BondDamping::maxwell, BondDamping::kelvin_voigt}) {
        Elements e;
        e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::terminus);  // both held at rest
        e.add(25.0, 0.0, 10.0, 20.0, 910.0, Kind::calving);
        BondList bonds;
        bonds.add(0, 1);
        const double f0 = -0.5 * 1e6 * k_area;  // half the tensile strength
        bonds.normal_N[0] = f0;
        DemParams p = no_drag(1e-3);
        p.bond.damping_model = model;
        Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
        m.advance(1000);
        REQUIRE(m.bonds().size() == 1);
        INFO(static_cast<int>(model));
        if (model == BondDamping::kelvin_voigt) {
            CHECK(m.bonds().normal_N[0] == f0);
        } else {
            // (the fresh start's force evaluation neither loads nor decays)
            CHECK(m.bonds().normal_N[0] ==
                  Approx(f0 * std::exp(-p.bond.damping_rate_per_s * m.time_s())).epsilon(1e-9));
        }
        CHECK(m.elements().fx_N[1] == Approx(m.bonds().normal_N[0]));  // tension pulls j back towards i
    }
}

TEST_CASE("kelvin_voigt: an iceberg bonded to a wall rings down at the dashpot's damping ratio", "[melange][bond]") {
    // A 30 m iceberg (60 m thick) 5 m from a wall disk, in 2 m ice, pushed off
    // along the line of centres: the normal mode m u'' = -k u - C u' with
    // m_eff = m (the wall adds 0) and C = 2 zeta sqrt(k m). Successive
    // extremes of the same sign are one damped period apart and shrink by
    // exp(-2 pi zeta/sqrt(1 - zeta^2)), whatever the amplitude.
    for (const double zeta : {0.1, 0.3}) {
        Elements e;
        e.add(0.0, 0.0, 30.0, 60.0, 910.0, Kind::wall);
        e.add(65.0, 0.0, 30.0, 60.0, 910.0, Kind::iceberg);
        e.vx_m_s[1] = 1e-3;
        BondList bonds;
        bonds.add(0, 1);
        DemParams p = no_drag(2e-4);  // omega dt = 0.02
        p.bond.damping_model = BondDamping::kelvin_voigt;
        p.bond.dashpot_damping_ratio = zeta;
        Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
        // Tension extremes of the stored (elastic) load: local minima of F_n.
        std::vector<double> peaks;
        double before = 0.0, now = m.bonds().normal_N[0];
        while (peaks.size() < 4 && m.time_s() < 1.0) {
            m.advance(1);
            const double next = m.bonds().normal_N[0];
            if (now < before && now <= next && now < 0.0) peaks.push_back(now);
            before = now;
            now = next;
        }
        REQUIRE(peaks.size() == 4);
        const double decrement = std::log(peaks[0] / peaks[3]) / 3.0;
        const double measured = decrement / std::sqrt(4.0 * M_PI * M_PI + decrement * decrement);
        INFO("zeta " << zeta);
        CHECK(measured == Approx(zeta).epsilon(0.01));
    }
}

TEST_CASE("kelvin_voigt: a dashpot load above the strength breaks no bond", "[melange][bond]") {
    // Critically damped (zeta = 1), a 10 m iceberg jerked away from a wall
    // at v: the dashpot pulls at 2 v sqrt(k m) = 2 sigma_t A at once, the
    // elastic tension peaks at v sqrt(k m)/e = 0.37 sigma_t A. Breaking
    // compares the stored elastic load only: the bond holds.
    Elements e;
    e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::wall);
    e.add(25.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.update_derived();
    const BondStiffness k = bond_stiffness(BondParams{}, ten_metre_bond());
    const double sigma_a = 1e6 * k_area;
    const double v = sigma_a / std::sqrt(k.normal_N_m * e.mass_kg[1]);
    e.vx_m_s[1] = v;
    BondList bonds;
    bonds.add(0, 1);
    DemParams p = no_drag(1e-5);  // omega dt = 0.006
    p.bond.damping_model = BondDamping::kelvin_voigt;
    p.bond.dashpot_damping_ratio = 1.0;
    Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
    // The first pull: the dashpot's 2 sigma_t A alone (the bond is unloaded at the start).
    CHECK(m.elements().fx_N[1] == Approx(-2.0 * sigma_a).epsilon(1e-9));
    double worst = 0.0;
    for (int n = 0; n < 2000; ++n) {  // 20 ms, ~11 rise times 1/omega
        m.advance(1);
        REQUIRE(m.bonds().size() == 1);
        worst = std::min(worst, m.bonds().normal_N[0]);
    }
    CHECK(-worst == Approx(sigma_a / std::exp(1.0)).epsilon(0.02));
}

TEST_CASE("a bond pulled apart at constant speed breaks at the same time with dt and dt/2", "[melange][bond]") {
    // A free 90 m iceberg bonded to a 10 m element pulled away at 2 mm/s
    // (prescribed), in 2 m ice: the bond stretches, drags the iceberg along
    // and breaks in tension at its first overshoot, after ~0.06 s, at a time
    // set by the bond's stiffness, its damping and the iceberg's inertia.
    // The damping is a rate (maxwell) or a dashpot coefficient
    // (kelvin_voigt), both independent of dt, so halving dt moves the break by
    // well under 1 % (the original 0.995 per step would double the decay rate).
    for (const BondDamping model : {BondDamping::maxwell, BondDamping::kelvin_voigt}) {
        const auto time_to_break = [model](double dt) {
            Elements e;
            e.add(0.0, 0.0, 90.0, 180.0, 910.0, Kind::iceberg);
            e.add(105.0, 0.0, 10.0, 20.0, 910.0, Kind::calving);
            e.vx_m_s[1] = 2e-3;
            BondList bonds;
            bonds.add(0, 1);
            DemParams p = no_drag(dt);
            p.bond.damping_model = model;
            Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
            while (m.bonds().size() == 1 && m.time_s() < 1.0) m.advance(1);
            CHECK(m.bond_counters().broken_tension == 1);
            return m.time_s();
        };
        const double t1 = time_to_break(1e-4), t2 = time_to_break(5e-5);
        INFO("model " << static_cast<int>(model) << ": " << t1 << " s and " << t2 << " s");
        CHECK(t1 > 0.03);
        CHECK(t1 < 0.1);
        CHECK(std::fabs(t1 / t2 - 1.0) < 0.01);
    }
}

TEST_CASE("a bonded chain transmits a balanced load", "[melange][bond]") {
    // wall - 3 icebergs - terminus, all 10 m, bonded in a line and pushed at
    // v: at steady state every bond carries k_n A (v/4)/rate and the wall
    // takes what the terminus gives.
    Elements e;
    e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::wall);
    for (int k = 1; k <= 3; ++k) e.add(25.0 * k, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.add(100.0, 0.0, 10.0, 20.0, 910.0, Kind::terminus);
    const double v = 1e-4;
    e.vx_m_s[4] = -v;  // pushing towards the wall
    BondList bonds;
    for (std::uint32_t k = 0; k < 4; ++k) bonds.add(k, k + 1);
    DemParams p;
    p.drag.skin_coefficient = 0.0;
    Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
    m.advance(static_cast<std::size_t>(std::lround(5.0 / m.dt_s())));  // 12 relaxation times
    const double expected = k_kn * k_area * (v / 4.0) / p.bond.damping_rate_per_s;
    REQUIRE(m.bonds().size() == 4);
    for (std::size_t k = 0; k < 4; ++k) CHECK(m.bonds().normal_N[k] == Approx(expected).epsilon(0.01));
    const Elements& s = m.elements();
    CHECK(s.fx_N[4] == Approx(expected).epsilon(0.01));   // the chain pushes the terminus back
    CHECK(s.fx_N[0] == Approx(-expected).epsilon(0.01));  // and the wall the other way
    for (int k = 1; k <= 3; ++k) CHECK(std::abs(s.fx_N[k]) < 1e-3 * expected);  // icebergs in balance
}

TEST_CASE("refreezing: gap rules, terminus never, walls only with landfast ice", "[melange][bond]") {
    auto scene = [] {
        Elements e;
        e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
        e.add(29.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);    // gap 9 m to #0: bonds
        e.add(0.0, 31.0, 10.0, 20.0, 910.0, Kind::iceberg);    // gap 11 m to #0: does not
        e.add(-25.0, 0.0, 10.0, 20.0, 910.0, Kind::wall);      // gap 5 m to #0: landfast only
        e.add(29.0, -25.0, 10.0, 20.0, 910.0, Kind::terminus);  // gap 5 m to #1: never
        return e;
    };
    for (bool landfast : {false, true}) {
        DemParams p;
        p.sea_ice.landfast = landfast;
        Melange m(scene(), p, 1, {}, 1.0);
        const std::size_t formed = m.refreeze();
        const BondList& b = m.bonds();
        REQUIRE(formed == (landfast ? 2u : 1u));
        CHECK(b.i[0] == 0);
        CHECK(b.j[0] == 1);
        if (landfast) {
            CHECK(b.i[1] == 0);
            CHECK(b.j[1] == 3);
        }
        CHECK(m.refreeze() == 0);  // existing bonds are not made twice
        CHECK(m.bond_counters().formed == formed);
    }
    DemParams p;  // no sea ice: nothing freezes
    Melange dry(scene(), p, 1);
    CHECK(dry.refreeze() == 0);
}

TEST_CASE("thinning ice: bonds take the current thickness, and without ice there are no bonds", "[melange][bond]") {
    Elements e;
    e.add(0.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    e.add(25.0, 0.0, 10.0, 20.0, 910.0, Kind::iceberg);
    BondList bonds;
    bonds.add(0, 1);
    DemParams p;
    Melange m(std::move(e), p, 1, std::move(bonds), 2.0);
    const double dt_2m = m.dt_s();
    m.set_sea_ice_thickness(3.0);  // stiffer bonds: the step is derived anew
    CHECK(m.dt_s() < dt_2m);
    CHECK(m.dt_s() == Approx(m.max_timestep().value_s));
    m.set_sea_ice_thickness(0.5);
    CHECK(m.sea_ice_thickness_m() == 0.5);
    CHECK(m.bonds().size() == 1);
    CHECK(m.dt_s() > dt_2m);
    m.set_sea_ice_thickness(0.0);
    CHECK(m.bonds().size() == 0);
    CHECK(m.max_timestep().reason.find("bond") == std::string::npos);
}

TEST_CASE("calving: the block moves at its speed, is free after, the rest of the terminus is untouched",
          "[melange][calving]") {
    Elements e;
    for (int k = -3; k <= 3; ++k) e.add(0.0, 200.0 * k, 100.0, 200.0, 910.0, Kind::terminus);
    e.add(500.0, 2000.0, 50.0, 100.0, 910.0, Kind::iceberg);
    for (std::size_t i = 0; i < 7; ++i) e.vx_m_s[i] = 1e-3;
    Melange m(std::move(e), DemParams{}, 1);
    const CalvingEvent ev{0.0, 500.0, 0.0, 0.5, 60.0};
    const std::vector<std::size_t> block = start_calving(m.elements(), ev);
    m.changed();
    REQUIRE(block == std::vector<std::size_t>{2, 3, 4});  // |y| <= 250 m
    const std::size_t steps = static_cast<std::size_t>(std::lround(ev.duration_s / m.dt_s()));
    m.advance(steps);
    for (std::size_t i : block) CHECK(m.elements().x_m[i] == Approx(0.5 * m.time_s()).epsilon(1e-9));
    CHECK(m.elements().x_m[0] == Approx(1e-3 * m.time_s()).epsilon(1e-9));
    CHECK(m.elements().kind[0] == Kind::terminus);
    end_calving(m.elements(), block);
    m.changed();
    for (std::size_t i : block) CHECK(m.elements().kind[i] == Kind::iceberg);
    m.advance(steps);
    for (std::size_t i : block) CHECK(m.elements().vx_m_s[i] < 0.5);  // free: drag slows them
    CHECK(m.elements().x_m[6] == Approx(1e-3 * m.time_s()).epsilon(1e-9));
}
