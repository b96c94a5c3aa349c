// The program as a user runs it: bad input stops with a clear message and
// exit code 2 before any result is written; a good run writes a complete
// file that `fjord info` describes; `keys`, `check` and `--version` print what
// they promise. Exit codes: 2 input error, 3 numerical error, 1 other.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "tests/support/run_fjord.hpp"
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "io/checkpoint.hpp"
#include "io/result_file.hpp"
#include "io/state_file.hpp"
#include "melange/scene/liggghts_import.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using fjord::testing::TempDir;

namespace {

using fjord::testing::Outcome;
using fjord::testing::run_fjord;

// A tiny scene in the LIGGGHTS data format: two wall disks, one terminus
// disk and three icebergs in a line along the fjord.
const char* const k_scene =
    "tiny test scene\n\n"
    " 6 atoms\n 2 atom types\n -500 2000 xlo xhi\n -300 300 ylo yhi\n -100 100 zlo zhi\n"
    " 1 bonds\n 1 bond types\n\n"
    " Atoms\n\n"
    " 1 2    0.0  250.0 0 200.0 200.0 910 1\n"
    " 2 2    0.0 -250.0 0 200.0 200.0 910 1\n"
    " 3 1 -400.0    0.0 0 200.0 200.0 910 1\n"
    " 4 1 -250.0    0.0 0 100.0 100.0 910 1\n"
    " 5 1 -140.0    0.0 0 100.0 100.0 910 1\n"
    " 6 1  200.0    0.0 0  40.0  40.0 910 1\n\n"
    " Bonds\n\n"
    " 1 1 4 5\n";

std::string scenario(const fs::path& data, const fs::path& out, const std::string& extra = "") {
    std::ostringstream s;
    s << "[run]\nend_time_s = 60\nthreads = 1\n[melange.initial]\nliggghts_data = \"" << data.string()
      << "\"\n[melange.terminus]\nvelocity_m_per_day = 2000\n[output]\npath = \"" << out.string()
      << "\"\nseries_interval_s = 5\nsnapshot_interval_s = 30\n"
      << extra;
    return s.str();
}

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

constexpr int k_input_error = 2;
constexpr int k_numerical_error = 3;

// Runs `fjord run` on scenario text and checks that it fails with
// `exit_code`, that the message contains `expected`, and that a good result
// already at the output path is untouched and no other result file appeared.
// Bad input stops before a result file is begun: not even a .partial is left
// (a run that fails midway, a numerical error, leaves one).
void expect_refusal(const TempDir& dir, const std::string& toml, const std::string& expected,
                    int exit_code = k_input_error) {
    const fs::path out = dir.path() / "result.h5";
    std::ofstream(out) << "a good earlier result";
    const fs::path file = dir.write("bad.toml", toml);
    const Outcome r = run_fjord("run " + file.string());
    INFO(r.output);
    CHECK(r.exit_code == exit_code);
    CHECK_THAT(r.output, Contains(expected));
    CHECK(read_text(out) == "a good earlier result");
    for (const auto& entry : fs::directory_iterator(dir.path())) {
        INFO(entry.path().string());
        CHECK((entry.path() == out || entry.path().extension() != ".h5"));
        if (exit_code == k_input_error) CHECK(entry.path().extension() != ".partial");
    }
}

}  // namespace

TEST_CASE("bad input: malformed TOML", "[app][cli]") {
    TempDir dir;
    expect_refusal(dir, "[run\nend_time_s = 1\n", "TOML syntax error");
}

TEST_CASE("bad input: unknown key", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    expect_refusal(dir, scenario(data, dir.path() / "result.h5", "[melange.contact]\nfrcition = 0.5\n"),
                   "unknown key 'melange.contact.frcition'");
}

