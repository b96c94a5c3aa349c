#pragma once
// What drives the glacier from outside (GLACIER.md §2, §4): the mélange's
// buttressing force F_m(t) and the frontal melt rate m_f(t). When the
// glacier runs alone, a stand-in gives F_m:
//   none:       F_m = 0 (open water)
//   prescribed: piecewise linear through (force_time_s, force_N_m), held outside
//   surrogate:  F_m = F_open + F_ice (h_si(t) / h_ref)^p with h_si the
//               sea-ice thickness forcing (glacier/sea_ice.hpp); the coupling
//               fits F_open, F_ice, h_ref and p to DEM runs
// Frontal melt: m_f = peak sin(pi (d - start) / (end - start)) on days of
// the year start <= d <= end, else 0 (a summer melt season, 1-3 m/day at
// its peak for Greenland outlet glaciers; 0 = none).
#include <vector>

#include "glacier/sea_ice.hpp"

namespace fjord::glacier {

enum class MelangeStandIn { none, prescribed, surrogate };

struct SurrogateMelange {
    double open_water_force_N_m = 0.0;  // F_open
    double sea_ice_force_N_m = 2.0e7;   // F_ice
    double reference_thickness_m = 1.0; // h_ref
    double exponent = 1.0;              // p
};

struct FrontalMelt {
    double peak_m_per_day = 0.0;
    double start_day = 152.0;  // 1 June
    double end_day = 274.0;    // 1 October
    double start_day_of_year = 0.0;  // day of the year at t = 0
};

struct GlacierForcing {
    MelangeStandIn melange = MelangeStandIn::none;
    std::vector<double> force_time_s;  // prescribed
    std::vector<double> force_N_m;
    SurrogateMelange surrogate;
    SeaIceThickness sea_ice;           // surrogate: h_si(t)
    FrontalMelt melt;
};

double melange_force_N_m(const GlacierForcing& f, double t_s);
double frontal_melt_m_s(const GlacierForcing& f, double t_s);
// The first time after t at which a forcing jumps or changes slope; +infinity if none.
double next_forcing_change_s(const GlacierForcing& f, double t_s);

// Throws InputError naming the offending key (scenario names) and the fix.
void validate(const GlacierForcing& f);

}  // namespace fjord::glacier
