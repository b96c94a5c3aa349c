#pragma once
// What drives the glacier from outside, as live inputs over an interval
// (GLACIER.md §2, §6): the mélange's buttressing force F_m(t) and the
// frontal melt rate m_f(t). The glacier knows nothing of where they come
// from: the DEM's interval-mean force, a stand-in law or a table (the
// coupler builds them). Empty functions read as 0; an empty next_change_s
// as "no discontinuity".
#include <functional>

namespace fjord::glacier {

struct Drivers {
    std::function<double(double t_s)> melange_force_N_m;  // F_m [N/m]
    std::function<double(double t_s)> frontal_melt_m_s;   // m_f [m/s]
    // The first time after t at which F_m or m_f jumps or changes slope:
    // the solver stops and restarts there rather than step across it.
    std::function<double(double t_s)> next_change_s;
};

}  // namespace fjord::glacier
