// libFuzzer target: the checkpoint reader (io/checkpoint.hpp) on arbitrary
// bytes, written to a file, as `fjord run --resume` would read it.
//
// A checkpoint's user block holds the FNV-1a hash of the bytes after it, so
// a mutated file is nearly always refused by the checksum before HDF5 sees
// it. The target therefore re-seals most inputs: it hashes the bytes after
// the user block and writes the header the reader expects
// (io::checkpoint_header) at the block's start, leaving the rest of the
// block as it was, and the fuzzer explores the HDF5 reader behind the check.
// The block's last byte, which the reader never looks at, is the switch:
// odd, the input is written as it is, so the refusal of an unsealed or
// damaged file (and of one with no header) stays covered. Inputs shorter
// than the block are written as they are.
//
// An InputError is the reader's answer to a bad file and is ignored;
// anything else is a finding: a crash or sanitizer report (in our code or
// in libhdf5), std::bad_alloc, another exception, or an accepted checkpoint
// whose mélange state a resumed run could not use (fuzz/check_state.hpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fjord/error.hpp"
#include "fuzz/check_state.hpp"
#include "fuzz/input_file.hpp"
#include "io/checkpoint.hpp"

namespace {

constexpr const char* target = "fuzz_checkpoint";

// The input, re-sealed unless the switch byte says otherwise (see above).
std::vector<std::uint8_t> sealed(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> bytes(data, data + size);
    constexpr std::size_t block = fjord::io::checkpoint_user_block_bytes;
    if (size < block || (bytes[block - 1] & 1u) != 0) return bytes;
    const std::span<const unsigned char> rest(bytes.data() + block, size - block);
    const std::string header = fjord::io::checkpoint_header(fjord::io::fnv1a64(rest), rest.size());
    std::copy(header.begin(), header.end(), bytes.begin());
    bytes[header.size()] = 0;  // the reader takes the text up to the first NUL
    return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const fjord::fuzz::InputFile file("checkpoint.h5");
    const std::vector<std::uint8_t> bytes = sealed(data, size);
    try {
        const fjord::io::Checkpoint c = fjord::io::read_checkpoint(file.write(bytes.data(), bytes.size()));
        if (c.dem) fjord::fuzz::check_state(*c.dem, target);
    } catch (const fjord::InputError&) {
    }
    return 0;
}
