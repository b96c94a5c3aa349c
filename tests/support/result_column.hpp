#pragma once
// One dataset of a result file as doubles (counts converted), for tests that run the program.
#include <filesystem>
#include <string>
#include <vector>

#include "io/h5.hpp"

namespace fjord::testing {

inline std::vector<double> result_column(const std::filesystem::path& file, const std::string& dataset) {
    const io::h5::File f = io::h5::open_file_read_only(file);
    return io::h5::read_doubles(io::h5::open_dataset(f.id(), dataset).id());
}

}  // namespace fjord::testing
