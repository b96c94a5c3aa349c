#pragma once
// The two-stage glacier's fluxes (Robel, Roe & Haseloff 2018, JGR Earth
// Surface 123, doi 10.1029/2018JF004709, eqs. 1-4; GLACIER.md §1):
//   bed                  b(x) = b0 + b_x x - A_od exp(-((x - x_od)/w_od)^2)   [m]
//   flotation thickness  h_g = -(rho_w / rho_i) b(L)                           [m]
//   interior flux        Q = nu H^(2n+1) / L^n                                 [m^2/s]
//   grounding-line flux  Q_g = Omega_1 theta^(n/(m+1)) h_g^beta,
//                        beta = (m + n + 3)/(m + 1)   (Schoof 2007, JFM eq. 3.11) [m^2/s]
// Templates over the scalar type, so the Jacobian is the exact derivative of
// these same expressions (automatic differentiation, glacier/model.hpp).
#include <cmath>

#include "glacier/params.hpp"

namespace fjord::glacier::laws {

inline double schoof_exponent(const IceParams& ice) { return (ice.m + ice.n + 3.0) / (ice.m + 1.0); }
inline double buttressing_exponent(const IceParams& ice) { return ice.n / (ice.m + 1.0); }

template <class T>
T bed_elevation_m(const BedParams& b, const T& x_m) {
    using std::exp;
    const T s = (x_m - b.overdeepening_x_m) / b.overdeepening_width_m;
    return b.b0_m + b.slope * x_m - b.overdeepening_depth_m * exp(-s * s);
}

// b'(x)
inline double bed_slope(const BedParams& b, double x_m) {
    const double s = (x_m - b.overdeepening_x_m) / b.overdeepening_width_m;
    return b.slope + b.overdeepening_depth_m * 2.0 * s / b.overdeepening_width_m * std::exp(-s * s);
}

template <class T>
T flotation_thickness_m(const IceParams& ice, const BedParams& b, const T& L_m) {
    return -(ice.water_density_kg_m3 / ice.ice_density_kg_m3) * bed_elevation_m(b, L_m);
}

template <class T>
T interior_flux_m2_s(const IceParams& ice, const FlowParams& f, const T& H_m, const T& L_m) {
    using std::pow;
    return f.nu * pow(H_m, 2.0 * ice.n + 1.0) / pow(L_m, ice.n);
}

template <class T>
T grounding_line_flux_m2_s(const IceParams& ice, const FlowParams& f, const T& theta, const T& h_g_m) {
    using std::pow;
    return f.omega_unbuttressed * pow(theta, buttressing_exponent(ice)) * pow(h_g_m, schoof_exponent(ice));
}

// Omega_1 of the published verification set (GLACIER.md §1, Robel et al. 2018 eq. 4):
//   Omega = [A (rho_i g)^(n+1) (theta (1 - rho_i/rho_w))^n / (4^n C)]^(1/(m+1)), here at theta = 1.
// A [Pa^-n s^-1], C [Pa m^-m s^m].
inline double schoof_coefficient(const IceParams& ice, double rate_factor_A, double sliding_C) {
    const double r = ice.ice_density_kg_m3 / ice.water_density_kg_m3;
    return std::pow(rate_factor_A * std::pow(ice.ice_density_kg_m3 * ice.gravity_m_s2, ice.n + 1.0) *
                        std::pow(1.0 - r, ice.n) / (std::pow(4.0, ice.n) * sliding_C),
                    1.0 / (ice.m + 1.0));
}

// nu = (rho_i g / C)^n (Robel et al. 2018, from the sliding law with the
// driving stress rho_i g H^2 / L).
inline double interior_coefficient(const IceParams& ice, double sliding_C) {
    return std::pow(ice.ice_density_kg_m3 * ice.gravity_m_s2 / sliding_C, ice.n);
}

// Stability number St = 1 + beta (rho_w/rho_i) b'(L) L / h_g (GLACIER.md §7):
// at a steady state one mode is unstable iff St > 0.
inline double stability_number(const IceParams& ice, const BedParams& b, double L_m) {
    return 1.0 + schoof_exponent(ice) * (ice.water_density_kg_m3 / ice.ice_density_kg_m3) * bed_slope(b, L_m) * L_m /
                     flotation_thickness_m(ice, b, L_m);
}

}  // namespace fjord::glacier::laws
