#pragma once
// `fjord export-liggghts INPUT OUT [--snapshot N]`: a snapshot of a result
// file, or a state file, as a LIGGGHTS data file (read_element_source ->
// melange::liggghts_from_elements -> write_liggghts_data). Here rather than in
// app/main.cpp, which only parses the command line.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace fjord::io {

// Writes OUT and returns the one line that says what was written. Throws
// fjord::InputError for OUT naming the same file as INPUT, and for anything
// read_element_source or write_liggghts_data refuses (OUT is then untouched).
std::string export_liggghts(const std::filesystem::path& input, const std::filesystem::path& out,
                            std::optional<std::size_t> snapshot);

}  // namespace fjord::io
