#pragma once
// Stored energy of the DEM's interactions and the power of its dissipative
// forces, one contact, bond or element at a time (docs/melange.md "Energy
// budget"; melange/energy.hpp sums them over a state).
//
// Sign convention: a contact's forces deliver F_n v_n - F_t v_t to the
// elements' motion (F_n repulsive positive, F_t along t on element i, v_n
// the separation speed, v_t the tangential relative speed at the contact
// point: laws/contact.hpp); a bond's deliver F_n v_n + F_s v_s + M omega_rel
// (stored loads, compression positive: laws/bond.hpp). Every D below is
// what a force takes out of the motion and does not store, >= 0 for a
// dissipative force.
//
// Contact (laws/contact.hpp):
//   The elastic normal force F_e = K_n h f(s) delta depends on the overlap
//   alone, so it has the potential
//     U_n(delta) = int_0^delta K_n h f(s(u)) u du,  s(u) = u R*/(2 h^2),
//   by Gauss-Legendre quadrature, 8 points per panel of 0.02 in s: the fit
//   f has its poles at s = -0.0211 and -1.503, and the overlaps that occur
//   (s < 1e-2, laws/contact.hpp) take one panel.
//   The tangential spring stores U_t = k_t xi^2 / 2, k_t = K_t h f(s).
//   Normal dashpot: D_n = -(F_n - F_e) v_n >= 0 (the force clipped at 0 has
//   a dashpot share of -F_e, still dissipative: it acts only while v_n > 0).
//   Tangential dashpot, while the spring sticks: D_t = (F_t - k_t xi) v_t.
//   The spring's share is per step, not a rate: the step's trial
//   displacement xi* = xi_0 + v_t dt (v_t on the half-step velocities) is
//   returned to the cap, xi = F_cap / k_t, and the cap can change within a
//   step by a finite fraction when the normal force is mostly its dashpot
//   (a rate at the state misses that). With xi_0, k_0 and xi, k the
//   displacement and stiffness before and after the step and the slip
//   sigma = xi* - xi, summation by parts of velocity Verlet's work sum
//   (force at a step times the mean of the half-step velocities around it)
//   gives the spring's work over the step exactly as dU_t + E_f - E_k with
//     E_f = sigma (k xi + k_0 xi_0) / 2                    Coulomb friction,
//     E_k = (k - k_0) xi xi_0 / 2                          the stiffness change.
//   E_k is energy the law itself creates: k_t follows the overlap while xi
//   stays (an overlap-dependent stiffness without the matching rescaling
//   of xi is not conservative). E_f < 0 is possible: the trial force
//   includes the dashpot, so the cap can take the sign of v_t against that
//   of xi*, and the reset then stores more than the trial held.
//   A contact that opens with xi != 0 loses its history (the pair list
//   sets xi = 0): E_o = k_0 xi_0^2 / 2 of its last step in contact, at most
//   (mu F_n)^2 / (2 k_t) of that step, so O(dt^2) when the normal force
//   falls to 0 continuously (the spring's work in the opening step,
//   k_0 xi_0 v_t dt / 2, is left out).
// Bond (laws/bond.hpp), stored loads F_n, F_s, M over their stiffnesses:
//   U_b = F_n^2/(2 k_n A) + F_s^2/(2 k_s A) + M^2/(2 beta k_n I_b);
//   maxwell relaxation: the step's increment F* = F_0 - k v dt (the loads
//   before and after the step F_0, F = e^(-lambda dt) F*, per mode) is
//   decayed, and the same summation by parts gives per step and mode
//     E_r = (e^(lambda dt) - 1) F (F + F_0) / (2 k)
//   (-> lambda F^2 dt / k = 2 lambda U dt as dt -> 0, the continuous law's
//   rate; at lambda dt = 0.07 the two differ by 3.5 %, which the rate at the
//   states would leave in the residual). A bond that breaks (or is removed)
//   loses U_b of its last step before.
//   kelvin_voigt dashpots D_c = C_n v_n^2 + C_s v_s^2 + C_b omega_rel^2
//   (the dashpot force on the half-step velocities times the state's).
// Drag (laws/drag.hpp): D_d = -(F_d . v + tau_d omega), >= 0 in still
// water; in a current the ocean can also drive the elements (D_d < 0).
//
// Each power takes the force as the DEM applies it (its viscous parts on the
// half-step velocity, laws/contact.hpp) and the velocity the elements have at
// the state (synchronous with the positions): for velocity Verlet that
// product is exactly the force's share of the kinetic energy change between
// half steps, so the budget's residual is the integration error of the
// conservative forces and the approximations named here.
#include <array>
#include <cstddef>
#include <cmath>

