#pragma once
// Diagnostics of a mélange state (MODEL.md §1 "Diagnostics"): pure functions
// of the element arrays, evaluated at output times only.
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "melange/scene/channel.hpp"
#include "melange/elements.hpp"

namespace fjord::melange {

// Along-fjord force the mélange exerts on the terminus, per metre of terminus
// width, positive when the mélange pushes up-fjord (against the advance) [N/m].
// Terminus elements interact only with free elements (pairs of prescribed
// elements are never evaluated) and carry no drag, so their summed force is
// exactly the mélange's contact force on them. Calving elements are excluded.
double buttressing_force_N_m(const Elements& e, double terminus_width_m);

double kinetic_energy_J(const Elements& e);     // free elements, translation + rotation
double max_speed_m_s(const Elements& e);        // free elements
double terminus_x_m(const Elements& e);         // terminus front: largest x + r of terminus elements (NaN if none)

// Iceberg area over the channel area between the terminus front (largest
// x + r of terminus elements) and the mélange's down-fjord edge (largest
// x + r of icebergs).
double packing_fraction(const Elements& e, const ChannelParams& c);

// Width-averaged along-fjord velocity: area-weighted mean vx of the icebergs
// whose centres lie in each bin; NaN for empty bins.
struct ProfileBins {
    double x0_m = 0, bin_m = 250;
    std::size_t count = 0;
    std::vector<double> centres_m() const;
};
ProfileBins profile_bins_for(const ChannelParams& c, double bin_m);
std::vector<double> velocity_profile_m_s(const Elements& e, const ProfileBins& bins);

// How quasi-static the mélange is: its inertial number (GDR MiDi 2004, Eur.
// Phys. J. E 14:341, eq. 2; da Cruz et al. 2005, Phys. Rev. E 72:021309)
//   I = gamma_dot d sqrt(rho / P),
// the time of a grain's rearrangement under the confining pressure P over
// that of the shear; the flow is quasi-static (rate-independent) for I below
// ~1e-3. Here, for the free icebergs (area weights): d their mean diameter,
// rho their mean density, P the along-fjord stress at the terminus, the
// buttressing force per unit width over their mean thickness; gamma_dot the
// larger of the largest along-fjord gradient of the width-averaged velocity
// between neighbouring non-empty bins and the agitation, the RMS of the
// icebergs' velocity about their bin's mean over d (the kinetic-energy
// measure: rattling counts as shear). I is +inf when the mélange pushes on
// nothing (P <= 0): nothing confines it, so nothing says it is quasi-static.
struct InertialNumber {
    double value = 0, shear_rate_per_s = 0, diameter_m = 0, density_kg_m3 = 0, pressure_Pa = 0;
};
inline double inertial_number(double shear_rate_per_s, double diameter_m, double density_kg_m3, double pressure_Pa) {
    return pressure_Pa > 0 ? shear_rate_per_s * diameter_m * std::sqrt(density_kg_m3 / pressure_Pa)
                           : std::numeric_limits<double>::infinity();
}
InertialNumber inertial_number(const Elements& e, const ProfileBins& bins, double buttressing_force_N_m);

}  // namespace fjord::melange
