#pragma once
// The process's resident memory, for `fjord bench`'s bytes per element: a
// measurement of what a scene holds, not a sum of sizeof over its arrays.
#include <cstdint>

namespace fjord::coupling {

// The resident set now [bytes] (/proc/self/statm), after handing the heap's
// free pages back to the system (glibc malloc_trim), so that memory freed by
// the scene's construction does not count as held; 0 where it cannot be read.
std::uint64_t resident_bytes();

// The largest resident set of the process so far [bytes] (getrusage ru_maxrss).
std::uint64_t peak_resident_bytes();

}  // namespace fjord::coupling
