// Progress lines and end summaries; what they show is in report.hpp.
#include "coupling/report.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "fjord/units.hpp"
#include "melange/diagnostics.hpp"

namespace fjord::coupling {

std::string duration_text(double s) {
    char buf[32];
    if (std::fabs(s) < 120.0)
        std::snprintf(buf, sizeof buf, "%.3g s", s);
    else if (std::fabs(s) < 2 * units::seconds_per_hour)
        std::snprintf(buf, sizeof buf, "%.3g min", s / 60.0);
    else if (std::fabs(s) < 2 * units::seconds_per_day)
        std::snprintf(buf, sizeof buf, "%.3g h", s / units::seconds_per_hour);
    else if (std::fabs(s) < units::seconds_per_year)
        std::snprintf(buf, sizeof buf, "%.3g days", s / units::seconds_per_day);
    else
        std::snprintf(buf, sizeof buf, "%.3g yr", s / units::seconds_per_year);
    return buf;
}

namespace {

// Characters, not bytes, so labels with accents line up.
std::size_t width_of(const std::string& s) {
    std::size_t n = 0;
    for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
    return n;
}

// "label   value" lines, the labels padded to one width.
class Lines {
public:
    Lines& add(const std::string& label, const std::string& value) {
        m_rows.emplace_back(label, value);
        return *this;
    }
    std::string text() const {
        std::size_t w = 0;
        for (const auto& r : m_rows) w = std::max(w, width_of(r.first));
        std::string out;
        for (const auto& r : m_rows) out += r.first + std::string(w - width_of(r.first) + 2, ' ') + r.second + "\n";
        if (!out.empty()) out.pop_back();
        return out;
    }

private:
    std::vector<std::pair<std::string, std::string>> m_rows;
};

// Three significant digits and the unit; never "-0".
std::string g3(double x, const char* unit) {
    char buf[48];
    std::snprintf(buf, sizeof buf, *unit ? "%.3g %s" : "%.3g", x + 0.0, unit);
    return buf;
}

// The limiting element and partner of the step, "a/b" ("-" for none).
struct StepLimitIds {
    ElementId element, partner;
    std::string text() const {
        auto one = [](ElementId id) { return id == no_element ? std::string("-") : std::to_string(id); };
        return one(element) + "/" + one(partner);
    }
};

}  // namespace

Report::Report(const config::ScenarioConfig& cfg, double start_s, std::function<void(const std::string&)> log)
    : m_cfg(cfg), m_start_s(start_s), m_wall0(std::chrono::steady_clock::now()), m_log(std::move(log)) {}

void Report::dem_step(const melange::Melange& m) {
    const double dt = m.dt_s();
    if (m_logged_dt_s > 0.0 && dt < 1.25 * m_logged_dt_s && dt > 0.8 * m_logged_dt_s) return;
    m_logged_dt_s = dt;
    m_log(fmt::format("DEM step {:.4g} s (stable limit {:.4g} s: {})", dt, m.max_timestep().value_s,
                      m.max_timestep().reason));
}

double Report::wall_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_wall0).count();
}

bool Report::due() {
    const double w = wall_s();
    if (w - m_last_line_s < m_cfg.run.progress_interval_s) return false;
    m_last_line_s = w;
    return true;
}

std::string Report::eta(double t_s) const {
    const double done = t_s - m_start_s, left = m_cfg.run.end_time_s - t_s;
    return done > 0 ? duration_text(wall_s() * left / done) : "?";
}

void Report::dem_progress(const melange::Melange& m, const melange::IntervalDiagnostics& last, double t_s) {
    dem_step(m);
    if (!due()) return;
    const double pss = static_cast<double>(m.counters().steps * m.elements().size()) / wall_s();
    const StepLimitIds ids{m.max_timestep().element, m.max_timestep().partner};
    spdlog::info("t {} of {} | F {} | KE {} | bonds {} | front x {} | dt {} (ids {}) | {:.2g} p-steps/s | ETA {}",
                 duration_text(t_s - m_start_s), duration_text(m_cfg.run.end_time_s - m_start_s),
                 g3(last.mean_buttressing_force_N_m / 1e3, "kN/m"), g3(melange::kinetic_energy_J(m.elements()), "J"),
                 m.bonds().size(), g3(melange::terminus_x_m(m.elements()), "m"), g3(m.dt_s() * 1e3, "ms"),
                 ids.text(), pss, eta(t_s));
}

