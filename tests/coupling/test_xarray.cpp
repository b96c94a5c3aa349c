// xarray opens each group of the results of real runs (a shortened
// quickstart, a year of the glacier scenario) with engine h5netcdf:
// tests/io/open_with_xarray.py --present checks dimensions, coordinates,
// units, long_name, calendar and flags of every group the file has.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "config/scenario.hpp"
#include "coupling/run.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using fjord::testing::TempDir;

namespace {

// Runs the check script on a result; its exit status and what it printed.
std::pair<int, std::string> open_with_xarray(const fs::path& result, const fs::path& dir) {
    const fs::path log = dir / "xarray.txt";
    const std::string script = FJORD_SOURCE_DIR "/tests/io/open_with_xarray.py";
    const int status = std::system(("/usr/bin/python3 '" + script + "' '" + result.string() + "' --present > '" +
                                    log.string() + "' 2>&1")
                                       .c_str());
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    return {status, text.str()};
}

}  // namespace

TEST_CASE("xarray opens each group of a quickstart result and of a glacier result", "[coupling][xarray][long]") {
    const TempDir dir;
    const fs::path quick = dir.path() / "quickstart.h5", glacier = dir.path() / "glacier.h5";
    fjord::coupling::run_scenario(fjord::config::load_scenario(
        FJORD_SOURCE_DIR "/scenarios/quickstart.toml",
        {"run.end_time_s=1200.0", "output.snapshot_interval_s=600.0", "output.path=\"" + quick.string() + "\""}));
    fjord::coupling::run_scenario(fjord::config::load_scenario(
        FJORD_SOURCE_DIR "/scenarios/glacier_seasonal.toml",
        {"run.end_time_s=31536000.0", "output.path=\"" + glacier.string() + "\""}));
    for (const fs::path& result : {quick, glacier}) {
        const auto [status, text] = open_with_xarray(result, dir.path());
        INFO(result.filename() << ":\n" << text);
        CHECK(status == 0);
        CHECK(text.find("0 failed checks") != std::string::npos);
    }
}
