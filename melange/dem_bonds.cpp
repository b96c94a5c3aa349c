// Sea-ice bonds in the DEM: the bond loop, breaking, refreezing.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "melange/dem_impl.hpp"
#include "melange/neighbour.hpp"

namespace fjord::melange {

// Loads and forces of the bonds [b, end) (MODEL.md §1 "Sea-ice bonds"; the law
// is laws/bond.hpp), added into fx, fy, tq. A bond that breaks is counted by
// mode and acts no more; remove_broken_bonds() drops it after the step loop.
// Two passes: the first (bond_loads) advances every bond on its own and
// computes what it applies, with no writes to shared accumulators, so
// iterations overlap freely; the second scatters the forces.
void Melange::Impl::bond_forces(std::size_t b, std::size_t end, double* fx, double* fy, double* tq,
                                BondCounters& broken) {
    if (p.bond.damping_model == laws::BondDamping::kelvin_voigt)
        bond_loads<true>(b, end, broken);
    else
        bond_loads<false>(b, end, broken);
    const std::uint32_t* I = bonds.i.data();
    const std::uint32_t* J = bonds.j.data();
    const double* fxs = bond_fx_N.data();
    const double* fys = bond_fy_N.data();
    const double* tis = bond_torque_i_N_m.data();
    const double* tjs = bond_torque_j_N_m.data();
    // The list is sorted by i, so an element's bonds as i come in one run:
    // their sum is kept in registers and added once. Adding each bond into
    // fx[i] in turn would chain every addition on the last one's store.
    // (j > i, so the j writes never touch the element being summed.)
    std::size_t k = b;
    while (k < end) {
        const std::uint32_t i = I[k];
        double sx = 0.0, sy = 0.0, st = 0.0;
        for (; k < end && I[k] == i; ++k) {
            const std::uint32_t j = J[k];
            sx += fxs[k];
            sy += fys[k];
            st += tis[k];
            fx[j] -= fxs[k];
            fy[j] -= fys[k];
            tq[j] += tjs[k];
        }
        fx[i] += sx;
        fy[i] += sy;
        tq[i] += st;
    }
}

// Advances the loads of bonds [b, end) by one step, breaks those past their
// strength (their loads are held at 0 from then on, so they act no more; a
// broken bond is not counted twice) and stores what each bond applies for
// the force pass: its force on i (j takes the opposite) and its torques on
// i and j, the shear force acting at the lever arms (laws/lever.hpp).
// Branch-free and on plain double arrays, so that it vectorises: its square
// root and division dominate otherwise. Under maxwell the dashpots are 0 and
// their three arrays are not read (the pass is bound by what it loads).
template <bool dashpots>
[[gnu::noinline]] void Melange::Impl::bond_loads(std::size_t b, std::size_t end, BondCounters& broken) {
    const double* x = e.x_m.data();
    const double* y = e.y_m.data();
    const double* vx = e.vx_m_s.data();
    const double* vy = e.vy_m_s.data();
    const double* w = e.omega_rad_s.data();
    const std::uint32_t* I = bonds.i.data();
    const std::uint32_t* J = bonds.j.data();
    double* fn = bonds.normal_N.data();
    double* fs = bonds.shear_N.data();
    double* mz = bonds.moment_N_m.data();
    double* fxs = bond_fx_N.data();
    double* fys = bond_fy_N.data();
    double* tis = bond_torque_i_N_m.data();
    double* tjs = bond_torque_j_N_m.data();
    double* alive = bond_alive.data();
    const double* kn = bond_k.normal_N_m.data();
    const double* ks = bond_k.shear_N_m.data();
    const double* kb = bond_k.bending_N_m.data();
    const double* ia = bond_k.inv_area_per_m2.data();
    const double* fib = bond_k.fibre_per_m3.data();
    const double* ri = bond_k.radius_i_m.data();
    const double* rj = bond_k.radius_j_m.data();
    const double* cn = bond_k.dashpot_normal_N_s_m.data();
    const double* cs = bond_k.dashpot_shear_N_s_m.data();
    const double* cb = bond_k.dashpot_bending_N_m_s.data();
    const laws::BondParams bp = p.bond;  // a local copy: the stores below cannot alias it
    const double decay = bond_decay, step = dt;
    // Integer counts: a floating-point sum would not vectorise without reassociation.
    std::int64_t tension = 0, compression = 0, shear = 0;
#pragma GCC ivdep
    for (std::size_t k = b; k < end; ++k) {
        const std::uint32_t i = I[k], j = J[k];
        const double dx = x[j] - x[i], dy = y[j] - y[i];
        const double d = std::sqrt(dx * dx + dy * dy);
        const double inv_d = 1.0 / d;
        const double nx = dx * inv_d, ny = dy * inv_d;  // normal from i to j; tangent (-ny, nx)
        const laws::LeverArms lever = laws::lever_arms(d, ri[k], rj[k]);
        const double dvx = vx[j] - vx[i], dvy = vy[j] - vy[i];
        const double vn = dvx * nx + dvy * ny;
        const double vs = laws::bond_shear_speed_m_s(dvy * nx - dvx * ny, w[i], w[j], lever);
        const double spin = w[i] - w[j];
        const laws::BondStiffness stiff{kn[k], ks[k], kb[k], ia[k], fib[k]};
        const laws::BondLoad load = laws::bond_increment(stiff, {fn[k], fs[k], mz[k]}, vn, vs, spin, step, decay);
        const laws::BondFailure fail = laws::bond_failure(bp, laws::bond_stress(stiff, load));
        const double was = alive[k];
        const double now = was * (1.0 - fail.tension - fail.compression - fail.shear);
        tension += static_cast<std::int64_t>(was * fail.tension);
        compression += static_cast<std::int64_t>(was * fail.compression);
        shear += static_cast<std::int64_t>(was * fail.shear);
        alive[k] = now;
        fn[k] = now * load.normal_N;
        fs[k] = now * load.shear_N;
        mz[k] = now * load.moment_N_m;
        laws::BondLoad act = load;
        if constexpr (dashpots) act = laws::bond_acting_load({cn[k], cs[k], cb[k]}, load, vn, vs, spin);
        // On i: compression pushes it away from j, shear drags it along j's motion.
        fxs[k] = now * (-act.normal_N * nx + act.shear_N * ny);
        fys[k] = now * (-act.normal_N * ny - act.shear_N * nx);
        tis[k] = now * (-lever.i_m * act.shear_N + act.moment_N_m);
        tjs[k] = now * (-lever.j_m * act.shear_N - act.moment_N_m);
    }
    broken.broken_tension += static_cast<std::uint64_t>(tension);
    broken.broken_compression += static_cast<std::uint64_t>(compression);
    broken.broken_shear += static_cast<std::uint64_t>(shear);
}

// Each thread evaluates the bonds whose first element it owns, as for the
// contact pairs. An equal share of the bond list would balance the threads
// better, but its boundaries move whenever broken bonds are dropped from the
// list, and with them the order in which forces are summed: the result
// would then depend on when the list is compacted (at the end of each
// advance, so on the output cadence). Owned by element, a bond always goes
// to the same thread, and a broken bond adds exact zeros until it is dropped.
void Melange::Impl::assign_bond_ranges() {
    bond_alive.assign(bonds.size(), 1.0);
    derive_bond_stiffness();
    bond_ranges.resize(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) {
        const auto [eb, ee] = thread_share(e.size(), t, threads);
        bond_ranges[static_cast<std::size_t>(t)] = index_range(bonds.i, eb, ee);
    }
}

void Melange::Impl::derive_bond_stiffness() {
    bond_decay = laws::bond_decay(p.bond, clock_dt());
    for (auto* a : {&bond_fx_N, &bond_fy_N, &bond_torque_i_N_m, &bond_torque_j_N_m}) a->resize(bonds.size());
    bond_k.resize(bonds.size());
    derive_bond_stiffness(0, bonds.size(), sea_ice_m);
}

// The dashpots' shear mode takes the lever arms of touching disks (the
// radii), not those of the current gap (r + g/2): so the coefficients depend
// on nothing that moves, and a run's result not on when they were derived
// (after each advance(), on a restart), which keeps splitting a run into
// calls and continuing it from a state file exact. With a gap, the shear
// dashpot is then a little above the aimed-for zeta: by 5 % for a 90 m and a
// 30 m iceberg 5 m apart, by 35 % for 10 m icebergs 10 m apart (the smallest
// icebergs at the default largest gap).
void Melange::Impl::derive_bond_stiffness(std::size_t b, std::size_t end, double thickness_m) {
    for (std::size_t k = b; k < end; ++k) {
        const std::uint32_t i = bonds.i[k], j = bonds.j[k];
        const double ri = e.radius_m[i], rj = e.radius_m[j];
        const laws::BondStiffness s = laws::bond_stiffness(p.bond, laws::bond_geometry(p.bond, ri, rj, thickness_m));
        bond_k.normal_N_m[k] = s.normal_N_m;
        bond_k.shear_N_m[k] = s.shear_N_m;
        bond_k.bending_N_m[k] = s.bending_N_m;
        bond_k.inv_area_per_m2[k] = s.inv_area_per_m2;
        bond_k.fibre_per_m3[k] = s.fibre_per_m3;
        bond_k.radius_i_m[k] = ri;
        bond_k.radius_j_m[k] = rj;
        const laws::BondDashpot c = laws::bond_dashpot(
            p.bond, s,
            {e.inv_mass_per_kg[i], e.inv_inertia_per_kg_m2[i], e.inv_mass_per_kg[j], e.inv_inertia_per_kg_m2[j]},
            laws::lever_arms(ri + rj, ri, rj));
        bond_k.dashpot_normal_N_s_m[k] = c.normal_N_s_m;
        bond_k.dashpot_shear_N_s_m[k] = c.shear_N_s_m;
        bond_k.dashpot_bending_N_m_s[k] = c.bending_N_m_s;
    }
}

void Melange::Impl::remove_broken_bonds() {
    for (ThreadSlot& s : slots) {
        bond_counters.broken_tension += s.broken.broken_tension;
        bond_counters.broken_compression += s.broken.broken_compression;
        bond_counters.broken_shear += s.broken.broken_shear;
        s.broken = {};
    }
    std::size_t kept = 0;
    for (std::size_t k = 0; k < bonds.size(); ++k) {
        if (bond_alive[k] == 0.0) continue;
        bonds.i[kept] = bonds.i[k];
        bonds.j[kept] = bonds.j[k];
        bonds.normal_N[kept] = bonds.normal_N[k];
        bonds.shear_N[kept] = bonds.shear_N[k];
        bonds.moment_N_m[kept] = bonds.moment_N_m[k];
        ++kept;
    }
    bonds.i.resize(kept);
    bonds.j.resize(kept);
    bonds.normal_N.resize(kept);
    bonds.shear_N.resize(kept);
    bonds.moment_N_m.resize(kept);
    assign_bond_ranges();
}

namespace {

// Who may freeze together (MODEL.md §1): icebergs always; an iceberg and a
// wall only with landfast ice; never terminus or calving elements.
bool may_bond(Kind a, Kind b, bool landfast) {
    if (a == Kind::iceberg && b == Kind::iceberg) return true;
    return landfast && ((a == Kind::iceberg && b == Kind::wall) || (a == Kind::wall && b == Kind::iceberg));
}

std::uint64_t key(std::uint32_t i, std::uint32_t j) { return std::uint64_t{i} << 32 | j; }

}  // namespace

// Bonds every pair that may freeze together, has no bond and whose gap is at
// most max_gap; returns how many were made. Keeps the list sorted by (i, j).
std::size_t Melange::Impl::refreeze() {
    remove_broken_bonds();
    if (sea_ice_m <= 0.0) return 0;
    const PairList near = build_pair_list(e, {p.sea_ice.max_gap_m, p.cell_size_m}, {});
    BondList merged;
    std::size_t old = 0, formed = 0;
    auto take_old = [&] {
        merged.add(bonds.i[old], bonds.j[old]);
        merged.normal_N.back() = bonds.normal_N[old];
        merged.shear_N.back() = bonds.shear_N[old];
        merged.moment_N_m.back() = bonds.moment_N_m[old];
        ++old;
    };
    for (std::size_t k = 0; k < near.size(); ++k) {
        const std::uint64_t kk = key(near.i[k], near.j[k]);
        while (old < bonds.size() && key(bonds.i[old], bonds.j[old]) < kk) take_old();
        if (old < bonds.size() && key(bonds.i[old], bonds.j[old]) == kk) {
            take_old();
            continue;
        }
        if (!may_bond(e.kind[near.i[k]], e.kind[near.j[k]], p.sea_ice.landfast)) continue;
        merged.add(near.i[k], near.j[k]);
        ++formed;
    }
    while (old < bonds.size()) take_old();
    bonds = std::move(merged);
    bond_counters.formed += formed;
    assign_bond_ranges();
    return formed;
}

}  // namespace fjord::melange