TEST_CASE("bad input: negative radius", "[app][cli]") {
    TempDir dir;
    expect_refusal(
        dir, "[melange.initial]\nradius_min_m = -5\n[output]\npath = \"" + (dir.path() / "result.h5").string() + "\"\n",
        "melange.initial.radius_min_m");
    // and in a data file
    std::string scene = k_scene;
    scene.replace(scene.find(" 40.0  40.0"), 11, "-40.0  40.0");
    const fs::path data = dir.write("negative.init", scene);
    expect_refusal(dir, scenario(data, dir.path() / "result.h5"), "line 18: diameter is -40.0");
}

TEST_CASE("bad input: missing data file", "[app][cli]") {
    TempDir dir;
    // Refused at load, naming the key, before the run starts.
    expect_refusal(dir, scenario(dir.path() / "absent.init", dir.path() / "result.h5"),
                   "key 'melange.initial.liggghts_data' = \"" + (dir.path() / "absent.init").string() +
                       "\" does not exist");
}

TEST_CASE("bad input: truncated data file", "[app][cli]") {
    TempDir dir;
    std::string scene = k_scene;
    scene.resize(scene.find(" 6 1  200.0"));  // the last atom and the bonds are cut off
    const fs::path data = dir.write("truncated.init", scene);
    expect_refusal(dir, scenario(data, dir.path() / "result.h5"), "truncated");
}

TEST_CASE("bad input: a time step above the stable step", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    expect_refusal(dir, scenario(data, dir.path() / "result.h5", "[melange]\ndt_s = 1.0\n"), "stable time step");
}

TEST_CASE("a run that blows up midway keeps the earlier result and leaves only a .partial", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    // The terminus (2000 m/day = 0.023 m/s) is faster than this limit: the guard stops the run.
    expect_refusal(dir, scenario(data, dir.path() / "result.h5", "[melange]\nspeed_limit_m_s = 1e-5\n"),
                   "numerical blow-up", k_numerical_error);
    CHECK(fs::exists(dir.path() / "result.h5.partial"));
    // The .partial says why it stopped, and fjord info reads it.
    const Outcome info = run_fjord("info " + (dir.path() / "result.h5.partial").string());
    INFO(info.output);
    CHECK(info.exit_code == 0);
    CHECK_THAT(info.output, Contains("status:    failed: ") && Contains("numerical blow-up") &&
                                Contains("complete:  no"));
    // The diagnosis names the element and a likely cause; the element and its neighbours are in /blow_up.
    CHECK_THAT(info.output, Contains("(id ") && Contains("likely cause") && Contains("blow_up/x_m") &&
                                Contains("blow_up/id"));
    // A second try is refused at once: the stale .partial holds the first one's records.
    const Outcome again = run_fjord("run " + (dir.path() / "bad.toml").string());
    CHECK(again.exit_code == k_input_error);
    CHECK_THAT(again.output, Contains("result.h5.partial' exists"));
    fs::remove(dir.path() / "result.h5.partial");
    CHECK(run_fjord("run " + (dir.path() / "bad.toml").string()).exit_code == k_numerical_error);
}

TEST_CASE("a file in the way of an output stops the run before any work, and is left as it was", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const fs::path out = dir.path() / "run.h5", state = dir.path() / "run.state.h5";
    const fs::path file = dir.write(
        "s.toml", scenario(data, out, "state_path = \"" + state.string() + "\"\n"));  // in [output]
    const fs::path stale = dir.write("run.state.h5.partial", "an earlier run's state, unfinished");
    const Outcome r = run_fjord("run " + file.string());
    INFO(r.output);
    CHECK(r.exit_code == k_input_error);
    CHECK_THAT(r.output, Contains("run.state.h5.partial' exists") && !Contains("particle-steps/s"));
    CHECK_FALSE(fs::exists(dir.path() / "run.h5.partial"));  // refused before the result was begun
    CHECK(read_text(stale) == "an earlier run's state, unfinished");
}

