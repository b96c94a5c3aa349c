#pragma once
// Resource limits: the largest count of each kind of work or output a run may
// ask for. Values that are each in range can still multiply into a run that
// never ends or fills the disk (melange.dt_s = 1e-300 over a day, a channel of
// 1e300 m lined with wall disks, a series row every nanosecond). Every count
// that follows from scenario keys is compared with its limit before the work
// starts: at load where the keys alone give it (config/bounds.cpp), else where
// it is first known (the stable step of a built scene, an imported channel, a
// calved block), and the message names the keys, the count, the limit and the
// fix. The limits are far above any run the models are meant for (a year of
// DEM at 2 ms is 1.6e10 steps; docs/keys.md, "Resource limits").
#include <cmath>
#include <cstdio>
#include <string>

namespace fjord::limits {

inline constexpr double dem_steps = 1e12;        // DEM steps of one run, or of the builder's relaxation
inline constexpr double output_rows = 1e8;       // rows of /series, /profiles, /glacier; exchanges of /coupling
inline constexpr double profile_bins = 1e6;      // bins of one velocity profile
inline constexpr double profile_values = 1e9;    // profile rows times bins (8 GB)
inline constexpr double snapshots = 1e6;         // element snapshots
inline constexpr double periodic_checks = 1e8;   // outflow checks, sea-ice refreezes
inline constexpr double channel_disks = 1e6;     // static disks of a built channel: walls, terminus line
inline constexpr double icebergs = 1e7;          // icebergs the builder draws (mélange and buffer)
inline constexpr double calved_icebergs = 1e5;   // icebergs one calving event inserts
inline constexpr double glacier_steps = 1e9;     // glacier solver steps (run.end_time_s / max_step_s)
inline constexpr double scene_extent_m = 1e8;    // |x| and |y| of every disk of a built channel

// A count within its limit: finite and not above it (NaN is not within).
inline bool within(double count, double limit) { return count <= limit; }

// A count or limit for a message: "1.08e+304", "1e+12", "250".
inline std::string text(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return buf;
}

}  // namespace fjord::limits
