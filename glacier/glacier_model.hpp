#pragma once
// The glacier's facade (ARCHITECTURE rule 6): integrates the reduced model
// (glacier/model.hpp) to a requested time with any of the solvers, with the
// drivers (F_m, m_f) as live inputs over the interval, stopping at every
// forcing discontinuity and at a located calving event, which it applies and
// returns (GLACIER.md §3, §5, §6):
//   - an event fires at a located root when all three root functions are
//     non-negative (the AND rule); its map is V_e -> V_e - f_w l_b h_g,
//     t_last -> t*, H and L unchanged; the solver then restarts (CVodeReInit)
//   - the solver restarts at every forcing discontinuity too, so no step
//     straddles a kink or a jump of F_m or m_f
//   - a start that already meets all three conditions calves at once
//   - runaway guard: more than calving.max_events_per_day events within one
//     day stops the run with a NumericalError that names the keys to change.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "fjord/timestep.hpp"
#include "glacier/drivers.hpp"
#include "glacier/model.hpp"
#include "glacier/ode.hpp"
#include "glacier/params.hpp"

namespace fjord::glacier {

struct NumericsParams {
    SolverKind solver = SolverKind::cvode;
    double rtol = 1e-6;               // atol_i = rtol * (the scale of slot i)
    bool analytic_jacobian = true;    // exact Jacobian; false: difference quotients
    double max_step_s = 86400.0;      // roots are seen as sign changes over a step
};

// One calved iceberg, as handed to the mélange: thickness h_g, along-flow
// size l_b, across-flow width f_w W_t, at the time of the event.
struct CalvingEventRecord {
    double time_s = 0.0;
    double width_m = 0.0;
    double length_m = 0.0;
    double thickness_m = 0.0;
    double volume_m2 = 0.0;              // removed from V_e: f_w l_b h_g (per unit terminus width)
    double front_x_m = 0.0;              // front position just before the event
    double force_N_m = 0.0;              // F at the event
};

// The starting point of a run; zeros mean "the natural choice".
struct InitialGlacier {
    double H_m = 0.0;                 // 0: the steady state (two-stage) or terminus.frozen_H_m (level 0)
    double L_m = 0.0;
    double extension_length_m = 0.0;  // l at t = 0 (V_e = l h_g); F(0) = F_m(0), no event before the run
};

// The validated initial state; InputError names the offending key.
// initial_force_N_m: F_m at the start, the filtered force's initial value.
GlacierState initial_state(const GlacierParams& p, double initial_force_N_m, const InitialGlacier& init);

// The typical size of each state slot at s: H, L, one iceberg's volume per
// unit width (l_b h_g), F_crit, and the glacier volume H L for the running
// totals. Absolute tolerances are rtol times these.
Vector slot_scales(const GlacierParams& p, const GlacierState& s);

// What one advance_to did: the time reached (t_end, or the event time) and
// the event located there, already applied to the state.
struct AdvanceResult {
    double time_s = 0.0;
    std::optional<CalvingEventRecord> event;
};

// The model at its solver's last restart (construction, an event, a
// forcing discontinuity): there the integrator has no history, so the
// model is fully described by these values, and a model restored to them
// and given the same advance_to calls since repeats the run bit for bit
// (checkpoints: coupling/checkpoint.hpp). CVODE's own history between
// restarts (step size, order, Nordsieck array) is not reachable through its
// API; replaying the calls since the restart rebuilds it exactly instead.
struct GlacierAnchor {
    double time_s = 0.0;
    Vector y;
    double last_event_s = 0.0;
    std::vector<CalvingEventRecord> events;  // every event since the start of the run
    std::vector<double> recent_events_s;     // the runaway guard's window
    double calved_events_m2 = 0.0;
    bool started = false;
};

class GlacierModel {
public:
    GlacierModel(const GlacierParams& params, const NumericsParams& numerics, const GlacierState& initial,
                 double t0_s = 0.0);
    ~GlacierModel();
    GlacierModel(const GlacierModel&) = delete;
    GlacierModel& operator=(const GlacierModel&) = delete;

    // Integrates towards t_end (>= time_s()) under `drivers` (read live
    // over the interval; kept until the next call), and stops early at a
    // calving event: the event map is applied, the solver restarted, and the
    // event returned. Call again to go on. advance_to(a); advance_to(b)
    // equals advance_to(b) when the drivers are the same and no event falls
    // in between (the solver stops at a either way: tested).
    AdvanceResult advance_to(double t_end_s, const Drivers& drivers);
    // Replaces the drivers without advancing (diagnostics read F_m at time_s()).
    void set_drivers(const Drivers& drivers) { *m_drivers = drivers; }
    // advance_to until t_end, whatever the events; for runs without output.
    void advance(double t_end_s, const Drivers& drivers);

    double time_s() const { return m_t; }
    GlacierState state() const { return unpack(m_y); }
    GlacierDiagnostics diagnostics() const;
    const std::vector<CalvingEventRecord>& events() const { return m_events; }
    SolverStats stats() const;
    MaxTimestep max_timestep() const;
    // H L + V_e - accumulated + melted + calved now, minus the same at the
    // start [m^2]: zero up to the integration error.
    double mass_residual_m2() const;
    double initial_volume_m2() const { return m_initial_budget_m2; }

    // The state at the solver's last restart, and a return to it (the
    // model must have been constructed as the one the anchor came from:
    // same parameters, numerics and initial state, hence tolerances).
    GlacierAnchor anchor() const;
    std::uint64_t restarts() const { return m_restarts; }  // solver restarts so far: the anchor moved when it grew
    void restore(const GlacierAnchor& anchor);

    const GlacierParams& params() const { return m_params; }
    // The drivers of the last advance_to (empty before the first).
    const Drivers& drivers() const { return *m_drivers; }

private:
    CalvingEventRecord fire(const GlacierDiagnostics& before);
    void restart();  // the solver at (m_t, m_y), and the anchor there
    double budget_m2() const;

    GlacierParams m_params;
    std::unique_ptr<Drivers> m_drivers;      // read by the solver's callbacks; stable address
    NumericsParams m_numerics;
    double m_t;
    Vector m_y;
    std::unique_ptr<double> m_last_event_s;  // read by the root functions; stable address
    std::unique_ptr<OdeSolver> m_solver;
    std::vector<CalvingEventRecord> m_events;
    std::deque<double> m_recent_events_s;    // the runaway guard's window
    double m_calved_events_m2 = 0.0;
    bool m_started = false;                  // the start has been checked for an event
    double m_initial_budget_m2 = 0.0;
    GlacierAnchor m_anchor;          // without its events: they are the first m_anchor_events of m_events
    std::size_t m_anchor_events = 0;
    std::uint64_t m_restarts = 0;
};

}  // namespace fjord::glacier
