// fjord sweep as a user runs it: four tiny members, two at a time, one of
// which blows up (an element faster than its melange.speed_limit_m_s, exit
// status 3) while the others complete; running the sweep again skips the
// finished members; collect lists every member with its status and the
// force that its own /series gives; collect --rerun runs a member whose
// result is gone.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include "tests/support/run_fjord.hpp"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "tests/ensemble/sweep_scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
namespace h5 = fjord::io::h5;
using Catch::Matchers::Contains;
using fjord::testing::TempDir;

namespace {

using fjord::testing::Outcome;
using fjord::testing::run_fjord;

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& file) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(read_text(file));
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> f;
        std::string cell;
        std::istringstream cells(line);
        while (std::getline(cells, cell, ',')) f.push_back(cell);
        if (!line.empty() && line.back() == ',') f.emplace_back();
        rows.push_back(f);
    }
    return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i;
    FAIL("no column " << name);
    return 0;
}

std::size_t lines_of(const fs::path& file) {
    std::istringstream in(read_text(file));
    std::size_t n = 0;
    std::string line;
    while (std::getline(in, line)) n += !line.empty();
    return n;
}

const char* const k_ok = "m000_speed_limit_m_s-50_seed-7";
const char* const k_bad = "m002_speed_limit_m_s-0.01_seed-7";

}  // namespace

