#include "forcing/surrogate_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fjord/error.hpp"

namespace fjord::forcing {
namespace {

struct Linear {
    double open, ice, sum_squares;
};

// The best F_open, F_ice >= 0 for the shape s_k = (h_k/h_ref)^p.
Linear best_linear(const std::vector<SurrogatePoint>& pts, double h_ref, double p) {
    const double n = static_cast<double>(pts.size());
    double ss = 0, s = 0, sf = 0, f = 0;
    for (const SurrogatePoint& q : pts) {
        const double x = std::pow(q.thickness_m / h_ref, p);
        ss += x * x;
        s += x;
        sf += x * q.force_N_m;
        f += q.force_N_m;
    }
    const auto residual = [&](double open, double ice) {
        double r = 0;
        for (const SurrogatePoint& q : pts) {
            const double e = open + ice * std::pow(q.thickness_m / h_ref, p) - q.force_N_m;
            r += e * e;
        }
        return r;
    };
    const double det = n * ss - s * s;
    Linear best{0, 0, std::numeric_limits<double>::infinity()};
    const auto consider = [&](double open, double ice) {
        if (open < 0 || ice < 0) return;
        if (const double r = residual(open, ice); r < best.sum_squares) best = {open, ice, r};
    };
    if (det > 0) consider((ss * f - s * sf) / det, (n * sf - s * f) / det);  // unconstrained
    consider(std::max(0.0, f / n), 0.0);                                     // F_ice = 0
    consider(0.0, ss > 0 ? std::max(0.0, sf / ss) : 0.0);                    // F_open = 0
    return best;
}

}  // namespace

SurrogateFit fit_surrogate(const std::vector<SurrogatePoint>& points, double reference_thickness_m) {
    if (points.size() < 3)
        throw InputError("fit-surrogate: " + std::to_string(points.size()) +
                         " result files give too few points for the law's three parameters; give at least 3");
    const auto [lo, hi] = std::minmax_element(points.begin(), points.end(), [](const auto& a, const auto& b) {
        return a.thickness_m < b.thickness_m;
    });
    if (!(hi->thickness_m > lo->thickness_m))
        throw InputError("fit-surrogate: every result file has the same sea-ice thickness; the law needs runs at "
                         "several thicknesses (the sea-ice sweep)");
    const auto cost = [&](double p) { return best_linear(points, reference_thickness_m, p).sum_squares; };
    // Scan, then refine the best bracket by golden sections.
    constexpr double p_min = 0.1, p_max = 4.0;
    constexpr int grid = 40;
    int best = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= grid; ++k)
        if (const double c = cost(p_min + (p_max - p_min) * k / grid); c < best_cost) {
            best_cost = c;
            best = k;
        }
    double a = p_min + (p_max - p_min) * std::max(0, best - 1) / grid;
    double b = p_min + (p_max - p_min) * std::min(grid, best + 1) / grid;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double c = b - g * (b - a), d = a + g * (b - a);
    for (int it = 0; it < 80; ++it) {
        if (cost(c) < cost(d))
            b = d;
        else
            a = c;
        c = b - g * (b - a);
        d = a + g * (b - a);
    }
    const double p = 0.5 * (a + b);
    const Linear l = best_linear(points, reference_thickness_m, p);
    SurrogateFit fit;
    fit.law = {l.open, l.ice, reference_thickness_m, p};
    fit.rms_residual_N_m = std::sqrt(l.sum_squares / static_cast<double>(points.size()));
    for (const SurrogatePoint& q : points) fit.mean_force_N_m += q.force_N_m / static_cast<double>(points.size());
    return fit;
}

}  // namespace fjord::forcing
