#include "bench/errbench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <ostream>
#include <stdexcept>

#include "bench/errbench_runs.hpp"
#include "bench/odebench.hpp"
#include "config/scenario.hpp"
#include "coupling/run.hpp"
#include "fjord/output_names.hpp"
#include "fjord/units.hpp"
#include "io/result_digest.hpp"
#include "melange/laws/bond.hpp"

namespace fjord::bench {
namespace {

namespace fs = std::filesystem;

constexpr double real_advance_m_per_day = 40.0;
constexpr double spinup_advance_m = 500.0;

// The physical rates of the base scenario, whose file scales them by hand.
std::vector<std::string> physical(const std::string& channel, int threads) {
    return {"melange.channel.shape=" + config::toml_string(channel),
            "melange.terminus.velocity_m_per_day=" + toml_real(real_advance_m_per_day),
            "melange.bonds.damping_rate_per_s=" + toml_real(melange::laws::BondParams{}.damping_rate_per_s),
            "run.threads=" + std::to_string(threads), "output.snapshot_interval_s=0"};
}

struct Series {
    std::vector<double> time_s, force_N_m, scale;
};

Series read_series(const fs::path& result) {
    auto c = io::read_result_columns(result, {"/series/time", "/series/mean_buttressing_force_N_m", "/series/time_scale"});
    return {std::move(c[0]), std::move(c[1]), std::move(c[2])};
}

struct Stats {
    double mean = 0, stderr_ = 0, trend = 0, scale = 0;
};

// Over the rows whose interval lies in (t0, t1]: each row is the mean over
// the equal interval before it.
Stats window_stats(const Series& s, double t0, double t1, std::size_t blocks) {
    std::vector<double> f, S;
    for (std::size_t k = 0; k < s.time_s.size(); ++k)
        if (s.time_s[k] > t0 + 1e-6 * (t1 - t0) && s.time_s[k] <= t1 + 1e-6 * (t1 - t0)) {
            f.push_back(s.force_N_m[k]);
            S.push_back(s.scale[k]);
        }
    if (f.size() < 3 * blocks)
        throw std::runtime_error(fmt::format("errbench: {} series rows in the window, fewer than 3 per block", f.size()));
    Stats r;
    const auto mean = [](auto b, auto e) { return std::accumulate(b, e, 0.0) / static_cast<double>(e - b); };
    r.mean = mean(f.begin(), f.end());
    r.scale = mean(S.begin(), S.end());
    std::vector<double> means;
    for (std::size_t b = 0; b < blocks; ++b)
        means.push_back(mean(f.begin() + static_cast<std::ptrdiff_t>(b * f.size() / blocks),
                             f.begin() + static_cast<std::ptrdiff_t>((b + 1) * f.size() / blocks)));
    double var = 0;
    for (const double m : means) var += (m - r.mean) * (m - r.mean);
    r.stderr_ = std::sqrt(var / static_cast<double>(blocks - 1) / static_cast<double>(blocks));
    const auto third = static_cast<std::ptrdiff_t>(f.size() / 3);
    r.trend = mean(f.end() - third, f.end()) - mean(f.begin(), f.begin() + third);
    return r;
}

}  // namespace

int run_errbench(const ErrbenchOptions& o, std::ostream& out) {
    if (o.scales.empty() && !o.automatic) throw std::invalid_argument("errbench: no time scale to run");
    for (const double S : o.scales)
        if (!(S >= 1.0)) throw std::invalid_argument("errbench: a time scale must be >= 1, got " + std::to_string(S));
    const fs::path& scenario = o.scenario;
    fs::create_directories(o.out_dir);
    const double spin_s = spinup_advance_m / real_advance_m_per_day * units::seconds_per_day;
    const double t0 = spin_s + o.settle_days * units::seconds_per_day;
    const double t1 = t0 + o.window_days * units::seconds_per_day;
    const double row_s = (t1 - t0) / static_cast<double>(20 * o.blocks);
    std::vector<double> scales = o.scales;
    std::sort(scales.begin(), scales.end());
    std::vector<ErrbenchRow> rows;
    for (const std::string& channel : o.channels) {
        const fs::path state = o.out_dir / ("spinup_" + channel + ".state.h5");
        std::vector<std::string> spin = physical(channel, o.threads);
        spin.insert(spin.end(), {"melange.sea_ice.thickness_m=0", "melange.sea_ice.refreeze_interval_s=" + toml_real(spin_s + 1),
                                 "melange.time_scale.mode=\"fixed\"", "melange.time_scale.value=" + toml_real(o.spinup_scale),
                                 "run.end_time_s=" + toml_real(spin_s), "output.series_interval_s=3600",
                                 "output.profile_interval_s=86400", "output.state_path=" + config::toml_string(state.string())});
        if (!fs::exists(state)) fs::remove(o.out_dir / ("spinup_" + channel + ".wall"));
        // (A point's step count goes on from its state's: the spin-up's are not its own.)
        const double spin_steps = run_point(scenario, spin, o.out_dir / ("spinup_" + channel + ".h5"), out).steps;
        const auto point = [&](const std::string& setting, const std::vector<std::string>& scale_keys) {
            std::vector<std::string> sets = physical(channel, o.threads);
            sets.insert(sets.end(), {"melange.initial.state_file=" + config::toml_string(state.string()),
                                     "melange.sea_ice.thickness_m=" + toml_real(o.sea_ice_m), "melange.sea_ice.landfast=true",
                                     "melange.sea_ice.refreeze_interval_s=86400", "run.end_time_s=" + toml_real(t1),
                                     "output.series_interval_s=" + toml_real(row_s), "output.profile_interval_s=" + toml_real(t1 - t0)});
            sets.insert(sets.end(), scale_keys.begin(), scale_keys.end());
            const fs::path result = o.out_dir / (channel + "_" + setting + ".h5");
            const PointRun d = run_point(scenario, sets, result, out);
            const Stats st = window_stats(read_series(result), t0, t1, o.blocks);
            ErrbenchRow r;
            r.channel = channel;
            r.setting = setting;
            r.scale = st.scale;
            r.wall_s = d.wall_s;
            r.steps = d.steps - spin_steps;
            r.mean_force_N_m = st.mean;
            r.stderr_N_m = st.stderr_;
            r.trend_N_m = st.trend;
            rows.push_back(r);
        };
        const std::size_t first = rows.size();
        for (const double S : scales)
            point(fmt::format("S{:g}", S),
                  {"melange.time_scale.mode=\"fixed\"", "melange.time_scale.value=" + toml_real(S)});
        if (o.automatic)
            point("auto", {"melange.time_scale.mode=\"auto\"",
                           "melange.time_scale.max=" + toml_real(scales.empty() ? 1000.0 : scales.back())});
        const ErrbenchRow ref = rows[first];
        for (std::size_t k = first; k < rows.size(); ++k) {
            ErrbenchRow& r = rows[k];
            r.rel_error = (r.mean_force_N_m - ref.mean_force_N_m) / ref.mean_force_N_m;
            r.rel_stat_error = k == first ? r.stderr_N_m / std::fabs(ref.mean_force_N_m)
                                          : std::hypot(r.stderr_N_m, ref.stderr_N_m) / std::fabs(ref.mean_force_N_m);
            r.speedup = ref.wall_s / r.wall_s;
        }
    }
    const fs::path csv = o.out_dir / "quasi_static.csv";
    std::vector<std::string> lines;
    for (const ErrbenchRow& r : rows)
        lines.push_back(fmt::format("{},{},{:.6g},{:.6g},{:.0f},{:.8g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", r.channel,
                                    r.setting, r.scale, r.wall_s, r.steps, r.mean_force_N_m, r.stderr_N_m, r.trend_N_m,
                                    r.rel_error, r.rel_stat_error, r.speedup));
    write_csv(csv,
              "channel,setting,time_scale,wall_s,dem_steps,mean_force_N_m,stderr_N_m,trend_N_m,rel_error,"
              "rel_stat_error,speedup",
              lines);
    out << fmt::format("\nquasi-static time scaling: {} m of landfast sea ice, terminus at {} m/day; window {} days "
                       "after {} days of bonded loading; reference: the smallest S of each channel\n",
                       o.sea_ice_m, real_advance_m_per_day, o.window_days, o.settle_days);
    out << fmt::format("{:<9} {:<7} {:>8} {:>10} {:>12} {:>11} {:>11} {:>10} {:>9} {:>8}\n", "channel", "setting", "S",
                       "wall [s]", "force [N/m]", "+- [N/m]", "trend [N/m]", "rel. err", "+- stat", "speed-up");
    for (const ErrbenchRow& r : rows)
        out << fmt::format("{:<9} {:<7} {:>8.4g} {:>10.4g} {:>12.4g} {:>11.3g} {:>11.3g} {:>10.3g} {:>9.2g} {:>8.3g}\n",
                           r.channel, r.setting, r.scale, r.wall_s, r.mean_force_N_m, r.stderr_N_m, r.trend_N_m,
                           r.rel_error, r.rel_stat_error, r.speedup);
    out << "wrote " << csv.string() << "\n";
    if (o.plot) plot_csv(o.tools_dir, "plot_errbench.py", csv, o.out_dir / "quasi_static.png", out);
    return 0;
}

}  // namespace fjord::bench
