// The one factory over the solvers (ARCHITECTURE rule 11) and the input checks
// every solver shares.
#include "glacier/ode.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "fjord/error.hpp"
#include "glacier/cvode/cvode_solver.hpp"
#include "glacier/ode_checks.hpp"
#include "glacier/odeint/odeint_solver.hpp"

namespace fjord::glacier {

const char* solver_name(SolverKind kind) {
    switch (kind) {
        case SolverKind::cvode:
            return "cvode";
        case SolverKind::rosenbrock4:
            return "rosenbrock4";
        case SolverKind::dopri5:
            return "dopri5";
    }
    return "unknown solver";
}

std::unique_ptr<OdeSolver> make_solver(SolverKind kind, const OdeSystem& system, const SolverOptions& options,
                                       double t0, ConstVectorView y0) {
    switch (kind) {
        case SolverKind::cvode:
            return std::make_unique<CvodeSolver>(system, options, t0, y0);
        case SolverKind::rosenbrock4:
            return make_rosenbrock4_solver(system, options, t0, y0);
        case SolverKind::dopri5:
            return make_dopri5_solver(system, options, t0, y0);
    }
    throw std::invalid_argument("make_solver: unknown SolverKind " + std::to_string(static_cast<int>(kind)));
}

namespace {

void require(bool ok, SolverKind kind, const std::string& what) {
    if (!ok) throw std::invalid_argument(std::string(solver_name(kind)) + ": " + what);
}

}  // namespace

void check_solver_inputs(SolverKind kind, const OdeSystem& system, const SolverOptions& options, ConstVectorView y0) {
    const auto n = static_cast<Eigen::Index>(system.size);
    require(system.size > 0, kind, "OdeSystem::size must be positive, got " + std::to_string(system.size));
    require(static_cast<bool>(system.rhs), kind, "OdeSystem::rhs is empty");
    require(y0.size() == n, kind,
            "initial state has " + std::to_string(y0.size()) + " components, system " + std::to_string(n));
    require(y0.allFinite(), kind, "initial state is not finite");
    require(system.root_count >= 0, kind, "OdeSystem::root_count must not be negative");
    require(system.root_count == 0 || static_cast<bool>(system.roots), kind,
            "OdeSystem::root_count > 0 but OdeSystem::roots is empty");
    require(
        system.root_directions.empty() || system.root_directions.size() == static_cast<std::size_t>(system.root_count),
        kind, "OdeSystem::root_directions needs root_count entries or none");
    for (int d : system.root_directions) require(d >= -1 && d <= 1, kind, "root directions are -1, 0 or +1");
    require(std::isfinite(options.rtol) && options.rtol >= 0, kind, "SolverOptions::rtol must be finite and >= 0");
    require(
        options.atol.size() == n, kind,
        "SolverOptions::atol has " + std::to_string(options.atol.size()) + " components, system " + std::to_string(n));
    // atol > 0 (not >= 0): odeint's error test divides by atol + rtol |y|,
    // which a zero atol turns into 0/0 for a component passing through zero.
    require(options.atol.allFinite() && (options.atol.array() > 0).all(), kind,
            "every SolverOptions::atol component must be finite and > 0");
    require(options.max_step_s > 0, kind, "SolverOptions::max_step_s must be > 0 (infinity: no limit)");
    require(options.max_steps > 0, kind, "SolverOptions::max_steps must be positive");
}

void check_forward(SolverKind kind, double t, double t_stop) {
    if (!(t_stop >= t)) {
        std::ostringstream what;
        what.precision(17);
        what << "advance to t_stop = " << t_stop << " lies behind the current time (solvers integrate forward only)";
        throw NumericalError(solver_failure(kind, t, what.str()));
    }
}

bool within_roundoff(double t, double t_stop) {
    const double eps = std::numeric_limits<double>::epsilon();
    return std::abs(t_stop - t) <= 4 * eps * std::max(std::abs(t), std::abs(t_stop));
}

std::string solver_failure(SolverKind kind, double t, const std::string& what) {
    std::ostringstream out;
    out.precision(10);
    out << solver_name(kind) << " at t = " << t << ": " << what;
    return out.str();
}

}  // namespace fjord::glacier
