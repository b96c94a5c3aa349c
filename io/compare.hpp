#pragma once
// Two result files compared dataset by dataset: what `fjord compare` and
// `fjord rerun` report, and what the resume tests check. Values are compared
// bit for bit (so NaN equals NaN); floating-point datasets also report
// their largest relative difference, for runs that are expected to agree
// only within a tolerance (other thread counts: docs/results.md).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fjord::io {

struct DatasetDifference {
    std::string path;
    std::string what;                // "shape 10 vs 12", "values", "only in the first file", ...
    double max_relative_difference;  // floating-point values of equal shape; otherwise infinity
};

struct Comparison {
    std::size_t datasets = 0;  // compared
    std::vector<DatasetDifference> differences;
    bool identical() const { return differences.empty(); }
    std::string text() const;  // one line per difference, then a total
};

// Every dataset of a and b except the run's wall-clock and log records
// (/config/run_log, its dimension /config/line, /config/summary) and those
// whose path is in skip. InputError for a file that is not HDF5.
Comparison compare_results(const std::filesystem::path& a, const std::filesystem::path& b,
                           const std::vector<std::string>& skip = {});

}  // namespace fjord::io
