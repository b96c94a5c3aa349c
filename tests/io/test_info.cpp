// describe_result, the text of `fjord info`: what the file holds first, where
// it came from next, the scenario last; and what is wrong with a file it
// cannot describe.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/h5.hpp"
#include "io/result_file.hpp"
#include "tests/io/h5_read.hpp"
#include "tests/io/sample_result.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace fjord::io;
using namespace fjord::io::testing;
using fjord::testing::TempDir;

TEST_CASE("describe_result lists datasets, time spans, then config, the scenario last", "[io][info]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5";
    write_reference(path, 42, true);
    const std::string text = describe_result(path);
    CHECK_THAT(text, Catch::StartsWith("fjord result "));
    CHECK_THAT(text, Catch::Contains("version:   test-1.0"));
    CHECK_THAT(text, Catch::Contains("seed:      42"));
    CHECK_THAT(text, Catch::Contains("complete:  yes"));
    CHECK_THAT(text, Catch::Contains("3 rows, 2 snapshots"));
    CHECK_THAT(text, Catch::Contains("seed = 42"));
    CHECK_THAT(text, Catch::Contains("series:    3 rows, t = 0 .. 20 s"));
    CHECK_THAT(text, Catch::Contains("profiles:  2 rows, t = 0 .. 20 s"));
    CHECK_THAT(text, Catch::Contains("snapshots: 2 groups, t = 0 .. 20 s"));
    CHECK_THAT(text, Catch::Contains("/series/buttressing_force_N_m"));
    CHECK_THAT(line_of(text, "/profiles/vx_m_s "), Catch::EndsWith(" 2 x 3  m/s"));
    CHECK_THAT(line_of(text, "/config/scenario_toml "), Catch::EndsWith(" scalar  text"));
    CHECK_THAT(line_of(text, "/series/time "), Catch::EndsWith(" 3  s"));
    CHECK_THAT(text, Catch::Contains("/snapshots/000000/radius_m"));
    CHECK_THAT(text, !Catch::Contains("/snapshots/000001/radius_m"));
    // Dimensions without values are structure, not data.
    CHECK(line_of(text, "/snapshots/000000/element ").empty());
    CHECK(line_of(text, "/config/line ").empty());
    CHECK_THAT(text, Catch::Contains("run log:\n    started\n    dt = 0.002 s (contact stiffness)\n"));

    // The order: holdings, then provenance, the scenario last.
    const auto at = [&](const std::string& word) { return text.find(word); };
    CHECK(at("datasets (shape, units):") < at("series:    3 rows"));
    CHECK(at("snapshots: 2 groups") < at("version:   "));
    CHECK(at("version:   ") < at("complete:  "));
    CHECK(at("complete:  ") < at("summary:"));
    CHECK(at("summary:") < at("run log:"));
    CHECK(at("run log:") < at("scenario:"));
    CHECK_THAT(text, Catch::EndsWith("seed = 42\n"));

    write_reference(dir.path() / "stopped.h5", 3, false);
    CHECK_THAT(describe_result(partial_of(dir.path() / "stopped.h5")), Catch::Contains("complete:  no"));
}

TEST_CASE("describe_result gives the span of glacier and event groups in years", "[io][info]") {
    TempDir dir;
    write_glacier(dir.path() / "glacier.h5");
    const std::string text = describe_result(dir.path() / "glacier.h5");
    CHECK_THAT(text, Catch::Contains("glacier:   4 rows, t = 0 .. 9.4608e+07 s (3 years)"));
    CHECK_THAT(text, Catch::Contains("events:    2 events, t = 1.5768e+07 .. 7.0956e+07 s (2.25 years)"));
    CHECK_THAT(line_of(text, "/glacier/H_m "), Catch::EndsWith(" 4  m"));
}

TEST_CASE("describe_result shows the end of a long run log", "[io][info]") {
    TempDir dir;
    const fs::path path = dir.path() / "run.h5";
    {
        ResultFile file(path, test_config(1));
        for (int i = 0; i < 100; ++i) file.log("line " + std::to_string(i));
        file.finish("");
    }
    const std::string text = describe_result(path);
    CHECK_THAT(text, Catch::Contains("run log: (last 30 of 100 lines)\n    line 70\n"));
    CHECK_THAT(text, Catch::Contains("    line 99\nscenario:"));
    CHECK_THAT(text, !Catch::Contains("line 69\n"));
}

TEST_CASE("describe_result names what is wrong with a file it cannot describe", "[io][info]") {
    TempDir dir;
    CHECK_THROWS_WITH(describe_result(dir.path() / "missing.h5"), Catch::Contains("no result file"));

    write_reference(dir.path() / "stopped.h5", 3, false);
    CHECK_THROWS_WITH(describe_result(dir.path() / "stopped.h5"), Catch::Contains("stopped.h5.partial"));

    const fs::path foreign = dir.path() / "foreign.h5";
    h5::create_file(foreign).close();
    CHECK_THROWS_WITH(describe_result(foreign), Catch::Contains("not a fjord result"));

    const fs::path text = dir.path() / "text.h5";
    std::ofstream(text) << "not hdf5\n";
    CHECK_THROWS_WITH(describe_result(text), Catch::Contains("H5Fopen"));
}

TEST_CASE("describe_result lists bond datasets, empty ones included", "[io][info]") {
    TempDir dir;
    write_reference(dir.path() / "run.h5", 42, true);
    const std::string text = describe_result(dir.path() / "run.h5");
    CHECK_THAT(line_of(text, "/snapshots/000000/bonds "), Catch::EndsWith(" 0 x 2  1"));
    CHECK_THAT(line_of(text, "/snapshots/000000/bond_thickness_m "), Catch::EndsWith(" 0  m"));
    CHECK_THAT(line_of(text, "/series/bonds_formed "), Catch::EndsWith(" 3  1"));

    write_bonded(dir.path() / "bonded.h5");
    CHECK_THAT(line_of(describe_result(dir.path() / "bonded.h5"), "/snapshots/000000/bonds "),
               Catch::EndsWith(" 2 x 2  1"));
}
