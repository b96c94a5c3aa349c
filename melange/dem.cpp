#include "melange/dem.hpp"

#include <omp.h>
#include <xmmintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fjord/error.hpp"
#include "fjord/limits.hpp"
#include "melange/dem_impl.hpp"
#include "melange/diagnostics.hpp"

namespace fjord::melange {

// Velocity Verlet, kick-drift-kick, with the closing half kick of one step
// and the opening half kick of the next fused into one full kick. Per step:
//   elements (forces completed, kick, drift) | barrier | list check, pairs | barrier
// Threads own fixed stretches of elements and the pairs starting in them.
// The list is rebuilt when the displacement bound sum(max|v| dt) since the
// last build exceeds skin/2: then no pair can have come into contact unseen.
// Each step also adds the force on the terminus elements to the interval's
// sum (each thread its share), and, with sea ice that varies continuously,
// evaluates the thickness at the step's time (its bonds' stiffness then
// re-derived by each thread for its own bonds before the force pass).
// At each list build the stable step is derived anew; if it asks for a new
// dt (or followed ice left the thickness the step was derived for), the
// loop stops at the end of that step and returns the steps done.
std::size_t Melange::Impl::run(std::size_t steps) {
    const std::size_t n = e.size();
    const double half_skin = 0.5 * p.skin_m;
    step_check_at.store(no_check);
    std::size_t done = steps;
    // An exception must not leave an OpenMP region (std::terminate): the
    // list build, the one place in the loop that throws (a blown-up scene,
    // memory), stores it; every thread stops after the build's barrier and
    // it is rethrown once the region is over.
    std::exception_ptr failure;
#pragma omp parallel num_threads(threads)
    {
        const int tid = omp_get_thread_num();
        // Flush denormals to zero in the DEM threads: bond loads and speeds
        // decaying towards zero would otherwise become subnormal numbers,
        // which cost ~100 times a normal operation (values below 1e-308 N or
        // m/s mean nothing here). Restored when the step loop ends.
        const unsigned int csr = _mm_getcsr();
        _mm_setcsr(csr | 0x8040);  // FTZ | DAZ
        const auto [eb, ee] = thread_share(n, tid, threads);
        ThreadSlot& slot = slots[static_cast<std::size_t>(tid)];
        double moved = moved_m;  // every thread keeps the same copy
        // Resuming: the half-step velocities left by the last call make the
        // first kick a full one, exactly as if the loop had not stopped.
        const bool resume = half_step_valid;
        if (resume)
            for (std::size_t i = eb; i < ee; ++i) {
                e.vx_m_s[i] = half_vx[i];
                e.vy_m_s[i] = half_vy[i];
                e.omega_rad_s[i] = half_w[i];
            }
        for (std::size_t s = 0; s < steps; ++s) {
            slot.max_speed2_bits = kick_drift(eb, ee, (s == 0 && !resume ? 0.5 : 1.0) * dt, s > 0);
            if (tid == 0 && sea_ice_of_time) {
                sea_ice_next_m = sea_ice_of_time(grid_origin_s + static_cast<double>(grid_steps + s + 1) * clock_dt());
                sea_ice_changes = sea_ice_next_m != sea_ice_m;
                const double grown = limit_thickness_m, thinned = grown / ((1 + sea_ice_margin) * (1 + sea_ice_margin));
                if (sea_ice_next_m > grown || (sea_ice_next_m < thinned && bonds.size() > 0)) request_step_check(s);
            }
#pragma omp barrier
            std::int64_t vmax2 = 0;
            for (const ThreadSlot& o : slots) vmax2 = std::max(vmax2, o.max_speed2_bits);
            moved += std::sqrt(std::bit_cast<double>(vmax2)) * dt;
            if (!(moved <= half_skin)) {  // also when NaN: advance() reports the blow-up
#pragma omp single
                {
                    try {
                        rebuild();
                        derive_limit();
                        if (wants_new_step()) request_step_check(s);
                    } catch (...) {
                        failure = std::current_exception();
                    }
                }  // implicit barrier
                if (failure) break;
                moved = 0.0;
            }
            // (A refreeze at the list build may have changed the bonds.)
            const auto [bb, be] = bond_ranges[static_cast<std::size_t>(tid)];
            if (sea_ice_changes) derive_bond_stiffness(bb, be, sea_ice_next_m);
            slot.contacts = thread_forces(tid, sea_ice_changes ? sea_ice_next_m : sea_ice_m);
            double fx = 0.0;
            const double* f = tid == 0 ? e.fx_N.data() : buffers[static_cast<std::size_t>(tid) - 1].fx.data();
            for (const std::uint32_t i : terminus_index) fx += f[i];
            slot.terminus_fx_N = fx;
#pragma omp barrier
            // Requests of this step came before the barrier; one of the next
            // step (by thread 0) may come before a slow thread reads, but it
            // names the next step, so all threads stop at the same step.
            const bool stop = step_check_at.load(std::memory_order_relaxed) == s;
            if (tid == 0) {
                for (const ThreadSlot& o : slots) terminus_fx_sum_N += o.terminus_fx_N;
                if (sea_ice_changes) sea_ice_m = sea_ice_next_m;
                sea_ice_changes = false;
                if (stop) done = s + 1;
            }
            if (stop) break;
        }
        gather_forces(eb, ee);
        for (std::size_t i = eb; i < ee; ++i) {
            half_vx[i] = e.vx_m_s[i];
            half_vy[i] = e.vy_m_s[i];
            half_w[i] = e.omega_rad_s[i];
        }
        kick(eb, ee, 0.5 * dt);  // velocities synchronous with positions
        if (tid == 0) moved_m = moved;
        _mm_setcsr(csr);
    }
    if (failure) std::rethrow_exception(failure);
    half_step_valid = true;
    counters.steps += done;
    grid_steps += done;
    time = grid_origin_s + static_cast<double>(grid_steps) * clock_dt();
    counters.contacts = 0;
    for (const ThreadSlot& o : slots) counters.contacts += o.contacts;
    return done;
}


Melange::Melange(Elements elements, const DemParams& params, int threads, BondList bonds, double sea_ice_thickness_m)
    : m(std::make_unique<Impl>()) {
    MelangeState s;
    s.elements = std::move(elements);
    s.bonds = std::move(bonds);
    s.sea_ice_thickness_m = sea_ice_thickness_m;
    *this = Melange(std::move(s), params, threads, false);
}

Melange::Melange(MelangeState state, const DemParams& params, int threads, bool resume) : m(std::make_unique<Impl>()) {
    if (threads < 1) throw InputError("threads must be at least 1, got " + std::to_string(threads));
    Impl& s = *m;
    s.e = std::move(state.elements);
    s.p = params;
    s.threads = threads;
    s.time = s.grid_origin_s = s.start_s = state.time_s;
    s.bonds = std::move(state.bonds);
    sort_bonds(s.bonds);
    s.bond_counters = state.bond_counters;
    // A checkpoint's list is kept as it was (below); the first build carries its history.
    PairList saved_pairs;
    // (Thread ranges need the list sorted by its first index, as built.)
    if (resume && state.has_step_limit && std::is_sorted(state.contacts.i.begin(), state.contacts.i.end()))
        saved_pairs = state.contacts;
    const std::size_t state_pairs = state.contacts.size();
    s.pairs = std::move(state.contacts);
    s.channel = state.channel;
    s.terminus_width_m = state.terminus_width_m;
    s.next_refreeze_s = state.next_refreeze_s;
    s.next_id = state.next_id;
    for (const ElementId id : s.e.id) s.next_id = std::max(s.next_id, id + 1);
    s.slots.resize(static_cast<std::size_t>(threads));
    s.sea_ice_m = state.sea_ice_thickness_m;
    if (!(state.time_scale >= 1.0) || !std::isfinite(state.time_scale))
        throw InputError("the mélange state's time scale is " + std::to_string(state.time_scale) +
                         "; it must be finite and at least 1");
    s.time_scale = state.time_scale;
    // The terminus velocity in the scene's clock, until the run sets it.
    for (std::size_t i = 0; i < s.e.size(); ++i)
        if (s.e.kind[i] == Kind::terminus) {
            s.terminus_velocity_m_s = s.e.vx_m_s[i] / s.time_scale;
            break;
        }
    changed();
    // The step and grid it was on; the next regular check (list build)
    // falls where it would have and re-derives the step.
    if (resume && state.dt_s > 0.0) {
        if (s.p.dt_s == 0.0) s.set_dt(state.dt_s);
        if (s.dt == state.dt_s) {  // (a set dt_s: the same step, and its grid too)
            s.grid_origin_s = state.grid_origin_s;
            s.grid_steps = state.grid_steps;
            s.moved_m = state.moved_m;
        }
    }
    if (resume && state.has_step_limit && saved_pairs.size() == state_pairs) {
        s.pairs = std::move(saved_pairs);
        s.index_pairs();
        s.limit = state.step_limit;
        s.limit_thickness_m = state.limit_thickness_m;
        s.counters = state.counters;
    }
    if (resume && state.half_vx_m_s.size() == s.e.size()) {
        s.half_vx = std::move(state.half_vx_m_s);
        s.half_vy = std::move(state.half_vy_m_s);
        s.half_w = std::move(state.half_omega_rad_s);
        s.half_step_valid = true;
    }
    if (!resume) s.evaluate_forces();
}

Melange::~Melange() = default;
Melange::Melange(Melange&&) noexcept = default;
Melange& Melange::operator=(Melange&&) noexcept = default;

// Forces of the current state (contacts, bonds, drag), for the first half
// kick of a fresh start. They are the forces of the start positions: the
// contact histories and bond loads take no increment (v dt would be a step
// not taken, and loaded a pair kicked apart at the start as if it had
// already moved: 28 % more energy than the kick gave a bonded 10 m iceberg,
// tests/melange/test_hard_cases.cpp), nor decay. A restored state keeps its
// saved forces instead.
void Melange::Impl::evaluate_forces() {
    std::fill(e.fx_N.begin(), e.fx_N.end(), 0.0);
    std::fill(e.fy_N.begin(), e.fy_N.end(), 0.0);
    std::fill(e.torque_N_m.begin(), e.torque_N_m.end(), 0.0);
    const double step = dt, decay = bond_decay;
    dt = 0.0;
    bond_decay = 1.0;
    counters.contacts = pair_forces(0, pairs.size(), e.fx_N.data(), e.fy_N.data(), e.torque_N_m.data());
    if (sea_ice_m > 0.0)
        bond_forces(0, bonds.size(), e.fx_N.data(), e.fy_N.data(), e.torque_N_m.data(), slots[0].broken);
    dt = step;
    bond_decay = decay;
    gather_forces(0, e.size());
    remove_broken_bonds();
}

// After the elements changed (kinds, insertions, removals, sea ice):
// derived state, drag, force buffers, the neighbour list (contact history
// carried), the bonds' ranges and the stable step, which shrinks dt if it
// must but never grows it (that waits for the next regular check): a scene
// that changes where nothing happens (an iceberg inserted far away) leaves
// the rest of the run untouched.
void Melange::Impl::derive_scene() {
    e.update_derived();
    derive_drag();
    terminus_index.clear();
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.kind[i] == Kind::terminus) terminus_index.push_back(static_cast<std::uint32_t>(i));
    half_vx.resize(e.size());
    half_vy.resize(e.size());
    half_w.resize(e.size());
    buffers.assign(static_cast<std::size_t>(threads - 1), ForceBuffer(e.size()));
    // The list is rebuilt but the displacement bound carried on, so the
    // next regular rebuild (and step check) falls where it would have.
    const double moved = moved_m;
    rebuild_list();
    moved_m = moved;
    assign_bond_ranges();
    derive_limit();
    set_dt(step_for_limit(false));
}