TEST_CASE("a good run writes a complete result that fjord info describes", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const fs::path out = dir.path() / "run.h5";
    const fs::path file = dir.write("good.toml", scenario(data, out));
    const Outcome r = run_fjord("run " + file.string() + " --set run.progress_interval_s=0.01");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    // The summary ("simulated 60 s ...": lower case since the run loop moved to coupling/run.cpp).
    CHECK_THAT(r.output, Contains("particle-steps/s") && Contains("simulated", Catch::CaseSensitive::No));
    CHECK(fs::exists(out));
    CHECK(fs::exists(dir.path() / "run.xdmf"));
    CHECK_FALSE(fs::exists(dir.path() / "run.h5.partial"));
    const Outcome info = run_fjord("info " + out.string());
    INFO(info.output);
    CHECK(info.exit_code == 0);
    CHECK_THAT(info.output, Contains("status:    complete"));
    CHECK_THAT(info.output,
               Contains("/series/buttressing_force_N_m") && Contains("/profiles/vx_m_s") && Contains("liggghts_data"));
    CHECK(run_fjord("info " + (dir.path() / "absent.h5").string()).exit_code != 0);
}

TEST_CASE("fjord bench steps a fixed time scale and refuses the automatic one", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const std::string bench = "bench --scene " + data.string() + " --steps 1000 --threads 1";
    const Outcome plain = run_fjord(bench);
    REQUIRE(plain.exit_code == 0);
    CHECK_THAT(plain.output, Contains(" time_scale=1"));
    const Outcome fixed =
        run_fjord(bench + " --set melange.time_scale.mode=fixed --set melange.time_scale.value=10");
    INFO(fixed.output);
    REQUIRE(fixed.exit_code == 0);
    CHECK_THAT(fixed.output, Contains(" time_scale=10"));
    const Outcome automatic = run_fjord(bench + " --set melange.time_scale.mode=auto");
    CHECK(automatic.exit_code == 2);
    CHECK_THAT(automatic.output, Contains("melange.time_scale.mode"));
}

TEST_CASE("fjord bench prints its one line", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const Outcome r = run_fjord("bench --scene " + data.string() + " --steps 1000 --threads 1");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("particle_steps_per_s=") && Contains(" elements=6 ") && Contains(" threads=1 ") &&
                             Contains(" steps=1000"));
    // The memory and build fields come after the older ones, which scripts parse by position too.
    const std::size_t older = r.output.find(" step_changes="), build = r.output.find(" build_s="),
                      memory = r.output.find(" bytes_per_element="), peak = r.output.find(" peak_rss_bytes=");
    REQUIRE(older != std::string::npos);
    CHECK(build > older);
    CHECK(memory > build);
    CHECK(peak > memory);
    CHECK(peak != std::string::npos);
}

TEST_CASE("a glacier-only run: a stand-in mélange and a glacier model", "[app][cli]") {
    TempDir dir;
    const fs::path out = dir.path() / "glacier.h5";
    const fs::path file = dir.write("glacier.toml",
                                    "[run]\nend_time_s = 864000\n[melange]\nmodel = \"surrogate\"\n"
                                    "[glacier]\nmodel = \"two_stage\"\n[output]\npath = \"" +
                                        out.string() + "\"\n");
    const Outcome r = run_fjord("run " + file.string());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const Outcome info = run_fjord("info " + out.string());
    INFO(info.output);
    CHECK(info.exit_code == 0);
    CHECK_THAT(info.output, Contains("/glacier/H_m") && !Contains("/series/"));
}

TEST_CASE("the model pairs that make no run are refused before any output", "[app][cli]") {
    TempDir dir;
    const std::string output = "[output]\npath = \"" + (dir.path() / "result.h5").string() + "\"\n";
    // A stand-in without a glacier model leaves nothing to run.
    expect_refusal(dir, "[melange]\nmodel = \"surrogate\"\n" + output, "leaves nothing to simulate");
    // Both models must agree on the terminus width.
    expect_refusal(dir, "[glacier]\nmodel = \"level0\"\n" + output, "contradicts the channel's width");
}

