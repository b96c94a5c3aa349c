// fjord errbench dynamic: the summer calving event against the DEM step
// (bench/errbench.hpp says what is measured and why these steps).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "bench/errbench.hpp"
#include "bench/errbench_runs.hpp"
#include "bench/odebench.hpp"
#include "config/scenario.hpp"
#include "io/result_digest.hpp"

namespace fjord::bench {
namespace {

namespace fs = std::filesystem;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The mélange's area as a grid occupancy (MODEL.md, Diagnostics; as
// tools/plot_summer_calving.py measures it): the plane is cut into square
// cells of cell_m and a cell counts when a disk touches it, so the area
// falls as the mélange compacts (its gaps close) and grows as it loosens;
// the disks' own area is fixed.
double occupancy_area_m2(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                         double cell_m) {
    if (x.empty()) return 0.0;
    double x0 = x[0] - r[0], y0 = y[0] - r[0], x1 = x[0] + r[0], y1 = y[0] + r[0];
    for (std::size_t i = 0; i < x.size(); ++i) {
        x0 = std::min(x0, x[i] - r[i]);
        y0 = std::min(y0, y[i] - r[i]);
        x1 = std::max(x1, x[i] + r[i]);
        y1 = std::max(y1, y[i] + r[i]);
    }
    x0 = std::floor(x0 / cell_m) * cell_m;
    y0 = std::floor(y0 / cell_m) * cell_m;
    const auto nx = static_cast<std::size_t>(std::ceil((x1 - x0) / cell_m)) + 1;
    const auto ny = static_cast<std::size_t>(std::ceil((y1 - y0) / cell_m)) + 1;
    std::vector<char> touched(nx * ny, 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
        const auto i0 = static_cast<std::size_t>((x[i] - r[i] - x0) / cell_m),
                   i1 = static_cast<std::size_t>((x[i] + r[i] - x0) / cell_m);
        const auto j0 = static_cast<std::size_t>((y[i] - r[i] - y0) / cell_m),
                   j1 = static_cast<std::size_t>((y[i] + r[i] - y0) / cell_m);
        for (std::size_t a = i0; a <= i1 && a < nx; ++a)
            for (std::size_t b = j0; b <= j1 && b < ny; ++b) {
                // The cell's nearest point to the disk's centre.
                const double cx = x0 + cell_m * static_cast<double>(a), cy = y0 + cell_m * static_cast<double>(b);
                const double dx = std::clamp(x[i], cx, cx + cell_m) - x[i],
                             dy = std::clamp(y[i], cy, cy + cell_m) - y[i];
                if (dx * dx + dy * dy <= r[i] * r[i]) touched[a * ny + b] = 1;
            }
    }
    return static_cast<double>(std::count(touched.begin(), touched.end(), 1)) * cell_m * cell_m;
}

struct Metrics {
    double dt_mean_s = 0;
    double peak_speed_m_s = nan;   // largest width-averaged speed at or after the event's start
    double fastest_m_s = nan;      // fastest iceberg while the block moves
    double front_speed_m_s = nan;  // mean speed of the fast front to the jammed mélange's end
    double front_arrival_s = nan;  // when it gets there, after the event's start
    double min_area = nan;         // smallest occupancy area after the start / the last before it
};

Metrics measure(const fs::path& result, const config::ScenarioConfig& cfg, double threshold_m_s, double cell_m) {
    const melange::CalvingEvent& ev = cfg.melange.calving_events.front();
    const double t0 = ev.start_s, t1 = ev.start_s + ev.duration_s;
    const auto& ch = cfg.melange.channel;
    Metrics m;
    auto series = io::read_result_columns(result, {"/series/time_s", "/series/max_speed_m_s", "/series/dt_s"});
    double dt_sum = 0;
    for (std::size_t k = 0; k < series[0].size(); ++k) {
        dt_sum += series[2][k];
        if (series[0][k] >= t0 && series[0][k] <= t1)
            m.fastest_m_s = std::isnan(m.fastest_m_s) ? series[1][k] : std::max(m.fastest_m_s, series[1][k]);
    }
    m.dt_mean_s = dt_sum / static_cast<double>(std::max<std::size_t>(series[0].size(), 1));

    // The fast front: the farthest profile bin whose width-averaged speed
    // exceeds the threshold; it has arrived once it reaches the jammed
    // mélange's end (its builder's length from the head where a buffer zone
    // lies beyond it, else the farthest bin occupied before the event).
    const auto prof = io::read_result_columns(result, {"/profiles/time_s", "/profiles/x_m", "/profiles/vx_m_s"});
    const std::vector<double>&tp = prof[0], &xb = prof[1], &vx = prof[2];
    const std::size_t bins = xb.size();
    if (bins < 2 || vx.size() != tp.size() * bins)
        throw std::runtime_error(result.string() + ": /profiles/vx_m_s is not rows x bins");
    const double front0 = ch.head_x_m + ch.wall_radius_m;
    double edge = ch.head_x_m + cfg.melange.initial.melange_length_m;
    if (!(cfg.melange.initial.buffer_length_m > 0)) {
        edge = nan;
        for (std::size_t k = 0; k < tp.size() && tp[k] < t0; ++k)
            for (std::size_t b = 0; b < bins; ++b)
                if (!std::isnan(vx[k * bins + b])) edge = std::isnan(edge) ? xb[b] : std::max(edge, xb[b]);
    }
    const double bin_m = xb[1] - xb[0];
    for (std::size_t k = 0; k < tp.size(); ++k) {
        if (tp[k] < t0) continue;
        double front = -std::numeric_limits<double>::infinity();
        for (std::size_t b = 0; b < bins; ++b) {
            const double v = vx[k * bins + b];
            if (std::isnan(v)) continue;
            m.peak_speed_m_s = std::isnan(m.peak_speed_m_s) ? v : std::max(m.peak_speed_m_s, v);
            if (v > threshold_m_s) front = std::max(front, xb[b]);
        }
        if (std::isnan(m.front_arrival_s) && tp[k] > t0 && front >= edge - bin_m) {
            m.front_arrival_s = tp[k] - t0;
            m.front_speed_m_s = (front - front0) / m.front_arrival_s;
        }
    }

    // The mélange's area: icebergs only, without the released block (whose
    // elements keep the terminus disks' radius).
    const std::vector<double> ts = io::read_result_columns(result, {"/snapshots/time_s"})[0];
    double before = nan, least = nan;
    for (std::size_t k = 0; k < ts.size(); ++k) {
        const auto e = io::read_snapshot_columns(result, k, {"x_m", "y_m", "radius_m", "kind"});
        std::vector<double> x, y, r;
        for (std::size_t i = 0; i < e[0].size(); ++i)
            if (e[3][i] == 0.0 && std::fabs(e[2][i] - ch.wall_radius_m) > 1e-9) {
                x.push_back(e[0][i]);
                y.push_back(e[1][i]);
                r.push_back(e[2][i]);
            }
        const double a = occupancy_area_m2(x, y, r, cell_m);
        if (ts[k] < t0)
            before = a;
        else
            least = std::isnan(least) ? a : std::min(least, a);
    }
    if (!(before > 0)) throw std::runtime_error(result.string() + ": no snapshot before the calving event");
    m.min_area = least / before;
    return m;
}

double rel(double x, double ref) { return (x - ref) / ref; }

}  // namespace

int run_errbench_dynamic(const DynamicErrbenchOptions& o, std::ostream& out) {
    if (o.steps_per_collision.empty()) throw std::invalid_argument("errbench dynamic: no steps per collision to run");
    std::vector<double> spc = o.steps_per_collision;
    std::sort(spc.rbegin(), spc.rend());  // the reference first
    const config::ScenarioConfig base = config::load_scenario(o.scenario);
    if (base.melange.calving_events.empty())
        throw std::invalid_argument("errbench dynamic: " + o.scenario.string() + " has no melange.calving_events");
    fs::create_directories(o.out_dir);
    // One built and relaxed mélange for every point (the build stops 1 s in,
    // long before the event).
    const fs::path state = o.out_dir / "summer_build.state.h5";
    if (!fs::exists(state)) fs::remove(o.out_dir / "summer_build.wall");
    const double build_steps =
        run_point(o.scenario,
                  {"run.threads=" + std::to_string(o.threads), "run.end_time_s=1", "output.snapshot_interval_s=0",
                   "output.state_path=" + config::toml_string(state.string())},
                  o.out_dir / "summer_build.h5", out)
            .steps;

    struct Row {
        std::string setting;
        double spc;
        PointRun run;
        Metrics m;
    };
    std::vector<Row> rows;
    const auto point = [&](const std::string& setting, double n) {
        const std::vector<std::string> sets = {"run.threads=" + std::to_string(o.threads),
                                               "melange.initial.state_file=" + config::toml_string(state.string()),
                                               "melange.steps_per_collision=" + toml_real(n),
                                               "melange.dt_safety=" + toml_real(o.dt_safety),
                                               "output.series_interval_s=5",
                                               "output.profile_interval_s=10",
                                               "output.snapshot_interval_s=30"};
        const fs::path result = o.out_dir / ("summer_" + setting + ".h5");
        PointRun run = run_point(o.scenario, sets, result, out);
        run.steps -= build_steps;
        rows.push_back(
            {setting, n, run,
             measure(result, config::load_scenario(o.scenario, sets), o.front_threshold_m_s, o.area_cell_m)});
    };
    for (const double n : spc) point(fmt::format("spc{:g}", n), n);
    point(fmt::format("spc{:g}_floor", spc.front()), 1.001 * spc.front());

    const Row& ref = rows.front();
    std::vector<std::string> lines;
    out << fmt::format(
        "\nsummer calving event against the DEM step (dt_safety {}, the step set by the collisions); "
        "reference: {} steps per collision\n",
        o.dt_safety, ref.spc);
    out << fmt::format("{:<16} {:>5} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9} {:>8} {:>10} {:>8} {:>9} {:>8}\n", "setting",
                       "steps", "dt [ms]", "wall [s]", "speed-up", "peak m/s", "err", "fastest", "err", "front m/s",
                       "err", "min area", "err");
    for (const Row& r : rows) {
        const Metrics& m = r.m;
        const double e_peak = rel(m.peak_speed_m_s, ref.m.peak_speed_m_s),
                     e_fast = rel(m.fastest_m_s, ref.m.fastest_m_s),
                     e_front = rel(m.front_speed_m_s, ref.m.front_speed_m_s), e_area = rel(m.min_area, ref.m.min_area),
                     speedup = ref.run.wall_s / r.run.wall_s;
        lines.push_back(
            fmt::format("{},{:g},{:.6g},{:.6g},{:.0f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
                        "{:.6g},{:.6g},{:.6g}",
                        r.setting, r.spc, m.dt_mean_s, r.run.wall_s, r.run.steps, speedup, m.peak_speed_m_s, e_peak,
                        m.fastest_m_s, e_fast, m.front_speed_m_s, m.front_arrival_s, e_front, m.min_area, e_area,
                        std::max({std::fabs(e_peak), std::fabs(e_fast), std::fabs(e_front), std::fabs(e_area)})));
        out << fmt::format(
            "{:<16} {:>5.4g} {:>9.3g} {:>9.3g} {:>9.3g} {:>9.4g} {:>+7.2f}% {:>9.4g} {:>+7.2f}% {:>10.4g} "
            "{:>+7.2f}% {:>9.4g} {:>+7.2f}%\n",
            r.setting, r.spc, 1e3 * m.dt_mean_s, r.run.wall_s, speedup, m.peak_speed_m_s, 100 * e_peak, m.fastest_m_s,
            100 * e_fast, m.front_speed_m_s, 100 * e_front, m.min_area, 100 * e_area);
    }
    const fs::path csv = o.out_dir / "dynamic.csv";
    write_csv(
        csv,
        "setting,steps_per_collision,dt_mean_s,wall_s,dem_steps,speedup,peak_speed_m_s,rel_error_peak,fastest_m_s,"
        "rel_error_fastest,front_speed_m_s,front_arrival_s,rel_error_front,min_area,rel_error_min_area,"
        "max_abs_rel_error",
        lines);
    out << "wrote " << csv.string() << "\n";
    if (o.plot) plot_csv(o.tools_dir, "plot_errbench.py", csv, o.out_dir / "dynamic.png", out);
    return 0;
}

}  // namespace fjord::bench
