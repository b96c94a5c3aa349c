#pragma once
// Reader for LIGGGHTS/DESIgn (LAMMPS-style) data files such as
// ../shared/data/fjordbond_lgberg_mbtr0_dmax10.init (format: ../shared/data/README.md
// is the reference; summary below).
//
//   header lines "<N> atoms", "<T> atom types", "<lo> <hi> xlo xhi" (and y, z),
//   "<B> bonds", "<BT> bond types", "<E> extra bond per atom";
//   section "Atoms": id type x y z diameter thickness density molecule
//   optional section "Velocities": id vx vy vz [wx wy wz]
//   section "Bonds": bond-id bond-type atom-i atom-j
// Comments start with '#'; the first line is a title.
#include <array>
#include <cstddef>
#include <filesystem>
#include <vector>

namespace fjord::melange {

struct LiggghtsData {
    // one entry per atom, in file order
    std::vector<long> id;
    std::vector<int> type;
    std::vector<double> x_m, y_m, z_m, diameter_m, thickness_m, density_kg_m3;
    std::vector<long> molecule;
    // empty unless the file has a Velocities section (then one per atom, file order of Atoms)
    std::vector<double> vx_m_s, vy_m_s, omega_z_rad_s;
    // bonds as 0-based indices into the atom arrays
    std::vector<std::array<std::size_t, 2>> bonds;
    double xlo_m = 0, xhi_m = 0, ylo_m = 0, yhi_m = 0, zlo_m = 0, zhi_m = 0;
    std::size_t atom_types = 0, bond_types = 0;
};

// Throws fjord::InputError naming the file, the line number and what is wrong
// (missing file, bad number, truncated section, count mismatch, unknown atom id in a bond).
LiggghtsData read_liggghts_data(const std::filesystem::path& path);

}  // namespace fjord::melange
