// Member expansion and names, members.tsv, the SLURM script, block means.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "ensemble/block_mean.hpp"
#include "ensemble/members.hpp"
#include "ensemble/slurm.hpp"
#include "ensemble/sweep_file.hpp"
#include "fjord/error.hpp"
#include "tests/ensemble/sweep_scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace fjord::ensemble;
using fjord::testing::TempDir;

namespace {

SweepConfig sweep_of(const TempDir& dir, const std::string& values, const std::string& more = "") {
    fjord::testing::write_tiny_base(dir);
    return load_sweep_text(std::string("[sweep]\nbase = \"base.toml\"\nseeds = [1, 2]\n") + more + "[values]\n" + values,
                           dir.path() / "s.toml");
}

}  // namespace

TEST_CASE("members: the cartesian product, first key slowest, seeds fastest, stable names", "[ensemble]") {
    TempDir dir;
    const SweepConfig s =
        sweep_of(dir, "\"melange.sea_ice.thickness_m\" = [0.0, 1.5]\n\"melange.sea_ice.landfast\" = [true, false]\n"
                      "\"melange.terminus.velocity_m_per_day\" = [4000]\n");
    const MemberList list = expand_members(s, dir.path() / "out");
    REQUIRE(list.members.size() == 8);
    CHECK(list.members[0].name == "m000_thickness_m-0_landfast-true_velocity_m_per_day-4000_seed-1");
    CHECK(list.members[1].name == "m001_thickness_m-0_landfast-true_velocity_m_per_day-4000_seed-2");
    CHECK(list.members[2].name == "m002_thickness_m-0_landfast-false_velocity_m_per_day-4000_seed-1");
    CHECK(list.members[7].name == "m007_thickness_m-1.5_landfast-false_velocity_m_per_day-4000_seed-2");
    CHECK(list.members[7].sets ==
          std::vector<std::string>{"melange.sea_ice.thickness_m=1.5", "melange.sea_ice.landfast=false",
                                   "melange.terminus.velocity_m_per_day=4000", "run.seed=2"});
    CHECK(list.members[7].seed == 2);
    CHECK(list.members[7].threads == 1);
    for (std::size_t i = 0; i < list.members.size(); ++i) CHECK(list.members[i].index == i);
}

TEST_CASE("members: names are sanitised and short key names kept distinct", "[ensemble]") {
    CHECK(name_part("\"a b/c\"") == "a_b_c");
    CHECK(name_part("0.50") == "0.5");
    CHECK(name_part("2.0") == "2");
    CHECK(name_part("1e-06") == "1e-06");
    CHECK(name_part("[0.0, 1.0]") == "_0.0__1.0_");
    const std::vector<SweptKey> keys{{"melange.drag.water_density_kg_m3", {}, "", true},
                                     {"constants.water_density_kg_m3", {}, "", true},
                                     {"melange.sea_ice.thickness_m", {}, "", true}};
    CHECK(short_key_names(keys) ==
          std::vector<std::string>{"drag.water_density_kg_m3", "constants.water_density_kg_m3", "sea_ice.thickness_m"});
}

TEST_CASE("members: a combination the scenario loader refuses stops the sweep, naming the member", "[ensemble]") {
    TempDir dir;
    const SweepConfig s = sweep_of(dir, "\"melange.initial.liggghts_data\" = [\"scene.init\", \"absent.init\"]\n");
    try {
        expand_members(s, dir.path() / "out");
        FAIL("accepted");
    } catch (const fjord::InputError& e) {
        const std::string m = e.what();
        CHECK_THAT(m, Contains("2 of 4 members have a scenario the loader refuses"));
        CHECK_THAT(m, Contains("m002_liggghts_data-absent.init_seed-1 (2):"));
        CHECK_THAT(m, Contains("absent.init"));
    }
}