TEST_CASE("command-line values are checked like file keys, parse errors exit 2", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const fs::path file = dir.write("s.toml", scenario(data, dir.path() / "r.h5"));
    for (const char* args : {"--threads 0", "--threads -2", "--out ''", "--no-such-option"}) {
        const Outcome r = run_fjord("run " + file.string() + " " + std::string(args));
        INFO(args << ":\n" << r.output);
        CHECK(r.exit_code == k_input_error);
        CHECK_THAT(r.output, Contains("input error"));
    }
    CHECK_FALSE(fs::exists(dir.path() / "r.h5.partial"));
    CHECK(run_fjord("no-such-command").exit_code == k_input_error);
    // A path with a quote and a tab is the path, not TOML text.
    const fs::path odd = dir.path() / "a\"b\tc.h5";
    const Outcome r = run_fjord("run " + file.string() + " --out '" + odd.string() + "'");
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK(fs::exists(odd));
}

TEST_CASE("fjord --version prints the program and its version", "[app][cli]") {
    const Outcome r = run_fjord("--version");
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK(r.output.starts_with("fjord "));
    CHECK(r.output.size() > 6);
    CHECK(r.output.find('\n') == r.output.size() - 1);  // one line
    CHECK(r.output.find_first_of("0123456789") == 6);   // "fjord <major>.<minor>..."
}

TEST_CASE("fjord without a subcommand prints the help and exits 2", "[app][cli]") {
    const Outcome r = run_fjord("");
    INFO(r.output);
    CHECK(r.exit_code == 2);
    for (const char* sub : {"run", "info", "bench", "keys", "check"})
        CHECK_THAT(r.output, Contains(std::string("  ") + sub + " "));
}

TEST_CASE("fjord keys lists the keys, a prefix filters them", "[app][cli]") {
    const Outcome all = run_fjord("keys", true);
    CHECK(all.exit_code == 0);
    CHECK(all.output.starts_with("| key "));
    CHECK_THAT(all.output, Contains("| melange.contact.friction ") && Contains("| constants.ice_density_kg_m3 ") &&
                               Contains("| glacier.model "));
    const Outcome some = run_fjord("keys melange.sea_ice", true);
    INFO(some.output);
    CHECK(some.exit_code == 0);
    std::istringstream lines(some.output);
    std::size_t rows = 0;
    for (std::string line; std::getline(lines, line);)
        if (line.starts_with("| ") && !line.starts_with("| key ")) {
            ++rows;
            CHECK(line.starts_with("| melange.sea_ice."));
        }
    CHECK(rows > 10);  // mode, thickness, table, bonds, seasonal.*, degree_days.*
    CHECK_THAT(some.output, Contains("| melange.sea_ice.degree_days.mean_air_C "));
    const Outcome md = run_fjord("keys constants --markdown", true);
    CHECK(md.exit_code == 0);
    CHECK(md.output.starts_with("# Scenario keys\n"));
    CHECK_THAT(md.output, Contains("| constants.water_density_kg_m3 ") && !Contains("| run."));
    // A prefix no key has is an input error with a message.
    const Outcome none = run_fjord("keys melange.bogus");
    CHECK(none.exit_code == 2);
    CHECK_THAT(none.output, Contains("no scenario key starts with 'melange.bogus'") && !Contains("| key "));
}

TEST_CASE("docs/keys.md is the output of fjord keys --markdown", "[app][cli]") {
    const fs::path page = fs::path(FJORD_SOURCE_DIR) / "docs" / "keys.md";
    REQUIRE(fs::exists(page));
    const Outcome r = run_fjord("keys --markdown", true);
    REQUIRE(r.exit_code == 0);
    INFO(
        "docs/keys.md differs from `fjord keys --markdown`: regenerate it with "
        "`build/fjord keys --markdown > docs/keys.md` (after adding or changing a key)");
    CHECK(read_text(page) == r.output);
}

