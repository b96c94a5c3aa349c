#pragma once
// Time mean of a series over a window (by default the last half of a run)
// and its standard error
// from block averages (Flyvbjerg & Petersen 1989, J. Chem. Phys. 91:461):
// successive rows of a mélange's force are correlated, so the spread of
// single rows underestimates the error of their mean; the means of long
// contiguous blocks are nearly independent, and sd(block means)/sqrt(B) is
// the standard error of the mean.
//
// How the blocks are chosen: B = 10 blocks (9 degrees of freedom: the error
// estimate itself is uncertain by ~1/sqrt(2*9) = 24 %), each of
// b = floor(n / B) rows, the last B*b rows of the window (the up to B-1
// rows left over are the oldest). With fewer than 2 * 10 rows there are
// only floor(n / 2) blocks of 2 rows; below 4 rows no error is given (NaN).
// The blocks are only as good as their length against the force's
// correlation time: the table records the block length in seconds, and an
// error from blocks shorter than the jamming/unjamming cycles (minutes to
// an hour in the sweeps here) is too small.
#include <cmath>
#include <cstddef>
#include <span>

namespace fjord::ensemble {

// Steady state. The trend is the change across the window of the straight
// line fitted (least squares) to the block means against their times, with
// its standard error from the scatter of the block means about that line
// (B - 2 degrees of freedom). A window counts as steady when the trend is
// within twice its standard error: no drift is detectable at about 95 %.
// (Asking the trend to lie within the standard error of the mean instead
// would fail most windows of pure noise: with B = 10 independent blocks the
// trend's own error is sqrt(12 B / (B^2 - 1)) ~ 3.5 times the mean's.)
// collect's table holds the trend, its error and the mean's error, so
// either reading can be checked.
//
// The trend test misses a jump: a jam forming late in the window inflates
// the scatter about the line as much as the line's slope, and passes (the
// headline sweep's m054: 1.4-6e6 N/m for 26 days, then 1.3e8 N/m by the
// end). So a window is steady only if, besides, no single block mean is an
// outlier by Grubbs' test at 5 % (Grubbs 1969, Technometrics 11:1, the
// two-sided test for one outlier): G = max |block mean - mean of blocks| /
// sd(block means) within G_crit = (B-1)/sqrt(B) sqrt(t^2 / (B-2+t^2)),
// t the upper alpha/(2B) point of Student's t with B-2 degrees of freedom
// (2.29 for B = 10). A window whose mean one block dominates is not a
// statistically steady mean, whether the jam drifts or comes and goes. Each
// test alone calls ~5 % of pure-noise windows unsteady, so both together
// up to ~10 %.
struct BlockMean {
    double window_start_s = 0, window_end_s = 0;  // rows with window_start_s <= t <= window_end_s
    std::size_t rows = 0;                 // rows in the window
    double mean = 0;                      // mean of all rows in the window (NaN if none)
    std::size_t blocks = 0;               // 0: no error estimate
    double block_length_s = 0;            // time spanned by one block (b rows at the series' spacing)
    double standard_error = 0;            // NaN without blocks
    double trend = 0;                     // fitted change across the window (NaN below 3 blocks)
    double trend_standard_error = 0;      // its standard error (NaN below 3 blocks)
    double outlier_g = 0;                 // Grubbs' G of the block means (NaN below 3 blocks; 0 if all equal)
    double outlier_g_critical = 0;        // its 5 % critical value for this many blocks (NaN below 3)
    bool trend_steady() const { return std::fabs(trend) <= 2.0 * trend_standard_error; }  // false when NaN
    bool no_outlier_block() const { return outlier_g <= outlier_g_critical; }          // false when NaN
    bool steady() const { return trend_steady() && no_outlier_block(); }
};

// Grubbs' two-sided 5 % critical value of G for n values (n >= 3).
double grubbs_critical(std::size_t n);

inline constexpr std::size_t k_blocks = 10;

// The window is the second half of [time.front(), time.back()]. time and
// values have the same length; time ascending.
BlockMean last_half_block_mean(std::span<const double> time_s, std::span<const double> values);
// The window is [window_start_s, time.back()].
BlockMean window_block_mean(std::span<const double> time_s, std::span<const double> values, double window_start_s);

}  // namespace fjord::ensemble
