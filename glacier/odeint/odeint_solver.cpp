// Boost.Odeint (1.74) behind OdeSolver. What odeint does not do, and what this
// file does instead:
//  - Vector atol: odeint's error tests take one scalar atol. The steppers
//    integrate the scaled state z_i = y_i / s_i with s_i = atol_i / a,
//    a = max_i atol_i; the scalar test |err(z_i)| <= a + rtol |z_i| is then
//    exactly |err(y_i)| <= atol_i + rtol |y_i|. The norms still differ:
//    odeint's rosenbrock4 uses an RMS norm, its dopri5 a max norm, CVODE a WRMS
//    norm, so one rtol is not quite one accuracy across the three.
//  - dopri5's default error checker adds a |dy/dt| dt term to the weight; it
//    is built with that term off so that atol and rtol mean what they mean
//    for CVODE.
//  - Hard stop: dense-output steppers pick their own steps and would step past
//    t_stop. Before a step that would end within 1 % of t_stop (or beyond)
//    the stepper is re-initialised at its current point with dt = t_stop - t,
//    so the step ends on t_stop and no right-hand side is evaluated past it
//    (a stage time that rounds one ulp past t_stop is evaluated at t_stop).
//    A rejected step is retried shorter and the next one is clamped again.
//  - Max step: odeint's own max_dt, which both controllers have in 1.74.
//  - Roots: after each step the root functions are evaluated at its end; a
//    sign change in an allowed direction is located by bisection on the dense
//    output to 100 eps (|t| + |h|) (CVODE's root tolerance), and the stepper
//    is re-initialised at the root, so the next step starts from the
//    dense-output state (accurate to about the tolerance). A reported root's
//    sign is then taken from its right side, so it does not fire again; a
//    root function exactly zero at a (re)start is inactive until it leaves
//    zero, as in CVODE. Two crossings of one function inside one step cancel
//    unless a bisection point happens to separate them (CVODE misses them too).
//  - rosenbrock4 needs dF/dt, which OdeSystem does not give: a forward
//    difference in t (backward where the forward point would pass the stop).
//  - Failed steps: the dense output retries rejected steps inside do_step;
//    they are counted from what each attempt evaluates (rosenbrock4: one
//    Jacobian, dopri5: six right-hand sides).
//  - odeint gives up after 500 consecutive rejections (step_adjustment_error);
//    that becomes a NumericalError. An exception from the system's own
//    functions passes through unchanged; reset() before using the solver again.
#include "glacier/odeint/odeint_solver.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "fjord/error.hpp"
#include "glacier/ode_checks.hpp"

namespace fjord::glacier {
namespace {

namespace odeint = boost::numeric::odeint;
using State = boost::numeric::ublas::vector<double>;
using OdeintMatrix = boost::numeric::ublas::matrix<double>;

Eigen::Map<const Vector> view(const State& x) { return {&x[0], static_cast<Eigen::Index>(x.size())}; }
Eigen::Map<Vector> view(State& x) { return {&x[0], static_cast<Eigen::Index>(x.size())}; }

int sign_of(double v) { return (v > 0) - (v < 0); }

// Plain loops, not Eigen's reductions (maxCoeff, allFinite, mean): with
// -march=native their AVX-512 code trips a false -Wmaybe-uninitialized in
// GCC 12 when inlined here.
double largest(const Vector& v) { return *std::max_element(v.data(), v.data() + v.size()); }
bool all_finite(ConstVectorView v) {
    return std::all_of(v.data(), v.data() + v.size(), [](double x) { return std::isfinite(x); });
}
// sqrt(mean((x_i / w_i)^2)), the weighted RMS norm.
double rms_norm(const State& x, const State& w) {
    double sum = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sum += (x[i] / w[i]) * (x[i] / w[i]);
    return std::sqrt(sum / static_cast<double>(x.size()));
}

// The system in the scaled variables z = y ./ s, with the evaluation counters.
class ScaledSystem {
public:
    ScaledSystem(const OdeSystem& system, const SolverOptions& options)
        : m_system(system),
          m_atol(largest(options.atol)),
          m_scale(options.atol / m_atol),
          m_difference_floor(options.atol / std::max(options.rtol, std::numeric_limits<double>::epsilon())),
          m_analytic(options.analytic_jacobian && static_cast<bool>(system.jacobian)),
          m_y(system.size),
          m_work(system.size),
          m_cache_y(system.size),
          m_cache_f(system.size),
          m_jac(system.size, system.size) {}

