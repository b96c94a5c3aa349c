#pragma once
// Unit conversions used only at the edges (parsing and output); SI inside.
// The model year is 365 days (no leap years): seasonal cycles repeat every
// seconds_per_year, and result files label it calendar = "365_day".

namespace fjord::units {

inline constexpr double seconds_per_hour = 3600.0;
inline constexpr double seconds_per_day = 86400.0;
inline constexpr double days_per_year = 365.0;
inline constexpr double seconds_per_year = days_per_year * seconds_per_day;

}  // namespace fjord::units
