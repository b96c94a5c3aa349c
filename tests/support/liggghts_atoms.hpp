#pragma once
// Building LIGGGHTS data in memory for tests: one atom at a time.
#include <cstddef>

#include "melange/scene/liggghts_import.hpp"

namespace fjord::testing {

// No atoms yet, in a box x_lo..x_hi, y_lo..y_hi (z +-100 m), 2 atom types and 1 bond type, as the study's files.
inline melange::LiggghtsData empty_data(double x_lo_m, double x_hi_m, double y_lo_m, double y_hi_m) {
    melange::LiggghtsData d;
    d.xlo_m = x_lo_m;
    d.xhi_m = x_hi_m;
    d.ylo_m = y_lo_m;
    d.yhi_m = y_hi_m;
    d.zlo_m = -100;
    d.zhi_m = 100;
    d.atom_types = 2;
    d.bond_types = 1;
    return d;
}

// An atom of thickness = diameter at z = 0 with the next id; returns its index.
// Velocities are left to the caller (all atoms have them or none does).
inline std::size_t add_atom(melange::LiggghtsData& d, int type, double x_m, double y_m, double radius_m,
                            double density_kg_m3 = 910.0) {
    d.id.push_back(static_cast<long>(d.id.size()) + 1);
    d.type.push_back(type);
    d.x_m.push_back(x_m);
    d.y_m.push_back(y_m);
    d.z_m.push_back(0.0);
    d.diameter_m.push_back(2 * radius_m);
    d.thickness_m.push_back(2 * radius_m);
    d.density_kg_m3.push_back(density_kg_m3);
    d.molecule.push_back(1);
    return d.x_m.size() - 1;
}

}  // namespace fjord::testing