    void rhs(const State& z, State& dzdt, double t) {
        t = std::min(t, m_t_stop);
        m_cache_y = m_scale.cwiseProduct(view(z));
        evaluate(t, m_cache_y, m_cache_f);
        m_cache_t = t;
        view(dzdt) = m_cache_f.cwiseQuotient(m_scale);
    }

    void jacobian(const State& z, OdeintMatrix& jac, double t, State& dfdt);

    void roots(double t, const State& z, Vector& g) {
        ++m_counters.root_evals;
        m_y = m_scale.cwiseProduct(view(z));
        m_system.roots(t, m_y, g);
    }

    State to_z(ConstVectorView y) const {
        State z(m_scale.size());
        view(z) = y.cwiseQuotient(m_scale);
        return z;
    }
    Vector to_y(const State& z) const { return m_scale.cwiseProduct(view(z)); }

    double scalar_atol() const { return m_atol; }
    const OdeSystem& system() const { return m_system; }
    // Right-hand sides are never evaluated past this time.
    void set_stop(double t_stop) { m_t_stop = t_stop; }
    SolverStats& counters() { return m_counters; }
    const SolverStats& counters() const { return m_counters; }

private:
    void evaluate(double t, const Vector& y, Vector& f) {
        ++m_counters.rhs_evals;
        m_system.rhs(t, y, f);
    }
    void difference_jacobian(double t);

    OdeSystem m_system;
    double m_atol;              // the scalar atol odeint sees
    Vector m_scale;             // s = atol / m_atol
    Vector m_difference_floor;  // |y_i| below atol_i / rtol: atol dominates the weight
    bool m_analytic;
    double m_t_stop = std::numeric_limits<double>::infinity();
    SolverStats m_counters;
    Vector m_y, m_work;  // work buffers in y-space
    double m_cache_t = std::numeric_limits<double>::quiet_NaN();
    Vector m_cache_y, m_cache_f;  // the last rhs evaluation: rosenbrock4 asks for f, then J, at one point
    Matrix m_jac;                 // dF/dy in y-space
};

void ScaledSystem::jacobian(const State& z, OdeintMatrix& jac, double t, State& dfdt) {
    ++m_counters.jac_evals;
    t = std::min(t, m_t_stop);
    m_y = m_scale.cwiseProduct(view(z));
    if (!(t == m_cache_t && m_y == m_cache_y)) {
        m_cache_y = m_y;
        evaluate(t, m_cache_y, m_cache_f);
        m_cache_t = t;
    }
    if (m_analytic) {
        m_jac.setZero();  // the system need only write its nonzero entries
        m_system.jacobian(t, m_y, m_jac);
    } else {
        difference_jacobian(t);
    }
    const Eigen::Index n = m_scale.size();
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j) jac(i, j) = m_jac(i, j) * m_scale(j) / m_scale(i);
    const double dt = std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t));
    const double t_other = t + dt <= m_t_stop ? t + dt : t - dt;
    evaluate(t_other, m_y, m_work);
    view(dfdt) = (m_work - m_cache_f).cwiseQuotient(m_scale) / (t_other - t);
}

// Forward differences around (t, m_y) with f(t, m_y) in m_cache_f. The step is
// sqrt(eps) relative to |y_j|, or to the size below which atol dominates.
void ScaledSystem::difference_jacobian(double t) {
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (Eigen::Index j = 0; j < m_y.size(); ++j) {
        const double y_j = m_y(j);
        m_y(j) = y_j + root_eps * std::max(std::abs(y_j), m_difference_floor(j));
        const double h = m_y(j) - y_j;  // the step actually represented
        evaluate(t, m_y, m_work);
        m_jac.col(j) = (m_work - m_cache_f) / h;
        m_y(j) = y_j;
    }
}

