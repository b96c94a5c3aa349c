// Sea-ice thickness forcing; formulas in sea_ice.hpp and below.
#include "forcing/sea_ice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "fjord/units.hpp"
#include "forcing/cycles.hpp"

namespace fjord::forcing {
namespace {

// ---- table: piecewise linear, held outside (an unvalidated empty table: no ice)

double table_thickness(const SeaIceThickness& c, double t_s) {
    return held_linear(c.table_time_s, c.table_thickness_m, t_s);
}

double table_max(const SeaIceThickness& c, double t0_s, double t1_s) {
    // Linear pieces: the maximum is at an end of the interval or at a knot inside.
    double m = std::max(table_thickness(c, t0_s), table_thickness(c, t1_s));
    const std::size_t n = std::min(c.table_time_s.size(), c.table_thickness_m.size());
    for (std::size_t k = 0; k < n; ++k)
        if (c.table_time_s[k] > t0_s && c.table_time_s[k] < t1_s) m = std::max(m, c.table_thickness_m[k]);
    return m;
}

// ---- seasonal: the yearly cycle, in days since freeze-up
//
// With F = freeze_up_day, T = thinning_start_day, g, r the growth and
// thinning rates, H = max_thickness_m, b = breakup_thickness_m:
//   growth season   G = (T - F) mod 365 days (wraps the new year when F > T),
//   thinning season S = 365 - G days, from T to the next freeze-up.
// First-year ice grows from open water at freeze-up: h(a) = min(H, g a) for
// a = days since freeze-up < G, so it reaches h_T = min(H, g G) at T; then
// h(s) = h_T - r s for s = days since T, until it is thinner than b: from
// s_b = (h_T - b) / r on, h = 0 until the next freeze-up.
// If it would still be at least b thick at the next freeze-up
// (h_T - r S >= b) the ice outlasts the summer, and the periodic cycle is
// perennial: it regrows from H - r S at freeze-up to H, which it reaches
// within the growth season (h_T - r S >= b implies g G >= r S), and thins back
// to H - r S by the next freeze-up; it never breaks up.
struct Cycle {
    double growth_days;   // G
    double start_m;       // thickness at freeze-up: 0, or H - r S for perennial ice
    double peak_m;        // thickness at the start of thinning, the year's largest
    double breakup_days;  // present while days since T <= this; infinite for perennial ice
};

Cycle cycle_of(const SeasonalSeaIce& s) {
    Cycle c;
    c.growth_days = wrap_days(s.thinning_start_day - s.freeze_up_day);
    const double thinning_days = days_per_year - c.growth_days;
    const double first_year_peak = std::min(s.max_thickness_m, s.growth_m_per_day * c.growth_days);
    if (first_year_peak - s.thinning_m_per_day * thinning_days >= s.breakup_thickness_m) {
        c.start_m = s.max_thickness_m - s.thinning_m_per_day * thinning_days;
        c.peak_m = s.max_thickness_m;
        c.breakup_days = std::numeric_limits<double>::infinity();
    } else {
        c.start_m = 0.0;
        c.peak_m = first_year_peak;
        // Thinner than b once h_T - r s < b; a peak below b breaks up at T itself
        // (-1: no s >= 0 qualifies).
        c.breakup_days = first_year_peak >= s.breakup_thickness_m
                             ? (first_year_peak - s.breakup_thickness_m) / s.thinning_m_per_day
                             : -1.0;
    }
    return c;
}

// Days since freeze-up at simulated time t: day of year = start_day_of_year + t / 1 day, mod 365.
double days_since_freeze_up(const SeasonalSeaIce& s, double t_s) {
    return wrap_days(day_of_year(s.start_day_of_year, t_s) - s.freeze_up_day);
}

double seasonal_thickness(const SeasonalSeaIce& s, double t_s) {
    const Cycle c = cycle_of(s);
    const double a = days_since_freeze_up(s, t_s);
    if (a < c.growth_days) return std::min(s.max_thickness_m, c.start_m + s.growth_m_per_day * a);
    const double since_thinning = a - c.growth_days;
    return since_thinning <= c.breakup_days ? c.peak_m - s.thinning_m_per_day * since_thinning : 0.0;
}

double seasonal_max(const SeasonalSeaIce& s, double t0_s, double t1_s) {
    // The thickness rises from freeze-up to T and falls (or is 0) from T to the
    // next freeze-up, so over an interval without a T in (t0, t1] the maximum
    // is at an end; with one, it is the peak (approached from before T).
    double m = std::max(seasonal_thickness(s, t0_s), seasonal_thickness(s, t1_s));
    const Cycle c = cycle_of(s);
    double days_to_thinning = wrap_days(c.growth_days - days_since_freeze_up(s, t0_s));
    if (days_to_thinning == 0.0) days_to_thinning = days_per_year;  // t0 at T: h(t0) holds the peak, or 0 after it
    if (days_to_thinning * units::seconds_per_day <= t1_s - t0_s) m = std::max(m, c.peak_m);
    return m;
}


// ---- degree days: Lebedev growth, degree-day melt
//
// With omega = 2 pi / 365 per day and c0 = (mean - T_f) / amplitude, the sea
// freezes while cos(omega (d - coldest)) > c0, i.e. for 2 D0 days centred on
// the coldest day, D0 = acos(c0) / omega. Integrating the sinusoid, a days
// after the freeze onset (phi0 = acos c0):
//   FDD(a) = (T_f - mean) a + (amplitude / omega) (sin(omega a - phi0) + sin phi0)
// and s days after the thaw onset:
//   PDD(s) = (mean - T_f) s - (amplitude / omega) (sin(omega s + phi0) - sin phi0).
constexpr double lebedev_m = 0.0133;   // 1.33 cm
constexpr double lebedev_exponent = 0.58;

struct DegreeDayCycle {
    bool freezes = false;   // the air gets cold enough to freeze the sea
    double half_season_days = 0.0;  // D0
    double phi0 = 0.0;
    double peak_m = 0.0;            // thickness at the thaw onset
};

double omega_per_day() { return 2.0 * M_PI / days_per_year; }

double fdd(const DegreeDaySeaIce& d, const DegreeDayCycle& c, double a_days) {
    return (d.freezing_C - d.mean_air_C) * a_days +
           (d.amplitude_air_C / omega_per_day()) * (std::sin(omega_per_day() * a_days - c.phi0) + std::sin(c.phi0));
}

double pdd(const DegreeDaySeaIce& d, const DegreeDayCycle& c, double s_days) {
    return (d.mean_air_C - d.freezing_C) * s_days -
           (d.amplitude_air_C / omega_per_day()) * (std::sin(omega_per_day() * s_days + c.phi0) - std::sin(c.phi0));
}

DegreeDayCycle degree_day_cycle(const DegreeDaySeaIce& d) {
    DegreeDayCycle c;
    const double c0 = (d.mean_air_C - d.freezing_C) / d.amplitude_air_C;
    if (c0 >= 1.0) return c;  // never below freezing: open water all year
    c.freezes = true;
    c.phi0 = std::acos(std::max(c0, -1.0));
    c.half_season_days = c.phi0 / omega_per_day();
    c.peak_m = lebedev_m * std::pow(fdd(d, c, 2.0 * c.half_season_days), lebedev_exponent);
    return c;
}

// Thickness s days after the thaw onset, before the break-up is applied.
double thinned_m(const DegreeDaySeaIce& d, const DegreeDayCycle& c, double s_days) {
    return c.peak_m - d.melt_m_per_degree_day * pdd(d, c, s_days);
}

// Days after the thaw onset at which the ice breaks up: thinned_m = b, found
// by bisection (PDD rises through the thaw season); +infinity when the ice
// survives the summer (the scenario check refuses that cycle). Only the
// change times need it: the thickness itself tests thinned_m > b.
double breakup_days(const DegreeDaySeaIce& d, const DegreeDayCycle& c) {
    auto excess = [&](double s) { return thinned_m(d, c, s) - d.breakup_thickness_m; };
    if (excess(0.0) <= 0.0) return 0.0;  // breaks up at the thaw onset
    double lo = 0.0, hi = days_per_year - 2.0 * c.half_season_days;
    if (excess(hi) > 0.0) return std::numeric_limits<double>::infinity();
    for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (lo + hi);
        (excess(mid) > 0.0 ? lo : hi) = mid;
    }
    return lo;
}

// Days since the freeze onset at simulated time t.
double days_since_freeze_onset(const DegreeDaySeaIce& d, const DegreeDayCycle& c, double t_s) {
    return wrap_days(day_of_year(d.start_day_of_year, t_s) - (d.coldest_day - c.half_season_days));
}

double degree_day_thickness(const DegreeDaySeaIce& d, double t_s) {
    const DegreeDayCycle c = degree_day_cycle(d);
    if (!c.freezes) return 0.0;
    const double a = days_since_freeze_onset(d, c, t_s);
    if (a < 2.0 * c.half_season_days) return lebedev_m * std::pow(std::max(fdd(d, c, a), 0.0), lebedev_exponent);
    const double h = thinned_m(d, c, a - 2.0 * c.half_season_days);
    return h > d.breakup_thickness_m ? h : 0.0;
}

double degree_day_max(const DegreeDaySeaIce& d, double t0_s, double t1_s) {
    // Rises to the thaw onset, falls after it: as for the seasonal cycle.
    double m = std::max(degree_day_thickness(d, t0_s), degree_day_thickness(d, t1_s));
    const DegreeDayCycle c = degree_day_cycle(d);
    if (!c.freezes) return m;
    double days_to_thaw = wrap_days(2.0 * c.half_season_days - days_since_freeze_onset(d, c, t0_s));
    if (days_to_thaw == 0.0) days_to_thaw = days_per_year;
    if (days_to_thaw * units::seconds_per_day <= t1_s - t0_s) m = std::max(m, c.peak_m);
    return m;
}

// ---- the next change of slope or value

std::vector<double> seasonal_change_days(const SeasonalSeaIce& s) {
    const Cycle c = cycle_of(s);
    std::vector<double> days{s.freeze_up_day, s.thinning_start_day};
    const double to_max = (s.max_thickness_m - c.start_m) / s.growth_m_per_day;
    if (to_max < c.growth_days) days.push_back(s.freeze_up_day + to_max);
    if (c.breakup_days >= 0.0 && std::isfinite(c.breakup_days)) days.push_back(s.thinning_start_day + c.breakup_days);
    return days;
}

std::vector<double> degree_day_change_days(const DegreeDaySeaIce& d) {
    const DegreeDayCycle c = degree_day_cycle(d);
    if (!c.freezes) return {};
    const double onset = d.coldest_day - c.half_season_days, thaw = d.coldest_day + c.half_season_days;
    return {onset, thaw, thaw + breakup_days(d, c)};
}

// Constant mode: is the ice there at t? freeze_time_s = 0 (the default)
// means always, negative times included.
bool frozen_by(const SeaIceThickness& c, double t_s) { return c.freeze_time_s <= 0.0 || t_s >= c.freeze_time_s; }

}  // namespace

