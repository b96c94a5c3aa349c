#pragma once
// Checkpoints: everything an interrupted run needs to go on bit for bit
// (fjord run --checkpoint-every, SIGTERM, SIGUSR1; fjord run --resume).
// The mélange's state is a state file's /state group (state_file.hpp,
// with its neighbour list, contact history, bond loads, step and counters);
// the run loop's own state (schedules, exchange, events, the glacier's
// anchor and the calls since it: coupling/run.cpp) is a set of named
// arrays, which this layer stores without knowing what they mean; and the
// result file's position (result_file.hpp, OutputPosition).
//
// Layout (HDF5, with a 512-byte user block): the user block holds
// "fjord checkpoint", the FNV-1a 64-bit hash of every byte after the block
// and their count, so a damaged or cut-short file is refused before HDF5
// reads it; /config as in result files; /checkpoint attributes
// format_version and time_s; /state (a run with a mélange); /run
// real_names, real_offsets, real_values and the same for counts (names
// joined by newlines, arrays concatenated, offsets n+1); /output paths
// (joined by newlines) and lengths.
//
// Written to "<path>.partial" (a stale one from a run killed while writing
// it is removed first: only the run owning the result's .partial writes
// there), synced, hashed and renamed over <path>: a checkpoint is always
// either the previous complete one or the new complete one.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/result_file.hpp"
#include "melange/dem.hpp"

namespace fjord::io {

struct Checkpoint {
    ConfigRecord config;   // the resolved scenario, seed and version of the run
    double time_s = 0.0;   // the run's simulated time at the checkpoint
    std::optional<melange::MelangeState> dem;
    std::map<std::string, std::vector<double>> reals;
    std::map<std::string, std::vector<std::uint64_t>> counts;
    OutputPosition output;
};

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

// fjord::InputError naming the file and what is wrong: missing, not a
// checkpoint, damaged (hash), a format this program does not read.
Checkpoint read_checkpoint(const std::filesystem::path& path);

// The checksum, exposed so that a tool can seal bytes the way
// write_checkpoint does (the checkpoint fuzzer re-seals its mutated files to
// reach the HDF5 reader behind the check).
inline constexpr std::size_t checkpoint_user_block_bytes = 512;
inline constexpr std::uint64_t fnv1a64_offset_basis = 14695981039346656037ull;
// FNV-1a, 64 bit (Fowler, Noll and Vo; IETF draft-eastlake-fnv): `hash`
// updated by `bytes`, so a long file can be hashed piece by piece.
std::uint64_t fnv1a64(std::span<const unsigned char> bytes, std::uint64_t hash = fnv1a64_offset_basis);
// The user block's text (NUL-terminated in the block) for a file whose bytes
// after the user block hash to `hash` and number `bytes`.
std::string checkpoint_header(std::uint64_t hash, std::uint64_t bytes);

}  // namespace fjord::io
