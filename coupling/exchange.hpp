#pragma once
// The exchange between the models (GLACIER.md §6), as pure maps: the only
// code that knows both conventions and frames.
//
// Frames. The DEM's x runs down-fjord from the scene's origin (the fjord
// head of a built channel, the data file's frame for an import); the
// glacier's x runs down-flow from the ice divide. Both point the same way,
// so x_glacier = x_dem + offset with one offset per run: the one that puts
// the DEM's terminus line on the glacier's calving front at the start.
//
// Force. The glacier feels the DEM's time-mean force over each exchange
// interval, per unit width of the DEM's terminus (IntervalDiagnostics), as
// F_m held constant over the next interval (first-order splitting).
#include "glacier/drivers.hpp"
#include "melange/dem.hpp"

namespace fjord::coupling {

struct Frame {
    double offset_m = 0.0;  // x_glacier - x_dem
    double to_glacier_x_m(double x_dem_m) const { return x_dem_m + offset_m; }
    double to_dem_x_m(double x_glacier_m) const { return x_glacier_m - offset_m; }
};
// The frame in which the DEM's terminus front at terminus_x_dem_m sits on the glacier's front.
Frame frame_at_start(double front_x_glacier_m, double terminus_x_dem_m);

// The front of a prescribed-front run: it advances at a fixed speed.
struct PrescribedFront {
    double start_x_m = 0.0;     // DEM frame
    double velocity_m_s = 0.0;  // + = advance (down-fjord)
    double start_s = 0.0;
    double x_m(double t_s) const { return start_x_m + velocity_m_s * (t_s - start_s); }
};

// mélange -> glacier: the interval's mean force as the glacier's F_m driver.
glacier::Drivers force_driver(const melange::IntervalDiagnostics& interval, glacier::Drivers others);

}  // namespace fjord::coupling
