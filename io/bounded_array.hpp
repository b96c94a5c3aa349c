#pragma once
// Reading a 1-D array from a file that stores its arrays uncompressed (state
// files, checkpoints): no array holds more values than the file has bytes,
// so a larger count is a damaged dataspace, refused before memory is
// allocated for it.
#include <cstdint>
#include <string>
#include <vector>

#include "io/h5.hpp"

namespace fjord::io {

// read: h5::read_doubles, read_uint64s, ...; fail(message) throws (it names
// the file); what names the array in the message.
template <class Read, class Fail>
auto read_bounded_array(const h5::Dataset& dataset, std::uintmax_t file_bytes, const std::string& what, Read read,
                        Fail fail) {
    const std::vector<hsize_t> shape = h5::shape(dataset.id());
    if (shape.size() != 1) fail(what + " is not a 1-D array");
    if (shape[0] > file_bytes)
        fail(what + " claims " + std::to_string(shape[0]) + " values, more than the file's " +
             std::to_string(file_bytes) + " bytes hold (damaged)");
    return read(dataset.id());
}

}  // namespace fjord::io