TEST_CASE("members.tsv: written and read back", "[ensemble]") {
    TempDir dir;
    const SweepConfig s = sweep_of(dir, "\"melange.sea_ice.thickness_m\" = [0.0, 1.5]\n\"melange.channel.shape\" = [\"narrowed\"]\n");
    const MemberList list = expand_members(s, dir.path() / "out");
    const std::string text = members_tsv(list);
    CHECK_THAT(text, Contains(std::string("# base\t") + s.base.string() + "\n"));
    CHECK_THAT(text, Contains("# key\tmelange.sea_ice.thickness_m\tm\n"));
    CHECK_THAT(text, Contains("\n3\tm003_thickness_m-1.5_shape-narrowed_seed-2\tmelange.sea_ice.thickness_m=1.5\t"
                              "melange.channel.shape=\"narrowed\"\trun.seed=2\n"));
    const MemberList back = parse_members_tsv(text, "members.tsv");
    REQUIRE(back.members.size() == 4);
    CHECK(back.base == list.base);
    CHECK(back.checkpoint_every == "30min");
    REQUIRE(back.keys.size() == 2);
    CHECK(back.keys[1].units == "text");
    CHECK_FALSE(back.keys[1].numeric);
    for (std::size_t i = 0; i < 4; ++i) {
        CHECK(back.members[i].name == list.members[i].name);
        CHECK(back.members[i].sets == list.members[i].sets);
        CHECK(back.members[i].values == list.members[i].values);
        CHECK(back.members[i].seed == list.members[i].seed);
    }
    CHECK_THROWS_WITH(parse_members_tsv("# base\tb.toml\n1\tm001\tx=1\n", "m.tsv"), Contains("out of order"));
}

TEST_CASE("members: the fixed keys of the set table go to every member first, average_from_s is kept in members.tsv", "[ensemble]") {
    TempDir dir;
    const SweepConfig s = sweep_of(dir, "\"melange.sea_ice.thickness_m\" = [0.0, 1.5]\n[set]\n"
                                        "\"melange.sea_ice.freeze_time_s\" = 20.0\nrun.end_time_s = 40.0\n",
                                   "average_from_s = 30.0\n");
    REQUIRE(s.fixed.size() == 2);
    CHECK(s.keys.size() == 1);  // fixed keys are not swept: no column, no part of the names
    const MemberList list = expand_members(s, dir.path() / "out");
    REQUIRE(list.members.size() == 4);
    CHECK(list.members[0].name == "m000_thickness_m-0_seed-1");
    const std::vector<std::string> want{"melange.sea_ice.freeze_time_s=20.0", "run.end_time_s=40.0",
                                        "melange.sea_ice.thickness_m=1.5", "run.seed=2"};
    CHECK(list.members[3].sets == want);
    const MemberList back = parse_members_tsv(members_tsv(list), "members.tsv");
    REQUIRE(back.average_from_s);
    CHECK(*back.average_from_s == 30.0);
    CHECK(back.members[3].sets == want);
    CHECK(back.members[3].values == std::vector<std::string>{"1.5"});
    CHECK_FALSE(parse_members_tsv(members_tsv(expand_members(sweep_of(dir, "\"run.end_time_s\" = [1.0]\n"), dir.path() / "o")),
                                  "m.tsv")
                    .average_from_s);
}

TEST_CASE("members.tsv: the same members with their set arguments in another order are the same sweep", "[ensemble]") {
    TempDir dir;
    const SweepConfig s = sweep_of(dir, "\"melange.sea_ice.thickness_m\" = [0.0, 1.5]\n[set]\n"
                                        "\"melange.sea_ice.freeze_time_s\" = 20.0\nrun.end_time_s = 40.0\n");
    const MemberList list = expand_members(s, dir.path() / "out");
    MemberList reordered = parse_members_tsv(members_tsv(list), "members.tsv");
    for (Member& m : reordered.members) std::swap(m.sets.front(), m.sets.back());
    REQUIRE(members_tsv(reordered) != members_tsv(list));
    CHECK(same_members(reordered, list));
    MemberList changed = reordered;
    changed.members[1].sets.back() = "run.end_time_s=41.0";
    CHECK_FALSE(same_members(changed, list));
    MemberList renamed = reordered;
    renamed.members[0].name += "x";
    CHECK_FALSE(same_members(renamed, list));
    MemberList other_window = reordered;
    other_window.average_from_s = 10.0;
    CHECK_FALSE(same_members(other_window, list));
}