void Melange::changed() {
    m->half_step_valid = false;  // velocities or kinds may have been edited
    m->derive_scene();
}

double Melange::Impl::free_kinetic_energy_J() const {
    double energy = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i)
        if (e.inv_mass_per_kg[i] > 0.0)
            energy += 0.5 * e.mass_kg[i] * (e.vx_m_s[i] * e.vx_m_s[i] + e.vy_m_s[i] * e.vy_m_s[i]);
    return energy;
}

// Where a blow-up most likely comes from, by when and at what step it happened.
std::string Melange::Impl::likely_cause() const {
    std::ostringstream o;
    if (time - start_s <= 100.0 * dt)
        o << "likely cause: the initial state, right after the start (overlapping elements: "
             "melange.initial.overlap_policy; or velocities given with it)";
    else if (p.dt_s > 0.0)
        o << "likely cause: the time step, melange.dt_s = " << p.dt_s << " s is set (the stable limit is "
          << limit.value_s << " s: " << limit.reason << "); set melange.dt_s = 0 or lower it";
    else
        o << "likely cause: the time step (dt = " << dt << " s, stable limit " << limit.value_s
          << " s; lower melange.dt_safety) or a parameter that makes forces too large for it (melange.contact.*, "
             "melange.sea_ice.* bond moduli and strengths, the speed of calving blocks)";
    return o.str();
}

