#include "melange/energy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "melange/diagnostics.hpp"
#include "melange/laws/drag.hpp"
#include "melange/laws/energy.hpp"

namespace fjord::melange {
namespace {

// A pair's relative motion along its normal n (from i to j) and tangent
// t = z x n at lever arms l: separation speed, tangential speed at the
// contact or bond point, relative spin (laws/contact.hpp, laws/bond.hpp).
struct Relative {
    double normal_m_s, tangential_m_s, spin_rad_s;
};

Relative relative(const double* vx, const double* vy, const double* w, std::uint32_t i, std::uint32_t j, double nx,
                  double ny, const laws::LeverArms& l) {
    const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
    return {dvx * nx + dvy * ny, dvy * nx - dvx * ny - (w[i] * l.i_m + w[j] * l.j_m), w[i] - w[j]};
}

// The velocities the last step's forces saw (half a step back) and those of the state.
struct Velocities {
    const double *hvx, *hvy, *hw, *vx, *vy, *w;
};

Velocities velocities(const MelangeState& s) {
    const Elements& e = s.elements;
    const std::size_t n = e.size();
    const bool half = s.half_vx_m_s.size() == n && s.half_vy_m_s.size() == n && s.half_omega_rad_s.size() == n;
    return {half ? s.half_vx_m_s.data() : e.vx_m_s.data(), half ? s.half_vy_m_s.data() : e.vy_m_s.data(),
            half ? s.half_omega_rad_s.data() : e.omega_rad_s.data(), e.vx_m_s.data(), e.vy_m_s.data(),
            e.omega_rad_s.data()};
}

// One contact of a state as the DEM evaluated it (dem_kernels.cpp).
struct Contact {
    std::uint32_t i, j;
    double overlap_m, reduced_radius_m, thickness_m, scale_m, reduced_mass_kg;
    Relative applied, now;  // on the half-step velocities, and at the state
    double normal_force_N;  // as applied
    double displacement_m;  // xi after the step
};

// Calls f(Contact) for each pair of the state's list in contact, in list order.
template <class F>
void for_each_contact(const MelangeState& s, const DemParams& p, F&& f) {
    const Elements& e = s.elements;
    const Velocities v = velocities(s);
    const laws::ContactParams& c = p.contact;
    const auto inverse_mass = [&](std::size_t i) {
        return laws::contact_inverse_mass_per_kg(is_free(e.kind[i]), e.kind[i] != Kind::wall, e.mass_kg[i], c);
    };
    const PairList& pairs = s.contacts;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::uint32_t i = pairs.i[k], j = pairs.j[k];
        const double dx = e.x_m[j] - e.x_m[i], dy = e.y_m[j] - e.y_m[i];
        const double rs = e.radius_m[i] + e.radius_m[j];
        if (!(dx * dx + dy * dy < rs * rs)) continue;
        Contact x{};
        x.i = i;
        x.j = j;
        const double d = std::sqrt(dx * dx + dy * dy);
        const double nx = dx / d, ny = dy / d;
        x.overlap_m = rs - d;
        x.reduced_radius_m = e.radius_m[i] * e.radius_m[j] / rs;
        x.thickness_m = std::min(e.thickness_m[i], e.thickness_m[j]);
        x.scale_m = laws::contact_scale_m(x.overlap_m, x.reduced_radius_m, x.thickness_m);
        x.reduced_mass_kg = laws::reduced_mass_kg(inverse_mass(i), inverse_mass(j));
        const laws::LeverArms arm = laws::lever_arms(d, e.radius_m[i], e.radius_m[j]);
        x.applied = relative(v.hvx, v.hvy, v.hw, i, j, nx, ny, arm);
        x.now = relative(v.vx, v.vy, v.w, i, j, nx, ny, arm);
        x.normal_force_N = laws::normal_force_N(c, x.overlap_m, x.scale_m, x.reduced_mass_kg, x.applied.normal_m_s);
        x.displacement_m = pairs.tangential_m[k];
        f(x);
    }
}

// A contact is held at the cap when its spring force equals mu F_n: the
// reset (laws/contact.hpp) stores xi = cap / k_t, which round-off keeps
// within a few ulp of it.
bool at_cap(double spring_N, double cap_N) { return std::fabs(std::fabs(spring_N) - cap_N) <= 1e-9 * cap_N; }

struct SpringRecord {
    std::uint64_t key;
    double stiffness_N_m, displacement_m, applied_tangential_m_s;
};

std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) { return std::uint64_t{i} << 32 | j; }

std::vector<SpringRecord> springs(const MelangeState& s, const DemParams& p) {
    std::vector<SpringRecord> out;
    for_each_contact(s, p, [&](const Contact& x) {
        out.push_back({pair_key(x.i, x.j), p.contact.tangential_modulus_Pa * x.scale_m, x.displacement_m,
                       x.applied.tangential_m_s});
    });
    // (The pair list is sorted by its first index only.)
    std::sort(out.begin(), out.end(), [](const SpringRecord& a, const SpringRecord& b) { return a.key < b.key; });
    return out;
}

