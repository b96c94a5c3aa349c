#pragma once
// Quasi-static acceleration of the DEM (melange::Melange::set_time_scale):
// the slow forcing runs S times faster than the mélange's dynamics, so a
// simulated month takes S times fewer DEM steps. The physics is the same as
// long as the mélange stays quasi-static: its response then depends on how
// far it has been pushed, not how fast, and the forces (contacts, bonds)
// are those of the unscaled run; what does not scale (inertia, drag,
// contact damping, the dynamics of a calving event) is the error, measured
// by `fjord errbench` (docs/performance.md).
//
// The controller (melange.time_scale.*):
//   off    S = 1;
//   fixed  S = melange.time_scale.value, except while a calving block moves
//          (S = 1: a block's prescribed speed is not slow forcing); the
//          return to S after it leaves the icebergs' velocities as they
//          are (the mélange moves from the event, not with the forcing);
//   auto   evaluated from the mélange's inertial number I
//          (melange/diagnostics.hpp) every control_interval_s (mélange-only
//          runs) or at each exchange (coupled runs):
//            I > threshold, a calving event, a moving block: S = 1, held
//              there for hold_after_event_s;
//            I growth <= threshold: S grows by growth (up to max);
//            otherwise S stays (a band of one growth factor, so S does not
//              chatter between two values).
//          The inertial number of the scaled scene itself is what is
//          controlled: its shear rate grows with S.
#include "config/scenario.hpp"

namespace fjord::coupling {

class TimeScaleControl {
public:
    explicit TimeScaleControl(const config::TimeScaleConfig& c);
    double scale() const { return m_scale; }
    bool automatic() const { return m_c.mode == config::TimeScaleMode::automatic; }
    // An evaluation at t: I of the mélange, and whether a calving block moves.
    // Returns the new S.
    double evaluate(double t_s, double inertial_number, bool block_moving);
    // A calving event starts at t: S = 1 (auto: held for hold_after_event_s).
    void event(double t_s);
    // A checkpoint: S and the end of the hold; restore() puts them back.
    double hold_until_s() const { return m_hold_until_s; }
    void restore(double scale, double hold_until_s);

private:
    config::TimeScaleConfig m_c;
    double m_scale = 1.0;
    double m_hold_until_s;
};

}  // namespace fjord::coupling
