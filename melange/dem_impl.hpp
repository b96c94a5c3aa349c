#pragma once
// Internal state of the DEM facade (dem.hpp), shared by dem.cpp (facade and
// time loop), dem_kernels.cpp (contacts and the element pass) and
// dem_bonds.cpp (sea-ice bonds). Not part of the library's interface.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "melange/dem.hpp"

namespace fjord::melange {

// Force accumulator of threads 1..T-1 over all elements (thread 0 adds into
// the elements' own force arrays); separate allocations, so threads never
// write to the same cache line except at their stretch's ends.
struct ForceBuffer {
    AlignedVector<double> fx, fy, tq;
    explicit ForceBuffer(std::size_t n) : fx(n, 0.0), fy(n, 0.0), tq(n, 0.0) {}
};

struct alignas(64) ThreadSlot {
    std::int64_t max_speed2_bits = 0;  // largest v^2 of the thread's elements, as bits (see kick_drift)
    std::size_t contacts = 0;
    double terminus_fx_N = 0.0;        // this thread's share of the force on the terminus elements
    BondCounters broken;               // bonds this thread broke since the last compaction
};

// [begin, end) of `count` items for thread t of T, boundaries on multiples of
// 8 (one cache line of doubles).
std::pair<std::size_t, std::size_t> thread_share(std::size_t count, int t, int threads);

// [first, last) of the entries of a list sorted by `first_index` whose first
// index lies in [begin, end).
std::pair<std::size_t, std::size_t> index_range(const AlignedVector<std::uint32_t>& first_index, std::size_t begin,
                                                std::size_t end);

struct Melange::Impl {
    Elements e;
    DemParams p;
    StepLimit limit;
    // The step grows only when the limit exceeds it by this factor, so that
    // small fluctuations of the limit do not change it at every list build.
    static constexpr double step_growth = 1.25;
    // The limit covers bonds up to this much thicker ice than now; followed
    // ice that grows past it (or thins below 1/(1 + margin)^2 of it) asks
    // for a new derivation.
    static constexpr double sea_ice_margin = 0.1;
    double limit_thickness_m = 0;
    // The step of run()'s loop at whose end the loop stops so that advance()
    // can re-derive dt (asked for at a list build or by followed ice; the
    // first request wins).
    static constexpr std::size_t no_check = static_cast<std::size_t>(-1);
    std::atomic<std::size_t> step_check_at{no_check};
    void request_step_check(std::size_t step) {
        std::size_t none = no_check;
        step_check_at.compare_exchange_strong(none, step);
    }
    int threads = 1;
    double dt = 0, time = 0;
    // Quasi-static time scaling (Melange::set_time_scale): each step of dt
    // advances the scene's clock, and so its slow forcing, by time_scale dt.
    double time_scale = 1.0;
    double clock_dt() const { return time_scale * dt; }
    double terminus_velocity_m_s = 0;  // in the scene's clock (set_terminus_velocity)
    // The time grid: time = grid_origin_s + grid_steps clock_dt(), so where
    // advance_to stops never changes which times the steps fall on. A new
    // dt starts a new grid at the current time.
    double grid_origin_s = 0;
    std::uint64_t grid_steps = 0;
    ChannelParams channel;
    double terminus_width_m = 0;
    double next_refreeze_s = 0;
    ElementId next_id = 0;
    AlignedVector<std::uint32_t> terminus_index;  // elements of kind terminus (the force on them is the buttressing)
    double terminus_fx_sum_N = 0;                 // sum over the steps of one run() of their along-fjord force
    double terminus_impulse_N_s = 0, interval_s = 0;  // over advance_to's interval: sum of force x dt, and of dt
    // Sea ice that varies continuously: evaluated at every step (thread 0),
    // the bonds' stiffness re-derived by each thread for its own bonds.
    std::function<double(double)> sea_ice_of_time;
    double sea_ice_next_m = 0;
    bool sea_ice_changes = false;
    double moved_m = 0;  // bound on any element's displacement since the last list build
    // Velocities at the last half step, before advance() synchronised them:
    // the next advance() resumes from them, so splitting a run into calls
    // changes no bit of it. Invalid once the elements may have been edited.
    AlignedVector<double> half_vx, half_vy, half_w;
    bool half_step_valid = false;
    PairList pairs;
    AlignedVector<std::uint32_t> contact_list;  // pairs in contact, listed within each thread's pair range
    // Drag coefficients per element (0 for prescribed elements): derived
    // from radius, thickness and the drag law, so the hot loop is branch-free.
    AlignedVector<double> drag_kg_m, drag_torque_kg_m2;
    // Inverse masses in the contact law's reduced mass (laws/contact.hpp:
    // prescribed elements count with their own mass with two-body masses).
    AlignedVector<double> contact_inv_mass_per_kg;
    std::vector<ForceBuffer> buffers;  // threads 1..T-1
    // Each thread evaluates the pairs and bonds whose first element it owns.
    std::vector<std::pair<std::size_t, std::size_t>> pair_ranges, bond_ranges;
    std::vector<ThreadSlot> slots;
    DemCounters counters;

