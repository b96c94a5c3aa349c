#pragma once
// The calving threshold (GLACIER.md §3).
// Event variant: three root functions, each of order one and crossing upward,
//   g1 = (l - l_b) / l_b              a whole iceberg is available, l_b = E h_g
//   g2 = (F_crit - F) / F_crit        the mélange is too weak to hold it
//   g3 = (t - t_last - tau_r) / tau_r the refractory time has passed
// and an event fires at a located root when all three are non-negative.
// Continuous variant: a calving rate c = kappa u_g S_F S_l [m/s] with
//   S_F = (1 - tanh((F - F_crit) / (0.1 F_crit))) / 2
//   S_l = (1 + tanh((l - l_b) / (0.25 l_b))) / 2.
#include <array>
#include <cmath>

#include "glacier/params.hpp"

namespace fjord::glacier::laws {

template <class T>
T iceberg_length_m(const CalvingParams& c, const T& h_g_m) {
    return c.aspect_ratio * h_g_m;
}

inline std::array<double, 3> calving_roots(double extension_length_m, double iceberg_length_m, double force_N_m,
                                           double critical_force_N_m, double since_last_event_s,
                                           double refractory_time_s) {
    return {(extension_length_m - iceberg_length_m) / iceberg_length_m,
            (critical_force_N_m - force_N_m) / critical_force_N_m,
            (since_last_event_s - refractory_time_s) / refractory_time_s};
}

// The AND rule. A root that has just been located counts as reached
// (crossed[i]): at the located time its value is zero to within the root
// tolerance and may be a rounding error below it.
inline bool calving_fires(const std::array<double, 3>& g, const std::array<bool, 3>& crossed) {
    for (int i = 0; i < 3; ++i)
        if (!(g[i] >= 0.0 || crossed[i])) return false;
    return true;
}

template <class T>
T continuous_calving_rate_m_s(const CalvingParams& c, const T& speed_m_s, const T& extension_length_m,
                              const T& iceberg_length_m, const T& force_N_m, const T& critical_force_N_m) {
    using std::tanh;
    const T S_F = 0.5 * (1.0 - tanh((force_N_m - critical_force_N_m) / (0.1 * critical_force_N_m)));
    const T S_l = 0.5 * (1.0 + tanh((extension_length_m - iceberg_length_m) / (0.25 * iceberg_length_m)));
    return c.continuous_rate_factor * speed_m_s * S_F * S_l;
}

}  // namespace fjord::glacier::laws