struct Deriv {
    ScaledSystem* system;
    void operator()(const State& z, State& dzdt, double t) const { system->rhs(z, dzdt, t); }
};
struct Jacobi {
    ScaledSystem* system;
    void operator()(const State& z, OdeintMatrix& jac, double t, State& dfdt) const {
        system->jacobian(z, jac, t, dfdt);
    }
};

// odeint 1.74's Rosenbrock coefficients are those of Hairer & Wanner's RODAS
// (rodas.f, "Solving ODEs II" IV.7) with the sign of d4 flipped: RODAS has
// d4 = -0.0362, odeint +0.0362. d_i weighs dF/dt in stage i, so autonomous
// problems never notice, while a time-dependent right-hand side drops to
// first order (steps x10 per rtol / 100, tests/glacier/test_solvers.cpp).
// Hiding d4 here restores the published method.
struct RodasCoefficients : odeint::default_rosenbrock_coefficients<double> {
    const double d4 = -0.3620000000000023e-01;
};

struct Rosenbrock4 {
    using Stepper = odeint::rosenbrock4<double, RodasCoefficients>;
    using Dense = odeint::rosenbrock4_dense_output<odeint::rosenbrock4_controller<Stepper>>;
    static constexpr SolverKind kind = SolverKind::rosenbrock4;
    static Dense make(double atol, double rtol, double max_dt) {
        return odeint::make_dense_output(atol, rtol, max_dt, Stepper());
    }
    static std::pair<Deriv, Jacobi> system(ScaledSystem& s) { return {Deriv{&s}, Jacobi{&s}}; }
    // Each attempt evaluates the Jacobian once.
    static long attempts(const SolverStats& before, const SolverStats& after, bool) {
        return after.jac_evals - before.jac_evals;
    }
};

struct Dopri5 {
    using Stepper =
        odeint::runge_kutta_dopri5<State, double, State, double, odeint::range_algebra, odeint::default_operations>;
    using Controlled = odeint::controlled_runge_kutta<Stepper>;
    using Dense = odeint::dense_output_runge_kutta<Controlled>;
    static constexpr SolverKind kind = SolverKind::dopri5;
    static Dense make(double atol, double rtol, double max_dt) {
        // a_x = 1, a_dxdt = 0: the weight is atol + rtol |y|, as in CVODE.
        return Dense(
            Controlled(Controlled::error_checker_type(atol, rtol, 1.0, 0.0), Controlled::step_adjuster_type(max_dt)));
    }
    static Deriv system(ScaledSystem& s) { return Deriv{&s}; }
    // Each attempt evaluates six stages (first-same-as-last); a freshly
    // initialised stepper first evaluates f at its start once.
    static long attempts(const SolverStats& before, const SolverStats& after, bool fresh_derivative) {
        return (after.rhs_evals - before.rhs_evals - (fresh_derivative ? 1 : 0)) / 6;
    }
};

template <class Method>
class OdeintSolver final : public OdeSolver {
public:
    OdeintSolver(const OdeSystem& system, const SolverOptions& options, double t0, ConstVectorView y0)
        : OdeSolver(Method::kind), m_system(system, options), m_options(options), m_g(system.root_count) {
        reset(t0, y0);
    }

    void reset(double t, ConstVectorView y) override;
    StepOutcome advance(double t_stop, double& t, Vector& y, std::vector<int>& roots_found) override;
    SolverStats stats() const override { return m_system.counters(); }

private:
    void start();
    double first_step(double t, const State& z);
    void restart(double t, const State& z, double dt);
    void take_step(double t_stop);
    bool find_root(std::vector<int>& roots_found);
    std::vector<int> crossings(const Vector& g) const;
    StepOutcome finish(StepOutcome outcome, double& t, Vector& y) const {
        t = m_t;
        y = m_system.to_y(m_z);
        return outcome;
    }
    std::string failure(const std::string& what) const {
        return solver_failure(kind(), m_started ? m_stepper->current_time() : m_t, what);
    }

    ScaledSystem m_system;
    SolverOptions m_options;
    // optional: odeint's rosenbrock4 cannot be assigned (const coefficient
    // members), so start() re-creates it in place after each reset().
    std::optional<typename Method::Dense> m_stepper;
    double m_t = 0;  // where the caller is; the stepper's current point between calls
    State m_z;       // the scaled state there
    // Sign of each root function just right of the stepper's current point; 0: inactive.
    std::vector<int> m_sign;
    bool m_started = false;           // start() has run since the last reset()
    bool m_fresh_derivative = false;  // dopri5 evaluates f once after a (re)initialisation
    Vector m_g;                       // root values, work buffer
};