TEST_CASE("fjord sweep: --jobs 2, a failing member reported, a rerun skips, collect summarises", "[ensemble][app]") {
    TempDir dir;
    fjord::testing::write_tiny_base(dir);
    // The terminus pushes icebergs at 4.6 cm/s: a speed limit of 1 cm/s
    // stops that member as a blow-up (exit 3).
    const fs::path sweep = dir.write("sweep.toml",
                                     "[sweep]\nbase = \"base.toml\"\nseeds = [7]\ncheckpoint_every = \"1h\"\n"
                                     "[values]\n\"melange.speed_limit_m_s\" = [50.0, 40.0, 0.01, 30.0]\n");
    const fs::path out = dir.path() / "runs";
    const auto t0 = std::chrono::steady_clock::now();
    const Outcome first = run_fjord(std::string("sweep ") + sweep.string() + " --jobs 2 --out " + out.string());
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(first.output);
    WARN("four-member local sweep, --jobs 2: " << wall_s << " s wall");
    CHECK(first.exit_code == 1);
    CHECK_THAT(first.output, Contains("4 members: 3 ran to completion, 0 already complete (skipped), 1 failed"));
    CHECK_THAT(first.output, Contains(std::string(k_bad) + ": failed, exit status 3, log " + (out / k_bad).string() + ".log"));
    CHECK_THAT(first.output, Contains("numerical error"));  // the last line of its log
    CHECK(fs::exists(out / "members.tsv"));
    for (const char* name : {"m000_speed_limit_m_s-50_seed-7", "m001_speed_limit_m_s-40_seed-7",
                             "m003_speed_limit_m_s-30_seed-7"}) {
        INFO(name);
        CHECK(fs::exists(out / (std::string(name) + ".h5")));
        CHECK(read_text(out / (std::string(name) + ".attempts.tsv")).rfind("fresh\t0\t", 0) == 0);
    }
    CHECK_FALSE(fs::exists(out / (std::string(k_bad) + ".h5")));
    CHECK_THAT(read_text(out / (std::string(k_bad) + ".log")), Contains("speed"));
    CHECK(read_text(out / (std::string(k_bad) + ".attempts.tsv")).rfind("fresh\t3\t", 0) == 0);
    // A blow-up while the scene is built leaves no .partial; one in the run does.
    const fs::path bad_partial = out / (std::string(k_bad) + ".h5.partial");
    const bool left_partial = fs::exists(bad_partial);

    // Again: the three complete members are skipped, the failed one tried again.
    const Outcome second = run_fjord(std::string("sweep ") + sweep.string() + " --jobs 2 --out " + out.string());
    INFO(second.output);
    CHECK(second.exit_code == 1);
    CHECK_THAT(second.output, Contains("4 members: 0 ran to completion, 3 already complete (skipped), 1 failed"));
    CHECK(lines_of(out / (std::string(k_ok) + ".attempts.tsv")) == 1);
    CHECK(lines_of(out / (std::string(k_bad) + ".attempts.tsv")) == 2);
    // A .partial its first attempt left (status failed) was moved aside for the second.
    CHECK(fs::exists(out / (std::string(k_bad) + ".h5.partial.old")) == left_partial);

    const Outcome collected = run_fjord(std::string("sweep collect ") + out.string());
    INFO(collected.output);
    CHECK(collected.exit_code == 0);
    CHECK_THAT(collected.output, Contains("4 members: 3 complete, 0 incomplete, 0 missing, 1 failed"));
    const auto rows = csv_rows(out / "summary.csv");
    REQUIRE(rows.size() == 5);
    const auto& header = rows[0];
    const std::size_t status = column(header, "status"), force = column(header, "buttressing_force_mean_N_m");
    const std::size_t se = column(header, "buttressing_force_stderr_N_m"), key = column(header, "melange.speed_limit_m_s");
    CHECK(rows[1][column(header, "member")] == k_ok);
    CHECK(rows[1][key] == "50.0");
    CHECK(rows[1][column(header, "seed")] == "7");
    CHECK(rows[1][status] == "complete");
    CHECK(rows[3][status] == "failed");
    CHECK(rows[3][column(header, "last_exit_status")] == "3");
    CHECK(rows[3][force].empty());
    CHECK(std::stod(rows[1][column(header, "simulated_time_s")]) == Approx(30.0).margin(0.1));
    CHECK(std::stod(rows[1][column(header, "wall_time_s")]) > 0);
    CHECK(std::isfinite(std::stod(rows[1][se])));

    // The force of member 0, computed here from its own /series: the mean of
    // the interval means of the rows of the second half of the run.
    std::vector<double> t, F;
    {
        const h5::File f = h5::open_file_read_only(out / (std::string(k_ok) + ".h5"));
        t = h5::read_doubles(h5::open_dataset(f.id(), "series/time_s").id());
        F = h5::read_doubles(h5::open_dataset(f.id(), "series/mean_buttressing_force_N_m").id());
    }
    const double half = t.front() + 0.5 * (t.back() - t.front());
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] >= half) sum += F[k], ++n;
    REQUIRE(n > 10);
    CHECK(std::stod(rows[1][force]) == Approx(sum / n).epsilon(1e-9));
    CHECK(sum / n > 0.0);

    // summary.h5: the same rows, every dataset with units.
    {
        const h5::File f = h5::open_file_read_only(out / "summary.h5");
        const std::vector<double> means = h5::read_doubles(h5::open_dataset(f.id(), "buttressing_force_mean_N_m").id());
        REQUIRE(means.size() == 4);
        CHECK(means[0] == Approx(sum / n).epsilon(1e-12));
        CHECK(std::isnan(means[2]));
        const std::vector<double> swept = h5::read_doubles(h5::open_dataset(f.id(), "swept/melange.speed_limit_m_s").id());
        CHECK(swept == std::vector<double>{50.0, 40.0, 0.01, 30.0});
        for (const char* name : {"index", "member", "seed", "status", "swept/melange.speed_limit_m_s",
                                 "buttressing_force_mean_N_m", "buttressing_force_stderr_N_m", "final_bond_count",
                                 "calving_events", "simulated_time_s", "wall_time_s", "block_length_s"}) {
            INFO(name);
            const h5::Dataset d = h5::open_dataset(f.id(), name);
            CHECK(h5::attribute_exists(d.id(), "units"));
        }
        CHECK(h5::read_string_attribute(h5::open_dataset(f.id(), "swept/melange.speed_limit_m_s").id(), "units") == "m/s");
        CHECK(h5::read_strings(h5::open_dataset(f.id(), "status").id(), 0, 4) ==
              std::vector<std::string>{"complete", "complete", "failed", "complete"});
    }

    // A member whose result is gone: missing, and collect --rerun runs it.
    fs::remove(out / (std::string(k_ok) + ".h5"));
    const Outcome rerun = run_fjord(std::string("sweep collect ") + out.string() + " --rerun --jobs 2");
    INFO(rerun.output);
    CHECK(rerun.exit_code == 1);  // the failing member fails again
    CHECK_THAT(rerun.output, Contains("running 2 members that are not complete"));
    CHECK_THAT(rerun.output, Contains("4 members: 3 complete, 0 incomplete, 0 missing, 1 failed"));
    CHECK(fs::exists(out / (std::string(k_ok) + ".h5")));
}