TEST_CASE("fjord check validates a scenario and prints it resolved, writing nothing", "[app][cli]") {
    TempDir dir;
    const fs::path out = dir.path() / "never.h5";
    const fs::path file = dir.write(
        "s.toml", "[run]\nseed = 7\n[constants]\nice_density_kg_m3 = 900\n[output]\npath = \"" + out.string() + "\"\n");
    const Outcome r = run_fjord("check " + file.string() + " --set run.threads=3", true);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.starts_with("# fjord scenario, resolved"));
    CHECK_THAT(r.output, Contains("\nseed = 7 ") && Contains("\nthreads = 3 "));
    // Every key, defaults included; the densities follow [constants].
    CHECK_THAT(r.output, Contains("\n[constants]\nice_density_kg_m3 = 900.0 ") && Contains("\n[glacier.ice]\n") &&
                             Contains("\nmodel = \"prescribed_front\" ") && Contains("\nfriction = "));
    // The model keys that follow it are echoed as comments, so the echo
    // reloaded with another constant still follows it.
    std::size_t density_lines = 0;
    for (std::size_t at = r.output.find("\n# ice_density_kg_m3 = 900.0 "); at != std::string::npos;
         at = r.output.find("\n# ice_density_kg_m3 = 900.0 ", at + 1))
        ++density_lines;
    CHECK(density_lines == 2);  // melange, glacier.ice
    CHECK_THAT(r.output, Contains("# follows constants.ice_density_kg_m3"));
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(fs::path(out.string() + ".partial")));
    // The printed scenario is itself a scenario that checks to the same text.
    const fs::path resolved = dir.write("resolved.toml", r.output);
    const Outcome again = run_fjord("check " + resolved.string(), true);
    CHECK(again.exit_code == 0);
    CHECK(again.output == r.output);
}

TEST_CASE("fjord check exits 2 on a bad key, naming it", "[app][cli]") {
    TempDir dir;
    const fs::path file = dir.write("bad.toml", "[melange.contact]\nfrcition = 0.5\n");
    const Outcome r = run_fjord("check " + file.string());
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("unknown key 'melange.contact.frcition'") &&
                             Contains("did you mean 'melange.contact.friction'?") && !Contains("# fjord scenario"));
    const fs::path good = dir.write("good.toml", "");
    const Outcome o = run_fjord("check " + good.string() + " --set run.threads=0");
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Contains("key 'run.threads' = 0 is out of range"));
    const Outcome coupled = run_fjord("check " + good.string() + " --set glacier.model=two_stage");
    CHECK(coupled.exit_code == 2);
    CHECK_THAT(coupled.output, Contains("contradicts the channel's width"));
    CHECK(run_fjord("check " + (dir.path() / "absent.toml").string()).exit_code == 2);
}

TEST_CASE("fjord fit-surrogate fits the law to result files and writes its TOML fragment", "[app][cli]") {
    TempDir dir;
    // Three mélange results with constant ice and force: F = 1e5 + 4e5 h.
    std::string args = "fit-surrogate";
    for (double h : {0.0, 1.0, 2.0}) {
        const fs::path file = dir.path() / ("h" + std::to_string(static_cast<int>(h)) + ".h5");
        fjord::io::ResultFile r(file, {"[run]\n", 1, "test"});
        for (int k = 0; k <= 20; ++k) {
            fjord::io::SeriesRow row;
            row.time_s = 100.0 * k;
            row.sea_ice_thickness_m = h;
            row.buttressing_force_N_m = 1e5 + 4e5 * h;
            r.series().append(row);
        }
        r.finish("test");
        args += " " + file.string();
    }
    const fs::path toml = dir.path() / "surrogate.toml";
    const Outcome ok = run_fjord(args + " --window-s 500 --out " + toml.string());
    INFO(ok.output);
    CHECK(ok.exit_code == 0);
    CHECK_THAT(ok.output, Contains("rms residual") && Contains("[melange.surrogate]"));
    std::ifstream in(toml);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The fragment is a scenario's: it loads, and its law is the one the files hold.
    const auto cfg = fjord::config::load_scenario_text(text + "[melange]\nmodel = \"surrogate\"\n[glacier]\n"
                                                              "model = \"two_stage\"\n",
                                                       dir.path());
    CHECK(cfg.forcing.stand_in.surrogate.open_water_force_N_m == Approx(1e5).epsilon(1e-3));
    CHECK(cfg.forcing.stand_in.surrogate.sea_ice_force_N_m == Approx(4e5).epsilon(1e-3));
    CHECK(cfg.forcing.stand_in.surrogate.exponent == Approx(1.0).epsilon(1e-3));
    // Too few files, and a file that is not a result, are input errors.
    CHECK(run_fjord("fit-surrogate " + (dir.path() / "h0.h5").string()).exit_code == 2);
    const Outcome bad = run_fjord("fit-surrogate " + toml.string() + " " + (dir.path() / "h1.h5").string() + " " +
                                  (dir.path() / "h2.h5").string());
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.output, Contains("not an HDF5 file"));
}