template <class Method>
void OdeintSolver<Method>::reset(double t, ConstVectorView y) {
    if (y.size() != m_system.system().size || !all_finite(y))
        throw std::invalid_argument(std::string(solver_name(kind())) +
                                    ": reset state must be finite with one value per component");
    m_t = t;
    m_z = m_system.to_z(y);
    m_started = false;
}

// The first evaluations wait for advance(), as CVODE's do, so that an
// exception from the system's functions comes from advance(), not from the
// constructor or reset().
template <class Method>
void OdeintSolver<Method>::start() {
    // A new stepper object: the controllers keep step-size history of their own.
    const double max_dt = std::isfinite(m_options.max_step_s) ? m_options.max_step_s : 0.0;  // 0: no limit
    m_stepper.emplace(Method::make(m_system.scalar_atol(), m_options.rtol, max_dt));
    m_system.set_stop(std::numeric_limits<double>::infinity());
    restart(m_t, m_z, first_step(m_t, m_z));
    m_sign.assign(static_cast<std::size_t>(m_system.system().root_count), 0);
    if (!m_sign.empty()) {
        m_system.roots(m_t, m_z, m_g);
        for (std::size_t i = 0; i < m_sign.size(); ++i) m_sign[i] = sign_of(m_g(static_cast<Eigen::Index>(i)));
    }
    m_started = true;
}

// The first trial step of Hairer, Norsett & Wanner, "Solving ODEs I", II.4
// (the h0 = 0.01 |y0| / |f0| part): the controllers correct it from there.
template <class Method>
double OdeintSolver<Method>::first_step(double t, const State& z) {
    State f(z.size());
    m_system.rhs(z, f, t);
    State weight(z.size());
    for (std::size_t i = 0; i < z.size(); ++i) weight[i] = m_system.scalar_atol() + m_options.rtol * std::abs(z[i]);
    const double d0 = rms_norm(z, weight);
    const double d1 = rms_norm(f, weight);
    const double h = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    if (!(std::isfinite(h) && h > 0))
        throw NumericalError(solver_failure(kind(), t, "the right-hand side is not finite at the start"));
    return std::min(h, m_options.max_step_s);
}

template <class Method>
void OdeintSolver<Method>::restart(double t, const State& z, double dt) {
    const State start = z;  // z may be the stepper's own current state
    m_stepper->initialize(start, t, dt);
    m_fresh_derivative = true;
}

template <class Method>
void OdeintSolver<Method>::take_step(double t_stop) {
    const double t = m_stepper->current_time();
    if (t + 1.01 * m_stepper->current_time_step() >= t_stop) restart(t, m_stepper->current_state(), t_stop - t);
    m_system.set_stop(t_stop);
    const SolverStats before = m_system.counters();
    try {
        m_stepper->do_step(Method::system(m_system));
    } catch (const odeint::odeint_error& e) {
        m_system.counters().failed_steps += Method::attempts(before, m_system.counters(), m_fresh_derivative);
        throw NumericalError(failure(std::string("odeint gave up: ") + e.what()));
    }
    SolverStats& after = m_system.counters();
    ++after.steps;
    after.failed_steps += Method::attempts(before, after, m_fresh_derivative) - 1;
    m_fresh_derivative = false;
    if (!(m_stepper->current_time() > t)) throw NumericalError(failure("step size underflow: t no longer advances"));
    for (double v : m_stepper->current_state())
        if (!std::isfinite(v)) throw NumericalError(failure("the state is no longer finite"));
}

