#pragma once
// `fjord fit-surrogate RESULTS... [--window-s W] [--out FILE.toml]`: the
// surrogate mélange force law fitted to DEM results (forcing/surrogate_fit.hpp),
// one point per result file: its mean sea-ice thickness and mean
// buttressing force over the last W seconds of /series.
#include <filesystem>
#include <string>
#include <vector>

namespace fjord::coupling {

struct SurrogateFitReport {
    std::string table;  // one line per point with the law's value, and the fit's residual
    std::string toml;   // [melange.surrogate] with the fitted keys, residual in a comment
};

// Throws fjord::InputError for an unreadable or unsuitable file, and for too few or degenerate points.
SurrogateFitReport fit_surrogate_to_results(const std::vector<std::filesystem::path>& results, double window_s);

}  // namespace fjord::coupling