TEST_CASE("fjord export-liggghts writes a state file as a data file the importer reads", "[app][cli]") {
    TempDir dir;
    fjord::melange::MelangeState s;
    s.elements.add(0.0, 300.0, 100.0, 100.0, 910.0, fjord::melange::Kind::wall);
    s.elements.add(-150.0, 0.0, 50.0, 50.0, 910.0, fjord::melange::Kind::terminus);
    s.elements.add(200.0, 0.0, 40.0, 80.0, 917.0, fjord::melange::Kind::iceberg);
    s.elements.add(300.0, 0.0, 40.0, 80.0, 917.0, fjord::melange::Kind::iceberg);
    s.elements.update_derived();
    s.elements.vx_m_s[2] = 0.1;
    s.next_id = s.elements.size();
    s.bonds.add(2, 3);
    s.time_s = 120.0;
    const fs::path state = dir.path() / "state.h5";
    fjord::io::write_state(state, s, {"", 1, "test"});

    const fs::path out = dir.path() / "scene.data";
    const Outcome r = run_fjord("export-liggghts " + state.string() + " " + out.string());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("4 atoms (1 walls), 1 bonds") && Contains("the state at t = 120 s"));
    const fjord::melange::LiggghtsData d = fjord::melange::read_liggghts_data(out);
    CHECK(d.id.size() == 4);
    CHECK(d.type == std::vector<int>{2, 1, 1, 1});
    CHECK(d.vx_m_s[2] == 0.1);
    CHECK(d.bonds.size() == 1);

    // Bad input: not a fjord file; OUT = INPUT (also spelled differently); --snapshot on a state file.
    const Outcome text = run_fjord("export-liggghts " + out.string() + " " + (dir.path() / "x.data").string());
    CHECK(text.exit_code == k_input_error);
    CHECK_THAT(text.output, Contains("not a fjord result or state file"));
    CHECK_FALSE(fs::exists(dir.path() / "x.data"));
    const Outcome same =
        run_fjord("export-liggghts " + state.string() + " " + (dir.path() / "." / "state.h5").string());
    CHECK(same.exit_code == k_input_error);
    CHECK_THAT(same.output, Contains("is the input file"));
    CHECK(fjord::io::read_state(state).elements.size() == 4);
    const Outcome snapshot = run_fjord("export-liggghts " + state.string() + " " + out.string() + " --snapshot 0");
    CHECK(snapshot.exit_code == k_input_error);
    CHECK(run_fjord("export-liggghts " + state.string()).exit_code != 0);  // OUT missing: a usage error
}

