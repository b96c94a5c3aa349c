// The checkpoint's checksum as exposed by io/checkpoint.hpp (fnv1a64,
// checkpoint_header): the published FNV-1a test vectors, and the header
// write_checkpoint puts in the user block is the one these functions give
// for the file's bytes after the block, so a tool sealing bytes with them
// (the checkpoint fuzzer) makes files read_checkpoint checks the same way.
#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <vector>

#include "fjord/error.hpp"
#include "io/checkpoint.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

std::uint64_t fnv_of(const std::string& text) {
    return fjord::io::fnv1a64(
        std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(text.data()), text.size()));
}

std::vector<unsigned char> bytes_of(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

TEST_CASE("fnv1a64 gives the published FNV-1a 64-bit values, also piece by piece", "[io][checkpoint]") {
    // Test vectors of the FNV reference code (test_fnv.c, FNV1A_64).
    CHECK(fnv_of("") == 0xcbf29ce484222325ull);
    CHECK(fnv_of("a") == 0xaf63dc4c8601ec8cull);
    CHECK(fnv_of("foobar") == 0x85944171f73967e8ull);
    const std::string foo = "foo", bar = "bar";
    const std::uint64_t first = fnv_of(foo);
    CHECK(fjord::io::fnv1a64(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(bar.data()), 3),
                             first) == 0x85944171f73967e8ull);
}

TEST_CASE("a checkpoint's header is checkpoint_header of the fnv1a64 of the bytes after its user block",
          "[io][checkpoint]") {
    const fjord::testing::TempDir dir;
    const std::filesystem::path path = dir.path() / "run.h5.ckpt";
    fjord::io::Checkpoint c;
    c.config.scenario_toml = "[run]\nend_time_s = 60\n";
    c.config.seed = 7;
    c.config.version = "test";
    c.time_s = 30.0;
    c.reals["schedule"] = {1.0, 2.0};
    c.counts["events"] = {3};
    c.output.lengths = {{"/series/time_s", 4}};
    fjord::io::write_checkpoint(path, c);

    std::vector<unsigned char> bytes = bytes_of(path);
    constexpr std::size_t block = fjord::io::checkpoint_user_block_bytes;
    REQUIRE(bytes.size() > block);
    const std::span<const unsigned char> rest(bytes.data() + block, bytes.size() - block);
    const std::string header = fjord::io::checkpoint_header(fjord::io::fnv1a64(rest), rest.size());
    CHECK(std::string(reinterpret_cast<const char*>(bytes.data())) == header);

    SECTION("a byte changed after the block is refused; re-sealed with these functions, the file is read") {
        // A byte of the file's free space (its end, past HDF5's last object) changes no object.
        bytes.push_back(0x5a);
        write_bytes(path, bytes);
        CHECK_THROWS_WITH(fjord::io::read_checkpoint(path), Catch::Matchers::Contains("damaged: its checksum"));
        const std::span<const unsigned char> grown(bytes.data() + block, bytes.size() - block);
        const std::string sealed = fjord::io::checkpoint_header(fjord::io::fnv1a64(grown), grown.size());
        std::memcpy(bytes.data(), sealed.c_str(), sealed.size() + 1);
        write_bytes(path, bytes);
        const fjord::io::Checkpoint back = fjord::io::read_checkpoint(path);
        CHECK(back.time_s == 30.0);
        CHECK(back.reals.at("schedule") == std::vector<double>{1.0, 2.0});
        CHECK(back.output.lengths == c.output.lengths);
    }
}
