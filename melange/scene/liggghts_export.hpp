#pragma once
// The inverse of scene_from_liggghts (scene.hpp): elements and bonds as the
// contents of a LIGGGHTS/LAMMPS data file (format: liggghts_import.hpp), so a
// scene or a run's state can be read back by this program or by the study's
// LIGGGHTS decks. Pure conversion; io/liggghts_file.hpp writes the text.
//
// Mapping:
//   atom type 2 = Kind::wall; 1 = every other kind (iceberg, terminus, calving).
//     The study's decks declare 2 atom types and select the terminus by
//     region, as the importer does (x < xlo + terminus_distance_m), so the
//     terminus and calving kinds are not encoded.
//   atom ids 1..N in element order (element ids are not kept: a data file's
//     ids only need to be unique and positive, and 1..N is what the decks have);
//   diameter = 2 radius; thickness and density as they are; z = 0; molecule 1;
//   velocities vx, vy, 0 and angular velocity 0, 0, omega; the angle is not kept.
//   box: x and y the bounding box of the disks (x - r .. x + r), as in the
//     study's file, whose box is exactly the extent of its wall and terminus
//     disks; z +-max(100 m, the largest thickness / 2): the study's +-100 m
//     unless an element is thicker, so that the box holds every disk (the
//     study's file keeps +-100 m with icebergs up to 970 m thick).
//   atom_types = 2, bond_types = 1.
#include <array>
#include <cstdint>
#include <span>

#include "melange/elements.hpp"
#include "melange/scene/liggghts_import.hpp"

namespace fjord::melange {

// The z half-height the study's files have (m).
inline constexpr double liggghts_min_half_height_m = 100.0;

// bonds: element index pairs (as Scene::bonds). Throws std::invalid_argument
// for no elements (a data file needs a box with lo < hi) or a bond index
// outside the elements.
LiggghtsData liggghts_from_elements(const Elements& e, std::span<const std::array<std::uint32_t, 2>> bonds);

}  // namespace fjord::melange
