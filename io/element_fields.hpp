#pragma once
// The per-element doubles that snapshots and state files both store, with
// their names, units and descriptions: one table, so a snapshot and a state
// file name and describe a field alike. Only io/*.cpp include it.
#include <array>

#include "fjord/aligned.hpp"
#include "melange/elements.hpp"

namespace fjord::io {

// One array of doubles of Owner, stored under name.
template <class Owner>
struct DoubleArray {
    const char* name;
    const char* units;
    const char* description;
    AlignedVector<double> Owner::*member;
};

using melange::Elements;

inline constexpr std::array<DoubleArray<Elements>, 10> element_fields{{
    {"x_m", "m", "position along the fjord", &Elements::x_m},
    {"y_m", "m", "position across the fjord", &Elements::y_m},
    {"vx_m_s", "m/s", "velocity along the fjord", &Elements::vx_m_s},
    {"vy_m_s", "m/s", "velocity across the fjord", &Elements::vy_m_s},
    {"angle_rad", "rad", "rotation angle", &Elements::angle_rad},
    {"omega_rad_s", "rad/s", "angular velocity", &Elements::omega_rad_s},
    {"radius_m", "m", "disk radius", &Elements::radius_m},
    {"thickness_m", "m", "disk thickness", &Elements::thickness_m},
    {"fx_N", "N", "force along the fjord at the last evaluation", &Elements::fx_N},
    {"fy_N", "N", "force across the fjord at the last evaluation", &Elements::fy_N},
}};

}  // namespace fjord::io
