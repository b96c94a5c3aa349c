// Resource bounds at load (config/bounds.cpp, common/fjord/limits.hpp): keys
// each in range but together asking for a run that never ends or fills the
// disk are refused before any work, naming the keys, the count, the limit and
// the fix; a scenario just inside each limit loads.
#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "config/bounds.hpp"  // internal: expected_iceberg_count, against the builder's sampler
#include "config/scenario.hpp"
#include "fjord/error.hpp"
#include "fjord/limits.hpp"
#include "melange/scene/channel.hpp"

using Catch::Matchers::Contains;
using fjord::config::load_scenario;
using fjord::config::load_scenario_text;

namespace {

const std::string quickstart = FJORD_SOURCE_DIR "/scenarios/quickstart.toml";             // coupled
const std::string glacier_seasonal = FJORD_SOURCE_DIR "/scenarios/glacier_seasonal.toml";  // glacier only

// The refusal of a melange-only scenario (the defaults) with these keys, or "".
std::string refusal(const std::string& text) {
    try {
        load_scenario_text(text, "/base/dir");
    } catch (const fjord::InputError& e) {
        return e.what();
    }
    return {};
}

std::string refusal_of(const std::string& file, const std::vector<std::string>& sets) {
    try {
        load_scenario(file, sets);
    } catch (const fjord::InputError& e) {
        return e.what();
    }
    return {};
}

}  // namespace

TEST_CASE("a DEM step so small the run would never end is refused at load", "[config][bounds]") {
    CHECK_THAT(refusal("melange.dt_s = 1e-300\n"),
               Contains("key 'melange.dt_s' = 1e-300 with key 'run.end_time_s' = 10800.0 gives 1.08e+304 DEM steps; "
                        "the limit is 1e+12: raise melange.dt_s"));
    CHECK_THAT(refusal("run.end_time_s = 1e4\nmelange.dt_s = 0.9e-8\n"), Contains("DEM steps"));
    CHECK(refusal("run.end_time_s = 1e4\nmelange.dt_s = 1.1e-8\n").empty());
    CHECK(refusal("melange.dt_s = 0\n").empty());  // the scene's own step: checked once the scene is built
}

TEST_CASE("output intervals so small the result grows without bound are refused at load", "[config][bounds]") {
    CHECK_THAT(refusal("output.series_interval_s = 1e-9\nrun.end_time_s = 1e7\n"),
               Contains("key 'output.series_interval_s' = 1e-09 with key 'run.end_time_s' = 1e+07 gives 1e+16 "
                        "series rows; the limit is 1e+08: raise output.series_interval_s"));
    CHECK(refusal("output.series_interval_s = 1.1e-4\n").empty());  // 9.8e7 rows
    CHECK_THAT(refusal("output.profile_interval_s = 1e-5\n"),
               Contains("key 'output.profile_interval_s' = 1e-05") && Contains("profile rows; the limit is 1e+08"));
    CHECK_THAT(refusal("output.snapshot_interval_s = 1e-3\n"),
               Contains("key 'output.snapshot_interval_s' = 0.001") &&
                   Contains("gives 1.08e+07 snapshots; the limit is 1e+06: raise output.snapshot_interval_s"));
    CHECK(refusal("output.snapshot_interval_s = 0.011\n").empty());
    CHECK(refusal("output.snapshot_interval_s = 0\n").empty());  // none
}

TEST_CASE("profile bins and profile values are bounded", "[config][bounds]") {
    CHECK_THAT(refusal("output.profile_bin_m = 1e-3\n"),
               Contains("key 'output.profile_bin_m' = 0.001 over key 'melange.channel.length_m' = 20000.0 gives "
                        "2e+07 profile bins; the limit is 1e+06: raise output.profile_bin_m"));
    CHECK(refusal("output.profile_bin_m = 0.021\n").empty());
    // 20000 bins, 108001 profiles: 2.2e9 values.
    CHECK_THAT(refusal("output.profile_bin_m = 1\noutput.profile_interval_s = 0.1\n"),
               Contains("2.16e+09 profile values; the limit is 1e+09: raise output.profile_bin_m or "
                        "output.profile_interval_s"));
    CHECK(refusal("output.profile_bin_m = 1\noutput.profile_interval_s = 0.3\n").empty());
}

TEST_CASE("periodic checks are bounded only when they happen", "[config][bounds]") {
    CHECK_THAT(refusal("melange.outflow.enabled = true\nmelange.outflow.interval_s = 1e-5\n"),
               Contains("key 'melange.outflow.interval_s' = 1e-05") && Contains("outflow checks; the limit is 1e+08"));
    CHECK(refusal("melange.outflow.enabled = false\nmelange.outflow.interval_s = 1e-5\n").empty());
    CHECK_THAT(refusal("melange.sea_ice.refreeze_interval_s = 1e-5\n"),
               Contains("key 'melange.sea_ice.refreeze_interval_s' = 1e-05") && Contains("refreezes"));
    CHECK(refusal("melange.sea_ice.refreeze = \"continuous\"\nmelange.sea_ice.refreeze_interval_s = 1e-5\n").empty());
}