double sea_ice_thickness_m(const SeaIceThickness& c, double t_s) {
    switch (c.mode) {
        case SeaIceMode::constant:
            return frozen_by(c, t_s) ? c.thickness_m : 0.0;
        case SeaIceMode::table:
            return table_thickness(c, t_s);
        case SeaIceMode::seasonal:
            return seasonal_thickness(c.seasonal, t_s);
        case SeaIceMode::degree_days:
            return degree_day_thickness(c.degree_days, t_s);
    }
    return 0.0;
}

double max_sea_ice_thickness_m(const SeaIceThickness& c, double t0_s, double t1_s) {
    if (t1_s < t0_s) std::swap(t0_s, t1_s);
    switch (c.mode) {
        case SeaIceMode::constant:
            return frozen_by(c, t1_s) ? c.thickness_m : 0.0;
        case SeaIceMode::table:
            return table_max(c, t0_s, t1_s);
        case SeaIceMode::seasonal:
            return seasonal_max(c.seasonal, t0_s, t1_s);
        case SeaIceMode::degree_days:
            return degree_day_max(c.degree_days, t0_s, t1_s);
    }
    return 0.0;
}

double next_sea_ice_change_s(const SeaIceThickness& c, double t_s) {
    switch (c.mode) {
        case SeaIceMode::constant:
            return frozen_by(c, t_s) ? std::numeric_limits<double>::infinity() : c.freeze_time_s;
        case SeaIceMode::table:
            return next_knot_s(c.table_time_s, t_s);
        case SeaIceMode::seasonal:
            return next_yearly_s(c.seasonal.start_day_of_year, seasonal_change_days(c.seasonal), t_s);
        case SeaIceMode::degree_days:
            return next_yearly_s(c.degree_days.start_day_of_year, degree_day_change_days(c.degree_days), t_s);
    }
    return std::numeric_limits<double>::infinity();
}

double freezing_degree_days_per_season(const DegreeDaySeaIce& d) {
    const DegreeDayCycle c = degree_day_cycle(d);
    return c.freezes ? fdd(d, c, 2.0 * c.half_season_days) : 0.0;
}

bool degree_day_ice_survives_summer(const DegreeDaySeaIce& d) {
    const DegreeDayCycle c = degree_day_cycle(d);
    return c.freezes && std::isinf(breakup_days(d, c));
}

bool sea_ice_varies_after(const SeaIceThickness& c, double t_s) {
    if (c.mode == SeaIceMode::constant) return false;
    // Between change points the thickness is constant or monotone, so three
    // samples decide: just after t, half-way and just before the change.
    const double next = std::min(next_sea_ice_change_s(c, t_s), t_s + units::seconds_per_year);
    const double span = next - t_s, eps = 1e-6 * span;
    const double a = sea_ice_thickness_m(c, t_s + eps), b = sea_ice_thickness_m(c, t_s + 0.5 * span),
                 z = sea_ice_thickness_m(c, next - eps);
    return a != b || b != z;
}

}  // namespace fjord::forcing
