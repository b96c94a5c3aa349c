#pragma once
// What a run tells its user: a short progress line (physics beside speed
// and ETA; the DEM step's reason when it changes) and the end summary, a few
// aligned lines.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "coupling/run.hpp"
#include "glacier/glacier_model.hpp"
#include "melange/dem.hpp"

namespace fjord::coupling {

class Report {
public:
    // log: where lines worth keeping go (the DEM step and its reason, when it changes).
    Report(const config::ScenarioConfig& cfg, double start_s, std::function<void(const std::string&)> log);
    // The DEM step and what limits it, at the start and whenever the step
    // changed by more than 25 % since the last line (it follows the scene,
    // so small changes are many).
    void dem_step(const melange::Melange& m);
    void dem_progress(const melange::Melange& m, const melange::IntervalDiagnostics& last, double t_s);
    void glacier_progress(const glacier::GlacierModel& g, double t_s, std::size_t events);
    // end_s: the run's end (a coupled run may end with the DEM waiting at an earlier time).
    RunSummary dem_summary(const melange::Melange& m, const melange::IntervalDiagnostics& last, std::size_t snapshots,
                           double end_s);
    RunSummary glacier_summary(const glacier::GlacierModel& g, const std::vector<std::size_t>& events_per_year);
    // The step of the last dem_step line (a checkpoint keeps it, so a resumed
    // run logs its step changes where the uninterrupted one would).
    double logged_dt_s() const { return m_logged_dt_s; }
    void set_logged_dt_s(double dt_s) { m_logged_dt_s = dt_s; }

private:
    bool due();  // a progress line is due (run.progress_interval_s of wall time)
    double wall_s() const;
    std::string eta(double t_s) const;

    const config::ScenarioConfig& m_cfg;
    double m_start_s;
    std::chrono::steady_clock::time_point m_wall0;
    double m_last_line_s = 0.0;
    double m_logged_dt_s = 0.0;
    std::function<void(const std::string&)> m_log;
};

// Seconds as a readable duration: "42 s", "3.5 min", "2.25 h", "1.3 days", "4.00 yr".
std::string duration_text(double s);

}  // namespace fjord::coupling
