#pragma once
// Initial mélange scenes (MODEL.md §1 "Building the initial mélange"): built
// in a channel from the size distribution, or imported from a LIGGGHTS/DESIgn
// data file.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "melange/scene/channel.hpp"
#include "melange/dem.hpp"
#include "melange/elements.hpp"
#include "melange/scene/liggghts_import.hpp"

namespace fjord::melange {

struct Scene {
    Elements elements;
    std::vector<std::array<std::uint32_t, 2>> bonds;  // sea-ice bonds (element indices), kept for the bond model
    ChannelParams channel;
    double terminus_width_m = 0;  // across-channel width the buttressing force is divided by
    std::string log;              // what building or importing did, for the run log
};

struct BuildParams {
    ChannelParams channel;
    SizeDistribution sizes;
    double density_kg_m3 = 910.0;
    double melange_length_m = 12000.0;  // from the terminus front
    double packing_fraction = 0.75;
    double buffer_length_m = 0.0;
    double buffer_packing_fraction = 0.45;
    double relax_time_s = 1800.0;
    std::uint64_t seed = 42;
    std::function<void(const std::string&)> progress;  // told each stage of the build (may be empty)
};

// Draws radii for the target packing fraction, places them at reduced size
// without overlap, grows them to full size in small steps (each followed by a
// short damped DEM relaxation against a temporary barrier at the mélange's
// down-fjord end), removes the barrier, and relaxes under drag to rest.
// The buffer zone, if any, is placed at full size beyond the barrier.
// Same seed, same scene (for the same thread count).
Scene build_scene(const BuildParams& b, const DemParams& dem, int threads);

// Orders the elements by along-fjord position (bonds re-indexed). Neighbours
// then have nearby indices, so each DEM thread's elements and pairs lie in
// one stretch of the fjord and threads share only the cache lines at its ends.
void sort_along_fjord(Scene& s);

enum class OverlapPolicy { remove, shrink, keep };

// Which type-1 elements of a data file are the terminus (the decks' group
// `term`; the file's types say only wall or not):
//   distance:  x < xlo + terminus_distance_m (a file from the start of a
//              chain, whose terminus sits at the box's up-fjord end);
//   region:    terminus_x_m <= x <= terminus_x_m + terminus_length_m and
//              ylo + side_margin_m <= y <= yhi - side_margin_m (the decks'
//              block from xtbot to xtermbot = xtbot + 220 m between ycleft
//              = ymin + 210 m and ycright = ymax - 210 m);
//   front_row: the same block, starting at the up-fjord-most element inside
//              the side margins (a later-stage file, wherever its terminus
//              has advanced to).
enum class TerminusGroup { distance, region, front_row };

struct ImportParams {
    TerminusGroup terminus_group = TerminusGroup::distance;
    double terminus_distance_m = 310.0;  // distance: type-1 elements with x < xlo + this
    double terminus_x_m = 0.0;           // region: the block's up-fjord end (xtbot) [m]
    double terminus_length_m = 220.0;    // region, front_row: the block's along-fjord length [m]
    double side_margin_m = 210.0;        // region, front_row, corners: distance from the box's sides [m]
    // The decks' `extrabits`: type-1 elements within side_margin_m of either
    // side bound, up-fjord of the terminus block's end or within
    // corner_length_m of xhi, become walls (frozen, as the decks froze them).
    bool freeze_corners = false;
    double corner_length_m = 210.0;
    OverlapPolicy overlap_policy = OverlapPolicy::remove;
    double overlap_tolerance_m = 1.0;
    double formation_gap_m = 10.0;  // the log counts the file's bonds whose gap exceeds this
};

// Types: 2 = wall; 1 = iceberg, terminus (ImportParams::terminus_group) or,
// with freeze_corners, a frozen corner element (a wall). Initial overlaps larger than the tolerance between a
// free element and any other are handled by the policy: `remove` drops the
// free element (and its bonds), `shrink` reduces its radius until the overlap
// equals the tolerance (to half its radius at most), `keep` leaves it (it will be thrown out at speed).
// Every bond of the file is kept whatever the gap of its pair (after weeks
// of slow deformation a bonded pair can sit farther apart than the gap it
// froze at), with zero initial loads; only bonds of removed elements go.
// Throws InputError when the terminus rule selects no element.
Scene scene_from_liggghts(const LiggghtsData& d, const ImportParams& p);

}  // namespace fjord::melange
