// The glacier-only run loop; what it writes is in glacier_run.hpp.
#include "coupling/glacier_run.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "coupling/h5/glacier_writer.hpp"
#include "fjord/units.hpp"
#include "fjord_version.hpp"

namespace fjord::coupling {
namespace {

constexpr double year_s = 365.0 * units::seconds_per_day;

GlacierRow row_of(const glacier::GlacierModel& g) {
    const glacier::GlacierForcing& f = g.forcing();
    const glacier::GlacierState s = g.state();
    const glacier::GlacierDiagnostics d = g.diagnostics();
    GlacierRow r;
    r.time_s = g.time_s();
    r.H_m = s.H_m;
    r.L_m = s.L_m;
    r.front_x_m = d.front_x_m;
    r.extension_m = d.extension_length_m;
    r.theta = d.theta;
    r.F_filtered_N_m = d.force_N_m;
    r.u_g_m_s = d.u_g_m_s;
    r.F_melange_N_m = glacier::melange_force_N_m(f, g.time_s());
    r.critical_force_N_m = d.critical_force_N_m;
    r.sea_ice_thickness_m = glacier::sea_ice_thickness_m(f.sea_ice, g.time_s());
    r.frontal_melt_m_per_day = glacier::frontal_melt_m_s(f, g.time_s()) * units::seconds_per_day;
    return r;
}

EventRow row_of(const glacier::CalvingEventRecord& e) { return {e.time_s, e.width_m, e.length_m, e.thickness_m}; }

}  // namespace

std::unique_ptr<glacier::GlacierModel> make_glacier(const ScenarioConfig& cfg) {
    const glacier::GlacierForcing forcing = glacier_forcing(cfg);
    const glacier::GlacierState s0 = glacier::initial_state(cfg.glacier.params, forcing, cfg.glacier.initial);
    return std::make_unique<glacier::GlacierModel>(cfg.glacier.params, forcing, cfg.glacier.numerics, s0);
}

std::vector<std::size_t> events_per_year(const std::vector<glacier::CalvingEventRecord>& events, double end_time_s) {
    std::vector<std::size_t> out(static_cast<std::size_t>(std::max(1.0, std::ceil(end_time_s / year_s - 1e-9))), 0);
    for (const auto& e : events)
        ++out[std::min(out.size() - 1, static_cast<std::size_t>(std::max(0.0, e.time_s / year_s)))];
    return out;
}

RunSummary run_glacier_scenario(const ScenarioConfig& cfg) {
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<glacier::GlacierModel> g = make_glacier(cfg);
    GlacierWriter out(cfg.output.path, {cfg.resolved_toml, cfg.run.seed, FJORD_VERSION});
    out.append(row_of(*g));
    std::size_t written = 0;
    const double end = cfg.run.end_time_s, every = cfg.output.glacier_interval_s;
    for (std::size_t k = 1; g->time_s() < end; ++k) {
        g->advance(std::min(end, k * every));
        for (; written < g->events().size(); ++written) out.append(row_of(g->events()[written]));
        out.append(row_of(*g));
    }

    const std::vector<std::size_t> per_year = events_per_year(g->events(), end);
    const glacier::SolverStats st = g->stats();
    RunSummary r;
    r.simulated_s = end;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.steps = static_cast<std::size_t>(st.steps);
    std::ostringstream text;
    text << "glacier run (" << cfg.glacier.preset << ", " << glacier::solver_name(cfg.glacier.numerics.solver)
         << ", rtol " << cfg.glacier.numerics.rtol << "): " << end / year_s << " years in " << r.wall_s << " s wall, "
         << g->events().size() << " calving events\nevents per year:";
    for (std::size_t y = 0; y < per_year.size(); ++y) text << (y ? ", " : " ") << "year " << y + 1 << ": " << per_year[y];
    const glacier::GlacierDiagnostics d = g->diagnostics();
    text << "\nfinal: L = " << g->state().L_m / 1e3 << " km, front at " << d.front_x_m / 1e3 << " km, H = "
         << g->state().H_m << " m, u_g = " << d.u_g_m_s * units::seconds_per_day << " m/day\n"
         << "solver: " << st.steps << " steps, " << st.rhs_evals << " right-hand sides, " << st.jac_evals
         << " Jacobians; mass residual " << g->mass_residual_m2() / g->initial_volume_m2()
         << " of the initial volume\nresult: " << cfg.output.path.string();
    r.text = text.str();
    out.finish(r.text);
    return r;
}

}  // namespace fjord::coupling
