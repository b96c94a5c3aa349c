#pragma once
// Solver-agnostic ODE vocabulary (ARCHITECTURE rule 10): a right-hand side,
// an optional Jacobian and optional root functions written once over Eigen
// views, run by CVODE (glacier/cvode/) or by Boost.Odeint
// (glacier/odeint_solver.hpp). Only make_solver's switch knows the solvers.
#include <Eigen/Dense>

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace fjord::glacier {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using VectorView = Eigen::Ref<Vector>;
using ConstVectorView = Eigen::Ref<const Vector>;
using MatrixView = Eigen::Ref<Matrix>;

struct OdeSystem {
    int size = 0;
    std::function<void(double t, ConstVectorView y, VectorView dydt)> rhs;
    // dF/dy (size x size); empty: none (CVODE then uses difference quotients,
    // rosenbrock4 a forward-difference Jacobian).
    std::function<void(double t, ConstVectorView y, MatrixView jac)> jacobian;
    // Root functions g(t, y); a root is a sign change in an allowed direction.
    int root_count = 0;
    std::function<void(double t, ConstVectorView y, VectorView g)> roots;
    std::vector<int> root_directions;  // per root: +1 upward only, -1 downward only, 0 both; empty: all 0
};

enum class SolverKind { cvode, rosenbrock4, dopri5 };

const char* solver_name(SolverKind kind);  // "cvode", "rosenbrock4", "dopri5"

struct SolverOptions {
    double rtol = 1e-6;
    Vector atol;                                                  // per component; size = system size
    double max_step_s = std::numeric_limits<double>::infinity();  // upper bound on the internal step
    bool analytic_jacobian = true;                                // use OdeSystem::jacobian when present
    long max_steps = 500000;                                      // per advance() call; more is a NumericalError
};

struct SolverStats {
    long steps = 0;         // accepted internal steps
    long rhs_evals = 0;     // right-hand-side evaluations, including those for difference-quotient Jacobians
    long jac_evals = 0;     // Jacobian evaluations (analytic or by differences)
    long root_evals = 0;    // root-function evaluations
    long failed_steps = 0;  // error-test and convergence failures
};

enum class StepOutcome { reached_stop, root_found };

// One integrator with its history. Every failure is a fjord::NumericalError
// naming the solver, the time and the cause.
class OdeSolver {
public:
    virtual ~OdeSolver() = default;
    // Restart from (t, y) after a jump in the state: forgets the step history
    // (CVodeReInit for CVODE). Statistics keep accumulating.
    virtual void reset(double t, ConstVectorView y) = 0;
    // Integrates from the current point towards t_stop and never past it
    // (t_stop is a hard stop). Returns early at the first located root: then
    // t is the root time, y the state there and roots_found[i] is +1 / -1 for
    // each root crossing upward / downward at t (0 otherwise). The solver
    // continues from (t, y) on the next call; a root just returned is not
    // reported again.
    virtual StepOutcome advance(double t_stop, double& t, Vector& y, std::vector<int>& roots_found) = 0;
    virtual SolverStats stats() const = 0;
    SolverKind kind() const { return m_kind; }

protected:
    explicit OdeSolver(SolverKind kind) : m_kind(kind) {}

private:
    SolverKind m_kind;
};

// The one factory: a solver for `system` starting at (t0, y0).
std::unique_ptr<OdeSolver> make_solver(SolverKind kind, const OdeSystem& system, const SolverOptions& options,
                                       double t0, ConstVectorView y0);

}  // namespace fjord::glacier
