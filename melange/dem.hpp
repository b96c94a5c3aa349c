#pragma once
// The mélange DEM facade (ARCHITECTURE rule 6): advance_to, max_timestep,
// diagnostics, and the exchange interface of the coupling: set_terminus,
// insert and remove of icebergs by stable id.
// One step (MODEL.md §1 "Integration", velocity Verlet, kick-drift-kick):
//   v += dt/2 a;  x += dt v;  [rebuild the neighbour list if needed];
//   forces (contacts from the list + drag) -> a;  v += dt/2 a.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "fjord/error.hpp"
#include "fjord/timestep.hpp"
#include "melange/bonds.hpp"
#include "melange/elements.hpp"
#include "melange/laws/bond.hpp"
#include "melange/laws/contact.hpp"
#include "melange/laws/drag.hpp"
#include "melange/neighbour.hpp"
#include "melange/scene/channel.hpp"

namespace fjord::melange {

struct DemParams {
    laws::ContactParams contact;
    laws::BondParams bond;
    SeaIceParams sea_ice;
    laws::DragParams drag;
    double dt_s = 0.0;             // 0: the step follows the scene's stable step (below)
    double dt_safety = 0.5;        // fraction of the Verlet limit that counts as stable
    // A contact lasts pi/omega of its pair; the step resolves it by this many
    // steps (collision outcomes then change < 1 % between dt and dt/2).
    double steps_per_collision = 16.0;
    double skin_m = 1.0;           // neighbour-list skin; rebuilt when any element moved > skin/2
    double cell_size_m = 100.0;    // neighbour grid cell edge
    // An element faster than this means the run is blowing up (icebergs
    // drift at cm/s; a calving block moves at a few m/s): stop with a message.
    double speed_limit_m_s = 50.0;
    // The other blow-up checks, after every piece of steps: a contact whose
    // overlap exceeds this fraction of the smaller radius (disks of ice do
    // not interpenetrate that far: the contact law has failed);
    double max_overlap_fraction = 0.5;
    // an intact bond stretched since it formed (its stored tension over its
    // stiffness) by more than this fraction of the smaller radius (no sea
    // ice stretches to a strain of order one unbroken);
    double max_bond_stretch_fraction = 0.5;
    // the free elements' kinetic energy growing by more than this factor in
    // one piece, above the energy they would have at the fastest
    // prescribed speed (terminus, calving blocks) or 10 cm/s.
    double energy_jump_factor = 1e3;
};

// A numerical blow-up found by those checks: the message names the check,
// the elements (by id) and their interaction, the time and the likely cause;
// elements holds the ids involved, for a snapshot of them.
struct BlowUp : NumericalError {
    BlowUp(const std::string& what, std::vector<ElementId> ids) : NumericalError(what), elements(std::move(ids)) {}
    std::vector<ElementId> elements;
};

// The stable step of a scene (dem_step.cpp), per interaction: each contact
// and bond with its own two masses, its stiffness at its overlap plus the
// growth it can have before the next check, and its own damping, combined
// per element by the bound of laws/stability.hpp; the smallest element
// limit times the safety factor. Elements without bonds take no bond mode.
struct StepLimit : MaxTimestep {
    ElementId element = no_element;  // the limiting element
    ElementId partner = no_element;  // the partner of its strongest interaction
    // No element is free: the value is what they would need if they were
    // (bond loads and contact history still integrate over dt), and a set
    // dt_s above it is not refused, since nothing can go unstable.
    bool hypothetical = false;
};

// Everything the bound reads besides the elements: the pairs of the
// neighbour list (all that can touch before the next list build, when each
// element has moved at most skin/2, so an overlap grows by at most
// overlap_margin_m = skin), the intact bonds at bond_thickness_m.
struct StepLimitScene {
    const PairList* pairs = nullptr;
    const BondList* bonds = nullptr;
    const double* bond_alive = nullptr;  // 1 intact, 0 broken; null: all intact
    double bond_thickness_m = 0.0;
    double overlap_margin_m = 0.0;
};
StepLimit stable_timestep(const Elements& e, const StepLimitScene& scene, const DemParams& p);

struct DemCounters {
    std::uint64_t steps = 0;
    std::uint64_t rebuilds = 0;
    std::size_t pairs = 0;     // pairs in the neighbour list
    std::size_t contacts = 0;  // pairs in contact at the last force evaluation
    std::uint64_t step_changes = 0;  // times dt changed
};

// Everything needed to continue a run bit for bit (same thread count).
struct MelangeState {
    Elements elements;      // incl. ids and the forces of the last evaluation (the next half kick uses them)
    BondList bonds;         // with their stored loads
    PairList contacts;      // neighbour pairs with their tangential contact history
    double time_s = 0.0;
    double sea_ice_thickness_m = 0.0;
    BondCounters bond_counters;
    ChannelParams channel;           // the scene's channel (packing fraction, profiles)
    double terminus_width_m = 0.0;   // across-channel width the buttressing force is divided by
    double next_refreeze_s = 0.0;    // simulated time of the next interval refreeze
    ElementId next_id = 0;           // the id the next inserted element gets (> every id so far)
    // The step and its time grid (time_s = grid_origin_s + grid_steps dt_s);
    // dt_s = 0: unknown (the step is derived anew).
    // With the displacement bound since the last list build, a continued
    // run builds its next list, and checks its step, where this one would.
    double dt_s = 0.0, grid_origin_s = 0.0, moved_m = 0.0;
    std::uint64_t grid_steps = 0;
    // The quasi-static time scale S at the time of the state
    // (Melange::set_time_scale); velocities are those of the scaled scene.
    double time_scale = 1.0;
    // Velocities half a step back (empty if unknown): with them a continued
    // run resumes exactly; without, it restarts the integrator (a half kick).
    AlignedVector<double> half_vx_m_s, half_vy_m_s, half_omega_rad_s;
    // A checkpoint's extras (state() fills them; state files from older
    // versions lack them): the stable step at its last derivation and the
    // ice thickness it covers, and the counters. With them a continued run
    // keeps its neighbour list as it was (contacts above, not rebuilt) and
    // derives its next step where this one would; without, both are derived
    // anew at the start, which can move the next step change.
    bool has_step_limit = false;
    StepLimit step_limit;
    double limit_thickness_m = 0.0;
    DemCounters counters;
};

// What advance_to reports of the interval it ran: the force the coupling
// hands to the glacier is the time mean over its DEM steps, not a sample.
struct IntervalDiagnostics {
    std::uint64_t steps = 0;
    // Mean over the interval's steps of the along-fjord force per unit
    // terminus width on the terminus elements, positive when the mélange
    // pushes up-fjord (as buttressing_force_N_m); the value at the end when
    // the interval has no step.
    double mean_buttressing_force_N_m = 0.0;
    double terminus_width_m = 0.0;  // the width the force is divided by
    BondCounters bonds;             // cumulative since the start of the run
};

// An iceberg to insert: a disk at rest in the scene's frame unless given a velocity.
struct NewElement {
    double x_m = 0, y_m = 0, radius_m = 0, thickness_m = 0, density_kg_m3 = 917.0;
    double vx_m_s = 0, vy_m_s = 0;
    Kind kind = Kind::iceberg;
};

class Melange {
public:
    // A fresh start: bonds (element index pairs, unloaded) act at the given
    // sea-ice thickness; forces are evaluated once for the first half kick.
    // Throws InputError if params.dt_s exceeds the stable step (message gives the limit).
    Melange(Elements elements, const DemParams& params, int threads, BondList bonds = {},
            double sea_ice_thickness_m = 0.0);
    // resume = true continues a saved state exactly (its forces, contact
    // history, bond loads); false starts it fresh as above (bond loads as given).
    Melange(MelangeState state, const DemParams& params, int threads, bool resume = true);
    ~Melange();
    Melange(Melange&&) noexcept;
    Melange& operator=(Melange&&) noexcept;

