// The glacier facade; behaviour in glacier_model.hpp.
#include "glacier/glacier_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "fjord/error.hpp"
#include "fjord/units.hpp"
#include "glacier/laws/calving.hpp"

namespace fjord::glacier {
namespace {

std::string at_time(double t_s) {
    std::ostringstream o;
    o << "t = " << t_s << " s (" << t_s / units::seconds_per_day << " days)";
    return o.str();
}

}  // namespace

Vector slot_scales(const GlacierParams& p, const GlacierState& s) {
    const GlacierDiagnostics d = diagnose(p, ForcingValues{}, s);
    GlacierState scale;
    scale.H_m = s.H_m;
    scale.L_m = s.L_m;
    scale.extension_m2 = d.iceberg_length_m * d.h_g_m;
    scale.force_N_m = d.critical_force_N_m;
    scale.accumulated_m2 = scale.melted_m2 = scale.calved_continuous_m2 = s.H_m * s.L_m;
    return pack(scale);
}

GlacierState initial_state(const GlacierParams& p, double initial_force_N_m, const InitialGlacier& init) {
    if (init.H_m < 0.0) throw InputError("glacier.initial.H_m = " + std::to_string(init.H_m) + " must be > 0 (0: the steady state)");
    if (init.L_m < 0.0) throw InputError("glacier.initial.L_m = " + std::to_string(init.L_m) + " must be > 0 (0: the steady state)");
    if (init.extension_length_m < 0.0)
        throw InputError("glacier.initial.extension_length_m = " + std::to_string(init.extension_length_m) +
                         " must be >= 0");
    GlacierState s;
    const double frozen_H = p.mode == GlacierMode::level0 ? p.terminus.frozen_H_m : 0.0;
    const double frozen_L = p.mode == GlacierMode::level0 ? p.terminus.frozen_L_m : 0.0;
    s.H_m = init.H_m > 0.0 ? init.H_m : frozen_H;
    s.L_m = init.L_m > 0.0 ? init.L_m : frozen_L;
    if (s.H_m == 0.0 || s.L_m == 0.0) {
        const GlacierState steady = steady_state(p);
        if (s.H_m == 0.0) s.H_m = steady.H_m;
        if (s.L_m == 0.0) s.L_m = steady.L_m;
    }
    const GlacierDiagnostics d = diagnose(p, ForcingValues{}, s);
    if (!(d.h_g_m > 0.0))
        throw InputError("glacier: the bed is above sea level at L = " + std::to_string(s.L_m) +
                         " m; move glacier.initial.L_m onto the marine bed");
    s.extension_m2 = init.extension_length_m * d.h_g_m;
    s.force_N_m = initial_force_N_m;
    return s;
}

GlacierModel::GlacierModel(const GlacierParams& params, const NumericsParams& numerics, const GlacierState& initial,
                           double t0_s)
    : m_params(params),
      m_drivers(std::make_unique<Drivers>()),
      m_numerics(numerics),
      m_t(t0_s),
      m_y(pack(initial)),
      m_last_event_s(std::make_unique<double>(-1e300)) {  // no event before the run
    validate(m_params);
    if (!(initial.H_m > 0.0) || !(initial.L_m > 0.0))
        throw InputError("glacier: the initial thickness and length must be > 0 (got H = " +
                         std::to_string(initial.H_m) + " m, L = " + std::to_string(initial.L_m) + " m)");
    if (!(numerics.rtol > 0.0 && numerics.rtol < 1e-1))
        throw InputError("glacier.numerics.rtol = " + std::to_string(numerics.rtol) + " must be in (0, 0.1)");
    if (!(numerics.max_step_s > 0.0))
        throw InputError("glacier.numerics.max_step_s = " + std::to_string(numerics.max_step_s) + " must be > 0");
    SolverOptions o;
    o.rtol = numerics.rtol;
    o.atol = numerics.rtol * slot_scales(m_params, initial);
    o.max_step_s = numerics.max_step_s;
    o.analytic_jacobian = numerics.analytic_jacobian;
    m_solver = make_solver(numerics.solver, glacier_system(m_params, m_drivers.get(), m_last_event_s.get()), o, m_t, m_y);
    m_initial_budget_m2 = budget_m2();
    m_anchor = {m_t, m_y, *m_last_event_s, {}, {}, 0.0, false};
}

void GlacierModel::restart() {
    m_solver->reset(m_t, m_y);
    ++m_restarts;
    m_anchor = {m_t,    m_y, *m_last_event_s, {}, std::vector<double>(m_recent_events_s.begin(), m_recent_events_s.end()),
                m_calved_events_m2, m_started};
    m_anchor_events = m_events.size();
}

GlacierAnchor GlacierModel::anchor() const {
    GlacierAnchor a = m_anchor;
    a.events.assign(m_events.begin(), m_events.begin() + static_cast<std::ptrdiff_t>(m_anchor_events));
    return a;
}

void GlacierModel::restore(const GlacierAnchor& a) {
    if (a.y.size() != m_y.size() || !a.y.allFinite() || !std::isfinite(a.time_s))
        throw InputError("glacier: a restored state needs " + std::to_string(m_y.size()) +
                         " finite values and a finite time");
    m_t = a.time_s;
    m_y = a.y;
    *m_last_event_s = a.last_event_s;
    m_events = a.events;
    m_recent_events_s.assign(a.recent_events_s.begin(), a.recent_events_s.end());
    m_calved_events_m2 = a.calved_events_m2;
    m_started = a.started;
    restart();
}

GlacierModel::~GlacierModel() = default;

AdvanceResult GlacierModel::advance_to(double t_end_s, const Drivers& drivers) {
    set_drivers(drivers);
    if (!m_started) {
        // A state that already meets all three conditions calves at once: no
        // root will cross to say so.
        m_started = true;
        const std::array<double, 3> g =
            calving_root_values(m_params, forcing_at(*m_drivers, m_t), m_t, *m_last_event_s, m_y);
        if (m_params.calving.variant == CalvingVariant::event && laws::calving_fires(g, {false, false, false})) {
            const CalvingEventRecord e = fire(diagnostics());
            restart();
            return {m_t, e};
        }
    }
    // The forcing's own tolerance for "at a change now" (forcing/cycles.cpp).
    constexpr double change_tolerance_s = 1e-3;
    std::vector<int> roots;
    while (m_t < t_end_s) {
        const double change =
            m_drivers->next_change_s ? m_drivers->next_change_s(m_t) : std::numeric_limits<double>::infinity();
        const double t_stop = std::min(t_end_s, change);
        const StepOutcome outcome = m_solver->advance(t_stop, m_t, m_y, roots);
        const GlacierDiagnostics d = diagnostics();
        if (!(d.h_g_m > 0.0) || !m_y.allFinite())
            throw NumericalError("glacier: the state left the marine bed or became non-finite at " + at_time(m_t) +
                                 " (L = " + std::to_string(m_y[1]) + " m); check the bed and forcing parameters");
        if (outcome == StepOutcome::root_found) {
            const std::array<double, 3> g =
                calving_root_values(m_params, forcing_at(*m_drivers, m_t), m_t, *m_last_event_s, m_y);
            const std::array<bool, 3> crossed{roots[0] > 0, roots[1] > 0, roots[2] > 0};
            if (laws::calving_fires(g, crossed)) {
                const CalvingEventRecord e = fire(d);
                restart();
                return {m_t, e};
            }
        } else if (m_t >= change - change_tolerance_s) {
            // A kink or jump of the forcing: restart the history. (Within
            // round-off of it counts: the forcing then names the one after.)
            restart();
        }
    }
    return {m_t, std::nullopt};
}

void GlacierModel::advance(double t_end_s, const Drivers& drivers) {
    while (m_t < t_end_s) advance_to(t_end_s, drivers);
}

CalvingEventRecord GlacierModel::fire(const GlacierDiagnostics& before) {
    CalvingEventRecord e;
    e.time_s = m_t;
    e.width_m = m_params.calving.width_fraction * m_params.terminus.width_m;
    e.length_m = before.iceberg_length_m;
    e.thickness_m = before.h_g_m;
    e.volume_m2 = m_params.calving.width_fraction * before.iceberg_length_m * before.h_g_m;
    e.front_x_m = before.front_x_m;
    e.force_N_m = before.force_N_m;
    GlacierState s = unpack(m_y);
    s.extension_m2 -= e.volume_m2;
    m_y = pack(s);
    *m_last_event_s = m_t;
    m_calved_events_m2 += e.volume_m2;
    m_events.push_back(e);

    m_recent_events_s.push_back(m_t);
    while (m_recent_events_s.front() < m_t - units::seconds_per_day) m_recent_events_s.pop_front();
    if (static_cast<double>(m_recent_events_s.size()) > m_params.calving.max_events_per_day) {
        std::ostringstream o;
        o << "glacier: runaway calving, " << m_recent_events_s.size() << " events within one day up to "
          << at_time(m_t) << " (the guard glacier.calving.max_events_per_day is "
          << m_params.calving.max_events_per_day << "); the refractory time glacier.calving.refractory_time_s = "
          << m_params.calving.refractory_time_s
          << " s allows this many, so raise it, or check why the front never stops calving (the mélange force, "
             "the extension length)";
        throw NumericalError(o.str());
    }
    return e;
}

GlacierDiagnostics GlacierModel::diagnostics() const {
    return diagnose(m_params, forcing_at(*m_drivers, m_t), unpack(m_y));
}

SolverStats GlacierModel::stats() const { return m_solver->stats(); }

MaxTimestep GlacierModel::max_timestep() const {
    return MaxTimestep{m_numerics.max_step_s, "glacier.numerics.max_step_s: calving roots are seen as sign changes over a step"};
}

double GlacierModel::budget_m2() const {
    const GlacierState s = unpack(m_y);
    return s.H_m * s.L_m + s.extension_m2 - s.accumulated_m2 + s.melted_m2 + s.calved_continuous_m2 +
           m_calved_events_m2;
}

double GlacierModel::mass_residual_m2() const { return budget_m2() - m_initial_budget_m2; }

}  // namespace fjord::glacier
