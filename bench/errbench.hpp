#pragma once
// Speed against error: `fjord errbench quasi-static | dynamic | coupled`.
//
// quasi-static (run_errbench; the time scaling of coupling/time_scale.hpp):
// the buttressing force of a
// mélange frozen into landfast sea ice, pushed by a terminus advancing at
// the real 40 m/day, averaged over a window of simulated days, at each time
// scale S (fixed) and under the automatic controller, against the smallest
// S as the reference.
//
// Protocol per channel (scenarios/buttressing_vs_sea_ice.toml with the
// physical rates: 40 m/day, the default Maxwell relaxation, a refreeze a day):
//   spin-up   the built mélange without sea ice compacted by 500 m of advance
//             (12.5 days at S = spinup_scale; its state file is shared by all
//             points, so every point starts from the same mélange);
//   point     from that state, sea_ice_m of landfast ice freezes 1 s in;
//             settle_days of bonded loading (not averaged), then the window:
//             the mean of /series/mean_buttressing_force_N_m (each row the
//             time mean over its DEM steps) over window_days.
// Statistical error of a mean: `blocks` contiguous block means of the
// window, standard error sd / sqrt(blocks) (Flyvbjerg & Petersen 1989, J.
// Chem. Phys. 91:461), so that a difference from the reference can be told
// from noise: the table gives each point's relative error and the combined
// standard error of the difference. Trend: the mean of the window's last
// third minus that of its first third (a steady state has it within ~2
// standard errors).
// Results already in out_dir (a complete result file) are kept, so an
// interrupted errbench goes on where it stopped.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace fjord::bench {

// What every study is given: DEM threads, its base scenario (fjord errbench
// defaults it per study), the directory of its runs, CSV and PNG, and
// where tools/plot_errbench.py is (empty: "tools").
struct ErrbenchCommon {
    int threads = 2;
    std::filesystem::path scenario;
    std::filesystem::path out_dir = "results/errbench";
    std::filesystem::path tools_dir;
    bool plot = true;
};

struct ErrbenchOptions : ErrbenchCommon {  // scenario: scenarios/buttressing_vs_sea_ice.toml
    std::vector<double> scales = {1, 3, 10, 30, 100, 300, 1000};
    bool automatic = true;  // also a point under melange.time_scale.mode = "auto"
    std::vector<std::string> channels = {"straight", "narrowed"};
    double sea_ice_m = 2.0;
    double settle_days = 0.25;
    double window_days = 1.0;
    double spinup_scale = 25.0;
    std::size_t blocks = 10;
};

struct ErrbenchRow {
    std::string channel, setting;  // setting: "S=10" or "auto"
    double scale = 0;              // S; auto: the window's time mean of /series/time_scale
    double wall_s = 0;             // of the point's run
    double steps = 0;              // its DEM steps
    double mean_force_N_m = 0, stderr_N_m = 0, trend_N_m = 0;
    double rel_error = 0, rel_stat_error = 0, speedup = 0;  // against the channel's reference
};

// Runs the study, prints the table, writes out_dir/quasi_static.csv and
// (plot) out_dir/quasi_static.png by tools/plot_errbench.py; returns 0.
int run_errbench(const ErrbenchOptions& options, std::ostream& out);

// `fjord errbench dynamic` (errbench_dynamic.cpp): the summer calving event
// (scenarios/summer_calving.toml) at several DEM steps up to the stability
// limit. The step is min(dt_safety x the damped Verlet bound, the shortest
// collision / steps_per_collision) (melange/dem.hpp); without sea ice the
// collisions set it, so the points vary melange.steps_per_collision (16 by
// default) at dt_safety = 0.9: 2 steps per collision is 1.57/omega against
// the Verlet bound's 0.9 x 2/omega, the largest stable step. Every point
// starts from one built and relaxed mélange (a state file). Reference: the
// most steps per collision. Measured per point: the peak width-averaged
// speed after the event starts, the fastest iceberg while the block moves,
// the mean speed of the front of fast mélange (> front_threshold_m_s) from
// the terminus to the jammed mélange's end, and the smallest grid-occupancy
// area (area_cell_m cells) of the icebergs after the event, over the last
// one before it. A last row, the floor, runs the reference with 0.1 % more
// steps per collision: its own truncation error differs from the
// reference's by ~0.2 % (second order), but every trajectory is perturbed,
// so its differences are what the mélange's chaos makes of any small
// change, below which a step's error cannot be told.
struct DynamicErrbenchOptions : ErrbenchCommon {  // scenario: scenarios/summer_calving.toml
    std::vector<double> steps_per_collision = {128, 64, 32, 16, 8, 4, 2};
    double dt_safety = 0.9;
    double front_threshold_m_s = 0.05;  // as tools/plot_summer_calving.py
    double area_cell_m = 25.0;          // as tools/plot_summer_calving.py
};
int run_errbench_dynamic(const DynamicErrbenchOptions& options, std::ostream& out);

// `fjord errbench coupled` (errbench_coupled.cpp): the spring cascade
// (scenarios/spring_cascade.toml from its spin-up,
// spring_cascade_spinup.toml beside it, run once) against the exchange
// interval (coupling.dt_min_s and dt_max_s both times each factor) and
// against the time scale S (fixed, and the automatic controller up to the
// largest S) at the scenario's exchange interval. Reference: the smallest
// factor at S = 1. Measured: the time of the first event after the
// spin-up, the events within 24 h of it, the front's position at the end,
// and the mélange's side, the mean DEM force an hour after the events.
struct CoupledErrbenchOptions : ErrbenchCommon {  // scenario: scenarios/spring_cascade.toml
    std::vector<double> exchange_factors = {0.5, 1, 2};
    std::vector<double> scales = {3, 10, 30};
    bool automatic = true;
};
int run_errbench_coupled(const CoupledErrbenchOptions& options, std::ostream& out);

}  // namespace fjord::bench