namespace {

// Starts fjord with args (output to log); returns its pid.
pid_t spawn_fjord(const std::vector<std::string>& args, const fs::path& log) {
    std::fflush(nullptr);  // or the child would write the test's buffered output again
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        std::FILE* out = std::freopen(log.c_str(), "w", stdout);
        if (out == nullptr || ::dup2(::fileno(stdout), 2) < 0) ::_exit(127);
        std::vector<char*> argv{const_cast<char*>(FJORD_EXE)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(FJORD_EXE, argv.data());
        ::_exit(127);
    }
    return pid;
}

int exit_status_of(pid_t pid) {
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("signals: SIGUSR1 writes a checkpoint and the run goes on, SIGTERM writes one and stops with status 75, "
          "--resume completes the run as the uninterrupted one",
          "[app][cli][checkpoint][long]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const fs::path out = dir.path() / "signalled.h5", whole = dir.path() / "whole.h5";
    // About 10 s of running on this machine.
    std::string text = scenario(data, out);
    text.replace(text.find("end_time_s = 60"), std::string("end_time_s = 60").size(), "end_time_s = 60000");
    const fs::path file = dir.write("long.toml", text);
    const pid_t pid = spawn_fjord({"run", file.string()}, dir.path() / "run.log");
    ::usleep(1'500'000);
    ::kill(pid, SIGUSR1);
    ::usleep(1'500'000);
    const auto asked = std::chrono::steady_clock::now();
    ::kill(pid, SIGTERM);
    const int status = exit_status_of(pid);
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
    const std::string log = read_text(dir.path() / "run.log");
    INFO(log);
    REQUIRE(status == 75);
    CHECK(took_s < 5.0);
    CHECK_THAT(log, Contains("SIGUSR1") && Contains("SIGTERM") && Contains("fjord run --resume"));
    const fs::path ckpt = fs::path(out.string() + ".ckpt");
    REQUIRE(fs::exists(ckpt));
    CHECK(!fs::exists(out));
    const Outcome info = run_fjord("info " + out.string() + ".partial");
    CHECK_THAT(info.output, Contains("stopped: stopped at t = "));
    const Outcome resumed = run_fjord("run --resume " + ckpt.string());
    INFO(resumed.output);
    CHECK(resumed.exit_code == 0);
    CHECK(fs::exists(out));
    CHECK(!fs::exists(ckpt));
    const Outcome once = run_fjord("run " + file.string() + " --out " + whole.string());
    REQUIRE(once.exit_code == 0);
    // The two results differ in output.path only (/config/scenario_toml).
    const Outcome cmp = run_fjord("compare " + out.string() + " " + whole.string());
    CHECK_THAT(cmp.output, Contains("/config/scenario_toml: values") && Contains(" compared, 1 differ"));
}

TEST_CASE("a checkpoint of another scenario, another program version or a damaged one is refused, naming why",
          "[app][cli][checkpoint]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const fs::path out = dir.path() / "r.h5";
    std::string text = scenario(data, out);
    text.replace(text.find("end_time_s = 60"), std::string("end_time_s = 60").size(), "end_time_s = 60000");
    const fs::path file = dir.write("s.toml", text);
    // Stopped by SIGTERM half a second in: the checkpoint stays.
    const pid_t stopped = spawn_fjord({"run", file.string(), "--checkpoint-every-simulated", "1000s"}, dir.path() / "b.log");
    ::usleep(500'000);
    ::kill(stopped, SIGTERM);
    const int status = exit_status_of(stopped);
    INFO(read_text(dir.path() / "b.log"));
    REQUIRE(status == 75);
    const fs::path ckpt = fs::path(out.string() + ".ckpt");
    REQUIRE(fs::exists(ckpt));
    SECTION("a run started afresh to the same --out is refused while the checkpoint is there") {
        fs::rename(out.string() + ".partial", dir.path() / "moved.partial");
        const Outcome r = run_fjord("run " + file.string());
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains(".ckpt"));
    }
    SECTION("another scenario") {
        std::string other = text;
        other.replace(other.find("series_interval_s = 5"), std::string("series_interval_s = 5").size(),
                      "series_interval_s = 6");
        const Outcome r = run_fjord("run " + dir.write("other.toml", other).string() + " --resume " + ckpt.string());
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("differ from the checkpoint's run"));
    }
    SECTION("other command-line values") {
        const Outcome r = run_fjord("run --resume " + ckpt.string() + " --set output.series_interval_s=6");
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("differ from the checkpoint's run"));
    }
    SECTION("another thread count") {
        const Outcome r = run_fjord("run --resume " + ckpt.string() + " --threads 2");
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("differ from the checkpoint's run"));
    }
    SECTION("another program version") {
        fjord::io::Checkpoint c = fjord::io::read_checkpoint(ckpt);
        c.config.version = "0.0.1-older";
        fs::remove(ckpt);
        fjord::io::write_checkpoint(ckpt, c);
        const Outcome r = run_fjord("run --resume " + ckpt.string());
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("was written by fjord 0.0.1-older") && Contains("only the program that wrote"));
    }
    SECTION("a damaged checkpoint: one byte changed") {
        std::string bytes = read_text(ckpt);
        bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
        std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << bytes;
        const Outcome r = run_fjord("run --resume " + ckpt.string());
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("damaged: its checksum does not match"));
    }
    SECTION("a checkpoint cut short") {
        const std::string bytes = read_text(ckpt);
        std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 100);
        const Outcome r = run_fjord("run --resume " + ckpt.string());
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("damaged"));
    }
    SECTION("not a checkpoint") {
        const Outcome r = run_fjord("run --resume " + file.string());
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("not a fjord checkpoint"));
    }
    SECTION("a result file that is not the checkpoint's") {
        fs::remove(out.string() + ".partial");
        const Outcome r = run_fjord("run --resume " + ckpt.string());
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.output, Contains("cannot resume into") && Contains("does not exist"));
    }
}

