// The resident-set readings behind fjord bench's bytes_per_element: memory
// the process touches shows up in resident_bytes, and is gone from it once
// freed; the peak does not fall below the current reading.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <memory>

#include "coupling/process_memory.hpp"

using fjord::coupling::peak_resident_bytes;
using fjord::coupling::resident_bytes;

TEST_CASE("resident_bytes grows by memory the process touches and falls when it is freed", "[coupling]") {
    constexpr std::size_t block = 64u << 20;  // far above the allocator's and the test framework's noise
    const std::uint64_t before = resident_bytes();
    REQUIRE(before > 0);
    std::uint64_t held = 0;
    {
        const auto bytes = std::make_unique<unsigned char[]>(block);
        std::memset(bytes.get(), 1, block);  // resident only once written
        // The pointer escapes, so the compiler keeps the writes of a block it sees freed unread.
        asm volatile("" : : "g"(bytes.get()) : "memory");
        held = resident_bytes();
        CHECK(held >= before + block * 3 / 4);
        // The kernel counts resident pages per thread in batches, so the two
        // readings may differ by some pages; a peak in the wrong unit would be 1024x off.
        CHECK(peak_resident_bytes() + (1u << 20) >= held);
    }
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer keeps freed memory in its quarantine, so it stays resident.
    WARN("AddressSanitizer build: the fall after freeing is not checked");
#else
    CHECK(resident_bytes() + block / 2 <= held);
#endif
}