TEST_CASE("a built channel's static disks, its extent and its icebergs are bounded", "[config][bounds]") {
    CHECK_THAT(refusal("melange.channel.length_m = 1e300\n"),
               Contains("reaches 1e+300 m from the origin; the limit is 1e+08 m"));
    CHECK_THAT(refusal("melange.channel.length_m = 1e6\nmelange.channel.wall_spacing_m = 1\n"),
               Contains("melange.channel.* (key 'length_m' = 1e+06") &&
                   Contains("key 'wall_spacing_m' = 1.0") &&
                   Contains("gives 2e+06 static disks (walls and terminus line); the limit is 1e+06: raise "
                            "melange.channel.wall_spacing_m"));
    CHECK(refusal("melange.channel.length_m = 1e6\nmelange.channel.wall_spacing_m = 2.5\n").empty());
    CHECK_THAT(refusal("melange.channel.head_x_m = 2e8\n"), Contains("key 'melange.channel.head_x_m' = 2e+08") &&
                                                               Contains("reaches 2e+08 m from the origin"));
    CHECK(refusal("melange.channel.head_x_m = -9e7\n").empty());
    // Radii of about 0.6 m over the default 12 km by 5 km of mélange: 3.6e7 icebergs.
    const std::string small = "[melange.initial]\nradius_min_m = 0.2\nradius_max_m = 1\nlog_radius_mean = -0.5\n"
                              "log_radius_sd = 0.5\n";
    CHECK_THAT(refusal(small), Contains("key 'melange.initial.radius_min_m' = 0.2") &&
                                   Contains("icebergs (expected); the limit is 1e+07: shorten "
                                            "melange.initial.melange_length_m or raise melange.initial.radius_min_m"));
    CHECK(refusal(small + "melange_length_m = 2000\n").empty());
}

TEST_CASE("the expected iceberg count is the builder's count", "[config][bounds]") {
    // The builder draws radii until their area reaches packing x area.
    for (const auto& [mean, sd, r_min, r_max] : {std::array{4.2, 0.7, 15.0, 400.0}, std::array{-0.5, 0.5, 0.2, 1.0},
                                                  std::array{3.0, 1.5, 10.0, 500.0}}) {
        fjord::melange::SizeDistribution s;
        s.log_radius_mean = mean;
        s.log_radius_sd = sd;
        s.radius_min_m = r_min;
        s.radius_max_m = r_max;
        const double area = 3000.0 * r_max * r_max;
        std::mt19937_64 rng(7);
        const double drawn =
            static_cast<double>(fjord::melange::sample_radii_to_area(s, 0.75 * area, rng).size());
        INFO("ln r ~ N(" << mean << ", " << sd << ") in [" << r_min << ", " << r_max << "]: drawn " << drawn);
        CHECK(fjord::config::detail::expected_iceberg_count(s, area, 0.75) == Approx(drawn).epsilon(0.05));
    }
}

TEST_CASE("a coupled run bounds its exchanges, a glacier run its rows and solver steps", "[config][bounds]") {
    CHECK(refusal_of(quickstart, {}).empty());
    CHECK_THAT(refusal_of(quickstart, {"coupling.dt_min_s=1e-5"}),
               Contains("key 'coupling.dt_min_s' = 1e-05 with key 'run.end_time_s' = 10800.0 gives 1.08e+09 exchanges "
                        "(at most); the limit is 1e+08: raise coupling.dt_min_s"));
    CHECK(refusal_of(glacier_seasonal, {}).empty());
    CHECK_THAT(refusal_of(glacier_seasonal, {"output.glacier_interval_s=0.1"}),
               Contains("key 'output.glacier_interval_s' = 0.1") && Contains("glacier rows; the limit is 1e+08"));
    CHECK_THAT(refusal_of(glacier_seasonal, {"glacier.numerics.max_step_s=0.1"}),
               Contains("key 'glacier.numerics.max_step_s' = 0.1") &&
                   Contains("glacier solver steps (at least); the limit is 1e+09: raise glacier.numerics.max_step_s"));
    // A run without the glacier does not check the glacier's counts, nor a run without the DEM the DEM's.
    CHECK(refusal("output.glacier_interval_s = 1e-9\nglacier.numerics.max_step_s = 1e-9\n").empty());
    CHECK(refusal_of(glacier_seasonal, {"output.series_interval_s=1e-9", "melange.dt_s=1e-300"}).empty());
}

TEST_CASE("run.end_time_s is at most 1e14 s", "[config][bounds]") {
    CHECK_THAT(refusal("run.end_time_s = 1.1e14\n"), Contains("must be > 0 and <= 1e+14"));
    CHECK(fjord::limits::within(1e8, fjord::limits::output_rows));
    CHECK_FALSE(fjord::limits::within(std::nan(""), fjord::limits::output_rows));
}
