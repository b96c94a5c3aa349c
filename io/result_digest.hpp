#pragma once
// What an ensemble's summary needs of one result file (fjord sweep
// collect), read without HDF5 outside io/.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fjord::io {

struct ResultDigest {
    bool complete = false;     // /config attribute complete = 1
    std::string status;        // /config attribute status ("complete", "running", "failed: ..."), if any
    std::string scenario_toml; // /config/scenario_toml
    std::vector<double> series_time_s, buttressing_force_N_m;  // /series (mélange runs; else empty)
    std::vector<double> mean_buttressing_force_N_m;             // /series, the mean since the previous row (empty if absent)
    std::optional<std::uint64_t> final_bond_count;              // last /series/bond_count
    std::optional<std::size_t> event_rows;                      // rows of /events (glacier and coupled runs)
    double end_time_s = 0;     // the latest time of /series and /glacier (0 if neither has rows)
};

// InputError naming the file for one that is missing or not a fjord result.
ResultDigest read_result_digest(const std::filesystem::path& result);

// Numeric datasets of a result as doubles (counts converted), e.g.
// "/series/time": InputError naming the file and the dataset if one is absent.
std::vector<std::vector<double>> read_result_columns(const std::filesystem::path& result,
                                                     const std::vector<std::string>& datasets);

// Datasets of the index-th snapshot group (/snapshots/NNNNNN/<name>, e.g.
// "x_m"), as read_result_columns reads them.
std::vector<std::vector<double>> read_snapshot_columns(const std::filesystem::path& result, std::size_t index,
                                                       const std::vector<std::string>& names);

// One column of a table file: doubles, counts or text, with its units and words.
struct TableColumn {
    std::string name, units, description;
    std::vector<double> reals;
    std::vector<std::uint64_t> counts;
    std::vector<std::string> texts;
    enum class Kind { real, count, text } kind = Kind::real;
};

// A table as an HDF5 file, one 1-D dataset per column (a column whose name
// has a '/' goes into that group), each with units and long_name; the
// attribute `title` on the root. Written to a temporary beside `path` and
// renamed over it when complete.
void write_table_file(const std::filesystem::path& path, const std::vector<TableColumn>& columns,
                      const std::string& title);

}  // namespace fjord::io
