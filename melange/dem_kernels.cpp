// The DEM's hot loops: contact search and forces, the element pass.
#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "melange/dem_impl.hpp"

namespace fjord::melange {

std::pair<std::size_t, std::size_t> thread_share(std::size_t count, int t, int threads) {
    const std::size_t chunk = ((count + threads - 1) / threads + 7) / 8 * 8;
    const std::size_t b = std::min(count, chunk * t);
    return {b, std::min(count, b + chunk)};
}

std::pair<std::size_t, std::size_t> index_range(const AlignedVector<std::uint32_t>& first_index, std::size_t begin,
                                                std::size_t end) {
    const auto lo = std::lower_bound(first_index.begin(), first_index.end(), begin) - first_index.begin();
    const auto hi = std::lower_bound(first_index.begin(), first_index.end(), end) - first_index.begin();
    return {static_cast<std::size_t>(lo), static_cast<std::size_t>(hi)};
}

void Melange::Impl::rebuild() {
    rebuild_list();
    if (p.sea_ice.refreeze_on_rebuild) refreeze();
}

void Melange::Impl::rebuild_list() {
    pairs = build_pair_list(e, {p.skin_m, p.cell_size_m}, pairs);
    index_pairs();
    moved_m = 0.0;
    ++counters.rebuilds;
}

void Melange::Impl::index_pairs() {
    contact_list.assign(pairs.size(), 0);
    // Thread t evaluates the pairs whose first element it owns (pairs are
    // sorted by i), so with elements ordered along the fjord its force
    // writes stay in its own stretch.
    pair_ranges.resize(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) {
        const auto [eb, ee] = thread_share(e.size(), t, threads);
        pair_ranges[static_cast<std::size_t>(t)] = index_range(pairs.i, eb, ee);
    }
    counters.pairs = pairs.size();
}

void Melange::Impl::derive_drag() {
    drag_kg_m.resize(e.size());
    drag_torque_kg_m2.resize(e.size());
    contact_inv_mass_per_kg.resize(e.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
        const bool free = e.inv_mass_per_kg[i] != 0.0;
        contact_inv_mass_per_kg[i] =
            laws::contact_inverse_mass_per_kg(free, e.kind[i] != Kind::wall, e.mass_kg[i], p.contact);
        drag_kg_m[i] = free ? laws::drag_coefficient_kg_m(p.drag, e.radius_m[i], e.thickness_m[i]) : 0.0;
        drag_torque_kg_m2[i] = free ? -laws::drag_torque_N_m(p.drag, e.radius_m[i], e.thickness_m[i], 1.0) : 0.0;
    }
}

// The hot loops below are kept out of line and marked `ivdep`: their arrays
// never alias, but GCC would need more run-time alias checks than it allows
// (vect-max-version-for-alias-checks) and so would not vectorise them.

// Lists the pairs of [b, end) in contact (and ends the history of the
// others), branch-free. Kept scalar: with six gathers per pair, vector
// gathers are slower here.
[[gnu::noinline, gnu::optimize("no-tree-vectorize")]] std::size_t Melange::Impl::find_contacts(std::size_t b,
                                                                                                std::size_t end) {
    const double* x = e.x_m.data();
    const double* y = e.y_m.data();
    const double* r = e.radius_m.data();
    const std::uint32_t* I = pairs.i.data();
    const std::uint32_t* J = pairs.j.data();
    double* xi = pairs.tangential_m.data();
    std::uint32_t* active = contact_list.data();
    std::size_t n = b;
    for (std::size_t k = b; k < end; ++k) {
        const double dx = x[J[k]] - x[I[k]], dy = y[J[k]] - y[I[k]];
        const double rs = r[I[k]] + r[J[k]];
        const bool t = dx * dx + dy * dy < rs * rs;
        xi[k] = t ? xi[k] : 0.0;  // apart: the contact history ends
        active[n] = static_cast<std::uint32_t>(k);
        n += t;
    }
    return n - b;
}

// Contact forces of the pairs [b, end) added into fx, fy, tq; returns the contacts.
[[gnu::noinline]] std::size_t Melange::Impl::pair_forces(std::size_t b, std::size_t end, double* fx, double* fy,
                                                         double* tq) {
    const std::size_t contacts = find_contacts(b, end);
    const double* x = e.x_m.data();
    const double* y = e.y_m.data();
    const double* r = e.radius_m.data();
    const double* vx = e.vx_m_s.data();
    const double* vy = e.vy_m_s.data();
    const double* w = e.omega_rad_s.data();
    const double* th = e.thickness_m.data();
    const double* cim = contact_inv_mass_per_kg.data();
    const std::uint32_t* I = pairs.i.data();
    const std::uint32_t* J = pairs.j.data();
    const std::uint32_t* active = contact_list.data();
    double* xi = pairs.tangential_m.data();
    const laws::ContactParams& c = p.contact;
    for (std::size_t a = b; a < b + contacts; ++a) {
        const std::size_t k = active[a];
        const std::uint32_t i = I[k], j = J[k];
        const double dx = x[j] - x[i], dy = y[j] - y[i];
        const double rs = r[i] + r[j];
        const double d = std::sqrt(dx * dx + dy * dy);
        const double nx = dx / d, ny = dy / d;  // normal from i to j; tangent (-ny, nx)
        const double overlap = rs - d;
        const double scale = laws::contact_scale_m(overlap, r[i] * r[j] / rs, std::min(th[i], th[j]));
        const double m_eff = laws::reduced_mass_kg(cim[i], cim[j]);
        const laws::LeverArms arm = laws::lever_arms(d, r[i], r[j]);  // to the middle of the overlap
        const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
        const double vn = dvx * nx + dvy * ny;
        const double vt = dvy * nx - dvx * ny - (w[i] * arm.i_m + w[j] * arm.j_m);
        const double fn = laws::normal_force_N(c, overlap, scale, m_eff, vn);
        const laws::TangentialForce ft = laws::tangential_force(c, scale, m_eff, fn, xi[k] + vt * dt, vt);
        xi[k] = ft.displacement_m;
        const double fxi = -fn * nx - ft.force_N * ny;  // force on i
        const double fyi = -fn * ny + ft.force_N * nx;
        fx[i] += fxi;
        fy[i] += fyi;
        fx[j] -= fxi;
        fy[j] -= fyi;
        tq[i] += arm.i_m * ft.force_N;
        tq[j] += arm.j_m * ft.force_N;
    }
    return contacts;
}

std::size_t Melange::Impl::thread_forces(int tid, double sea_ice_thickness_m) {
    const std::size_t t = static_cast<std::size_t>(tid);
    double* fx = e.fx_N.data();
    double* fy = e.fy_N.data();
    double* tq = e.torque_N_m.data();
    if (tid > 0) {
        fx = buffers[t - 1].fx.data();
        fy = buffers[t - 1].fy.data();
        tq = buffers[t - 1].tq.data();
    }
    const std::size_t contacts = pair_forces(pair_ranges[t].first, pair_ranges[t].second, fx, fy, tq);
    if (sea_ice_thickness_m > 0.0) bond_forces(bond_ranges[t].first, bond_ranges[t].second, fx, fy, tq, slots[t].broken);
    return contacts;
}

// One pass over the elements [b, end), which finishes one step and starts
// the next: with `gather`, the force is completed (other threads' buffers,
// cleared on the way, plus drag at the current velocity); then
//   v += kick F/m,  x += dt v   (prescribed elements: 1/m = 0, set velocity)
// and the force arrays are cleared for the coming pair pass. Returns the
// largest v^2 as the bits of the double: for non-negative doubles the bit
// patterns order like the values (a NaN sorts above all), and an integer
// max vectorises where a floating-point one does not.
[[gnu::noinline]] std::int64_t Melange::Impl::kick_drift(std::size_t b, std::size_t end, double kick, bool gather) {
    double* x = e.x_m.data();
    double* y = e.y_m.data();
    double* a = e.angle_rad.data();
    double* vx = e.vx_m_s.data();
    double* vy = e.vy_m_s.data();
    double* w = e.omega_rad_s.data();
    double* fx = e.fx_N.data();
    double* fy = e.fy_N.data();
    double* tq = e.torque_N_m.data();
    const double* im = e.inv_mass_per_kg.data();
    const double* ii = e.inv_inertia_per_kg_m2.data();
    const double* cd = drag_kg_m.data();
    const double* ct = drag_torque_kg_m2.data();
    if (gather) {
        for (ForceBuffer& buf : buffers) {
            double* bx = buf.fx.data();
            double* by = buf.fy.data();
            double* bt = buf.tq.data();
#pragma GCC ivdep
            for (std::size_t i = b; i < end; ++i) {
                fx[i] += bx[i];
                fy[i] += by[i];
                tq[i] += bt[i];
                bx[i] = by[i] = bt[i] = 0.0;
            }
        }
    }
    const double drag_on = gather ? 1.0 : 0.0;
    const double ux = p.drag.current_x_m_s, uy = p.drag.current_y_m_s, step = dt;
    std::int64_t vmax2 = 0;
#pragma GCC ivdep
    for (std::size_t i = b; i < end; ++i) {
        const laws::Force2 drag = laws::quadratic_drag(drag_on * cd[i], ux - vx[i], uy - vy[i]);
        const double f_x = fx[i] + drag.x_N, f_y = fy[i] + drag.y_N, t_z = tq[i] - drag_on * ct[i] * w[i];
        vx[i] += kick * f_x * im[i];
        vy[i] += kick * f_y * im[i];
        w[i] += kick * t_z * ii[i];
        x[i] += step * vx[i];
        y[i] += step * vy[i];
        a[i] += step * w[i];
        fx[i] = fy[i] = tq[i] = 0.0;
        vmax2 = std::max(vmax2, std::bit_cast<std::int64_t>(vx[i] * vx[i] + vy[i] * vy[i]));
    }
    return vmax2;
}

// Completes the forces of [b, end) (buffers and drag) without moving anything.
void Melange::Impl::gather_forces(std::size_t b, std::size_t end) {
    for (ForceBuffer& buf : buffers)
        for (std::size_t i = b; i < end; ++i) {
            e.fx_N[i] += buf.fx[i];
            e.fy_N[i] += buf.fy[i];
            e.torque_N_m[i] += buf.tq[i];
            buf.fx[i] = buf.fy[i] = buf.tq[i] = 0.0;
        }
    for (std::size_t i = b; i < end; ++i) {
        const laws::Force2 drag = laws::quadratic_drag(drag_kg_m[i], p.drag.current_x_m_s - e.vx_m_s[i],
                                                       p.drag.current_y_m_s - e.vy_m_s[i]);
        e.fx_N[i] += drag.x_N;
        e.fy_N[i] += drag.y_N;
        e.torque_N_m[i] -= drag_torque_kg_m2[i] * e.omega_rad_s[i];
    }
}

void Melange::Impl::kick(std::size_t b, std::size_t end, double kick) {
    for (std::size_t i = b; i < end; ++i) {
        e.vx_m_s[i] += kick * e.fx_N[i] * e.inv_mass_per_kg[i];
        e.vy_m_s[i] += kick * e.fy_N[i] * e.inv_mass_per_kg[i];
        e.omega_rad_s[i] += kick * e.torque_N_m[i] * e.inv_inertia_per_kg_m2[i];
    }
}

}  // namespace fjord::melange
