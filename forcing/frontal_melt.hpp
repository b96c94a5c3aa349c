#pragma once
// Frontal melt of the calving front (GLACIER.md §4):
//   m_f = peak sin(pi (d - start) / (end - start)) on days of the year
//   start <= d <= end, else 0
// a summer melt season, 1-3 m/day at its peak for Greenland outlet glaciers
// (0 = none).

namespace fjord::forcing {

struct FrontalMelt {
    double peak_m_per_day = 0.0;
    double start_day = 152.0;        // 1 June
    double end_day = 274.0;          // 1 October
    double start_day_of_year = 0.0;  // day of the year at t = 0
};

double frontal_melt_m_s(const FrontalMelt& m, double t_s);
// The start or end of the next melt season after t; +infinity without melt.
double next_melt_change_s(const FrontalMelt& m, double t_s);
// Throws InputError naming glacier.frontal_melt.* when the season is empty.
void validate(const FrontalMelt& m);

}  // namespace fjord::forcing
