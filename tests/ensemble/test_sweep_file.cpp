// Sweep files: the schema, and every value checked at load with a message
// naming the key, the value and what is allowed.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "ensemble/members.hpp"
#include "ensemble/sweep_file.hpp"
#include "fjord/error.hpp"
#include "tests/ensemble/sweep_scene.hpp"
#include "tests/support/sweep_files.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using fjord::ensemble::load_sweep_text;
using fjord::ensemble::SweepConfig;
using fjord::testing::TempDir;

namespace {

std::string refusal(const TempDir& dir, const std::string& text) {
    try {
        load_sweep_text(text, dir.path() / "s.toml");
    } catch (const fjord::InputError& e) {
        return e.what();
    }
    FAIL("the sweep file was accepted:\n" << text);
    return {};
}

const std::string k_head = "[sweep]\nbase = \"base.toml\"\nseeds = [1, 2]\n";

}  // namespace

TEST_CASE("sweep file: keys, values in file order, seeds, slurm resources", "[ensemble]") {
    TempDir dir;
    fjord::testing::write_tiny_base(dir);
    const SweepConfig c = load_sweep_text(
        "[sweep]\nbase = \"base.toml\"\nout_dir = \"runs/s\"\nseeds = [3, 1]\ncheckpoint_every = \"2h\"\n"
        "[values]\n\"melange.sea_ice.thickness_m\" = [0, 0.5, 2.5]\n"
        "melange.channel.shape = [\"straight\", \"narrowed\"]\n"
        "\"melange.sea_ice.landfast\" = [true, false]\n"
        "[slurm]\ntime = \"1-02:00:00\"\ncpus_per_task = 4\nmem = \"8G\"\npartition = \"long\"\njob_name = \"bt\"\n",
        dir.path() / "s.toml");
    CHECK(c.base == fs::weakly_canonical(dir.path() / "base.toml"));
    CHECK(c.out_dir == "runs/s");
    CHECK(c.seeds == std::vector<std::uint64_t>{3, 1});
    CHECK(c.checkpoint_every == "2h");
    REQUIRE(c.keys.size() == 3);
    CHECK(c.keys[0].key == "melange.sea_ice.thickness_m");
    CHECK(c.keys[0].values == std::vector<std::string>{"0", "0.5", "2.5"});  // an integer stays an integer
    CHECK(c.keys[0].numeric);
    CHECK(c.keys[0].units == "m");
    CHECK(c.keys[1].key == "melange.channel.shape");  // a dotted key reads as the quoted one
    CHECK(c.keys[1].values == std::vector<std::string>{"\"straight\"", "\"narrowed\""});
    CHECK(c.keys[1].units == "text");
    CHECK(c.keys[2].values == std::vector<std::string>{"true", "false"});
    CHECK(c.slurm.time == "1-02:00:00");
    CHECK(c.slurm.cpus_per_task == 4);
    CHECK(c.slurm.mem == "8G");
    CHECK(c.slurm.partition == "long");
    CHECK(c.slurm.job_name == "bt");
}

TEST_CASE("sweep file: defaults", "[ensemble]") {
    TempDir dir;
    fjord::testing::write_tiny_base(dir);
    const SweepConfig c = load_sweep_text(k_head + "[values]\n\"run.end_time_s\" = [10.0]\n", dir.path() / "my_sweep.toml");
    CHECK(c.checkpoint_every == "30min");
    CHECK(c.out_dir.empty());
    CHECK(c.slurm.time == "04:00:00");
    CHECK_FALSE(c.slurm.cpus_per_task);
    CHECK(c.slurm.job_name == "my_sweep");
    CHECK(c.keys[0].values == std::vector<std::string>{"10.0"});
}

