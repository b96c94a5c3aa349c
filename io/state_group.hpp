#pragma once
// The /state group of state files (state_file.hpp) on its own, for the other
// file that holds a mélange's state: checkpoints (checkpoint.hpp). Internal
// to io/ (it takes HDF5 handles).
#include <filesystem>

#include "io/h5.hpp"
#include "melange/dem.hpp"

namespace fjord::io::detail {

// Writes /state into file; std::invalid_argument for a state read_state_group would reject.
void write_state_group(hid_t file, const melange::MelangeState& dem);
// Reads /state of file; fjord::InputError naming path and the problem.
melange::MelangeState read_state_group(hid_t file, const std::filesystem::path& path);

}  // namespace fjord::io::detail
