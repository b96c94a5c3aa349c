#pragma once
// Fitting the surrogate mélange force law (melange_stand_in.hpp)
//   F_m = F_open + F_ice (h_si / h_ref)^p
// to DEM results: one (sea-ice thickness, mean buttressing force) point per
// run, as the sea-ice sweep gives them. Least squares in F: for a given p
// the law is linear in F_open and F_ice (solved exactly, both kept >= 0 as
// the keys require); p is found by a golden-section search of the residual
// over [0.1, 4] after a scan of that range on a grid, so a residual with
// several minima is not missed by the search.
#include <cstddef>
#include <vector>

#include "forcing/melange_stand_in.hpp"

namespace fjord::forcing {

struct SurrogatePoint {
    double thickness_m = 0;  // h_si
    double force_N_m = 0;    // the DEM's mean buttressing force
};

struct SurrogateFit {
    SurrogateMelange law;          // h_ref as given
    double rms_residual_N_m = 0;   // sqrt(mean (F_law - F)^2)
    double mean_force_N_m = 0;     // of the points, to read the residual against
};

// Throws InputError with fewer than 3 points, or when every point has the
// same thickness (the law's shape is then undetermined).
SurrogateFit fit_surrogate(const std::vector<SurrogatePoint>& points, double reference_thickness_m = 1.0);

}  // namespace fjord::forcing