#include "melange/laws/bond.hpp"
#include "melange/laws/contact.hpp"

namespace fjord::melange::laws {

// U_n of the header [J].
inline double contact_normal_energy_J(const ContactParams& p, double overlap_m, double reduced_radius_m,
                                      double thickness_m) {
    if (!(overlap_m > 0.0)) return 0.0;
    // 8-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 25.4.30).
    constexpr std::array<double, 4> node{0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                                0.9602898564975363};
    constexpr std::array<double, 4> weight{0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                                  0.1012285362903763};
    const double s_per_m = reduced_radius_m / (2.0 * thickness_m * thickness_m);
    const double panels = std::ceil(overlap_m * s_per_m / 0.02);
    const double width = overlap_m / panels;
    double sum = 0.0;
    for (double k = 0; k < panels; ++k) {
        const double mid = (k + 0.5) * width, half = 0.5 * width;
        for (std::size_t q = 0; q < node.size(); ++q)
            for (const double u : {mid - half * node[q], mid + half * node[q]})
                sum += weight[q] * half * contact_scale_m(u, reduced_radius_m, thickness_m) * u;
    }
    return p.normal_modulus_Pa * sum;
}

// k x^2 / 2 [J] of a linear spring.
inline double spring_energy_J(double stiffness_N_m, double displacement_m) {
    return 0.5 * stiffness_N_m * displacement_m * displacement_m;
}

// k_t xi^2 / 2 [J].
inline double contact_tangential_energy_J(const ContactParams& p, double scale_m, double displacement_m) {
    return spring_energy_J(p.tangential_modulus_Pa * scale_m, displacement_m);
}

// D_n of the header [W]: normal force applied (F_n) minus its elastic part (F_e).
inline double contact_normal_damping_W(double normal_force_N, double elastic_force_N, double separation_speed_m_s) {
    return -(normal_force_N - elastic_force_N) * separation_speed_m_s;
}

// D_t of the header [W] of a sticking contact: the applied force minus
// its spring part, times the tangential speed (0 for a sliding contact,
// whose applied force is the spring's).
inline double contact_tangential_damping_W(double tangential_force_N, double spring_force_N,
                                           double tangential_speed_m_s) {
    return (tangential_force_N - spring_force_N) * tangential_speed_m_s;
}

// E_f of the header [J]: the friction of one step of a contact.
inline double friction_step_J(double stiffness_before_N_m, double displacement_before_m, double stiffness_N_m,
                              double trial_displacement_m, double displacement_m) {
    return 0.5 * (trial_displacement_m - displacement_m) *
           (stiffness_N_m * displacement_m + stiffness_before_N_m * displacement_before_m);
}

// E_k of the header [J]: what one step's change of k_t creates in a contact.
inline double stiffness_change_J(double stiffness_before_N_m, double displacement_before_m, double stiffness_N_m,
                                 double displacement_m) {
    return 0.5 * (stiffness_N_m - stiffness_before_N_m) * displacement_m * displacement_before_m;
}

// U_b of the header [J].
inline double bond_energy_J(const BondStiffness& k, const BondLoad& load) {
    return 0.5 * (load.normal_N * load.normal_N / k.normal_N_m + load.shear_N * load.shear_N / k.shear_N_m +
                  load.moment_N_m * load.moment_N_m / k.bending_N_m);
}

// E_r of the header [J] of one step: loads before (F_0) and after (F) it,
// the stiffness, the decay e^(-lambda dt) of the step; 0 under kelvin_voigt
// (decay 1).
inline double bond_relaxation_step_J(const BondStiffness& k, const BondLoad& before, const BondLoad& after,
                                     double decay) {
    const auto mode = [](double f0, double f, double stiffness) { return f * (f + f0) / (2.0 * stiffness); };
    return (1.0 / decay - 1.0) * (mode(before.normal_N, after.normal_N, k.normal_N_m) +
                                  mode(before.shear_N, after.shear_N, k.shear_N_m) +
                                  mode(before.moment_N_m, after.moment_N_m, k.bending_N_m));
}

// D_c of the header [W]: the dashpot forces on the applied (half-step)
// relative velocities times those at the state.
inline double bond_dashpot_W(const BondDashpot& c, double applied_separation_m_s, double applied_shear_m_s,
                             double applied_spin_rad_s, double separation_m_s, double shear_m_s, double spin_rad_s) {
    return c.normal_N_s_m * applied_separation_m_s * separation_m_s + c.shear_N_s_m * applied_shear_m_s * shear_m_s +
           c.bending_N_m_s * applied_spin_rad_s * spin_rad_s;
}

}  // namespace fjord::melange::laws
