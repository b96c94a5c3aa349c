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
#include <vector>

#include "config/scenario.hpp"
#include "glacier/drivers.hpp"
#include "glacier/glacier_model.hpp"
#include "io/result_file.hpp"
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
// The same for a force given as a value: the DEM's mean over a whole
// exchange interval made of several advance_to pieces.
glacier::Drivers force_driver(double force_N_m, glacier::Drivers others);

// glacier -> mélange: the terminus line's velocity over a piece, from the
// glacier's front at its two ends (DEM frame), so that the DEM's terminus
// arrives where the glacier's front is (up to the DEM's time grid).
double terminus_velocity_m_s(double front_start_x_m, double front_end_x_m, double duration_s);

// The next exchange interval (config/scenario.hpp, CouplingConfig): dt_min
// while the mélange moves fast or within after_event_s of an event,
// otherwise double the previous one up to dt_max.
struct ExchangeInterval {
    double dt_c_s;
    io::ExchangeReason reason;
};
ExchangeInterval next_exchange_interval(const config::CouplingConfig& c, double previous_dt_c_s,
                                        double since_event_s, double max_speed_m_s);

// Whether the sea ice allows a surrogate phase (the schedule of
// CouplingConfig): thicker than surrogate_above_thickness_m, the mélange is
// frozen still; thinner than surrogate_below_thickness_m, it is open water
// that neither freezes nor breaks. In between, the ice forms or breaks up
// and the DEM runs.
bool sea_ice_allows_surrogate(const config::CouplingConfig& c, double sea_ice_thickness_m);

// A calved block as DEM icebergs (GLACIER.md §3 "Event map"): the block of
// thickness h_g, along-flow length l_b and across-fjord width W (the DEM's
// terminus width, centred on the axis; a coupled run calves the whole
// width) lies in front of the stepped-back terminus front, x from front_x_m
// to front_x_m + l_b. It becomes a row of n = max(1, floor(W / l_b)) disks
// of diameter min(l_b, W / n) at the row's centre line, evenly spaced across
// W: disks, not the block, so the row holds pi/4 of its volume when W/l_b
// is whole and less otherwise; the rest is recorded, not lost. A disk that
// would overlap an element of the scene by more than overlap_tolerance_m
// (an iceberg nestled between the terminus disks) is left out and its
// volume counted as not inserted. They are calving elements moving at
// speed_m_s down-fjord (released as icebergs by the loop).
struct CalvedBlock {
    double front_x_m, width_m, length_m, thickness_m, density_kg_m3, speed_m_s;
};
// The glacier's event as the DEM's block. The glacier is width-averaged:
// an event over f_w W_t (ev.width_m) takes f_w l_b h_g from V_e and steps
// its front back by f_w l_b. The DEM's terminus is one rigid line, so it
// steps back by the same f_w l_b over the whole width W, and the calved
// volume f_w l_b h_g W enters in that gap as a block of length f_w l_b and
// width W (f_w = 1: the glacier's block itself). A partial-width event thus
// enters as a row of smaller icebergs across the fjord, of the volume the
// glacier lost; where across the width it calved, the glacier does not know.
CalvedBlock calved_block(const glacier::CalvingEventRecord& ev, double front_x_m, double dem_width_m,
                         double density_kg_m3, double speed_m_s);
struct CalvedIcebergs {
    std::vector<melange::NewElement> elements;
    double block_volume_m3 = 0;     // l_b h_g W
    double inserted_volume_m3 = 0;  // sum of pi r^2 h_g of the elements
};
CalvedIcebergs calved_icebergs(const CalvedBlock& b, const melange::Elements& scene, double overlap_tolerance_m);

}  // namespace fjord::coupling
