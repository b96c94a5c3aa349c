#pragma once
// The elements and bonds of one moment of a run, from either file the
// program writes: a snapshot group of a result file, or a state file. What
// `fjord export-liggghts` converts; read with the file's own conventions
// (result_file.hpp, state_file.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "melange/elements.hpp"

namespace fjord::io {

enum class SourceKind { snapshot, state };

struct ElementSource {
    SourceKind kind = SourceKind::state;
    std::size_t snapshot_index = 0;  // snapshots only: the group read (0-based) ...
    std::size_t snapshot_count = 0;  // ... of this many
    double time_s = 0;
    melange::Elements elements;                       // with ids, velocities, angles, forces of the last evaluation
    std::vector<std::array<std::uint32_t, 2>> bonds;  // element index pairs
    // Snapshots written before they stored density: every element has /config's
    // melange.ice_density_kg_m3 (or constants.ice_density_kg_m3, which it follows unless set).
    bool density_from_config = false;
};

// A file with /state is a state file (read with read_state; `snapshot` must
// then be empty), one with /snapshots a result file: its snapshot group
// `snapshot` (0-based; empty: the last). Throws fjord::InputError naming the
// file and what is wrong: missing, not a fjord result or state file, an index
// out of range (saying how many there are), no snapshots, inconsistent arrays,
// no density and no density in /config.
ElementSource read_element_source(const std::filesystem::path& path, std::optional<std::size_t> snapshot);

}  // namespace fjord::io
