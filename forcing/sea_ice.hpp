#pragma once
// Sea-ice thickness over time, the seasonal forcing shared by the mélange
// (the thickness of sea-ice bonds, MODEL.md §1) and the glacier's mélange
// stand-in (GLACIER.md §4). Pure functions of the simulated time t (t = 0 is
// the run's start):
//   constant:    h(t) = thickness_m from freeze_time_s on, 0 before (an
//                ice-free spin-up, then the ice at once: a sweep's protocol)
//   table:       piecewise linear through (table_time_s, table_thickness_m),
//                held at the end values outside the table
//   seasonal:    a prescribed yearly cycle (SeasonalSeaIce); growth and
//                thinning rates are inputs, not a thermodynamic model
//   degree_days: grown from freezing degree-days of a sinusoidal air
//                temperature by Lebedev's law h[cm] = 1.33 FDD^0.58
//                (Lebedev 1938, as used by Maykut 1986), thinned by a
//                positive-degree-day melt factor (DegreeDaySeaIce)
#include <vector>

namespace fjord::forcing {

enum class SeaIceMode { constant, table, seasonal, degree_days };

// Seasonal sea-ice cycle, periodic in a 365-day year. Day numbers are days of
// the year; the run's t = 0 falls on start_day_of_year. From freeze_up_day
// the ice grows at growth_m_per_day up to max_thickness_m; from
// thinning_start_day it thins at thinning_m_per_day, and once thinner than
// breakup_thickness_m it breaks up (thickness 0) until the next freeze-up.
struct SeasonalSeaIce {
    double start_day_of_year = 0.0;
    double freeze_up_day = 335.0;       // 1 December
    double growth_m_per_day = 0.02;
    double max_thickness_m = 2.0;
    double thinning_start_day = 120.0;  // 30 April
    double thinning_m_per_day = 0.03;
    double breakup_thickness_m = 0.3;
};

// Sea ice grown from freezing degree-days. Air temperature
//   T(d) = mean_air_C - amplitude_air_C cos(2 pi (d - coldest_day) / 365)
// on day of year d (t = 0 on start_day_of_year). The ice grows while
// T < freezing_C: h = 0.0133 m * FDD^0.58 with FDD the degree-days below
// freezing since the freeze onset (1.09 m at 2000 degree-days); once T rises
// above freezing it thins by melt_m_per_degree_day per positive degree-day
// and breaks up (thickness 0) when thinner than breakup_thickness_m. The
// defaults (mean -5 C, amplitude 12 C, coldest mid-February) are a
// Disko Bay-like climate: about 2000 freezing degree-days, 1.1 m of ice.
struct DegreeDaySeaIce {
    double start_day_of_year = 0.0;
    double mean_air_C = -5.0;
    double amplitude_air_C = 12.0;
    double coldest_day = 45.0;
    double freezing_C = -1.8;                  // sea water
    double melt_m_per_degree_day = 0.01;
    double breakup_thickness_m = 0.3;
};

struct SeaIceThickness {
    SeaIceMode mode = SeaIceMode::constant;
    double thickness_m = 0.0;          // constant mode; 0 = no sea ice
    double freeze_time_s = 0.0;        // constant mode: no ice before this simulated time (0: always)
    std::vector<double> table_time_s;  // table mode: piecewise linear, held constant outside
    std::vector<double> table_thickness_m;
    SeasonalSeaIce seasonal;
    DegreeDaySeaIce degree_days;
};

// Sea-ice thickness at simulated time t [m].
double sea_ice_thickness_m(const SeaIceThickness& c, double t_s);

// The largest thickness over [t0, t1] (the supremum: at a break-up the
// thickness just before counts), for a DEM time step that stays stable over
// the whole run. Exact for every mode. t0 and t1 may come in either order.
double max_sea_ice_thickness_m(const SeaIceThickness& c, double t0_s, double t1_s);

// The first time after t at which the thickness jumps or its slope does
// (table knots, freeze-up, start of thinning, break-up); +infinity when there
// is none. ODE solvers stop there rather than step across it.
double next_sea_ice_change_s(const SeaIceThickness& c, double t_s);

// True when the thickness changes between t and the next change point
// (next_sea_ice_change_s): growth or thinning under way, or a sloping table
// segment. A constant piece is applied once; a varying one at every DEM step.
bool sea_ice_varies_after(const SeaIceThickness& c, double t_s);

// Freezing degree-days of the whole freezing season of a degree-day cycle
// [C day]; 0 when the air never freezes the sea.
double freezing_degree_days_per_season(const DegreeDaySeaIce& d);

// True when the degree-day ice is still thicker than its break-up thickness
// at the next freeze onset: a perennial cover, which this law does not model
// (scenario validation refuses it).
bool degree_day_ice_survives_summer(const DegreeDaySeaIce& d);

}  // namespace fjord::forcing
