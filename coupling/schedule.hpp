#pragma once
// When the run loop stops: each output group on its own cadence, the
// forcing at each of its changes, the prescribed calving events at their
// starts and ends. Output and forcing never share a clock, so an output
// setting cannot change the physics.
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "forcing/sea_ice.hpp"
#include "melange/calving.hpp"
#include "melange/dem.hpp"

namespace fjord::coupling {

inline constexpr double never = std::numeric_limits<double>::infinity();

// Every tolerance_s below is how far before a time asked for the loop may
// stop: half the DEM's current step (its grid step nearest the time), or
// round-off without a DEM.

// Every interval_s from t0: due at t0 + k interval.
class Cadence {
public:
    Cadence(double t0_s, double interval_s, std::size_t done = 0) : m_t0(t0_s), m_interval(interval_s), m_k(done) {}
    double t0_s() const { return m_t0; }
    std::size_t done_count() const { return m_k; }  // outputs done (a checkpoint keeps it)
    double next_s() const { return m_interval > 0 ? m_t0 + static_cast<double>(m_k) * m_interval : never; }
    bool due(double t_s, double tolerance_s) const { return t_s >= next_s() - tolerance_s; }
    // Marks the output at t_s done: the next is the first later multiple.
    void done(double t_s, double tolerance_s) {
        while (due(t_s, tolerance_s)) ++m_k;
    }

private:
    double m_t0, m_interval;
    std::size_t m_k;
};

// The sea-ice thickness forcing applied to the DEM at each of its changes:
// a constant piece is set once, a varying one is followed at every DEM step,
// and the DEM's step is derived for the thickest ice of the piece.
class SeaIceSchedule {
public:
    explicit SeaIceSchedule(const forcing::SeaIceThickness& ice) : m_ice(ice) {}
    // At t (a change point or the start): hands the DEM the piece that starts here.
    void apply(double t_s, double tolerance_s, melange::Melange& dem);
    double next_change_s() const { return m_next; }
    // A checkpoint: where the schedule is and whether the DEM follows the
    // ice; restore() puts a resumed run's schedule and DEM back there.
    bool following() const { return m_following; }
    void restore(double next_change_s, bool following, melange::Melange& dem);

private:
    void follow(melange::Melange& dem) const;

    forcing::SeaIceThickness m_ice;
    double m_next = -never;
    bool m_following = false;
};

// The scenario's [[melange.calving_events]]: the terminus elements within
// each event's width become a block moving down-fjord for its duration,
// then free icebergs (melange/calving.hpp).
class CalvingSchedule {
public:
    // log: where the schedule says what it does (events started, skipped).
    CalvingSchedule(const std::vector<melange::CalvingEvent>& events, double t0_s,
                    std::function<void(const std::string&)> log);
    // Starts and ends the events due at t; true if the DEM's elements changed.
    bool apply(double t_s, double tolerance_s, melange::Melange& dem);
    double next_change_s() const;
    // A checkpoint: per entry started, ended and its block (element
    // indices), and a resumed run's schedule set back to them.
    struct EntryState {
        bool started = false, ended = false;
        std::vector<std::size_t> block;
    };
    std::vector<EntryState> state() const;
    void restore(const std::vector<EntryState>& entries);  // std::invalid_argument if the count differs

private:
    struct Entry {
        melange::CalvingEvent event;
        bool started = false, ended = false;
        std::vector<std::size_t> block;
    };
    std::vector<Entry> m_entries;
    std::function<void(const std::string&)> m_log;
};

}  // namespace fjord::coupling
