// The DEM's stable step, per interaction (dem.hpp, laws/stability.hpp), and
// how the step follows it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "fjord/error.hpp"
#include "melange/dem_impl.hpp"
#include "melange/laws/stability.hpp"

namespace fjord::melange {
namespace {

// What one element's interactions add up to, and the strongest of them.
struct ElementBound {
    laws::ModeSums sums;
    double strongest_s = std::numeric_limits<double>::infinity();  // its two-body limit
    std::uint32_t partner = std::numeric_limits<std::uint32_t>::max();
    bool partner_bonded = false;
    std::uint32_t contacts = 0, bonds = 0;
    // Collision resolution: the shortest contact duration pi/omega of its
    // contacts (exact two-body omega of the faster of the two families).
    double collision_s = std::numeric_limits<double>::infinity();
    std::uint32_t collision_partner = std::numeric_limits<std::uint32_t>::max();
};

// One interaction's contribution to element i (inverse masses: a_n
// translational, a_t tangential at the lever arm; the partner's with _j).
struct Interaction {
    double k_n, c_n, k_t, c_t;  // stiffness [N/m] and dashpot [N s/m] of the normal and tangential families
    double k_r = 0, c_r = 0;    // a rotational mode (bond bending) [N m/rad], [N m s/rad]
};

void add(ElementBound& b, const Interaction& x, double an_i, double an_j, double at_i, double at_j, double ar_i,
         double ar_j, std::uint32_t partner, bool bonded) {
    if (an_i == 0.0) return;  // not free: moved by prescription
    laws::ModeSums s;
    const double wn = laws::row_weight(an_i, an_j), wt = laws::row_weight(at_i, at_j);
    const double wr = laws::row_weight(ar_i, ar_j);
    s.normal_omega2 = x.k_n * wn;
    s.normal_damping = x.c_n * wn;
    s.tangential_omega2 = x.k_t * wt + x.k_r * wr;
    s.tangential_damping = x.c_t * wt + x.c_r * wr;
    b.sums.normal_omega2 += s.normal_omega2;
    b.sums.normal_damping += s.normal_damping;
    b.sums.tangential_omega2 += s.tangential_omega2;
    b.sums.tangential_damping += s.tangential_damping;
    const double alone = laws::element_limit_s(s);
    if (alone < b.strongest_s) {
        b.strongest_s = alone;
        b.partner = partner;
        b.partner_bonded = bonded;
    }
    ++(bonded ? b.bonds : b.contacts);
}

// The contact of an element with a copy of itself at overlap `margin`: an
// element with no neighbour in the list (drifting alone) is limited by it,
// so that its step is finite; it meets no partner before the next check.
Interaction self_contact(const laws::ContactParams& c, double r, double t, double mass_kg, double margin_m) {
    const double scale = laws::contact_scale_m(margin_m, 0.5 * r, t);
    const double m_eff = 0.5 * mass_kg;
    return {c.normal_modulus_Pa * scale, c.normal_damping_per_m_s * scale * m_eff, c.tangential_modulus_Pa * scale,
            c.tangential_damping_per_m_s * scale * m_eff};
}

}  // namespace

StepLimit stable_timestep(const Elements& e, const StepLimitScene& scene, const DemParams& p) {
    const std::size_t n = e.size();
    const laws::ContactParams& c = p.contact;
    const double* im = e.inv_mass_per_kg.data();
    const double* ii = e.inv_inertia_per_kg_m2.data();
    std::vector<ElementBound> b(n);
    std::vector<double> cim(n);  // the inverse masses of the contact law's reduced mass
    for (std::size_t i = 0; i < n; ++i)
        cim[i] = laws::contact_inverse_mass_per_kg(is_free(e.kind[i]), e.kind[i] != Kind::wall, e.mass_kg[i], c);
    if (scene.pairs) {
        const PairList& pl = *scene.pairs;
        for (std::size_t k = 0; k < pl.size(); ++k) {
            const std::uint32_t i = pl.i[k], j = pl.j[k];
            const double ri = e.radius_m[i], rj = e.radius_m[j];
            const double d = std::hypot(e.x_m[j] - e.x_m[i], e.y_m[j] - e.y_m[i]);
            const double overlap = ri + rj - d + scene.overlap_margin_m;  // the most it can reach before the next check
            if (!(overlap > 0.0)) continue;
            const double scale = laws::contact_scale_m(overlap, ri * rj / (ri + rj),
                                                       std::min(e.thickness_m[i], e.thickness_m[j]));
            const double m_eff = laws::reduced_mass_kg(cim[i], cim[j]);
            const Interaction x{c.normal_modulus_Pa * scale, c.normal_damping_per_m_s * scale * m_eff,
                                c.tangential_modulus_Pa * scale, c.tangential_damping_per_m_s * scale * m_eff};
            const laws::LeverArms l = laws::lever_arms(std::min(d, ri + rj), ri, rj);
            const double at_i = laws::tangential_inverse_mass(im[i], ii[i], l.i_m);
            const double at_j = laws::tangential_inverse_mass(im[j], ii[j], l.j_m);
            add(b[i], x, im[i], im[j], at_i, at_j, 0, 0, j, false);
            add(b[j], x, im[j], im[i], at_j, at_i, 0, 0, i, false);
            const double w2 = std::max(x.k_n * (im[i] + im[j]), x.k_t * (at_i + at_j));
            const double duration = std::numbers::pi / std::sqrt(w2);
            for (const auto& [me, other] : {std::pair{i, j}, std::pair{j, i}})
                if (im[me] > 0.0 && duration < b[me].collision_s) {
                    b[me].collision_s = duration;
                    b[me].collision_partner = other;
                }
        }
    }
    if (scene.bonds && scene.bond_thickness_m > 0.0) {
        const BondList& bl = *scene.bonds;
        for (std::size_t k = 0; k < bl.size(); ++k) {
            if (scene.bond_alive && scene.bond_alive[k] == 0.0) continue;
            const std::uint32_t i = bl.i[k], j = bl.j[k];
            const double ri = e.radius_m[i], rj = e.radius_m[j];
            const laws::BondStiffness s =
                laws::bond_stiffness(p.bond, laws::bond_geometry(p.bond, ri, rj, scene.bond_thickness_m));
            // kelvin_voigt's dashpots as the bond law derives them (0 under maxwell)
            const laws::BondDashpot c_b =
                laws::bond_dashpot(p.bond, s, {im[i], ii[i], im[j], ii[j]}, laws::lever_arms(ri + rj, ri, rj));
            const double d = std::hypot(e.x_m[j] - e.x_m[i], e.y_m[j] - e.y_m[i]);
            const laws::LeverArms l = laws::lever_arms(d, ri, rj);
            const double at_i = laws::tangential_inverse_mass(im[i], ii[i], l.i_m);
            const double at_j = laws::tangential_inverse_mass(im[j], ii[j], l.j_m);
            const Interaction x{s.normal_N_m, c_b.normal_N_s_m, s.shear_N_m, c_b.shear_N_s_m, s.bending_N_m,
                                c_b.bending_N_m_s};
            add(b[i], x, im[i], im[j], at_i, at_j, ii[i], ii[j], j, true);
            add(b[j], x, im[j], im[i], at_j, at_i, ii[j], ii[i], i, true);
        }
    }
    StepLimit out;
    std::size_t worst = n;
    double worst_s = std::numeric_limits<double>::infinity();
    bool worst_is_collision = false;
    for (std::size_t i = 0; i < n; ++i) {
        if (im[i] == 0.0) continue;
        if (b[i].contacts + b[i].bonds == 0) {
            const Interaction x = self_contact(c, e.radius_m[i], e.thickness_m[i], e.mass_kg[i], scene.overlap_margin_m);
            add(b[i], x, im[i], im[i], 3.0 * im[i], 3.0 * im[i], 0, 0, static_cast<std::uint32_t>(n), false);
            b[i].contacts = 0;
        }
        const double stable = p.dt_safety * laws::element_limit_s(b[i].sums);
        const double resolved = b[i].collision_s / p.steps_per_collision;
        const double limit = std::min(stable, resolved);
        if (limit < worst_s) {
            worst_s = limit;
            worst = i;
            worst_is_collision = resolved < stable;
        }
    }
    if (worst == n) {
        // Only prescribed elements: nothing can go unstable, but the bonds'
        // loads and the contact history still integrate over dt; they take
        // the step the elements would need if they were free.
        if (n == 0) {
            out.reason = "no elements";
            return out;
        }
        Elements hypothetical = e;
        for (std::size_t i = 0; i < n; ++i) hypothetical.set_kind(i, Kind::iceberg);
        out = stable_timestep(hypothetical, scene, p);
        out.reason = "no free elements; as if they were free: " + out.reason;
        out.hypothetical = true;
        return out;
    }
    const ElementBound& w = b[worst];
    out.value_s = worst_s;
    out.element = e.id[worst];
    std::ostringstream why;
    if (worst_is_collision) {
        out.partner = e.id[w.collision_partner];
        why << "collision of element id " << e.id[worst] << " (r = " << e.radius_m[worst] << " m) with id "
            << e.id[w.collision_partner] << " (r = " << e.radius_m[w.collision_partner] << " m) resolved by "
            << p.steps_per_collision << " steps (melange.steps_per_collision)";
        out.reason = why.str();
        return out;
    }
    if (w.contacts + w.bonds == 0) {
        why << "contact stiffness of a free " << e.radius_m[worst] << " m iceberg (id " << e.id[worst]
            << ") against its own size";
    } else {
        const laws::ModeSums& sums = w.sums;
        const bool normal = laws::verlet_limit_s(sums.normal_omega2, sums.normal_damping) <=
                            laws::verlet_limit_s(sums.tangential_omega2, sums.tangential_damping);
        const double w2 = normal ? sums.normal_omega2 : sums.tangential_omega2;
        const double damping = normal ? sums.normal_damping : sums.tangential_damping;
        const char* what = damping * damping > 4.0 * w2 ? "damping" : (damping * damping > 0.4 * w2 ? "stiffness and damping" : "stiffness");
        why << (normal ? "normal " : "tangential ") << what << " of element id " << e.id[worst] << " (r = "
            << e.radius_m[worst] << " m, " << w.contacts << " neighbours, " << w.bonds << " bonds";
        if (w.partner < n) {
            out.partner = e.id[w.partner];
            why << "; strongest: " << (w.partner_bonded ? "bond" : "contact") << " with id " << e.id[w.partner]
                << ", r = " << e.radius_m[w.partner] << " m";
        }
        why << ")";
    }
    why << ", safety " << p.dt_safety;
    out.reason = why.str();
    return out;
}

void Melange::Impl::derive_limit() {
    limit_thickness_m = sea_ice_m * (1.0 + sea_ice_margin);
    limit = stable_timestep(e, {&pairs, &bonds, bond_alive.size() == bonds.size() ? bond_alive.data() : nullptr,
                                limit_thickness_m, p.skin_m},
                            p);
}

double Melange::Impl::step_for_limit(bool may_grow) const {
    if (p.dt_s > 0.0) {
        if (p.dt_s <= limit.value_s || limit.hypothetical) return p.dt_s;
        std::ostringstream msg;
        msg << "melange.dt_s = " << p.dt_s << " s is above the stable time step of this scene at t = " << time
            << " s, " << limit.value_s << " s (" << limit.reason << "); set melange.dt_s <= " << limit.value_s
            << " or 0 to let the step follow the scene";
        if (dt == 0.0) throw InputError(msg.str());
        throw NumericalError(msg.str());
    }
    if (dt == 0.0 || limit.value_s < dt) return limit.value_s;
    return may_grow && limit.value_s > step_growth * dt ? limit.value_s : dt;
}

bool Melange::Impl::wants_new_step() const {
    if (p.dt_s > 0.0) return p.dt_s > limit.value_s && !limit.hypothetical;
    return limit.value_s < dt || limit.value_s > step_growth * dt;
}

void Melange::Impl::set_dt(double new_dt) {
    if (new_dt == dt) return;
    dt = new_dt;
    grid_origin_s = time;
    grid_steps = 0;
    half_step_valid = false;  // the half-step velocities belong to the old step
    bond_decay = laws::bond_decay(p.bond, clock_dt());
    ++counters.step_changes;
}

}  // namespace fjord::melange