// Non-finite state or a speed above the limit, a contact overlapping beyond
// a fraction of its smaller radius, an intact bond stretched past any
// plausible strain, or a jump of the free kinetic energy stop the run with
// a BlowUp naming the elements.
void Melange::Impl::check_blow_up() {
    const auto element = [&](std::size_t i) {
        std::ostringstream o;
        o << "element #" << i << " (id " << e.id[i] << ", " << kind_name(e.kind[i]) << ", r = " << e.radius_m[i]
          << " m, at x = " << e.x_m[i] << " m, y = " << e.y_m[i] << " m, moving at "
          << std::hypot(e.vx_m_s[i], e.vy_m_s[i]) << " m/s)";
        return o.str();
    };
    const auto fail = [&](const std::string& what, std::vector<std::size_t> idx) {
        std::vector<ElementId> ids;
        for (const std::size_t i : idx) ids.push_back(e.id[i]);
        throw BlowUp("numerical blow-up at t = " + std::to_string(time) + " s: " + what + ". " + likely_cause(), ids);
    };
    for (std::size_t i = 0; i < e.size(); ++i) {
        const double speed = std::hypot(e.vx_m_s[i], e.vy_m_s[i]);
        const bool finite = std::isfinite(e.x_m[i]) && std::isfinite(e.y_m[i]) && std::isfinite(speed) &&
                            std::isfinite(e.fx_N[i]) && std::isfinite(e.fy_N[i]) && std::isfinite(e.omega_rad_s[i]);
        if (!finite) fail(element(i) + " has a position, velocity or force that is not finite", {i});
        if (speed > p.speed_limit_m_s)
            fail(element(i) + " moves faster than melange.speed_limit_m_s = " + std::to_string(p.speed_limit_m_s) +
                     " m/s",
                 {i});
    }
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::size_t i = pairs.i[k], j = pairs.j[k];
        const double overlap = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[i] - e.x_m[j], e.y_m[i] - e.y_m[j]);
        const double r = std::min(e.radius_m[i], e.radius_m[j]);
        if (overlap > p.max_overlap_fraction * r)
            fail("the contact of " + element(i) + " and " + element(j) + " overlaps by " + std::to_string(overlap) +
                     " m, more than melange.max_overlap_fraction = " + std::to_string(p.max_overlap_fraction) +
                     " of the smaller radius",
                 {i, j});
    }
    // A bond's stretch since it formed is its stored tension over its stiffness (bond loads are incremental).
    for (std::size_t b = 0; b < bonds.size() && sea_ice_m > 0.0 && bond_k.normal_N_m.size() == bonds.size(); ++b) {
        const std::size_t i = bonds.i[b], j = bonds.j[b];
        const double stretch = bond_k.normal_N_m[b] > 0.0 ? -bonds.normal_N[b] / bond_k.normal_N_m[b] : 0.0;
        const double r = std::min(e.radius_m[i], e.radius_m[j]);
        if (!std::isfinite(bonds.normal_N[b]) || stretch > p.max_bond_stretch_fraction * r)
            fail("the sea-ice bond of " + element(i) + " and " + element(j) + " is intact and stretched by " +
                     std::to_string(stretch) + " m since it formed, more than melange.max_bond_stretch_fraction = " +
                     std::to_string(p.max_bond_stretch_fraction) + " of the smaller radius: no ice stretches that "
                     "far unbroken",
                 {i, j});
    }
    // The energy check, against what prescribed motion could give every free element.
    double fastest = 0.1, mass = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (e.inv_mass_per_kg[i] > 0.0)
            mass += e.mass_kg[i];
        else if (e.kind[i] != Kind::wall)
            fastest = std::max(fastest, std::hypot(e.vx_m_s[i], e.vy_m_s[i]));
    }
    const double energy = free_kinetic_energy_J(), floor = 0.5 * mass * fastest * fastest;
    if (piece_energy_J >= 0.0 && energy > p.energy_jump_factor * std::max(piece_energy_J, floor)) {
        std::size_t fastest_free = 0;
        double top = -1.0;
        for (std::size_t i = 0; i < e.size(); ++i)
            if (e.inv_mass_per_kg[i] > 0.0 && std::hypot(e.vx_m_s[i], e.vy_m_s[i]) > top) {
                top = std::hypot(e.vx_m_s[i], e.vy_m_s[i]);
                fastest_free = i;
            }
        std::ostringstream o;
        o << "the free elements' kinetic energy jumped from " << piece_energy_J << " J to " << energy
          << " J within " << dt << " s steps, more than melange.energy_jump_factor = " << p.energy_jump_factor
          << " times what prescribed motion gives; the fastest is " << element(fastest_free);
        fail(o.str(), {fastest_free});
    }
}

