#pragma once
// The files in scenarios/ are scenarios or sweep files; a sweep file (fjord
// sweep, ensemble/sweep_file.hpp) is the one with a [sweep] table.
#include <filesystem>
#include <fstream>
#include <string>

namespace fjord::testing {

inline bool is_sweep_file(const std::filesystem::path& file) {
    std::ifstream text(file);
    std::string line;
    while (std::getline(text, line))
        if (line.rfind("[sweep]", 0) == 0) return true;
    return false;
}

}  // namespace fjord::testing