void Report::glacier_progress(const glacier::GlacierModel& g, double t_s, std::size_t events) {
    if (!due()) return;
    const glacier::GlacierDiagnostics d = g.diagnostics();
    spdlog::info("t {} of {} | F {} | front x {} | {} events | ETA {}", duration_text(t_s),
                 duration_text(m_cfg.run.end_time_s), g3(d.force_N_m, "N/m"), g3(d.front_x_m / 1e3, "km"), events,
                 eta(t_s));
}

RunSummary Report::dem_summary(const melange::Melange& m, const melange::IntervalDiagnostics& last,
                               std::size_t snapshots, double end_s) {
    RunSummary s;
    const melange::Elements& e = m.elements();
    s.simulated_s = end_s - m_start_s;
    s.wall_s = wall_s();
    s.steps = m.counters().steps;
    s.elements = e.size();
    s.snapshots = snapshots;
    s.particle_steps_per_s = s.wall_s > 0 ? static_cast<double>(s.steps * s.elements) / s.wall_s : 0.0;
    const melange::BondCounters b = last.bonds;
    std::ostringstream bonds;
    bonds << m.bonds().size() << " at " << m.sea_ice_thickness_m() << " m of sea ice (" << b.formed << " formed; broken "
          << b.broken_tension << " tension, " << b.broken_compression << " compression, " << b.broken_shear << " shear)";
    Lines l;
    // A coupled run that ends in a surrogate phase has a DEM waiting at an earlier time.
    const std::string waited = m.time_s() < end_s ? ", last run to t = " + g3(m.time_s(), "s") : std::string();
    l.add("simulated", duration_text(s.simulated_s) + " (to t = " + g3(end_s, "s") + ") in " +
                           duration_text(s.wall_s) + " wall, " + std::to_string(m.threads()) + " thread(s)")
        .add("DEM", std::to_string(s.elements) + " elements, " + std::to_string(s.steps) + " steps of " +
                        g3(m.dt_s(), "s") + ", " + g3(s.particle_steps_per_s, "particle-steps/s") + waited)
        .add("step limit", m.max_timestep().reason)
        .add("buttressing", g3(melange::buttressing_force_N_m(e, m.terminus_width_m()) / 1e3, "kN/m") + " at the end, " +
                                g3(last.mean_buttressing_force_N_m / 1e3, "kN/m") + " mean over the last interval")
        .add("terminus", "front at x = " + g3(melange::terminus_x_m(e), "m"))
        .add("mélange", "packing " + g3(melange::packing_fraction(e, m.channel()), "") + ", fastest " +
                            g3(melange::max_speed_m_s(e), "m/s"))
        .add("bonds", bonds.str())
        .add("result", m_cfg.output.path.string() + " (" + std::to_string(snapshots) + " snapshots)");
    s.text = l.text();
    return s;
}

RunSummary Report::glacier_summary(const glacier::GlacierModel& g, const std::vector<std::size_t>& per_year) {
    RunSummary s;
    s.simulated_s = m_cfg.run.end_time_s;
    s.wall_s = wall_s();
    const glacier::SolverStats st = g.stats();
    s.steps = static_cast<std::size_t>(st.steps);
    const glacier::GlacierDiagnostics d = g.diagnostics();
    std::size_t events = 0;
    std::string years;
    for (std::size_t y = 0; y < per_year.size(); ++y) {
        events += per_year[y];
        years += (y ? ", " : "") + std::to_string(per_year[y]);
    }
    std::ostringstream solver;
    solver << glacier::solver_name(m_cfg.glacier.numerics.solver) << " (rtol " << m_cfg.glacier.numerics.rtol << "): "
           << st.steps << " steps, " << st.rhs_evals << " right-hand sides, " << st.jac_evals << " Jacobians";
    Lines l;
    l.add("simulated", duration_text(s.simulated_s) + " of glacier " + m_cfg.glacier.preset + " in " +
                           duration_text(s.wall_s) + " wall")
        .add("calving", std::to_string(events) + " events")
        .add("events per year", years)
        .add("final", "L = " + g3(g.state().L_m / 1e3, "km") + ", front at " + g3(d.front_x_m / 1e3, "km") +
                          ", H = " + g3(g.state().H_m, "m") + ", u_g = " +
                          g3(d.u_g_m_s * units::seconds_per_day, "m/day"))
        .add("solver", solver.str())
        .add("mass residual", g3(g.mass_residual_m2() / g.initial_volume_m2(), "of the initial volume"))
        .add("result", m_cfg.output.path.string());
    s.text = l.text();
    return s;
}

}  // namespace fjord::coupling
