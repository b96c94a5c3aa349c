// libFuzzer target: the state-file reader (io/state_file.hpp) on arbitrary
// bytes, written to a file and opened as HDF5, as a run given
// melange.initial.state_file would. An InputError is the reader's answer to
// a bad file (it also turns every failed HDF5 call into one) and is ignored;
// anything else is a finding: a crash or sanitizer report (in our code or in
// libhdf5), std::bad_alloc, another exception, or an accepted state that a
// run could not use (arrays of unequal length, pairs of elements that do
// not exist, ids not below next_id).
#include <cstddef>
#include <cstdint>

#include "fjord/error.hpp"
#include "fuzz/check_state.hpp"
#include "fuzz/input_file.hpp"
#include "io/state_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const fjord::fuzz::InputFile file("state.h5");
    try {
        fjord::fuzz::check_state(fjord::io::read_state(file.write(data, size)), "fuzz_state_file");
    } catch (const fjord::InputError&) {
    }
    return 0;
}
