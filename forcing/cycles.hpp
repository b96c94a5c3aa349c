#pragma once
// Time helpers shared by the forcings (sea ice, mélange stand-in, frontal
// melt): tables that are piecewise linear and held at their ends, and cycles
// periodic in a 365-day year whose t = 0 falls on a given day of the year.
#include <vector>

#include "fjord/units.hpp"

namespace fjord::forcing {

using units::days_per_year;

// x mod 365 in [0, 365).
double wrap_days(double x_days);
// Day of the year at simulated time t for a cycle whose t = 0 is on start_day.
double day_of_year(double start_day, double t_s);
// The first t' > t at which such a cycle reaches one of `days` (days of the
// year; non-finite entries are skipped); +infinity for none.
double next_yearly_s(double start_day, const std::vector<double>& days, double t_s);

// Piecewise linear through (t_i, v_i), held at the end values outside; the
// first min(sizes) points count, and an empty table is 0.
double held_linear(const std::vector<double>& t, const std::vector<double>& v, double x);
// The first table time after t; +infinity for none.
double next_knot_s(const std::vector<double>& t, double t_s);

}  // namespace fjord::forcing
