#pragma once
// Element state of the mélange as structure-of-arrays (MODEL.md §1 "Elements").
// Every element is a vertical cylinder: a disk of radius r and thickness t.
// Minimal state (positions, velocities, angles, radii, thickness, density,
// kind) is kept apart from derived state (mass, inertia and their inverses),
// which only update_derived() recomputes.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fjord/aligned.hpp"
#include "fjord/ids.hpp"

namespace fjord::melange {

// iceberg: free; wall: static; terminus and calving: velocity prescribed.
enum class Kind : std::uint8_t { iceberg = 0, wall = 1, terminus = 2, calving = 3 };

std::string_view kind_name(Kind k);
inline bool is_free(Kind k) { return k == Kind::iceberg; }

struct Elements {
    // state
    AlignedVector<double> x_m, y_m;        // position: x along the fjord (down-fjord +), y across
    AlignedVector<double> vx_m_s, vy_m_s;  // velocity (prescribed for terminus/calving, 0 for wall)
    AlignedVector<double> angle_rad, omega_rad_s;
    AlignedVector<double> radius_m, thickness_m, density_kg_m3;
    AlignedVector<Kind> kind;
    AlignedVector<ElementId> id;           // stable name (fjord/ids.hpp): travels with the element
    // forces of the last evaluation (contacts + drag)
    AlignedVector<double> fx_N, fy_N, torque_N_m;
    // derived (update_derived): inverse mass and inertia are 0 for non-free elements,
    // so one integrator loop moves free elements and carries prescribed ones.
    AlignedVector<double> mass_kg, inv_mass_per_kg, inv_inertia_per_kg_m2;

    std::size_t size() const { return x_m.size(); }
    // Appends one element at rest with id = its index; returns the index.
    // Call update_derived() after adding.
    std::size_t add(double x, double y, double radius, double thickness, double density, Kind k);
    void update_derived();
    void set_kind(std::size_t i, Kind k);  // also updates that element's derived state
};

// V = pi r^2 t, m = rho V, I = m r^2 / 2 (MODEL.md §1).
double disk_volume_m3(double radius_m, double thickness_m);
double disk_mass_kg(double radius_m, double thickness_m, double density_kg_m3);
double disk_inertia_kg_m2(double mass_kg, double radius_m);

}  // namespace fjord::melange
