// CVODE behind OdeSolver (ARCHITECTURE rule 9). Every SUNDIALS handle is owned
// by a unique_ptr with its destroy function; every SUNDIALS call that returns
// a flag goes through Impl::check (or check_ls for the linear-solver layer,
// whose flags have their own names), which throws a NumericalError naming the
// call, the flag and the time. The C callbacks never let an exception out:
// they store it, return -1, and advance() rethrows it once CVode has returned.
#include "glacier/cvode/cvode_solver.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <sundials/sundials_context.hpp>
#include <type_traits>
#include <utility>

#include "fjord/error.hpp"
#include "glacier/ode_checks.hpp"

namespace fjord::glacier {
namespace {

struct NVectorDeleter {
    void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct MatrixDeleter {
    void operator()(SUNMatrix m) const noexcept { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
    void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
struct CvodeMemDeleter {
    void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
// CVodeGet*ReturnFlagName hand back malloc'd strings.
struct FreeDeleter {
    void operator()(char* p) const noexcept { std::free(p); }
};

using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using CvodeMemPtr = std::unique_ptr<void, CvodeMemDeleter>;
using CString = std::unique_ptr<char, FreeDeleter>;

std::string flag_text(CString name, int flag) {
    return name ? std::string(name.get()) : "flag " + std::to_string(flag);
}

SolverStats sum(const SolverStats& a, const SolverStats& b) {
    return {a.steps + b.steps, a.rhs_evals + b.rhs_evals, a.jac_evals + b.jac_evals, a.root_evals + b.root_evals,
            a.failed_steps + b.failed_steps};
}

Eigen::Map<Vector> view(N_Vector v, int size) { return {N_VGetArrayPointer(v), size}; }

}  // namespace

struct CvodeSolver::Impl {
    Impl(const OdeSystem& system, const SolverOptions& options, double t0, ConstVectorView y0);
    void configure(const SolverOptions& options);
    StepOutcome advance(double t_stop, double& t, Vector& y, std::vector<int>& roots_found);
    void reset(double t, ConstVectorView y);
    SolverStats counters() const;

    void check(int flag, const char* call) const {
        if (flag < 0) fail(flag_text(CString(CVodeGetReturnFlagName(flag)), flag), call);
    }
    void check_ls(int flag, const char* call) const {
        if (flag < 0) fail(flag_text(CString(CVodeGetLinReturnFlagName(flag)), flag), call);
    }
    template <class Handle>
    Handle created(Handle handle, const char* call) const {
        if (handle == nullptr) fail("NULL (out of memory or bad size)", call);
        return handle;
    }
    [[noreturn]] void fail(const std::string& flag, const char* call) const {
        std::string what = std::string(call) + " returned " + flag;
        if (!m_last_message.empty()) what += " (CVODE: " + m_last_message + ")";
        throw NumericalError(solver_failure(SolverKind::cvode, m_t, what));
    }

    static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept;
    static int jacobian_callback(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user_data, N_Vector,
                                 N_Vector, N_Vector) noexcept;
    static int root_callback(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) noexcept;
    static void message_callback(int code, const char* module, const char* function, char* msg,
                                 void* user_data) noexcept;

    // Declared first so that it is destroyed last, after every handle made in it.
    sundials::Context m_context;
    OdeSystem m_system;
    NVectorPtr m_y;  // the state: initial value for (Re)Init, output of CVode
    NVectorPtr m_atol;
    MatrixPtr m_matrix;
    LinearSolverPtr m_linear_solver;
    CvodeMemPtr m_mem;
    double m_t = 0;      // where the caller is: the last time returned (or reset to)
    SolverStats m_base;  // counters of the integrations before the last CVodeReInit
    // No CVode call since the last (Re)Init: CVODE zeroes its counters only
    // on that first call, so until then they still describe the old run.
    bool m_counters_stale = true;
    std::exception_ptr m_callback_error;  // thrown inside a callback, rethrown by advance()
    std::string m_last_message;           // CVODE's last error or warning text, for the next exception
};

CvodeSolver::Impl::Impl(const OdeSystem& system, const SolverOptions& options, double t0, ConstVectorView y0)
    : m_system(system), m_t(t0) {
    m_y.reset(created(N_VNew_Serial(system.size, m_context), "N_VNew_Serial"));
    view(m_y.get(), system.size) = y0;
    m_mem.reset(created(CVodeCreate(CV_BDF, m_context), "CVodeCreate"));
    // Messages go into the next exception instead of onto stderr.
    check(CVodeSetErrHandlerFn(m_mem.get(), message_callback, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(m_mem.get(), rhs_callback, t0, m_y.get()), "CVodeInit");
    check(CVodeSetUserData(m_mem.get(), this), "CVodeSetUserData");
    configure(options);
}

void CvodeSolver::Impl::configure(const SolverOptions& options) {
    void* mem = m_mem.get();
    m_atol.reset(created(N_VNew_Serial(m_system.size, m_context), "N_VNew_Serial"));
    view(m_atol.get(), m_system.size) = options.atol;
    check(CVodeSVtolerances(mem, options.rtol, m_atol.get()), "CVodeSVtolerances");
    m_matrix.reset(created(SUNDenseMatrix(m_system.size, m_system.size, m_context), "SUNDenseMatrix"));
    m_linear_solver.reset(created(SUNLinSol_Dense(m_y.get(), m_matrix.get(), m_context), "SUNLinSol_Dense"));
    check_ls(CVodeSetLinearSolver(mem, m_linear_solver.get(), m_matrix.get()), "CVodeSetLinearSolver");
    // Without CVodeSetJacFn CVODE builds the Jacobian by difference quotients.
    if (options.analytic_jacobian && m_system.jacobian)
        check_ls(CVodeSetJacFn(mem, jacobian_callback), "CVodeSetJacFn");
    if (std::isfinite(options.max_step_s)) check(CVodeSetMaxStep(mem, options.max_step_s), "CVodeSetMaxStep");
    check(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps");
    if (m_system.root_count > 0) {
        check(CVodeRootInit(mem, m_system.root_count, root_callback), "CVodeRootInit");
        if (!m_system.root_directions.empty()) {
            std::vector<int> directions = m_system.root_directions;  // CVODE takes a non-const pointer
            check(CVodeSetRootDirection(mem, directions.data()), "CVodeSetRootDirection");
        }
    }
}

StepOutcome CvodeSolver::Impl::advance(double t_stop, double& t, Vector& y, std::vector<int>& roots_found) {
    m_last_message.clear();
    sunrealtype t_internal = 0;
    check(CVodeGetCurrentTime(m_mem.get(), &t_internal), "CVodeGetCurrentTime");
    // After a root CVODE's internal time lies ahead of m_t. A t_stop inside
    // that step is answered by interpolation without a new step, and CVODE
    // refuses a stop time behind its internal time, so none is set then.
    if (t_stop > t_internal) check(CVodeSetStopTime(m_mem.get(), t_stop), "CVodeSetStopTime");
    sunrealtype t_reached = m_t;
    const int flag = CVode(m_mem.get(), t_stop, m_y.get(), &t_reached, CV_NORMAL);
    m_counters_stale = false;
    m_t = t_reached;
    if (flag < 0) {
        if (m_callback_error) std::rethrow_exception(std::exchange(m_callback_error, nullptr));
        check(flag, "CVode");
    }
    y = view(m_y.get(), m_system.size);
    if (flag == CV_ROOT_RETURN) {
        check(CVodeGetRootInfo(m_mem.get(), roots_found.data()), "CVodeGetRootInfo");
        t = m_t;
        return StepOutcome::root_found;
    }
    m_t = t_stop;  // CV_TSTOP_RETURN and an interpolated CV_SUCCESS both return y(t_stop)
    t = m_t;
    return StepOutcome::reached_stop;
}

void CvodeSolver::Impl::reset(double t, ConstVectorView y) {
    if (y.size() != m_system.size || !y.allFinite())
        throw std::invalid_argument("cvode: reset state must be finite with one value per component");
    if (!m_counters_stale) m_base = sum(m_base, counters());
    m_counters_stale = true;
    m_t = t;
    view(m_y.get(), m_system.size) = y;
    check(CVodeReInit(m_mem.get(), t, m_y.get()), "CVodeReInit");
}

SolverStats CvodeSolver::Impl::counters() const {
    void* mem = m_mem.get();
    long steps = 0, rhs = 0, rhs_ls = 0, jac = 0, roots = 0, error_fails = 0, convergence_fails = 0;
    check(CVodeGetNumSteps(mem, &steps), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(mem, &rhs), "CVodeGetNumRhsEvals");
    check_ls(CVodeGetNumLinRhsEvals(mem, &rhs_ls), "CVodeGetNumLinRhsEvals");
    check_ls(CVodeGetNumJacEvals(mem, &jac), "CVodeGetNumJacEvals");
    if (m_system.root_count > 0) check(CVodeGetNumGEvals(mem, &roots), "CVodeGetNumGEvals");
    check(CVodeGetNumErrTestFails(mem, &error_fails), "CVodeGetNumErrTestFails");
    check(CVodeGetNumNonlinSolvConvFails(mem, &convergence_fails), "CVodeGetNumNonlinSolvConvFails");
    return {steps, rhs + rhs_ls, jac, roots, error_fails + convergence_fails};
}

int CvodeSolver::Impl::rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
    auto& self = *static_cast<Impl*>(user_data);
    try {
        const Eigen::Map<Vector> y_view = view(y, self.m_system.size);
        Eigen::Map<Vector> dydt = view(ydot, self.m_system.size);
        self.m_system.rhs(t, y_view, dydt);
        // A non-finite derivative is recoverable (> 0): CVODE retries with a
        // smaller step and fails with CV_REPTD_RHSFUNC_ERR if it persists.
        return dydt.allFinite() ? 0 : 1;
    } catch (...) {
        self.m_callback_error = std::current_exception();
        return -1;
    }
}

int CvodeSolver::Impl::jacobian_callback(sunrealtype t, N_Vector y, N_Vector, SUNMatrix jac, void* user_data, N_Vector,
                                         N_Vector, N_Vector) noexcept {
    auto& self = *static_cast<Impl*>(user_data);
    try {
        const int n = self.m_system.size;
        // SUNDenseMatrix stores columns contiguously, as Eigen's default does.
        Eigen::Map<Matrix> jac_view(SUNDenseMatrix_Data(jac), n, n);
        jac_view.setZero();  // the system need only write its nonzero entries
        self.m_system.jacobian(t, view(y, n), jac_view);
        return jac_view.allFinite() ? 0 : 1;
    } catch (...) {
        self.m_callback_error = std::current_exception();
        return -1;
    }
}

int CvodeSolver::Impl::root_callback(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) noexcept {
    auto& self = *static_cast<Impl*>(user_data);
    try {
        Eigen::Map<Vector> g(gout, self.m_system.root_count);
        self.m_system.roots(t, view(y, self.m_system.size), g);
        return 0;
    } catch (...) {
        self.m_callback_error = std::current_exception();
        return -1;
    }
}

void CvodeSolver::Impl::message_callback(int, const char*, const char* function, char* msg, void* user_data) noexcept {
    auto& self = *static_cast<Impl*>(user_data);
    try {
        self.m_last_message = std::string(function ? function : "") + ": " + (msg ? msg : "");
    } catch (...) {
        // Out of memory while keeping a message: the flag still reaches check().
    }
}

CvodeSolver::CvodeSolver(const OdeSystem& system, const SolverOptions& options, double t0, ConstVectorView y0)
    : OdeSolver(SolverKind::cvode) {
    check_solver_inputs(SolverKind::cvode, system, options, y0);
    m_impl = std::make_unique<Impl>(system, options, t0, y0);
}

CvodeSolver::~CvodeSolver() = default;
CvodeSolver::CvodeSolver(CvodeSolver&&) noexcept = default;
CvodeSolver& CvodeSolver::operator=(CvodeSolver&&) noexcept = default;

void CvodeSolver::reset(double t, ConstVectorView y) { m_impl->reset(t, y); }

StepOutcome CvodeSolver::advance(double t_stop, double& t, Vector& y, std::vector<int>& roots_found) {
    Impl& impl = *m_impl;
    check_forward(SolverKind::cvode, impl.m_t, t_stop);
    roots_found.assign(static_cast<std::size_t>(impl.m_system.root_count), 0);
    if (within_roundoff(impl.m_t, t_stop)) {
        impl.m_t = t_stop;
        t = t_stop;
        y = view(impl.m_y.get(), impl.m_system.size);
        return StepOutcome::reached_stop;
    }
    return impl.advance(t_stop, t, y, roots_found);
}

SolverStats CvodeSolver::stats() const {
    return m_impl->m_counters_stale ? m_impl->m_base : sum(m_impl->m_base, m_impl->counters());
}

}  // namespace fjord::glacier
