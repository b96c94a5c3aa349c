#include "melange/scene/liggghts_export.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace fjord::melange {

LiggghtsData liggghts_from_elements(const Elements& e, std::span<const std::array<std::uint32_t, 2>> bonds) {
    const std::size_t n = e.size();
    if (n == 0) throw std::invalid_argument("liggghts_from_elements: no elements (a data file needs a box)");
    LiggghtsData d;
    constexpr double inf = std::numeric_limits<double>::infinity();
    d.xlo_m = d.ylo_m = inf;
    d.xhi_m = d.yhi_m = -inf;
    double half_height = liggghts_min_half_height_m;
    for (std::size_t k = 0; k < n; ++k) {
        const double r = e.radius_m[k];
        d.id.push_back(static_cast<long>(k) + 1);
        d.type.push_back(e.kind[k] == Kind::wall ? 2 : 1);
        d.x_m.push_back(e.x_m[k]);
        d.y_m.push_back(e.y_m[k]);
        d.z_m.push_back(0.0);
        d.diameter_m.push_back(2.0 * r);
        d.thickness_m.push_back(e.thickness_m[k]);
        d.density_kg_m3.push_back(e.density_kg_m3[k]);
        d.molecule.push_back(1);
        d.vx_m_s.push_back(e.vx_m_s[k]);
        d.vy_m_s.push_back(e.vy_m_s[k]);
        d.omega_z_rad_s.push_back(e.omega_rad_s[k]);
        d.xlo_m = std::min(d.xlo_m, e.x_m[k] - r);
        d.xhi_m = std::max(d.xhi_m, e.x_m[k] + r);
        d.ylo_m = std::min(d.ylo_m, e.y_m[k] - r);
        d.yhi_m = std::max(d.yhi_m, e.y_m[k] + r);
        half_height = std::max(half_height, 0.5 * e.thickness_m[k]);
    }
    d.zlo_m = -half_height;
    d.zhi_m = half_height;
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        const auto [i, j] = bonds[b];
        if (i >= n || j >= n)
            throw std::invalid_argument("liggghts_from_elements: bond " + std::to_string(b) + " joins elements " +
                                        std::to_string(i) + " and " + std::to_string(j) + " of " + std::to_string(n));
        d.bonds.push_back({i, j});
    }
    d.atom_types = 2;
    d.bond_types = 1;
    return d;
}

}  // namespace fjord::melange
