#pragma once
// The classic stiff test problems, as OdeSystems with analytic Jacobians, to
// verify the solvers (tests/glacier/test_solvers.cpp) and to draw their
// work-precision diagrams (fjord odebench). Equations, initial values, end
// times and reference final states are those of the Test Set for IVP Solvers,
// release 2.4: F. Mazzia and C. Magherini, Dept. of Mathematics, University of
// Bari, 2008 (the former CWI test set; http://www.dm.uniba.it/~testset/,
// problem files rober.f, vdpol.f, hires.f, orego.f, subroutine solut). The
// problems themselves are described in E. Hairer and G. Wanner, "Solving
// Ordinary Differential Equations II", 2nd ed., Springer 1996, section IV.10.
#include <string>
#include <vector>

#include "glacier/ode.hpp"

namespace fjord::bench {

using glacier::OdeSystem;
using glacier::Vector;

struct StiffProblem {
    std::string name;
    OdeSystem system;
    double t0 = 0;
    Vector y0;
    double t_end = 0;
    // Absolute tolerance per unit relative tolerance: atol = rtol * atol_scale.
    // Also the size below which a component's error counts as absolute in the
    // mixed error measure (coupling/odebench.hpp).
    Vector atol_scale;
    Vector reference;              // published y(t_end); empty when none is published
    std::string reference_source;  // where `reference` comes from
};

// Robertson's chemical kinetics, 3 species, to t = 1e11 (the test set's end
// time, not 4e10: the long tail is where a loose atol on y2 lets it go
// negative and the solution blow up).
StiffProblem robertson();
// Van der Pol in the test set's scaled form, y1' = y2,
// y2' = ((1 - y1^2) y2 - y1) / eps with eps = 1e-6 (mu = 1000 after the
// time scaling t = mu t'), y(0) = (2, 0), to t = 2 (2000 in unscaled time).
StiffProblem van_der_pol();
// HIRES: high-irradiance responses of photomorphogenesis, 8 components, to
// t = 321.8122.
StiffProblem hires();
// Oregonator: the Belousov-Zhabotinskii reaction (Field & Noyes), 3
// components, to t = 360.
StiffProblem oregonator();

// The four above, in that order.
std::vector<StiffProblem> stiff_problems();

// atol = rtol * problem.atol_scale.
Vector stiff_atol(const StiffProblem& problem, double rtol);

}  // namespace fjord::bench
