// The glacier's forcing; formulas in forcing.hpp.
#include "glacier/forcing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fjord/error.hpp"
#include "fjord/units.hpp"
#include "glacier/cycles.hpp"

namespace fjord::glacier {

double melange_force_N_m(const GlacierForcing& f, double t_s) {
    switch (f.melange) {
        case MelangeStandIn::none:
            return 0.0;
        case MelangeStandIn::prescribed:
            return held_linear(f.force_time_s, f.force_N_m, t_s);
        case MelangeStandIn::surrogate: {
            const SurrogateMelange& s = f.surrogate;
            const double h = sea_ice_thickness_m(f.sea_ice, t_s);
            return s.open_water_force_N_m + s.sea_ice_force_N_m * std::pow(h / s.reference_thickness_m, s.exponent);
        }
    }
    return 0.0;
}

double frontal_melt_m_s(const GlacierForcing& f, double t_s) {
    const FrontalMelt& m = f.melt;
    if (m.peak_m_per_day == 0.0) return 0.0;
    const double d = day_of_year(m.start_day_of_year, t_s);
    if (d < m.start_day || d > m.end_day) return 0.0;
    return m.peak_m_per_day / units::seconds_per_day * std::sin(M_PI * (d - m.start_day) / (m.end_day - m.start_day));
}

double next_forcing_change_s(const GlacierForcing& f, double t_s) {
    double next = std::numeric_limits<double>::infinity();
    if (f.melange == MelangeStandIn::prescribed) next = next_knot_s(f.force_time_s, t_s);
    if (f.melange == MelangeStandIn::surrogate) next = std::min(next, next_sea_ice_change_s(f.sea_ice, t_s));
    if (f.melt.peak_m_per_day != 0.0)
        next = std::min(next, next_yearly_s(f.melt.start_day_of_year, {f.melt.start_day, f.melt.end_day}, t_s));
    return next;
}

void validate(const GlacierForcing& f) {
    if (f.melange == MelangeStandIn::prescribed) {
        const auto& t = f.force_time_s;
        if (t.empty() || t.size() != f.force_N_m.size())
            throw InputError("melange.prescribed.time_s and melange.prescribed.force_N_m must be non-empty and of "
                             "equal length (got " + std::to_string(t.size()) + " and " +
                             std::to_string(f.force_N_m.size()) + " values)");
        for (std::size_t k = 1; k < t.size(); ++k)
            if (!(t[k] > t[k - 1]))
                throw InputError("melange.prescribed.time_s must be strictly increasing: entry " + std::to_string(k) +
                                 " (" + std::to_string(t[k]) + " s) is not after the one before");
    }
    if (f.melange == MelangeStandIn::surrogate && !(f.surrogate.reference_thickness_m > 0.0))
        throw InputError("melange.surrogate.reference_thickness_m must be > 0 (got " +
                         std::to_string(f.surrogate.reference_thickness_m) + ")");
    if (f.melt.peak_m_per_day != 0.0 && !(f.melt.end_day > f.melt.start_day))
        throw InputError("glacier.frontal_melt.end_day must be after glacier.frontal_melt.start_day (got " +
                         std::to_string(f.melt.start_day) + " and " + std::to_string(f.melt.end_day) + ")");
}

}  // namespace fjord::glacier