    // Advances to the step of the DEM's time grid (t_grid + k dt) nearest
    // t, doing the interval refreezes that fall due on the way, and reports
    // the interval. Splitting an interval into several calls changes no bit
    // of the result. Throws NumericalError on blow-up.
    // The step (DemParams::dt_s = 0) follows the scene: the stable step is
    // re-derived at every neighbour-list build, refreeze, change of the sea
    // ice and edit of the scene; dt shrinks to it when it falls below dt and,
    // except at an edit, grows to it when it exceeds dt by 1.25. A new dt
    // starts a new time grid at the end of the step in which it was found.
    // With a set dt_s, a stable step that falls below it stops the run
    // (NumericalError).
    IntervalDiagnostics advance_to(double t_s);
    // Raw steps of dt(), no refreeze schedule (benchmarks, tests).
    void advance(std::size_t steps);
    double dt_s() const;
    double time_s() const;
    // Quasi-static acceleration: the slow forcing runs S times faster than
    // the DEM's dynamics. Each step of dt_s() advances the scene's clock
    // (time_s(), refreezes, followed sea ice, the terminus velocity given to
    // set_terminus_velocity, calving events, the Maxwell bonds' load
    // relaxation) by S dt_s(); contacts, drag, inertia and the stable step
    // are untouched. The mélange's velocities, being the response to the
    // forcing, are S times those of the unscaled scene; a change of S
    // rescales those of the icebergs (dem.cpp) when they are that response
    // (VelocityRescale::quasi_static), and leaves them when the mélange is
    // moving from an event instead (keep: its motion is its own dynamics,
    // and S_new/S_old times it would be energy from nowhere). S = 1: no
    // scaling. std::invalid_argument unless S is finite and >= 1.
    enum class VelocityRescale { quasi_static, keep };
    void set_time_scale(double scale, VelocityRescale rescale = VelocityRescale::quasi_static);
    double time_scale() const;
    double clock_step_s() const;  // time_scale() dt_s(): the scene's clock per step
    const StepLimit& max_timestep() const;  // the stable step and what sets it
    const Elements& elements() const;
    Elements& elements();  // edit kinds/velocities between advance() calls, then call changed() (required)
    void changed();        // re-derive masses, the step and the neighbour list; restarts the integrator
    DemCounters counters() const;
    int threads() const;
    MelangeState state() const;
    const ChannelParams& channel() const;
    double terminus_width_m() const;