// Per root: the direction (+1 up, -1 down) of a crossing since the stepper's
// current point, if the root's direction filter allows it; else 0.
template <class Method>
std::vector<int> OdeintSolver<Method>::crossings(const Vector& g) const {
    const std::vector<int>& allowed = m_system.system().root_directions;
    std::vector<int> found(m_sign.size(), 0);
    for (std::size_t i = 0; i < m_sign.size(); ++i) {
        const double value = g(static_cast<Eigen::Index>(i));
        const bool crossed = m_sign[i] > 0 ? value <= 0 : (m_sign[i] < 0 && value >= 0);
        const int direction = -m_sign[i];
        if (crossed && (allowed.empty() || allowed[i] == 0 || allowed[i] == direction)) found[i] = direction;
    }
    return found;
}

template <class Method>
bool OdeintSolver<Method>::find_root(std::vector<int>& roots_found) {
    if (m_sign.empty()) return false;
    const auto any = [](const std::vector<int>& v) { return std::any_of(v.begin(), v.end(), [](int d) { return d; }); };
    const double t_lo = m_stepper->previous_time(), t_hi = m_stepper->current_time();
    m_system.roots(t_hi, m_stepper->current_state(), m_g);
    if (!any(crossings(m_g))) {
        for (std::size_t i = 0; i < m_sign.size(); ++i) m_sign[i] = sign_of(m_g(static_cast<Eigen::Index>(i)));
        return false;
    }
    const double tolerance = 100 * std::numeric_limits<double>::epsilon() * (std::abs(t_hi) + (t_hi - t_lo));
    double a = t_lo, b = t_hi;
    Vector g_b = m_g;
    State z_mid(m_z.size());
    while (b - a > tolerance) {
        const double mid = a + 0.5 * (b - a);
        if (mid <= a || mid >= b) break;
        m_stepper->calc_state(mid, z_mid);
        m_system.roots(mid, z_mid, m_g);
        if (any(crossings(m_g))) {
            b = mid;
            g_b = m_g;
        } else {
            a = mid;
        }
    }
    roots_found = crossings(g_b);
    for (std::size_t i = 0; i < m_sign.size(); ++i)
        m_sign[i] = roots_found[i] != 0 ? roots_found[i] : sign_of(g_b(static_cast<Eigen::Index>(i)));
    m_t = b;
    if (b == t_hi) {
        m_z = m_stepper->current_state();
    } else {
        m_stepper->calc_state(b, m_z);
        restart(m_t, m_z, m_stepper->current_time_step());
    }
    return true;
}

template <class Method>
StepOutcome OdeintSolver<Method>::advance(double t_stop, double& t, Vector& y, std::vector<int>& roots_found) {
    check_forward(kind(), m_t, t_stop);
    roots_found.assign(static_cast<std::size_t>(m_system.system().root_count), 0);
    if (within_roundoff(m_t, t_stop)) {
        if (m_started && m_t != t_stop) restart(t_stop, m_z, m_stepper->current_time_step());
        m_t = t_stop;
        return finish(StepOutcome::reached_stop, t, y);
    }
    if (!m_started) start();
    for (long step = 0; !within_roundoff(m_stepper->current_time(), t_stop) && m_stepper->current_time() < t_stop;
         ++step) {
        if (step >= m_options.max_steps)
            throw NumericalError(failure("more than " + std::to_string(m_options.max_steps) +
                                         " steps in one advance (SolverOptions::max_steps)"));
        take_step(t_stop);
        if (find_root(roots_found)) return finish(StepOutcome::root_found, t, y);
    }
    m_z = m_stepper->current_state();
    if (m_stepper->current_time() != t_stop) restart(t_stop, m_z, m_stepper->current_time_step());
    m_t = t_stop;
    return finish(StepOutcome::reached_stop, t, y);
}

}  // namespace

std::unique_ptr<OdeSolver> make_rosenbrock4_solver(const OdeSystem& system, const SolverOptions& options, double t0,
                                                   ConstVectorView y0) {
    check_solver_inputs(SolverKind::rosenbrock4, system, options, y0);
    return std::make_unique<OdeintSolver<Rosenbrock4>>(system, options, t0, y0);
}

std::unique_ptr<OdeSolver> make_dopri5_solver(const OdeSystem& system, const SolverOptions& options, double t0,
                                              ConstVectorView y0) {
    check_solver_inputs(SolverKind::dopri5, system, options, y0);
    return std::make_unique<OdeintSolver<Dopri5>>(system, options, t0, y0);
}

}  // namespace fjord::glacier
