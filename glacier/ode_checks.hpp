#pragma once
// Checks and message helpers shared by the solver implementations (CVODE and
// Boost.Odeint), so that both reject the same bad input with the same words.
// Internal to glacier/: model code uses glacier/ode.hpp only.
#include <string>

#include "glacier/ode.hpp"

namespace fjord::glacier {

// Throws std::invalid_argument naming the solver and the field when the
// system or the options cannot be integrated: a programming error in the
// caller, not a numerical failure of the run.
void check_solver_inputs(SolverKind kind, const OdeSystem& system, const SolverOptions& options, ConstVectorView y0);

// The solvers integrate forward only; a t_stop behind the current time is a
// NumericalError naming both times.
void check_forward(SolverKind kind, double t, double t_stop);

// True when t_stop is within a few rounding units of t: no step can be taken
// there (CVODE refuses one as "too close"), and the state cannot change by
// more than rounding, so the solver reports the stop reached.
bool within_roundoff(double t, double t_stop);

// "<solver> at t = <t>: <what>", the opening of every NumericalError.
std::string solver_failure(SolverKind kind, double t, const std::string& what);

}  // namespace fjord::glacier
