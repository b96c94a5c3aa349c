#pragma once
// Diagnostics of a mélange state (MODEL.md §1 "Diagnostics"): pure functions
// of the element arrays, evaluated at output times only.
#include <cstddef>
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

}  // namespace fjord::melange
