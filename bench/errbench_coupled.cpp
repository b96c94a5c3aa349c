// fjord errbench coupled: the spring cascade against the exchange interval
// and the time scale (bench/errbench.hpp says what is measured).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <ostream>
#include <stdexcept>

#include "bench/errbench.hpp"
#include "bench/errbench_runs.hpp"
#include "bench/odebench.hpp"
#include "config/scenario.hpp"
#include "fjord/units.hpp"
#include "io/result_digest.hpp"

namespace fjord::bench {
namespace {

namespace fs = std::filesystem;

struct Metrics {
    double first_event_s = std::numeric_limits<double>::quiet_NaN();  // after the spin-up
    double events_24h = 0;
    double front_end_m = 0;  // the glacier's front at the end
    double mean_scale = 1;   // time mean of /series/time_scale
    // The mélange's side: the DEM force an hour after each event, averaged
    // over the events (those an hour before the end), which the front's
    // events need not show while the glacier calves on its own clock.
    double force_after_1h_N_m = std::numeric_limits<double>::quiet_NaN();
};

Metrics measure(const fs::path& result, double start_s) {
    Metrics m;
    const auto c = io::read_result_columns(
        result, {"/events/time_s", "/glacier/front_x_m", "/series/time_scale", "/events/force_after_1h_N_m"});
    for (const double t : c[0]) {
        if (std::isnan(m.first_event_s)) m.first_event_s = t - start_s;
        if (t <= start_s + units::seconds_per_day) m.events_24h += 1;
    }
    if (c[1].empty()) throw std::runtime_error(result.string() + ": no /glacier rows");
    m.front_end_m = c[1].back();
    if (!c[2].empty()) m.mean_scale = std::accumulate(c[2].begin(), c[2].end(), 0.0) / static_cast<double>(c[2].size());
    double sum = 0, n = 0;
    for (const double f : c[3])
        if (std::isfinite(f)) {
            sum += f;
            n += 1;
        }
    if (n > 0) m.force_after_1h_N_m = sum / n;
    return m;
}

}  // namespace

int run_errbench_coupled(const CoupledErrbenchOptions& o, std::ostream& out) {
    if (o.exchange_factors.empty()) throw std::invalid_argument("errbench coupled: no exchange-interval factor to run");
    for (const double S : o.scales)
        if (!(S >= 1.0))
            throw std::invalid_argument("errbench coupled: a time scale must be >= 1, got " + std::to_string(S));
    std::vector<double> factors = o.exchange_factors, scales = o.scales;
    std::sort(factors.begin(), factors.end());  // the reference first
    std::sort(scales.begin(), scales.end());
    const fs::path spinup = o.scenario.parent_path() / "spring_cascade_spinup.toml";
    const double start_s = config::load_scenario(spinup).run.end_time_s;
    fs::create_directories(o.out_dir);
    const std::string threads = "run.threads=" + std::to_string(o.threads);

    const fs::path state = o.out_dir / "cascade_spinup.state.h5";
    if (!fs::exists(state)) fs::remove(o.out_dir / "cascade_spinup.wall");
    const double spin_steps =
        run_point(spinup,
                  {threads, "output.snapshot_interval_s=0", "output.state_path=" + config::toml_string(state.string())},
                  o.out_dir / "cascade_spinup.h5", out)
            .steps;
    // (Loaded once the spin-up's state exists: the scenario names it.)
    const std::string from_state = "melange.initial.state_file=" + config::toml_string(state.string());
    const config::ScenarioConfig base = config::load_scenario(o.scenario, {from_state});

    struct Row {
        std::string setting;
        double factor;
        PointRun run;
        Metrics m;
    };
    std::vector<Row> rows;
    const auto point = [&](const std::string& setting, double factor, std::vector<std::string> scale_keys) {
        std::vector<std::string> sets = {threads, from_state, "output.snapshot_interval_s=0",
                                         "coupling.dt_min_s=" + toml_real(factor * base.coupling.dt_min_s),
                                         "coupling.dt_max_s=" + toml_real(factor * base.coupling.dt_max_s)};
        sets.insert(sets.end(), scale_keys.begin(), scale_keys.end());
        const fs::path result = o.out_dir / ("cascade_" + setting + ".h5");
        PointRun run = run_point(o.scenario, sets, result, out);
        run.steps -= spin_steps;
        rows.push_back({setting, factor, run, measure(result, start_s)});
    };
    for (const double f : factors) point(fmt::format("dtc{:g}", f), f, {});
    for (const double S : scales)
        if (S > 1.0)
            point(fmt::format("S{:g}", S), 1.0,
                  {"melange.time_scale.mode=\"fixed\"", "melange.time_scale.value=" + toml_real(S)});
    if (o.automatic)
        point("auto", 1.0,
              {"melange.time_scale.mode=\"auto\"",
               "melange.time_scale.max=" + toml_real(scales.empty() ? 100.0 : scales.back())});

    const Row& ref = rows.front();
    out << fmt::format(
        "\nspring cascade against the exchange interval (dt_min {} s, dt_max {} s at factor 1) and the "
        "time scale; reference: factor {} at S = 1; times after the spin-up (t = {} s)\n",
        base.coupling.dt_min_s, base.coupling.dt_max_s, ref.factor, start_s);
    out << fmt::format("{:<8} {:>7} {:>7} {:>9} {:>9} {:>11} {:>12} {:>10} {:>8} {:>6} {:>12} {:>13} {:>8}\n",
                       "setting", "dt_c x", "S mean", "wall [s]", "speed-up", "DEM steps", "1st event s", "err [s]",
                       "events", "err", "front err m", "F 1h [N/m]", "err");
    std::vector<std::string> lines;
    for (const Row& r : rows) {
        const Metrics& m = r.m;
        const double speedup = ref.run.wall_s / r.run.wall_s, e_first = m.first_event_s - ref.m.first_event_s,
                     e_events = m.events_24h - ref.m.events_24h, e_front = m.front_end_m - ref.m.front_end_m,
                     // (The same zero force as the reference's is no error; any other against zero has none defined.)
            e_force = ref.m.force_after_1h_N_m != 0.0
                          ? (m.force_after_1h_N_m - ref.m.force_after_1h_N_m) / ref.m.force_after_1h_N_m
                          : (m.force_after_1h_N_m == 0.0 ? 0.0 : std::numeric_limits<double>::quiet_NaN());
        lines.push_back(
            fmt::format("{},{:g},{:.6g},{:.6g},{:.0f},{:.6g},{:.8g},{:.6g},{:g},{:g},{:.8g},{:.6g},{:.8g},{:.6g}",
                        r.setting, r.factor, m.mean_scale, r.run.wall_s, r.run.steps, speedup, m.first_event_s, e_first,
                        m.events_24h, e_events, m.front_end_m, e_front, m.force_after_1h_N_m, e_force));
        out << fmt::format(
            "{:<8} {:>7g} {:>7.3g} {:>9.4g} {:>9.3g} {:>11.4g} {:>12.6g} {:>+10.3g} {:>8g} {:>+6g} {:>+12.4g} "
            "{:>13.4g} {:>+7.2f}%\n",
            r.setting, r.factor, m.mean_scale, r.run.wall_s, speedup, r.run.steps, m.first_event_s, e_first,
            m.events_24h, e_events, e_front, m.force_after_1h_N_m, 100 * e_force);
    }
    const fs::path csv = o.out_dir / "coupled.csv";
    write_csv(
        csv,
        "setting,exchange_factor,time_scale,wall_s,dem_steps,speedup,first_event_s,error_first_event_s,events_24h,"
        "error_events_24h,front_end_m,error_front_end_m,force_after_1h_N_m,rel_error_force_after_1h",
        lines);
    out << "wrote " << csv.string() << "\n";
    if (o.plot) plot_csv(o.tools_dir, "plot_errbench.py", csv, o.out_dir / "coupled.png", out);
    return 0;
}

}  // namespace fjord::bench