TEST_CASE("fjord rerun runs a result's scenario again and finds the same datasets", "[app][cli]") {
    TempDir dir;
    const fs::path data = dir.write("scene.init", k_scene);
    const fs::path out = dir.path() / "first.h5";
    const fs::path file = dir.write("s.toml", scenario(data, out));
    REQUIRE(run_fjord("run " + file.string()).exit_code == 0);
    const Outcome r = run_fjord("rerun " + out.string());
    INFO(r.output);
    CHECK(r.exit_code == 0);
    CHECK(fs::exists(dir.path() / "first.rerun.h5"));
    CHECK_THAT(r.output, Contains(" compared, 0 differ (identical apart from the run log and summary)"));
    // Another seed or step is another result: compare says where.
    const fs::path other = dir.path() / "other.h5";
    REQUIRE(run_fjord("run " + file.string() + " --out " + other.string() + " --set melange.terminus.velocity_m_per_day=2100")
                .exit_code == 0);
    const Outcome c = run_fjord("compare " + out.string() + " " + other.string());
    CHECK(c.exit_code == 4);
    CHECK_THAT(c.output, Contains("/series/terminus_x_m: values (largest relative difference"));
}

TEST_CASE("a full disk stops the run with its error, not a crash, and leaves no result", "[app][cli]") {
    TempDir dir;
    const fs::path disk = dir.path() / "disk";
    fs::create_directories(disk);
    // A 600 kB file system for the result (needs root and mount; skipped otherwise).
    if (std::system(("mount -t tmpfs -o size=600k tmpfs " + disk.string() + " 2>/dev/null").c_str()) != 0) {
        std::puts("skipping: cannot mount a small tmpfs here (needs root)");
        return;
    }
    const fs::path data = dir.write("scene.init", k_scene);
    std::string text = scenario(data, disk / "r.h5");
    text.replace(text.find("end_time_s = 60"), std::string("end_time_s = 60").size(), "end_time_s = 60000");
    text.replace(text.find("snapshot_interval_s = 30"), std::string("snapshot_interval_s = 30").size(),
                 "snapshot_interval_s = 10");
    const Outcome r = run_fjord("run " + dir.write("s.toml", text).string());
    std::system(("umount " + disk.string()).c_str());
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains("No space left on device"));
    CHECK(!fs::exists(disk / "r.h5"));
}