    // The terminus line moves at velocity_m_s along +x (down-fjord): its
    // elements carry that velocity from now on (no restart of the integrator).
    void set_terminus_velocity(double velocity_m_s);
    // The terminus line as a whole: its elements are moved rigidly so that
    // its front (the largest x + r, melange/diagnostics.hpp) is at
    // front_x_m, and carry velocity_m_s. The shift counts towards the
    // neighbour list's displacement bound, so no contact goes unseen.
    void set_terminus(double front_x_m, double velocity_m_s);
    // Icebergs with new, never reused ids; the scene (masses, neighbour
    // list, stable step) is re-derived and the rest of it is not touched.
    std::vector<ElementId> insert(const std::vector<NewElement>& elements);
    // Removes these elements with their bonds and contact history; unknown
    // ids are an error (std::invalid_argument).
    void remove(const std::vector<ElementId>& ids);
    // Index of an id in elements(), or elements().size() if absent.
    std::size_t index_of(ElementId id) const;

    // Sea ice. Bonds take the thickness set here (0 removes them all); the
    // step is re-derived for it.
    void set_sea_ice_thickness(double thickness_m);
    // The thickness as a function of simulated time, evaluated at every
    // step from now on (until the next set_sea_ice_thickness): for forcing
    // that varies continuously. The step is re-derived whenever the ice has
    // grown past the thickness of the last derivation or thinned well below
    // it; the coupler stops at break-up and freeze-up, where it jumps.
    void follow_sea_ice_thickness(std::function<double(double)> thickness_at);
    double sea_ice_thickness_m() const;
    // Bonds icebergs (and, with landfast ice, icebergs and walls) whose gap is
    // below SeaIceParams::max_gap_m and that have no bond; returns how many.
    std::size_t refreeze();
    const BondList& bonds() const;
    BondCounters bond_counters() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace fjord::melange