TEST_CASE("sweep.sbatch: the array range, resources, the signal, the resume line, quoted paths", "[ensemble]") {
    TempDir dir;
    const SweepConfig s = sweep_of(dir, "\"melange.sea_ice.thickness_m\" = [0.0, 0.5, 1.0]\n",
                                   "checkpoint_every = \"20min\"\n");
    SweepConfig with_slurm = s;
    with_slurm.slurm.mem = "3G";
    with_slurm.slurm.partition = "short";
    with_slurm.slurm.time = "02:30:00";
    const fs::path out = dir.path() / "it's a dir";
    const MemberList list = expand_members(with_slurm, out);
    const std::string script = sbatch_script(with_slurm, list, "/opt/fjord build/fjord", out);
    CHECK(script.rfind("#!/bin/bash\n", 0) == 0);
    CHECK_THAT(script, Contains("#SBATCH --array=0-5\n"));
    CHECK_THAT(script, Contains("#SBATCH --time=02:30:00\n"));
    CHECK_THAT(script, Contains("#SBATCH --cpus-per-task=1\n"));  // run.threads of the base
    CHECK_THAT(script, Contains("#SBATCH --mem=3G\n"));
    CHECK_THAT(script, Contains("#SBATCH --partition=short\n"));
    CHECK_THAT(script, Contains("#SBATCH --job-name=s\n"));
    CHECK_THAT(script, Contains("#SBATCH --signal=B:TERM@300\n"));
    CHECK_THAT(script, Contains("#SBATCH --requeue\n"));
    // A directory that needs quoting stays out of the #SBATCH lines (sbatch parses them, not bash).
    CHECK_THAT(script, !Contains("#SBATCH --output"));
    CHECK_THAT(script, Contains("fjord='/opt/fjord build/fjord'\n"));
    CHECK_THAT(script, Contains(std::string("dir='") + dir.path().string() + "/it'\\''s a dir'\n"));
    CHECK_THAT(script, Contains("checkpoint_every='20min'\n"));
    CHECK_THAT(script, Contains("awk -F '\\t' -v i=\"$task\" '$1 == i' \"$dir/members.tsv\""));
    CHECK_THAT(script, Contains("cmd=(\"$fjord\" run --resume \"$out.ckpt\" --checkpoint-every \"$checkpoint_every\")"));
    CHECK_THAT(script, Contains("scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\""));
    CHECK_THAT(script, Contains("trap 'trapped=1; kill -TERM \"$pid\" 2>/dev/null' TERM"));
    // A plain directory gets the task's output file beside the members.
    const std::string plain = sbatch_script(s, expand_members(s, dir.path() / "plain"), "/f", dir.path() / "plain");
    CHECK_THAT(plain, Contains(std::string("#SBATCH --output=") + (dir.path() / "plain").string() + "/slurm-%A_%a.out\n"));
    CHECK_THAT(plain, !Contains("--mem"));
    CHECK_THAT(plain, !Contains("--partition"));
    CHECK(shell_quote("a'b") == "'a'\\''b'");
}

TEST_CASE("block mean: the last half, 10 blocks, standard error of independent blocks", "[ensemble]") {
    // 40 rows at 1 s: the window is t >= 19.5, rows 20..39; 10 blocks of 2 rows.
    std::vector<double> t, v;
    for (int i = 0; i < 40; ++i) {
        t.push_back(i);
        // first half far off (outside the window); in the window the block j
        // (rows 20+2j, 21+2j) has mean j.
        v.push_back(i < 20 ? 1e6 : double((i - 20) / 2) + ((i % 2) ? 0.25 : -0.25));
    }
    const BlockMean m = last_half_block_mean(t, v);
    CHECK(m.rows == 20);
    CHECK(m.blocks == 10);
    CHECK(m.mean == Approx(4.5));
    // sd of 0..9 is sqrt(82.5/9); the error of the mean divides it by sqrt(10).
    CHECK(m.standard_error == Approx(std::sqrt(82.5 / 9.0 / 10.0)));
    CHECK(m.block_length_s == Approx(2.0 * 19.0 / 19.0));
    CHECK(m.window_start_s == Approx(19.5));
    // Few rows: fewer blocks, and none below 4 rows.
    const std::vector<double> t3{0, 1, 2, 3, 4}, v3{1, 1, 1, 2, 3};
    const BlockMean few = last_half_block_mean(t3, v3);
    CHECK(few.rows == 3);
    CHECK(few.mean == Approx(2.0));
    CHECK(few.blocks == 0);
    CHECK(std::isnan(few.standard_error));
    CHECK(std::isnan(last_half_block_mean({}, {}).mean));
    CHECK(std::isnan(last_half_block_mean({}, {}).outlier_g));
    CHECK(std::isnan(few.outlier_g_critical));
}