laws::BondStiffness bond_stiffness(const MelangeState& s, const DemParams& p, std::size_t k) {
    const double ri = s.elements.radius_m[s.bonds.i[k]], rj = s.elements.radius_m[s.bonds.j[k]];
    return laws::bond_stiffness(p.bond, laws::bond_geometry(p.bond, ri, rj, s.sea_ice_thickness_m));
}

laws::BondLoad bond_load(const BondList& b, std::size_t k) { return {b.normal_N[k], b.shear_N[k], b.moment_N_m[k]}; }

}  // namespace

EnergyTerms energy_terms(const MelangeState& s, const DemParams& p) {
    const Elements& e = s.elements;
    const std::size_t n = e.size();
    const Velocities v = velocities(s);
    EnergyTerms t;
    t.kinetic_J = kinetic_energy_J(e);

    const laws::ContactParams& c = p.contact;
    for_each_contact(s, p, [&](const Contact& x) {
        // xi is already this step's (incremented, and reset if it slid).
        const double spring = c.tangential_modulus_Pa * x.scale_m * x.displacement_m;
        const double cap = c.friction * x.normal_force_N;
        const bool sliding = at_cap(spring, cap);
        t.contact_normal_J += laws::contact_normal_energy_J(c, x.overlap_m, x.reduced_radius_m, x.thickness_m);
        t.contact_tangential_J += laws::contact_tangential_energy_J(c, x.scale_m, x.displacement_m);
        t.contact_normal_damping_W += laws::contact_normal_damping_W(
            x.normal_force_N, c.normal_modulus_Pa * x.scale_m * x.overlap_m, x.now.normal_m_s);
        if (!sliding) {
            const double applied =
                spring + c.tangential_damping_per_m_s * x.scale_m * x.reduced_mass_kg * x.applied.tangential_m_s;
            t.contact_tangential_damping_W += laws::contact_tangential_damping_W(applied, spring, x.now.tangential_m_s);
        }
        ++t.contacts;
        t.sliding += sliding && cap > 0.0;
    });

    if (s.sea_ice_thickness_m > 0.0) {
        const BondList& b = s.bonds;
        for (std::size_t k = 0; k < b.size(); ++k) {
            const laws::BondStiffness stiff = bond_stiffness(s, p, k);
            t.bond_J += laws::bond_energy_J(stiff, bond_load(b, k));
            ++t.bonds;
            if (p.bond.damping_model != laws::BondDamping::kelvin_voigt) continue;
            // The dashpots take the lever arms of touching disks (dem_bonds.cpp),
            // the shear speed those of the current gap (laws/bond.hpp).
            const std::uint32_t i = b.i[k], j = b.j[k];
            const double ri = e.radius_m[i], rj = e.radius_m[j];
            const laws::BondDashpot dash = laws::bond_dashpot(
                p.bond, stiff,
                {e.inv_mass_per_kg[i], e.inv_inertia_per_kg_m2[i], e.inv_mass_per_kg[j], e.inv_inertia_per_kg_m2[j]},
                laws::lever_arms(ri + rj, ri, rj));
            const double dx = e.x_m[j] - e.x_m[i], dy = e.y_m[j] - e.y_m[i];
            const double d = std::sqrt(dx * dx + dy * dy);
            const laws::LeverArms lever = laws::lever_arms(d, ri, rj);
            const Relative applied = relative(v.hvx, v.hvy, v.hw, i, j, dx / d, dy / d, lever);
            const Relative now = relative(v.vx, v.vy, v.w, i, j, dx / d, dy / d, lever);
            t.bond_dashpot_W += laws::bond_dashpot_W(dash, applied.normal_m_s, applied.tangential_m_s,
                                                     applied.spin_rad_s, now.normal_m_s, now.tangential_m_s,
                                                     now.spin_rad_s);
        }
    }

    for (std::size_t i = 0; i < n; ++i) {
        if (is_free(e.kind[i])) {
            const laws::Force2 f = laws::drag_force(p.drag, e.radius_m[i], e.thickness_m[i], v.hvx[i], v.hvy[i]);
            const double tq = laws::drag_torque_N_m(p.drag, e.radius_m[i], e.thickness_m[i], v.hw[i]);
            t.drag_W -= f.x_N * v.vx[i] + f.y_N * v.vy[i] + tq * v.w[i];
        } else if (e.kind[i] != Kind::wall) {
            t.prescribed_W -= e.fx_N[i] * v.vx[i] + e.fy_N[i] * v.vy[i] + e.torque_N_m[i] * v.w[i];
        }
    }
    return t;
}

