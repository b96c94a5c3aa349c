#pragma once
// Channel geometry (MODEL.md §1 "Channel geometry") and the scene pieces built
// from it: wall disks lining both sides, the terminus line, iceberg radii and
// random non-overlapping placement.
#include <cstddef>
#include <random>
#include <vector>

#include "melange/elements.hpp"

namespace fjord::melange {

enum class ChannelShape { straight, narrowed };

// Where the terminus line's outermost disks sit (add_terminus_line):
// inside = centres one wall radius inside the faces, touching them (the
// original study's deck, 25 per row at |y| <= 2400 m in a 5 km channel);
// wall = centres on the faces. With `inside` the edge disk's curved front
// presses an iceberg that lies against the wall (in a pocket between wall
// disks) into the wall as the terminus advances: it is crushed between two
// elements that do not move back, and over weeks of advance that stops a
// run (a blow-up overlap). With `wall` the front is normal to the face at
// the wall, so it pushes such an iceberg along the wall and off it.
enum class TerminusEdge { inside, wall };

struct ChannelParams {
    ChannelShape shape = ChannelShape::narrowed;
    double width_m = 5000.0;            // full width of the straight part, wall face to wall face
    double length_m = 20000.0;          // walls run from the fjord head to head + length
    double head_x_m = 0.0;              // x of the initial terminus (fjord head)
    double narrowing_x_m = 10000.0;     // distance of the narrowing's centre down-fjord of the head
    double narrowing_length_m = 500.0;  // L_n of the Gaussian
    double narrowing_m = 1000.0;        // how far each side moves inward at the narrowing
    double wall_radius_m = 100.0;
    double wall_spacing_m = 200.0;
    // The walls reach this far up-fjord of the head (at least one spacing):
    // room for a terminus that retreats (a coupled run's calving events step
    // it back by l_b each; the fjord's walls go on to the grounding line).
    double head_room_m = 0.0;
    TerminusEdge terminus_edge = TerminusEdge::inside;
};

// Half-width (centre line to wall face) at along-fjord position x:
// w/2 - narrowing * exp(-((x - x_n)/L_n)^2) for the narrowed channel.
double half_width_m(const ChannelParams& c, double x_m);

// Appends static wall disks of radius wall_radius (thickness = diameter) lining
// both faces from head_x - max(wall_spacing, head_room) to head_x + length. Each disk touches
// its face from outside (centre offset by wall_radius along the face's outward
// normal) and neighbours are wall_spacing apart centre to centre; where the
// channel is straight that is y = +-(half_width(x) + wall_radius), every
// wall_spacing along x.
void add_channel_walls(Elements& e, const ChannelParams& c, double density_kg_m3);

// Appends the terminus: two staggered rows of disks of radius wall_radius
// across the channel at x = head_x (and head_x - wall_spacing), as in the
// original study's deck. Returns the number added.
// Rows and disks are terminus_spacing_m apart: wall_spacing, but never closer
// than a diameter (a calving block of overlapping disks would explode when
// released).
std::size_t add_terminus_line(Elements& e, const ChannelParams& c, double density_kg_m3);
double terminus_spacing_m(const ChannelParams& c);

// Truncated log-normal of MODEL.md: ln r ~ N(log_mean, log_sd), r in [r_min, r_max].
struct SizeDistribution {
    double radius_min_m = 10.0;
    double radius_max_m = 500.0;
    double log_radius_mean = 4.5;
    double log_radius_sd = 0.8;
};

// Draws radii (by rejection) until their total disk area reaches target_area_m2.
std::vector<double> sample_radii_to_area(const SizeDistribution& d, double target_area_m2, std::mt19937_64& rng);

// Channel area between x0 and x1 (integral of the full width).
double channel_area_m2(const ChannelParams& c, double x0_m, double x1_m);

struct Placement {
    std::vector<double> x_m, y_m, radius_m;  // placed disks (largest first)
    std::size_t rejected = 0;                // radii that found no free spot
};

// Random sequential placement, largest first, of disks inside the channel
// between x0 and x1, not overlapping each other or the walls (gap >= min_gap_m).
Placement place_disks(const ChannelParams& c, std::vector<double> radii_m, double x0_m, double x1_m,
                      double min_gap_m, std::mt19937_64& rng, std::size_t attempts_per_disk = 2000);

}  // namespace fjord::melange
