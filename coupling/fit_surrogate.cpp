#include "coupling/fit_surrogate.hpp"

#include <fmt/format.h>

#include <cmath>

#include "forcing/surrogate_fit.hpp"
#include "io/series_window.hpp"

namespace fjord::coupling {

SurrogateFitReport fit_surrogate_to_results(const std::vector<std::filesystem::path>& results, double window_s) {
    std::vector<forcing::SurrogatePoint> points;
    std::vector<io::SeriesWindowMean> means;
    for (const auto& r : results) {
        means.push_back(io::read_series_window_mean(r, window_s));
        points.push_back({means.back().sea_ice_thickness_m, means.back().buttressing_force_N_m});
    }
    const forcing::SurrogateFit fit = forcing::fit_surrogate(points);
    const forcing::SurrogateMelange& law = fit.law;
    const auto value = [&](double h) {
        return law.open_water_force_N_m + law.sea_ice_force_N_m * std::pow(h / law.reference_thickness_m, law.exponent);
    };
    SurrogateFitReport out;
    out.table = fmt::format("{:>10} {:>14} {:>14} {:>7}  {}\n", "h_si [m]", "DEM F [N/m]", "law F [N/m]", "rows",
                            "file (window)");
    for (std::size_t k = 0; k < points.size(); ++k)
        out.table += fmt::format("{:>10.4g} {:>14.5g} {:>14.5g} {:>7}  {} ({:.6g}-{:.6g} s)\n", points[k].thickness_m,
                                 points[k].force_N_m, value(points[k].thickness_m), means[k].rows,
                                 results[k].string(), means[k].start_s, means[k].end_s);
    const double relative = fit.mean_force_N_m != 0 ? fit.rms_residual_N_m / std::abs(fit.mean_force_N_m) : 0.0;
    out.table += fmt::format("F_m = {:.5g} + {:.5g} (h_si / {:g} m)^{:.4g} N/m; rms residual {:.4g} N/m, {:.3g} % of "
                             "the mean force {:.4g} N/m, over {} points\n",
                             law.open_water_force_N_m, law.sea_ice_force_N_m, law.reference_thickness_m, law.exponent,
                             fit.rms_residual_N_m, 100 * relative, fit.mean_force_N_m, points.size());
    out.toml = fmt::format(
        "# fitted by fjord fit-surrogate to {} DEM results, mean force over the last {:g} s of each;\n"
        "# rms residual {:.4g} N/m ({:.3g} % of the mean force)\n"
        "[melange.surrogate]\nopen_water_force_N_m = {:.8g}\nsea_ice_force_N_m = {:.8g}\n"
        "reference_thickness_m = {:.8g}\nexponent = {:.8g}\n",
        points.size(), window_s, fit.rms_residual_N_m, 100 * relative, law.open_water_force_N_m,
        law.sea_ice_force_N_m, law.reference_thickness_m, law.exponent);
    return out;
}

}  // namespace fjord::coupling
