// Mélange stand-ins; formulas in melange_stand_in.hpp.
#include "forcing/melange_stand_in.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "fjord/error.hpp"
#include "forcing/cycles.hpp"

namespace fjord::forcing {

double stand_in_force_N_m(const MelangeStandIn& m, const SeaIceThickness& sea_ice, double t_s) {
    switch (m.kind) {
        case StandInKind::none:
            return 0.0;
        case StandInKind::prescribed:
            return held_linear(m.time_s, m.force_N_m, t_s);
        case StandInKind::surrogate: {
            const SurrogateMelange& s = m.surrogate;
            const double h = sea_ice_thickness_m(sea_ice, t_s);
            return s.open_water_force_N_m + s.sea_ice_force_N_m * std::pow(h / s.reference_thickness_m, s.exponent);
        }
    }
    return 0.0;
}

double next_stand_in_change_s(const MelangeStandIn& m, const SeaIceThickness& sea_ice, double t_s) {
    switch (m.kind) {
        case StandInKind::none:
            return std::numeric_limits<double>::infinity();
        case StandInKind::prescribed:
            return next_knot_s(m.time_s, t_s);
        case StandInKind::surrogate:
            return next_sea_ice_change_s(sea_ice, t_s);
    }
    return std::numeric_limits<double>::infinity();
}

void validate(const MelangeStandIn& m) {
    if (m.kind == StandInKind::prescribed) {
        const auto& t = m.time_s;
        if (t.empty() || t.size() != m.force_N_m.size())
            throw InputError("melange.prescribed.time_s and melange.prescribed.force_N_m must be non-empty and of "
                             "equal length (got " + std::to_string(t.size()) + " and " +
                             std::to_string(m.force_N_m.size()) + " values)");
        for (std::size_t k = 1; k < t.size(); ++k)
            if (!(t[k] > t[k - 1]))
                throw InputError("melange.prescribed.time_s must be strictly increasing: entry " + std::to_string(k) +
                                 " (" + std::to_string(t[k]) + " s) is not after the one before");
    }
    if (m.kind == StandInKind::surrogate && !(m.surrogate.reference_thickness_m > 0.0))
        throw InputError("melange.surrogate.reference_thickness_m must be > 0 (got " +
                         std::to_string(m.surrogate.reference_thickness_m) + ")");
}

}  // namespace fjord::forcing
