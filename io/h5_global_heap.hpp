#pragma once
// A check of an HDF5 file's global heap collections (where variable-length
// strings, such as a state file's /state/channel shape, are stored) from the
// file's bytes, before HDF5 reads them.
//
// HDF5 1.10.8 (Debian 12) decodes a collection entry by entry and never
// checks that an entry advances it: a free-space entry (index 0) of size 0
// makes H5Aread of any string stored there loop forever, and an entry longer
// than the rest of its collection is read past its end. Found by
// fuzz/fuzz_state_file.cpp on a damaged state file; nothing the HDF5 API
// shows about the attribute (type, shape, storage size) reveals it.
#include <filesystem>
#include <string>

namespace fjord::io::h5 {

// The first problem with a global heap collection of the file: entries that
// do not tile the collection (one of size 0, one past its end). Empty: none
// found (also when the file cannot be read; opening it then says why).
// Assumes 8-byte lengths (HDF5's default, what fjord writes).
std::string global_heap_problem(const std::filesystem::path& path);

}  // namespace fjord::io::h5