TEST_CASE("fjord sweep: bad input exits 2 before any member runs", "[ensemble][app]") {
    TempDir dir;
    fjord::testing::write_tiny_base(dir);
    const fs::path sweep = dir.write("sweep.toml", "[sweep]\nbase = \"base.toml\"\nseeds = [1]\n"
                                                   "[values]\n\"melange.sea_ice.thickness_m\" = [-1.0]\n");
    const Outcome r = run_fjord(std::string("sweep ") + sweep.string() + " --out " + (dir.path() / "runs").string());
    INFO(r.output);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.output, Contains("melange.sea_ice.thickness_m takes a number >= 0"));
    CHECK_FALSE(fs::exists(dir.path() / "runs"));
    const Outcome none = run_fjord(std::string("sweep ") + dir.write("s2.toml", "[sweep]\nbase = \"base.toml\"\nseeds = [1]\n"
                                                                   "[values]\n\"run.end_time_s\" = [1.0]\n").string());
    CHECK(none.exit_code == 2);
    CHECK_THAT(none.output, Contains("no output directory"));
    const Outcome collect = run_fjord(std::string("sweep collect ") + (dir.path() / "nowhere").string());
    CHECK(collect.exit_code == 2);
    CHECK_THAT(collect.output, Contains("no member list"));
}

TEST_CASE("fjord sweep --slurm: the job array of the members", "[ensemble][app]") {
    TempDir dir;
    fjord::testing::write_tiny_base(dir);
    const fs::path sweep = dir.write("sweep.toml", "[sweep]\nbase = \"base.toml\"\nseeds = [1, 2]\n"
                                                   "[values]\n\"melange.sea_ice.thickness_m\" = [0.0, 1.0, 2.0]\n"
                                                   "[slurm]\ntime = \"00:30:00\"\nmem = \"1G\"\n");
    const fs::path out = dir.path() / "array";
    const Outcome r = run_fjord(std::string("sweep ") + sweep.string() + " --slurm " + out.string());
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const std::string script = read_text(out / "sweep.sbatch");
    CHECK_THAT(script, Contains("#SBATCH --array=0-5\n"));
    CHECK_THAT(script, Contains("#SBATCH --time=00:30:00\n"));
    CHECK_THAT(script, Contains(std::string("fjord='") + fs::canonical(FJORD_EXE).string() + "'\n"));
    CHECK(lines_of(out / "members.tsv") == 4 + 6 + 1);  // comments (with one key), members, header
    CHECK_FALSE(fs::exists(out / "m000_thickness_m-0_seed-1.h5"));  // nothing ran
    // The same again is fine; another sweep into that directory is refused.
    CHECK(run_fjord(std::string("sweep ") + sweep.string() + " --slurm " + out.string()).exit_code == 0);
    const fs::path other = dir.write("other.toml", "[sweep]\nbase = \"base.toml\"\nseeds = [3]\n"
                                                   "[values]\n\"melange.sea_ice.thickness_m\" = [0.0]\n");
    const Outcome refused = run_fjord(std::string("sweep ") + other.string() + " --slurm " + out.string());
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.output, Contains("lists other members"));
}