TEST_CASE("the trend across a window: a ramp is not steady, noise about a level is", "[ensemble]") {
    // 1000 rows at 1 s from t = 0; the window starts at 200 s.
    std::vector<double> t, ramp, level;
    for (int i = 0; i < 1000; ++i) {
        t.push_back(i);
        ramp.push_back(5.0 + 0.01 * i + ((i % 3) - 1) * 0.1);  // +8 across the window, a little jitter
        level.push_back(5.0 + ((i * 7919) % 13 - 6) * 0.1);     // deterministic scatter, no drift
    }
    const BlockMean r = window_block_mean(t, ramp, 200.0);
    CHECK(r.rows == 800);
    CHECK(r.window_start_s == 200.0);
    CHECK(r.mean == Approx(5.0 + 0.01 * 599.5).epsilon(1e-3));
    CHECK(r.trend == Approx(0.01 * 799.0).epsilon(0.01));  // the line's change over [200, 999]
    CHECK_FALSE(r.steady());
    const BlockMean l = window_block_mean(t, level, 200.0);
    CHECK(std::fabs(l.trend) < 0.1);
    CHECK(l.steady());
    CHECK(l.no_outlier_block());
    // Below 3 blocks there is no trend, and no verdict of steady.
    const std::vector<double> t4{0, 1, 2, 3}, v4{1, 2, 3, 4};
    const BlockMean few = window_block_mean(t4, v4, 0.0);
    CHECK(std::isnan(few.trend));
    CHECK(std::isnan(few.outlier_g));
    CHECK_FALSE(few.steady());
}

TEST_CASE("Grubbs' critical values of the steady-state test are the tabulated ones", "[ensemble]") {
    // The tabulated two-sided 5 % critical values of Grubbs' test (e.g. Grubbs 1969).
    CHECK(grubbs_critical(3) == Approx(1.155).margin(1e-3));
    CHECK(grubbs_critical(5) == Approx(1.715).margin(1e-3));
    CHECK(grubbs_critical(10) == Approx(2.290).margin(1e-3));
    CHECK(grubbs_critical(20) == Approx(2.709).margin(1e-3));
    CHECK_THROWS_AS(grubbs_critical(2), std::invalid_argument);
}

TEST_CASE("a jam late in the window is not steady, though its trend test passes", "[ensemble]") {
    // The shape of the headline sweep's m054: 30 days of hourly rows about
    // 3e6 N/m, then the last 4 days rising to 1.3e8 N/m.
    std::vector<double> t, v;
    for (int i = 0; i < 720; ++i) {
        t.push_back(3600.0 * i);
        const double noise = ((i * 7919) % 13 - 6) * 2e5;
        const double jam = i >= 624 ? 1.3e8 * (i - 624) / 96.0 : 0.0;
        v.push_back(3e6 + noise + jam);
    }
    const BlockMean m = window_block_mean(t, v, 0.0);
    REQUIRE(m.blocks == 10);
    CHECK(m.trend_steady());  // the jump inflates the trend's error: the line alone does not see it
    CHECK(m.outlier_g > m.outlier_g_critical);
    CHECK_FALSE(m.steady());
    // Without the jam both tests pass.
    for (int i = 624; i < 720; ++i) v[static_cast<std::size_t>(i)] = 3e6 + ((i * 7919) % 13 - 6) * 2e5;
    const BlockMean calm = window_block_mean(t, v, 0.0);
    CHECK(calm.no_outlier_block());
    CHECK(calm.steady());
}