// Steps until `steps` are done or dt changes; returns the steps done.
std::size_t Melange::Impl::advance_piece(std::size_t steps) {
    piece_energy_J = free_kinetic_energy_J();
    const std::size_t done = run(steps);
    terminus_impulse_N_s += terminus_fx_sum_N * clock_dt();
    interval_s += static_cast<double>(done) * clock_dt();
    terminus_fx_sum_N = 0.0;
    remove_broken_bonds();
    check_blow_up();
    if (step_check_at.load() != no_check) {
        derive_limit();
        set_dt(step_for_limit(true));
    }
    return done;
}

void Melange::advance(std::size_t steps) {
    while (steps > 0) steps -= m->advance_piece(steps);
}

IntervalDiagnostics Melange::advance_to(double t_s) {
    Impl& s = *m;
    IntervalDiagnostics d;
    // The grid step nearest t. The limits (fjord/limits.hpp) keep it far
    // inside uint64; checked before the conversion all the same.
    const auto grid_step = [&](double t) {
        const double n = std::round((t - s.grid_origin_s) / s.clock_dt());
        if (!limits::within(n, limits::dem_steps))
            throw NumericalError("advance_to(" + std::to_string(t) + " s): " + limits::text(n) + " DEM steps of " +
                                 limits::text(s.dt) + " s; the limit is " + limits::text(limits::dem_steps));
        return static_cast<std::uint64_t>(std::max(0.0, n));
    };
    const bool interval_refreeze = !s.p.sea_ice.refreeze_on_rebuild;
    s.terminus_impulse_N_s = s.interval_s = 0.0;
    // The grid (and so the target step) changes when dt does: the target is
    // taken afresh after every piece.
    while (true) {
        const std::uint64_t target = grid_step(t_s);
        // The first grid step at or after the refreeze time (1e-9 of a step
        // forgives round-off in the time); one beyond the target (or never:
        // a huge interval) counts as target + 1.
        const double refreeze_at = interval_refreeze
                                       ? std::ceil((s.next_refreeze_s - s.grid_origin_s) / s.clock_dt() - 1e-9)
                                       : std::numeric_limits<double>::infinity();
        const std::uint64_t refreeze_step = refreeze_at > static_cast<double>(target)
                                                ? target + 1
                                                : static_cast<std::uint64_t>(std::max(0.0, refreeze_at));
        if (refreeze_step <= s.grid_steps) {
            s.refreeze();
            s.next_refreeze_s += s.p.sea_ice.refreeze_interval_s;
            s.derive_limit();
            s.set_dt(s.step_for_limit(true));
            continue;
        }
        if (s.grid_steps >= target) break;
        const std::uint64_t stop = std::min(target, refreeze_step);
        d.steps += s.advance_piece(static_cast<std::size_t>(stop - s.grid_steps));
    }
    d.terminus_width_m = s.terminus_width_m;
    d.mean_buttressing_force_N_m = s.interval_s > 0 ? -s.terminus_impulse_N_s / s.interval_s / s.terminus_width_m
                                                    : buttressing_force_N_m(s.e, s.terminus_width_m);
    d.bonds = s.bond_counters;
    return d;
}

