#pragma once
// Boost.Odeint behind the OdeSolver interface, as a cross-check on CVODE
// (ARCHITECTURE rule 13: "CVODE vs odeint"):
//  - rosenbrock4: the stiff 4th-order Rosenbrock method of Kaps & Rentrop,
//    Jacobian from OdeSystem::jacobian or forward differences;
//  - dopri5: the explicit Dormand-Prince 5(4) pair, for non-stiff problems.
// Both run as dense-output steppers; how stops, roots and the vector atol are
// done on top of odeint, and what odeint cannot do, is the opening comment of
// odeint_solver.cpp. Boost headers stay in that file. Use make_solver; these
// are its back ends.
#include <memory>

#include "glacier/ode.hpp"

namespace fjord::glacier {

// Both throw std::invalid_argument for an unusable system or options.
std::unique_ptr<OdeSolver> make_rosenbrock4_solver(const OdeSystem& system, const SolverOptions& options, double t0,
                                                   ConstVectorView y0);
std::unique_ptr<OdeSolver> make_dopri5_solver(const OdeSystem& system, const SolverOptions& options, double t0,
                                              ConstVectorView y0);

}  // namespace fjord::glacier
