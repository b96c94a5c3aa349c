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

struct ImportParams {
    double terminus_distance_m = 310.0;  // type-1 elements with x < xlo + this are the terminus
    OverlapPolicy overlap_policy = OverlapPolicy::remove;
    double overlap_tolerance_m = 1.0;
};

// Types: 2 = wall; 1 = iceberg or, within terminus_distance of the box's
// up-fjord end, terminus. Initial overlaps larger than the tolerance between a
// free element and any other are handled by the policy: `remove` drops the
// free element (and its bonds), `shrink` reduces its radius until the overlap
// equals the tolerance (to half its radius at most), `keep` leaves it (it will be thrown out at speed).
Scene scene_from_liggghts(const LiggghtsData& d, const ImportParams& p);

}  // namespace fjord::melange