TEST_CASE("sweep file: errors name the key, the value and what is allowed", "[ensemble]") {
    TempDir dir;
    fjord::testing::write_tiny_base(dir);
    const std::string values = "[values]\n\"run.end_time_s\" = [10.0]\n";
    CHECK_THAT(refusal(dir, k_head + "jobs = 2\n" + values),
               Contains("sweep.jobs: unknown key; [sweep] takes base, out_dir, seeds, checkpoint_every"));
    CHECK_THAT(refusal(dir, k_head + values + "[slurm]\nnodes = 2\n"), Contains("slurm.nodes: unknown key"));
    CHECK_THAT(refusal(dir, k_head + values + "[extra]\n"), Contains("extra: unknown key"));
    CHECK_THAT(refusal(dir, k_head + values + "[set]\n\"melange.sea_ice.thicknes_m\" = 1.0\n"),
               Contains("set.\"melange.sea_ice.thicknes_m\": melange.sea_ice.thicknes_m is not a scenario key"));
    CHECK_THAT(refusal(dir, k_head + values + "[set]\n\"melange.sea_ice.freeze_time_s\" = -1.0\n"),
               Contains("set.\"melange.sea_ice.freeze_time_s\" = -1.0: melange.sea_ice.freeze_time_s takes a number >= 0"));
    CHECK_THAT(refusal(dir, k_head + values + "[set]\n\"run.end_time_s\" = 5.0\n"),
               Contains("run.end_time_s is also in [values]: fix it or sweep it, not both"));
    CHECK_THAT(refusal(dir, k_head + values + "[set]\n\"run.seed\" = 5\n"), Contains("list the seeds there"));
    CHECK_THAT(refusal(dir, k_head + "average_from_s = -3.0\n" + values),
               Contains("sweep.average_from_s = -3.0: give a simulated time >= 0"));
    CHECK_THAT(refusal(dir, k_head + "average_from_s = \"late\"\n" + values), Contains("sweep.average_from_s"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"melange.sea_ice.thicknes_m\" = [1.0]\n"),
               Contains("melange.sea_ice.thicknes_m is not a scenario key"));
    const std::string range = refusal(dir, k_head + "[values]\n\"melange.sea_ice.thickness_m\" = [1.0, -0.5]\n");
    CHECK_THAT(range, Contains("values.\"melange.sea_ice.thickness_m\"[1] = -0.5"));
    CHECK_THAT(range, Contains("takes a number >= 0"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"melange.channel.shape\" = [\"straight\", \"curved\"]\n"),
               Contains("= \"curved\": melange.channel.shape takes one of \"straight\", \"narrowed\""));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"melange.sea_ice.landfast\" = [1]\n"), Contains("takes true or false"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"run.threads\" = [1.5]\n"), Contains("takes an integer"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"run.seed\" = [1, 2]\n"), Contains("list the seeds there"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"output.path\" = [\"a.h5\"]\n"), Contains("is set per member"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"run.end_time_s\" = 10.0\n"), Contains("give a non-empty list"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n\"run.end_time_s\" = [10.0, 10.0]\n"), Contains("listed twice"));
    CHECK_THAT(refusal(dir, k_head + "[values]\n"), Contains("[values] is empty"));
    CHECK_THAT(refusal(dir, std::string("[sweep]\nbase = \"base.toml\"\n") + values), Contains("sweep.seeds is missing"));
    CHECK_THAT(refusal(dir, std::string("[sweep]\nbase = \"base.toml\"\nseeds = [1, -2]\n") + values),
               Contains("sweep.seeds[1] = -2: give an integer >= 0"));
    CHECK_THAT(refusal(dir, std::string("[sweep]\nbase = \"absent.toml\"\nseeds = [1]\n") + values),
               Contains("sweep.base = \"absent.toml\": no scenario file"));
    CHECK_THAT(refusal(dir, std::string("[sweep]\nseeds = [1]\n") + values), Contains("sweep.base is missing"));
    CHECK_THAT(refusal(dir, k_head + "checkpoint_every = \"30\"\n" + values),
               Contains("sweep.checkpoint_every = \"30\": give a positive duration with a unit"));
    CHECK_THAT(refusal(dir, k_head + values + "[slurm]\ntime = \"4 hours\"\n"),
               Contains("slurm.time = \"4 hours\": give SLURM's --time"));
    CHECK_THAT(refusal(dir, k_head + values + "[slurm]\ntime = \"5\"\n"), Contains("must be longer than 5 min"));
    CHECK_THAT(refusal(dir, k_head + values + "[slurm]\nmem = \"lots\"\n"), Contains("slurm.mem = \"lots\""));
    CHECK_THAT(refusal(dir, k_head + values + "[slurm]\ncpus_per_task = 0\n"),
               Contains("slurm.cpus_per_task = 0: give an integer >= 1"));
    CHECK_THAT(refusal(dir, k_head + values + "[slurm]\npartition = \"a b\"\n"),
               Contains("slurm.partition = \"a b\": give a name of letters"));
    CHECK_THAT(refusal(dir, k_head + "[values\n"), Contains("TOML syntax error"));
    // Every problem at once, in line order.
    const std::string many = refusal(dir, std::string("[sweep]\nbase = \"base.toml\"\nseeds = []\nbogus = 1\n") + values);
    CHECK_THAT(many, Contains("2 problems in the sweep file"));
    CHECK(many.find("seeds") < many.find("bogus"));
}

TEST_CASE("the sweep files in scenarios/ load and expand into members the scenario loader accepts", "[ensemble]") {
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(FJORD_SOURCE_DIR) / "scenarios")) {
        if (entry.path().extension() != ".toml") continue;
        if (!fjord::testing::is_sweep_file(entry.path())) continue;
        INFO(entry.path());
        ++files;
        const SweepConfig c = fjord::ensemble::load_sweep(entry.path());
        TempDir dir;
        const fjord::ensemble::MemberList list = fjord::ensemble::expand_members(c, dir.path() / "out");
        CHECK(!list.members.empty());
    }
    CHECK(files >= 2);  // the headline sweep and its step reference
}
