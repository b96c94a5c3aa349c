#pragma once
// The sea-ice bonds of a mélange, structure-of-arrays, sorted by (i, j).
#include <cstddef>
#include <cstdint>

#include "fjord/aligned.hpp"

namespace fjord::melange {

struct BondList {
    AlignedVector<std::uint32_t> i, j;                  // i < j
    AlignedVector<double> normal_N, shear_N, moment_N_m;  // stored loads (laws/bond.hpp)
    std::size_t size() const { return i.size(); }
    void add(std::uint32_t a, std::uint32_t b) {  // appends an unloaded bond
        i.push_back(a < b ? a : b);
        j.push_back(a < b ? b : a);
        normal_N.push_back(0.0);
        shear_N.push_back(0.0);
        moment_N_m.push_back(0.0);
    }
};

// Sorts by (i, j), as the DEM needs them, and drops repeated pairs.
void sort_bonds(BondList& b);

struct BondCounters {
    std::uint64_t formed = 0;  // cumulative, bonds made by refreezing
    std::uint64_t broken_tension = 0, broken_compression = 0, broken_shear = 0;  // cumulative
};

// Sea-ice settings of the DEM (thickness itself is set over time by the coupler).
struct SeaIceParams {
    bool landfast = false;                  // bonds between icebergs and walls
    double max_gap_m = 10.0;                // pairs this close (surface to surface) freeze together
    bool refreeze_on_rebuild = false;       // "continuous": refreeze at every neighbour-list build
    double refreeze_interval_s = 86400.0;   // otherwise: refreeze every this long
};

}  // namespace fjord::melange
