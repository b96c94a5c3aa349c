#include "io/h5_global_heap.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string_view>
#include <vector>

namespace fjord::io::h5 {
namespace {

// The collection layout (HDF5 file format specification, "Global Heap"):
// "GCOL", version 1, 3 reserved bytes, the collection's size in bytes
// (header included); then entries of a 16-byte header (index u16,
// reference count u16, 4 reserved bytes, object size) and the object padded
// to 8 bytes. Index 0 is free space, its size including its header; a tail
// shorter than an entry header is free space too.
constexpr std::string_view magic = "GCOL";
constexpr std::uint64_t header_bytes = 16, entry_header_bytes = 16;

std::uint64_t little_endian(const char* p, int bytes) {
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(p[i]);
    return v;
}

// Offsets of every "GCOL" in the file, read in blocks.
std::vector<std::uint64_t> signatures(std::ifstream& in) {
    std::vector<std::uint64_t> at;
    constexpr std::size_t block = 1 << 20;
    std::string buffer;
    std::uint64_t base = 0;  // file offset of buffer[0]
    std::vector<char> chunk(block);
    while (in.read(chunk.data(), block) || in.gcount() > 0) {
        buffer.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
        for (std::size_t k = buffer.find(magic); k != std::string::npos; k = buffer.find(magic, k + 1))
            at.push_back(base + k);
        const std::size_t keep = std::min<std::size_t>(magic.size() - 1, buffer.size());  // a signature across blocks
        base += buffer.size() - keep;
        buffer.erase(0, buffer.size() - keep);
    }
    return at;
}

// What is wrong with the collection in bytes (its whole size), or "".
std::string collection_problem(const std::string& c, std::uint64_t at) {
    const std::uint64_t size = c.size();
    for (std::uint64_t p = header_bytes; p + entry_header_bytes <= size;) {
        const std::uint64_t index = little_endian(&c[p], 2), object = little_endian(&c[p + 8], 8);
        const std::string where = "the global heap collection at byte " + std::to_string(at) +
                                  " has an entry at byte " + std::to_string(at + p) + " ";
        if (index == 0 && object == 0) return where + "of free space of size 0, which HDF5 1.10 cannot read past";
        // Free space counts its header in its size; an object does not, and is padded to 8 bytes.
        const std::uint64_t rest = size - p;
        if (index == 0 ? object > rest : object > rest - entry_header_bytes)
            return where + "of " + std::to_string(object) + " bytes, past the collection's end";
        p += index == 0 ? object : entry_header_bytes + (object + 7) / 8 * 8;
    }
    return "";
}

}  // namespace

std::string global_heap_problem(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return "";
    std::error_code ec;
    const std::uint64_t file_size = std::filesystem::file_size(path, ec);
    if (ec) return "";
    for (const std::uint64_t at : signatures(in)) {
        if (file_size - at < header_bytes) continue;
        in.clear();
        in.seekg(static_cast<std::streamoff>(at));
        char header[header_bytes];
        if (!in.read(header, header_bytes)) continue;
        const std::uint64_t size = little_endian(header + 8, 8);
        // Not a collection HDF5 would decode (another version, or bytes that
        // merely spell GCOL): HDF5 refuses it, or never reads it as one. Data
        // that passes these checks too and then fails the walk would take
        // 13 given bytes in a row.
        if (header[4] != 1 || size < header_bytes || size > file_size - at) continue;
        std::string collection(size, '\0');
        in.seekg(static_cast<std::streamoff>(at));
        if (!in.read(collection.data(), static_cast<std::streamsize>(size))) continue;
        if (std::string problem = collection_problem(collection, at); !problem.empty()) return problem;
    }
    return "";
}

}  // namespace fjord::io::h5