    BondList bonds;
    AlignedVector<double> bond_alive;  // 1 intact, 0 broken (removed after advance())
    double sea_ice_m = 0;                     // bond thickness now
    // laws::BondStiffness and laws::BondDashpot per bond as arrays, derived
    // from radii, thickness, masses and the law (derive_bond_stiffness).
    struct {
        AlignedVector<double> normal_N_m, shear_N_m, bending_N_m, inv_area_per_m2, fibre_per_m3;
        AlignedVector<double> radius_i_m, radius_j_m;  // the two radii, read in order rather than gathered
        // kelvin_voigt dashpots (0 under maxwell); the stable step is to read them under these names
        AlignedVector<double> dashpot_normal_N_s_m, dashpot_shear_N_s_m, dashpot_bending_N_m_s;
        void resize(std::size_t n) {
            for (auto* a : {&normal_N_m, &shear_N_m, &bending_N_m, &inv_area_per_m2, &fibre_per_m3, &radius_i_m,
                            &radius_j_m, &dashpot_normal_N_s_m, &dashpot_shear_N_s_m, &dashpot_bending_N_m_s})
                a->resize(n);
        }
    } bond_k;
    double bond_decay = 1.0;            // load decay factor over one step
    // What each bond applies this step (bond_loads -> bond_forces): its force
    // on i (j takes the opposite) and its torques on i and on j.
    AlignedVector<double> bond_fx_N, bond_fy_N, bond_torque_i_N_m, bond_torque_j_N_m;
    BondCounters bond_counters;

    // dem_kernels.cpp
    void rebuild();       // the list, then refreeze if continuous (in the time loop)
    void rebuild_list();  // the list only
    void index_pairs();   // the contact list and thread ranges of the pairs as they are
    void derive_drag();
    std::size_t find_contacts(std::size_t b, std::size_t end);
    std::size_t pair_forces(std::size_t b, std::size_t end, double* fx, double* fy, double* tq);
    std::size_t thread_forces(int tid, double sea_ice_thickness_m);  // contacts and bonds of thread tid's share
    std::int64_t kick_drift(std::size_t b, std::size_t end, double kick, bool gather);
    void gather_forces(std::size_t b, std::size_t end);
    void kick(std::size_t b, std::size_t end, double kick);
    // dem_bonds.cpp
    void bond_forces(std::size_t b, std::size_t end, double* fx, double* fy, double* tq, BondCounters& broken);
    template <bool dashpots>  // kelvin_voigt: read and apply the dashpot coefficients
    void bond_loads(std::size_t b, std::size_t end, BondCounters& broken);
    std::size_t refreeze();
    void remove_broken_bonds();
    void assign_bond_ranges();  // after the bond list changed: ranges, flags, derived stiffness
    void derive_bond_stiffness();
    void derive_bond_stiffness(std::size_t b, std::size_t end, double thickness_m);
    // dem_step.cpp
    void derive_limit();                       // limit for the current pairs, bonds and ice
    // The dt the limit asks for: below the limit always, grown to it only
    // with may_grow (regular checks, forcing); throws if a set dt_s exceeds it.
    double step_for_limit(bool may_grow) const;
    bool wants_new_step() const;               // step_for_limit(true) would change dt or throw
    void set_dt(double new_dt);                // a new dt starts a new time grid
    // dem.cpp
    std::size_t run(std::size_t steps);  // returns the steps done: fewer if a step check stopped the loop
    std::size_t advance_piece(std::size_t steps);  // run(), then breaks, blow-up check and the step check
    void evaluate_forces();
    void derive_scene();  // masses, drag, step, buffers, lists after the elements changed
    void check_blow_up();
    double free_kinetic_energy_J() const;
    std::string likely_cause() const;
    double start_s = 0;              // time at construction: a blow-up just after it points at the initial state
    double piece_energy_J = -1;      // free kinetic energy at the start of the current piece (-1: unknown)
};

}  // namespace fjord::melange