double Melange::dt_s() const { return m->dt; }
double Melange::clock_step_s() const { return m->clock_dt(); }
double Melange::time_scale() const { return m->time_scale; }
double Melange::time_s() const { return m->time; }
const StepLimit& Melange::max_timestep() const { return m->limit; }
const Elements& Melange::elements() const { return m->e; }
Elements& Melange::elements() { return m->e; }
DemCounters Melange::counters() const { return m->counters; }
const BondList& Melange::bonds() const { return m->bonds; }
BondCounters Melange::bond_counters() const { return m->bond_counters; }
double Melange::sea_ice_thickness_m() const { return m->sea_ice_m; }
std::size_t Melange::refreeze() {
    const std::size_t formed = m->refreeze();
    m->derive_limit();
    m->set_dt(m->step_for_limit(true));
    return formed;
}
const ChannelParams& Melange::channel() const { return m->channel; }
double Melange::terminus_width_m() const { return m->terminus_width_m; }

void Melange::set_sea_ice_thickness(double h_m) {
    m->sea_ice_of_time = nullptr;
    // (Followed ice may already have reached 0 at the last step: its bonds go now.)
    if (h_m == m->sea_ice_m && (h_m > 0.0 || m->bonds.size() == 0)) return;
    m->sea_ice_m = h_m;
    if (h_m <= 0.0) m->bonds = {};  // the ice has gone: so have the bonds
    m->assign_bond_ranges();
    m->derive_limit();
    m->set_dt(m->step_for_limit(true));
}

