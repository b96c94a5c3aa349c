#pragma once
// Writing LIGGGHTS/LAMMPS data files (the format read by
// melange/scene/liggghts_import.hpp, as in the study's decks): the output
// half of `fjord export-liggghts`.
//
// Layout, as the study's files: the title line; "N atoms", "2 atom types",
// "lo hi xlo xhi" (and y, z), "B bonds", "1 bond types", "E extra bond per
// atom" with E = max(40, the most bonds of one atom) (the study's 40 leaves
// room for bonds LIGGGHTS makes later); sections Atoms (id type x y z
// diameter thickness density molecule), Velocities (id vx vy vz wx wy wz),
// Bonds (bond-id bond-type atom-i atom-j), bond ids 1..B.
//
// Numbers are the shortest text that reads back as the same double
// (std::to_chars), so export then import gives every value bit for bit.
//
// Crash safety: written through io/atomic_file.hpp (a temporary created
// exclusively beside the target, renamed over it when complete).
#include <cstddef>
#include <filesystem>
#include <string>

#include "melange/scene/liggghts_import.hpp"

namespace fjord::io {

// The "extra bond per atom" the study's files declare; more when an atom has more bonds.
inline constexpr std::size_t liggghts_min_extra_bonds = 40;

// Throws fjord::InputError naming the path and the cause: arrays of unequal
// length, a bond index outside the atoms, a value that is not finite (the
// importer would refuse it), or a failure to create, write or rename.
void write_liggghts_data(const std::filesystem::path& path, const melange::LiggghtsData& data,
                         const std::string& title);

}  // namespace fjord::io
