#include "coupling/time_scale.hpp"

#include <algorithm>
#include <limits>

namespace fjord::coupling {

using config::TimeScaleMode;

TimeScaleControl::TimeScaleControl(const config::TimeScaleConfig& c)
    : m_c(c), m_hold_until_s(-std::numeric_limits<double>::infinity()) {
    // auto starts at 1: nothing is known of the mélange yet.
    m_scale = c.mode == TimeScaleMode::fixed ? c.value : 1.0;
}

double TimeScaleControl::evaluate(double t_s, double inertial_number, bool block_moving) {
    switch (m_c.mode) {
        case TimeScaleMode::off: m_scale = 1.0; break;
        case TimeScaleMode::fixed: m_scale = block_moving ? 1.0 : m_c.value; break;
        case TimeScaleMode::automatic:
            // (NaN counts as fast: a measure that cannot be taken says nothing is quasi-static.)
            if (block_moving || !(inertial_number <= m_c.inertial_threshold)) {
                m_scale = 1.0;
                m_hold_until_s = t_s + m_c.hold_after_event_s;
            } else if (t_s < m_hold_until_s) {
                m_scale = 1.0;
            } else if (inertial_number * m_c.growth_factor <= m_c.inertial_threshold) {
                m_scale = std::min(m_scale * m_c.growth_factor, m_c.max);
            }
            break;
    }
    return m_scale;
}

void TimeScaleControl::event(double t_s) {
    m_scale = 1.0;
    if (automatic()) m_hold_until_s = t_s + m_c.hold_after_event_s;
}

void TimeScaleControl::restore(double scale, double hold_until_s) {
    m_scale = scale;
    m_hold_until_s = hold_until_s;
}

}  // namespace fjord::coupling
