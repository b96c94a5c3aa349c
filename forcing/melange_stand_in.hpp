#pragma once
// Stand-ins for the mélange's buttressing force F_m(t) (GLACIER.md §2), for
// runs in which the glacier does not feel a DEM:
//   none:       F_m = 0 (open water)
//   prescribed: piecewise linear through (time_s, force_N_m), held outside
//   surrogate:  F_m = F_open + F_ice (h_si(t) / h_ref)^p with h_si the
//               sea-ice thickness forcing (sea_ice.hpp); F_open, F_ice, h_ref
//               and p are fitted to DEM runs
#include <vector>

#include "forcing/sea_ice.hpp"

namespace fjord::forcing {

enum class StandInKind { none, prescribed, surrogate };

struct SurrogateMelange {
    double open_water_force_N_m = 0.0;  // F_open
    double sea_ice_force_N_m = 2.0e7;   // F_ice
    double reference_thickness_m = 1.0; // h_ref
    double exponent = 1.0;              // p
};

struct MelangeStandIn {
    StandInKind kind = StandInKind::none;
    std::vector<double> time_s;  // prescribed
    std::vector<double> force_N_m;
    SurrogateMelange surrogate;
};

// F_m at t [N/m]; the surrogate reads the sea-ice thickness h_si(t).
double stand_in_force_N_m(const MelangeStandIn& m, const SeaIceThickness& sea_ice, double t_s);
// The first time after t at which F_m jumps or changes slope; +infinity if none.
double next_stand_in_change_s(const MelangeStandIn& m, const SeaIceThickness& sea_ice, double t_s);

// Throws InputError naming the offending key (melange.prescribed.*, melange.surrogate.*).
void validate(const MelangeStandIn& m);

}  // namespace fjord::forcing
