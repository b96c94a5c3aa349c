#pragma once
// CVODE (SUNDIALS 6.4) behind the OdeSolver interface: variable-order BDF,
// Newton iteration, dense direct linear solver, optional analytic Jacobian,
// root finding. SUNDIALS types stay in cvode_solver.cpp (pimpl), so no other
// file sees a SUNDIALS header (ARCHITECTURE layout: glacier/cvode/).
#include <memory>
#include <vector>

#include "glacier/ode.hpp"

namespace fjord::glacier {

class CvodeSolver final : public OdeSolver {
public:
    // Throws std::invalid_argument for an unusable system or options, and a
    // NumericalError naming the SUNDIALS call that failed during setup.
    CvodeSolver(const OdeSystem& system, const SolverOptions& options, double t0, ConstVectorView y0);
    ~CvodeSolver() override;
    CvodeSolver(CvodeSolver&&) noexcept;
    CvodeSolver& operator=(CvodeSolver&&) noexcept;
    CvodeSolver(const CvodeSolver&) = delete;
    CvodeSolver& operator=(const CvodeSolver&) = delete;

    void reset(double t, ConstVectorView y) override;
    StepOutcome advance(double t_stop, double& t, Vector& y, std::vector<int>& roots_found) override;
    SolverStats stats() const override;

private:
    // On the heap so that the address CVODE holds as user data stays valid
    // when the solver object moves.
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace fjord::glacier
