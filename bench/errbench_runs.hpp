#pragma once
// What the three `fjord errbench` studies share: running one point of a
// study (a scenario with overrides) unless an identical one is already done,
// and writing a table as CSV beside the runs.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace fjord::bench {

// x as a TOML value that reads back as the same double.
std::string toml_real(double x);

struct PointRun {
    double wall_s = 0;  // of the run, kept from an earlier errbench when reused
    double steps = 0;   // DEM steps of the run (a continued state's count goes on from its own)
};

// Runs `scenario` with `sets` and output.path = out, unless out is a result
// of an earlier errbench of this program version with exactly these
// overrides (its note `out`.wall holds the wall time, the steps, the
// version and the overrides); any other result is run again.
PointRun run_point(const std::filesystem::path& scenario, std::vector<std::string> sets,
                   const std::filesystem::path& out, std::ostream& log);

// A CSV table written whole or not at all (a temporary renamed over `path`).
void write_csv(const std::filesystem::path& path, const std::string& header, const std::vector<std::string>& lines);

}  // namespace fjord::bench
