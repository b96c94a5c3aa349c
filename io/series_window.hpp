#pragma once
// Reading a mélange result's time series back: the means over a window at
// the end of the run, as the sea-ice sweep's points are read
// (tools/plot_buttressing_sweep.py averages the same way).
#include <cstddef>
#include <filesystem>

namespace fjord::io {

struct SeriesWindowMean {
    double start_s = 0, end_s = 0;        // the window: the last window_s of /series
    std::size_t rows = 0;                 // rows in it
    double sea_ice_thickness_m = 0;       // mean of /series/sea_ice_thickness_m
    double buttressing_force_N_m = 0;     // mean of /series/buttressing_force_N_m
};

// Throws fjord::InputError naming the file for one that is missing, not a
// finished fjord result, has no /series (not a mélange run) or no row in the window.
SeriesWindowMean read_series_window_mean(const std::filesystem::path& result, double window_s);

}  // namespace fjord::io