void Melange::follow_sea_ice_thickness(std::function<double(double)> thickness_at) {
    m->sea_ice_of_time = std::move(thickness_at);
}

void Melange::set_terminus_velocity(double velocity_m_s) {
    Elements& e = m->e;
    m->terminus_velocity_m_s = velocity_m_s;
    const double v = velocity_m_s * m->time_scale;
    for (const std::uint32_t i : m->terminus_index) {
        e.vx_m_s[i] = m->half_vx[i] = v;
        e.vy_m_s[i] = m->half_vy[i] = 0.0;
    }
}

void Melange::set_terminus(double front_x_m, double velocity_m_s) {
    const double dx = front_x_m - terminus_x_m(m->e);
    if (std::isfinite(dx) && dx != 0.0) {
        for (const std::uint32_t i : m->terminus_index) m->e.x_m[i] += dx;
        m->moved_m += std::fabs(dx);
    }
    set_terminus_velocity(velocity_m_s);
}

// The forcing is slow, the mélange's response quasi-static: its velocities
// scale with the forcing's rate, so at a change of S the free icebergs'
// velocities (and those of the half step) scale by S_new / S_old, which
// keeps their speed in the scene's clock, and the terminus takes S_new times
// its velocity. Calving blocks keep theirs (the run loop holds S at 1 while
// a block moves). A new S starts a new time grid at the current time, like
// a new dt; the integrator goes on (dt is unchanged).
void Melange::set_time_scale(double scale, VelocityRescale rescale) {
    if (!(scale >= 1.0) || !std::isfinite(scale))
        throw std::invalid_argument("set_time_scale: the scale must be finite and at least 1, got " +
                                    std::to_string(scale));
    Impl& s = *m;
    if (scale == s.time_scale) return;
    const double ratio = rescale == VelocityRescale::quasi_static ? scale / s.time_scale : 1.0;
    Elements& e = s.e;
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (e.kind[i] != Kind::iceberg) continue;
        for (auto* v : {&e.vx_m_s, &e.vy_m_s, &e.omega_rad_s}) (*v)[i] *= ratio;
        for (auto* v : {&s.half_vx, &s.half_vy, &s.half_w}) (*v)[i] *= ratio;
    }
    s.time_scale = scale;
    s.grid_origin_s = s.time;
    s.grid_steps = 0;
    s.bond_decay = laws::bond_decay(s.p.bond, s.clock_dt());
    set_terminus_velocity(s.terminus_velocity_m_s);
}

std::size_t Melange::index_of(ElementId id) const {
    const auto& ids = m->e.id;
    return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
}

