#pragma once
// The buttressing factor (GLACIER.md §2):
//   theta = theta_0 - (F + F_lat(l)) / F_0(h_g), floored smoothly at theta_min
//   F_0(h)   = 0.5 rho_i g h^2 (1 - rho_i/rho_w)   hydrostatic imbalance at flotation [N/m]
//   F_lat(l) = 2 tau_w l h_g / W_t                side drag on the extension [N/m]
// With l = V_e / h_g the side drag is 2 tau_w V_e / W_t. The floor is a
// softplus, theta = theta_min + w ln(1 + exp((raw - theta_min)/w)), so the
// right-hand side stays smooth (no min/max); it differs from raw by less than
// w exp(-(raw - theta_min)/w), below 1e-80 at raw = 1 with the default w.
#include <cmath>

#include "glacier/params.hpp"

namespace fjord::glacier::laws {

template <class T>
T flotation_imbalance_N_m(const IceParams& ice, const T& h_m) {
    return 0.5 * ice.ice_density_kg_m3 * ice.gravity_m_s2 * h_m * h_m *
           (1.0 - ice.ice_density_kg_m3 / ice.water_density_kg_m3);
}

template <class T>
T side_drag_N_m(const TerminusParams& t, const T& extension_m2) {
    return t.side_drag ? T(2.0 * t.side_drag_Pa * extension_m2 / t.width_m) : T(0.0 * extension_m2);
}

// ln(1 + e^x) in the form that neither overflows nor loses x.
template <class T>
T softplus(const T& x) {
    using std::exp;
    using std::log;
    return x > 0.0 ? T(x + log(1.0 + exp(-x))) : T(log(1.0 + exp(x)));
}

template <class T>
T buttressing_factor(const IceParams& ice, const TerminusParams& t, const T& force_N_m, const T& extension_m2,
                     const T& h_g_m) {
    const T raw = t.theta_0 - (force_N_m + side_drag_N_m(t, extension_m2)) / flotation_imbalance_N_m(ice, h_g_m);
    return t.theta_min + t.theta_floor_width * softplus(T((raw - t.theta_min) / t.theta_floor_width));
}

}  // namespace fjord::glacier::laws
