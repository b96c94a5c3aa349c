#include "melange/elements.hpp"

#include <numbers>

namespace fjord::melange {

std::string_view kind_name(Kind k) {
    switch (k) {
        case Kind::iceberg: return "iceberg";
        case Kind::wall: return "wall";
        case Kind::terminus: return "terminus";
        case Kind::calving: return "calving";
    }
    return "unknown";
}

double disk_volume_m3(double radius_m, double thickness_m) { return std::numbers::pi * radius_m * radius_m * thickness_m; }

// (Not density * disk_volume_m3: this order of the product is the one every
// stored result and golden file was computed with.)
double disk_mass_kg(double radius_m, double thickness_m, double density_kg_m3) {
    return density_kg_m3 * std::numbers::pi * radius_m * radius_m * thickness_m;
}

double disk_inertia_kg_m2(double mass_kg, double radius_m) { return 0.5 * mass_kg * radius_m * radius_m; }

std::size_t Elements::add(double x, double y, double radius, double thickness, double density, Kind k) {
    x_m.push_back(x);
    y_m.push_back(y);
    vx_m_s.push_back(0.0);
    vy_m_s.push_back(0.0);
    angle_rad.push_back(0.0);
    omega_rad_s.push_back(0.0);
    radius_m.push_back(radius);
    thickness_m.push_back(thickness);
    density_kg_m3.push_back(density);
    kind.push_back(k);
    id.push_back(static_cast<ElementId>(size() - 1));
    fx_N.push_back(0.0);
    fy_N.push_back(0.0);
    torque_N_m.push_back(0.0);
    mass_kg.push_back(0.0);
    inv_mass_per_kg.push_back(0.0);
    inv_inertia_per_kg_m2.push_back(0.0);
    return size() - 1;
}

void Elements::set_kind(std::size_t i, Kind k) {
    kind[i] = k;
    const double m = disk_mass_kg(radius_m[i], thickness_m[i], density_kg_m3[i]);
    mass_kg[i] = m;
    inv_mass_per_kg[i] = is_free(k) ? 1.0 / m : 0.0;
    inv_inertia_per_kg_m2[i] = is_free(k) ? 1.0 / disk_inertia_kg_m2(m, radius_m[i]) : 0.0;
    if (k == Kind::wall) {
        vx_m_s[i] = vy_m_s[i] = omega_rad_s[i] = 0.0;
    }
}

void Elements::update_derived() {
    for (std::size_t i = 0; i < size(); ++i) set_kind(i, kind[i]);
}

}  // namespace fjord::melange
