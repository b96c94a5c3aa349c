#pragma once
// The force that stops a detached full-thickness block from rotating away
// (torque balance on a tilted floating block, Amundson et al. 2010, JGR 115
// F01005; GLACIER.md §3). Block of thickness H, along-flow length E H,
// tilted by theta_r, r = rho_i / rho_w, frictionless contacts.
//   small angle: F = theta_r rho_w g E H^2 [r/2 - E^2 / (12 (1 - r))]
//   exact:       a_s = H (1 - r - (E/2) tan theta_r),  a_g = a_s + E H tan theta_r
//                tau_B = (rho_w g / 12) [cos theta_r (H - a_g)^2 (H + 2 a_g)
//                        - cos theta_r (H - a_s)^2 (H + 2 a_s) + sin theta_r E^3 H^3]
//                F = -tau_B / (a_s cos theta_r)
// The small-angle force vanishes at E_c = sqrt(6 r (1 - r)) (0.760): only
// blocks thinner than E_c H need restraint.
#include <cmath>

#include "glacier/params.hpp"

namespace fjord::glacier::laws {

template <class T>
T rotation_force_small_angle_N_m(const IceParams& ice, double E, double tilt_rad, const T& H_m) {
    const double r = ice.ice_density_kg_m3 / ice.water_density_kg_m3;
    return tilt_rad * ice.water_density_kg_m3 * ice.gravity_m_s2 * E * H_m * H_m *
           (r / 2.0 - E * E / (12.0 * (1.0 - r)));
}

template <class T>
T rotation_force_exact_N_m(const IceParams& ice, double E, double tilt_rad, const T& H_m) {
    const double r = ice.ice_density_kg_m3 / ice.water_density_kg_m3;
    const double c = std::cos(tilt_rad), s = std::sin(tilt_rad), tn = std::tan(tilt_rad);
    const T a_s = H_m * (1.0 - r - 0.5 * E * tn);
    const T a_g = a_s + E * H_m * tn;
    const T tau_B = (ice.water_density_kg_m3 * ice.gravity_m_s2 / 12.0) *
                    (c * (H_m - a_g) * (H_m - a_g) * (H_m + 2.0 * a_g) -
                     c * (H_m - a_s) * (H_m - a_s) * (H_m + 2.0 * a_s) + s * E * E * E * H_m * H_m * H_m);
    return -tau_B / (a_s * c);
}

inline double critical_aspect_ratio(const IceParams& ice) {
    const double r = ice.ice_density_kg_m3 / ice.water_density_kg_m3;
    return std::sqrt(6.0 * r * (1.0 - r));
}

// F_crit at grounding-line thickness h_g, by the chosen form.
template <class T>
T critical_force_N_m(const IceParams& ice, const CalvingParams& c, const T& h_g_m) {
    switch (c.critical_force) {
        case CriticalForce::exact:
            return rotation_force_exact_N_m(ice, c.aspect_ratio, c.tilt_rad, h_g_m);
        case CriticalForce::small_angle:
            return rotation_force_small_angle_N_m(ice, c.aspect_ratio, c.tilt_rad, h_g_m);
        case CriticalForce::direct:
            break;
    }
    return T(c.critical_force_N_m + 0.0 * h_g_m);
}

}  // namespace fjord::glacier::laws