StepEnergy step_energy(const MelangeState& before, const MelangeState& after, const DemParams& p) {
    const double dt = before.dt_s;
    if (before.elements.size() != after.elements.size() || before.elements.id != after.elements.id)
        throw std::invalid_argument("step_energy: the two states hold different elements (an insert or remove "
                                    "between them); a budget spans a run without edits of the scene");
    if (!(dt > 0.0) || std::fabs(after.time_s - before.time_s - dt) > 1e-6 * dt)
        throw std::invalid_argument("step_energy: the states are " + std::to_string(after.time_s - before.time_s) +
                                    " s apart, not one step of " + std::to_string(dt) +
                                    " s; pass the state one step before");
    StepEnergy out;
    // The springs: each contact against itself a step before (a new contact:
    // xi_0 = 0); those of the contacts that opened are lost. Merged by (i, j).
    const std::vector<SpringRecord> old = springs(before, p), now = springs(after, p);
    std::size_t o = 0;
    for (const SpringRecord& c : now) {
        SpringRecord first = c;
        first.displacement_m = 0.0;
        for (; o < old.size() && old[o].key <= c.key; ++o) {
            if (old[o].key == c.key)
                first = old[o];
            else
                out.opened_J += laws::spring_energy_J(old[o].stiffness_N_m, old[o].displacement_m);
        }
        const double trial = first.displacement_m + c.applied_tangential_m_s * dt;
        out.friction_J +=
            laws::friction_step_J(first.stiffness_N_m, first.displacement_m, c.stiffness_N_m, trial, c.displacement_m);
        out.created_J +=
            laws::stiffness_change_J(first.stiffness_N_m, first.displacement_m, c.stiffness_N_m, c.displacement_m);
    }
    for (; o < old.size(); ++o) out.opened_J += laws::spring_energy_J(old[o].stiffness_N_m, old[o].displacement_m);

    // The bonds (sorted by (i, j), as the DEM keeps them): relaxation, and
    // the energy of those that broke. A bond formed in the step starts unloaded.
    const BondList& b0 = before.bonds;
    const BondList& b1 = after.bonds;
    const bool ice0 = before.sea_ice_thickness_m > 0.0, ice1 = after.sea_ice_thickness_m > 0.0;
    const double decay = laws::bond_decay(p.bond, dt);
    std::size_t k0 = 0;
    for (std::size_t k = 0; k < b1.size() && ice1; ++k) {
        const std::uint64_t key = pair_key(b1.i[k], b1.j[k]);
        laws::BondLoad first{};
        for (; k0 < b0.size() && pair_key(b0.i[k0], b0.j[k0]) <= key; ++k0) {
            if (!ice0) continue;
            if (pair_key(b0.i[k0], b0.j[k0]) == key)
                first = bond_load(b0, k0);
            else
                out.bond_broken_J += laws::bond_energy_J(bond_stiffness(before, p, k0), bond_load(b0, k0));
        }
        out.bond_relaxation_J += laws::bond_relaxation_step_J(bond_stiffness(after, p, k), first, bond_load(b1, k), decay);
    }
    for (; k0 < b0.size() && ice0; ++k0)
        out.bond_broken_J += laws::bond_energy_J(bond_stiffness(before, p, k0), bond_load(b0, k0));
    return out;
}

EnergyBudget::EnergyBudget(const MelangeState& start, const DemParams& params)
    : params_(params), start_(energy_terms(start, params)), last_(start_), time_s_(start.time_s) {}

void EnergyBudget::add(const MelangeState& before, const MelangeState& state) {
    const EnergyTerms now = energy_terms(state, params_);
    const StepEnergy step = step_energy(before, state, params_);
    const double dt = state.time_s - time_s_;
    const auto trapezoid = [&](double a, double b) { return 0.5 * (a + b) * dt; };
    work_in_J_ += trapezoid(last_.prescribed_W, now.prescribed_W);
    dissipated_J_ += trapezoid(last_.dissipation_W(), now.dissipation_W());
    contact_damping_J_ += trapezoid(last_.contact_normal_damping_W + last_.contact_tangential_damping_W,
                                    now.contact_normal_damping_W + now.contact_tangential_damping_W);
    drag_J_ += trapezoid(last_.drag_W, now.drag_W);
    const double step_s = state.time_s - before.time_s;
    const bool consecutive = std::fabs(dt - step_s) <= 1e-6 * step_s;
    const auto per_s = [&](double e) { return e / step_s; };
    const StepEnergy rate{per_s(step.friction_J), per_s(step.opened_J), per_s(step.bond_relaxation_J),
                          per_s(step.bond_broken_J), per_s(step.created_J)};
    const StepEnergy& from = has_rate_ ? last_rate_ : rate;
    const auto sum = [&](double StepEnergy::*term) {
        steps_.*term += consecutive ? step.*term : trapezoid(from.*term, rate.*term);
    };
    for (double StepEnergy::*term : {&StepEnergy::friction_J, &StepEnergy::opened_J, &StepEnergy::bond_relaxation_J,
                                     &StepEnergy::bond_broken_J, &StepEnergy::created_J})
        sum(term);
    last_rate_ = rate;
    has_rate_ = true;
    last_ = now;
    time_s_ = state.time_s;
}

}  // namespace fjord::melange
