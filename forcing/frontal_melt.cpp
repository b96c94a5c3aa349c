// Frontal melt; formula in frontal_melt.hpp.
#include "forcing/frontal_melt.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "fjord/error.hpp"
#include "fjord/units.hpp"
#include "forcing/cycles.hpp"

namespace fjord::forcing {

double frontal_melt_m_s(const FrontalMelt& m, double t_s) {
    if (m.peak_m_per_day == 0.0) return 0.0;
    const double d = day_of_year(m.start_day_of_year, t_s);
    if (d < m.start_day || d > m.end_day) return 0.0;
    return m.peak_m_per_day / units::seconds_per_day *
           std::sin(std::numbers::pi * (d - m.start_day) / (m.end_day - m.start_day));
}

double next_melt_change_s(const FrontalMelt& m, double t_s) {
    if (m.peak_m_per_day == 0.0) return std::numeric_limits<double>::infinity();
    return next_yearly_s(m.start_day_of_year, {m.start_day, m.end_day}, t_s);
}

void validate(const FrontalMelt& m) {
    if (m.peak_m_per_day != 0.0 && !(m.end_day > m.start_day))
        throw InputError("glacier.frontal_melt.end_day must be after glacier.frontal_melt.start_day (got " +
                         std::to_string(m.start_day) + " and " + std::to_string(m.end_day) + ")");
}

}  // namespace fjord::forcing
