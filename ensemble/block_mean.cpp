#include "ensemble/block_mean.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace fjord::ensemble {

double grubbs_critical(std::size_t n) {
    if (n < 3) throw std::invalid_argument("grubbs_critical: needs at least 3 values");
    const double b = static_cast<double>(n);
    const boost::math::students_t dist(b - 2.0);
    const double t = boost::math::quantile(boost::math::complement(dist, 0.05 / (2.0 * b)));
    return (b - 1.0) / std::sqrt(b) * std::sqrt(t * t / (b - 2.0 + t * t));
}

BlockMean last_half_block_mean(std::span<const double> time_s, std::span<const double> values) {
    const double start = time_s.empty() ? 0.0 : time_s.front() + 0.5 * (time_s.back() - time_s.front());
    return window_block_mean(time_s, values, start);
}

BlockMean window_block_mean(std::span<const double> time_s, std::span<const double> values, double window_start_s) {
    if (time_s.size() != values.size()) throw std::invalid_argument("window_block_mean: time and values differ in length");
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    BlockMean m;
    m.mean = m.standard_error = m.block_length_s = m.trend = m.trend_standard_error = nan;
    m.outlier_g = m.outlier_g_critical = nan;
    if (time_s.empty()) return m;
    m.window_end_s = time_s.back();
    m.window_start_s = window_start_s;
    std::size_t first = 0;
    while (first < time_s.size() && time_s[first] < m.window_start_s) ++first;
    m.rows = time_s.size() - first;
    if (m.rows == 0) return m;
    double sum = 0;
    for (std::size_t k = first; k < time_s.size(); ++k) sum += values[k];
    m.mean = sum / static_cast<double>(m.rows);
    const std::size_t blocks = m.rows >= 2 * k_blocks ? k_blocks : m.rows / 2;
    if (blocks < 2) return m;
    const std::size_t b = m.rows / blocks;
    const std::size_t start = time_s.size() - blocks * b;
    std::vector<double> means(blocks, 0.0), centres(blocks, 0.0);
    for (std::size_t j = 0; j < blocks; ++j) {
        for (std::size_t k = 0; k < b; ++k) {
            means[j] += values[start + j * b + k];
            centres[j] += time_s[start + j * b + k];
        }
        means[j] /= static_cast<double>(b);
        centres[j] /= static_cast<double>(b);
    }
    double grand = 0;
    for (const double x : means) grand += x;
    grand /= static_cast<double>(blocks);
    double ss = 0;
    for (const double x : means) ss += (x - grand) * (x - grand);
    m.blocks = blocks;
    m.standard_error = std::sqrt(ss / static_cast<double>(blocks - 1) / static_cast<double>(blocks));
    // Row spacing from the blocks' own span (the last row may sit off the series interval).
    m.block_length_s = (time_s.back() - time_s[start]) * static_cast<double>(b) / static_cast<double>(blocks * b - 1);
    if (blocks < 3) return m;
    double largest = 0;
    for (const double x : means) largest = std::max(largest, std::fabs(x - grand));
    const double sd = std::sqrt(ss / static_cast<double>(blocks - 1));
    m.outlier_g = sd > 0 ? largest / sd : 0.0;
    m.outlier_g_critical = grubbs_critical(blocks);
    double tc = 0;
    for (const double t : centres) tc += t;
    tc /= static_cast<double>(blocks);
    double stt = 0, sty = 0;
    for (std::size_t j = 0; j < blocks; ++j) {
        stt += (centres[j] - tc) * (centres[j] - tc);
        sty += (centres[j] - tc) * (means[j] - grand);
    }
    if (!(stt > 0)) return m;
    const double slope = sty / stt;
    double rss = 0;
    for (std::size_t j = 0; j < blocks; ++j) {
        const double r = means[j] - grand - slope * (centres[j] - tc);
        rss += r * r;
    }
    const double span = m.window_end_s - m.window_start_s;
    m.trend = slope * span;
    m.trend_standard_error = std::sqrt(rss / static_cast<double>(blocks - 2) / stt) * span;
    return m;
}

}  // namespace fjord::ensemble
