// A sweep stopped by SIGTERM: the running member writes its checkpoint and
// exits 75, the sweep exits 75 without starting the others, and collect
// --rerun continues that member from its checkpoint (fjord run --resume)
// and runs the rest.
#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "ensemble/process.hpp"
#include "tests/ensemble/sweep_scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using fjord::testing::TempDir;

namespace {

std::string read_text(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("fjord sweep: SIGTERM stops it after the running member's checkpoint, collect --rerun resumes", "[ensemble][app]") {
    TempDir dir;
    fjord::testing::write_tiny_base(dir);
    // 3000 simulated seconds: several seconds of wall time, long enough to be stopped.
    const fs::path sweep = dir.write("sweep.toml", "[sweep]\nbase = \"base.toml\"\nseeds = [1, 2]\n"
                                                   "[values]\n\"run.end_time_s\" = [3000.0]\n");
    const fs::path out = dir.path() / "runs";
    const std::string first = "m000_end_time_s-3000_seed-1", second = "m001_end_time_s-3000_seed-2";
    const fs::path log = dir.path() / "sweep.log";
    int status = -1;
    {
        const fjord::ensemble::FileDescriptor fd = fjord::ensemble::open_for_append(log);
        fjord::ensemble::ChildProcess sweep_process(
            FJORD_EXE, {"sweep", sweep.string(), "--jobs", "1", "--out", out.string()}, fd.get());
        // Stopped once the first member's run has begun (its .partial exists).
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (!fs::exists(out / (first + ".h5.partial")) && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        REQUIRE(fs::exists(out / (first + ".h5.partial")));
        sweep_process.terminate();
        status = sweep_process.wait().code;
    }
    const std::string text = read_text(log);
    INFO(text);
    CHECK(status == 75);
    CHECK_THAT(text, Contains(first + ": stopped, exit status 75"));
    CHECK_THAT(text, Contains(second + ": not started"));
    CHECK(fs::exists(out / (first + ".h5.ckpt")));
    CHECK(read_text(out / (first + ".attempts.tsv")).rfind("fresh\t75\t", 0) == 0);
    CHECK_FALSE(fs::exists(out / (second + ".log")));

    const fs::path collect_log = dir.path() / "collect.log";
    {
        const fjord::ensemble::FileDescriptor fd = fjord::ensemble::open_for_append(collect_log);
        fjord::ensemble::ChildProcess collect(FJORD_EXE, {"sweep", "collect", out.string(), "--rerun", "--jobs", "2"},
                                              fd.get());
        status = collect.wait().code;
    }
    const std::string collected = read_text(collect_log);
    INFO(collected);
    CHECK(status == 0);
    CHECK_THAT(collected, Contains("started " + first + " (resuming its checkpoint)"));
    CHECK_THAT(collected, Contains("2 members: 2 complete, 0 incomplete, 0 missing, 0 failed"));
    const std::string attempts = read_text(out / (first + ".attempts.tsv"));
    CHECK_THAT(attempts, Contains("\nresume\t0\t"));
    CHECK_THAT(read_text(out / (first + ".log")), Contains("--resume"));
    CHECK_FALSE(fs::exists(out / (first + ".h5.ckpt")));  // a finished run removes its checkpoint
}
