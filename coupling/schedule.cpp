// The run's schedules; what each does is in schedule.hpp.
#include "coupling/schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fjord::coupling {

void SeaIceSchedule::apply(double t_s, double tolerance_s, melange::Melange& dem) {
    if (t_s < m_next - tolerance_s) return;
    // Just before a change the piece after it starts: look from the change.
    const double from = std::max(t_s, m_next);
    m_next = forcing::next_sea_ice_change_s(m_ice, from);
    dem.set_sea_ice_thickness(forcing::sea_ice_thickness_m(m_ice, from));
    m_following = forcing::sea_ice_varies_after(m_ice, from);
    if (m_following) follow(dem);
}

void SeaIceSchedule::follow(melange::Melange& dem) const {
    const forcing::SeaIceThickness ice = m_ice;
    dem.follow_sea_ice_thickness([ice](double t) { return forcing::sea_ice_thickness_m(ice, t); });
}

void SeaIceSchedule::restore(double next_change_s, bool following, melange::Melange& dem) {
    m_next = next_change_s;
    m_following = following;
    if (following) follow(dem);
}

CalvingSchedule::CalvingSchedule(const std::vector<melange::CalvingEvent>& events, double t0_s,
                                 std::function<void(const std::string&)> log)
    : m_log(std::move(log)) {
    for (const melange::CalvingEvent& ev : events) {
        if (ev.start_s < t0_s) {
            m_log(fmt::format("calving event at t = {} s is before the start of this run (t = {} s): skipped",
                              ev.start_s, t0_s));
            continue;
        }
        m_entries.push_back({ev, false, false, {}});
    }
}

bool CalvingSchedule::apply(double t_s, double tolerance_s, melange::Melange& dem) {
    bool changed = false;
    for (Entry& en : m_entries) {
        if (!en.started && t_s >= en.event.start_s - tolerance_s) {
            en.started = true;
            en.block = melange::start_calving(dem.elements(), en.event);
            m_log(fmt::format("calving event at t = {} s: {} terminus elements ({} m wide at y = {} m) move "
                              "down-fjord at {} m/s for {} s",
                              t_s, en.block.size(), en.event.width_m, en.event.center_y_m, en.event.speed_m_s,
                              en.event.duration_s));
            changed = true;
        }
        if (en.started && !en.ended && t_s >= en.event.start_s + en.event.duration_s - tolerance_s) {
            en.ended = true;
            melange::end_calving(dem.elements(), en.block);
            changed = true;
        }
    }
    if (changed) dem.changed();
    return changed;
}

std::vector<CalvingSchedule::EntryState> CalvingSchedule::state() const {
    std::vector<EntryState> out;
    for (const Entry& en : m_entries) out.push_back({en.started, en.ended, en.block});
    return out;
}

void CalvingSchedule::restore(const std::vector<EntryState>& entries) {
    if (entries.size() != m_entries.size())
        throw std::invalid_argument("CalvingSchedule::restore: " + std::to_string(entries.size()) + " entries for " +
                                    std::to_string(m_entries.size()));
    for (std::size_t k = 0; k < entries.size(); ++k) {
        m_entries[k].started = entries[k].started;
        m_entries[k].ended = entries[k].ended;
        m_entries[k].block = entries[k].block;
    }
}

double CalvingSchedule::next_change_s() const {
    double next = never;
    for (const Entry& en : m_entries) {
        if (!en.started) next = std::min(next, en.event.start_s);
        if (!en.ended) next = std::min(next, en.event.start_s + en.event.duration_s);
    }
    return next;
}

}  // namespace fjord::coupling