std::vector<ElementId> Melange::insert(const std::vector<NewElement>& elements) {
    Impl& s = *m;
    std::vector<ElementId> ids;
    for (const NewElement& n : elements) {
        const std::size_t i = s.e.add(n.x_m, n.y_m, n.radius_m, n.thickness_m, n.density_kg_m3, n.kind);
        s.e.vx_m_s[i] = n.vx_m_s;
        s.e.vy_m_s[i] = n.vy_m_s;
        s.e.id[i] = s.next_id++;
        ids.push_back(s.e.id[i]);
        // Its first kick resumes from its own velocity (no force yet).
        s.half_vx.push_back(n.vx_m_s);
        s.half_vy.push_back(n.vy_m_s);
        s.half_w.push_back(0.0);
    }
    s.derive_scene();
    return ids;
}

void Melange::remove(const std::vector<ElementId>& ids) {
    Impl& s = *m;
    const std::size_t n = s.e.size();
    constexpr std::uint32_t gone = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> new_index(n, 0);
    for (const ElementId id : ids) {
        const std::size_t i = index_of(id);
        if (i == n) throw std::invalid_argument("Melange::remove: no element with id " + std::to_string(id));
        new_index[i] = gone;
    }
    // Broken bonds go first, while the element arrays still match the bonds'
    // indices (dropping them re-derives every bond from its elements).
    s.remove_broken_bonds();
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (new_index[i] != gone) new_index[i] = next++;
    const auto keep = [&](auto& a) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (new_index[i] != gone) a[k++] = a[i];
        a.resize(k);
    };
    Elements& e = s.e;
    for (auto* a : {&e.x_m, &e.y_m, &e.vx_m_s, &e.vy_m_s, &e.angle_rad, &e.omega_rad_s, &e.radius_m, &e.thickness_m,
                    &e.density_kg_m3, &e.fx_N, &e.fy_N, &e.torque_N_m, &e.mass_kg, &e.inv_mass_per_kg,
                    &e.inv_inertia_per_kg_m2, &s.half_vx, &s.half_vy, &s.half_w})
        keep(*a);
    keep(e.kind);
    keep(e.id);
    // Bonds and contact pairs of the removed go; the others are re-indexed
    // (the order by (i, j) is kept: the renumbering is monotone).
    BondList bonds;
    for (std::size_t k = 0; k < s.bonds.size(); ++k) {
        const std::uint32_t i = new_index[s.bonds.i[k]], j = new_index[s.bonds.j[k]];
        if (i == gone || j == gone) continue;
        bonds.add(i, j);
        bonds.normal_N.back() = s.bonds.normal_N[k];
        bonds.shear_N.back() = s.bonds.shear_N[k];
        bonds.moment_N_m.back() = s.bonds.moment_N_m[k];
    }
    s.bonds = std::move(bonds);
    PairList pairs;
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
        const std::uint32_t i = new_index[s.pairs.i[k]], j = new_index[s.pairs.j[k]];
        if (i == gone || j == gone) continue;
        pairs.i.push_back(i);
        pairs.j.push_back(j);
        pairs.tangential_m.push_back(s.pairs.tangential_m[k]);
    }
    s.pairs = std::move(pairs);
    s.derive_scene();
}

MelangeState Melange::state() const {
    MelangeState s;
    s.elements = m->e;
    s.bonds = m->bonds;
    s.contacts = m->pairs;
    s.time_s = m->time;
    s.sea_ice_thickness_m = m->sea_ice_m;
    s.bond_counters = m->bond_counters;
    s.channel = m->channel;
    s.terminus_width_m = m->terminus_width_m;
    s.next_refreeze_s = m->next_refreeze_s;
    s.next_id = m->next_id;
    s.dt_s = m->dt;
    s.grid_origin_s = m->grid_origin_s;
    s.grid_steps = m->grid_steps;
    s.moved_m = m->moved_m;
    s.time_scale = m->time_scale;
    s.has_step_limit = true;
    s.step_limit = m->limit;
    s.limit_thickness_m = m->limit_thickness_m;
    s.counters = m->counters;
    if (m->half_step_valid) {
        s.half_vx_m_s = m->half_vx;
        s.half_vy_m_s = m->half_vy;
        s.half_omega_rad_s = m->half_w;
    }
    return s;
}
int Melange::threads() const { return m->threads; }

}  // namespace fjord::melange
