// Tier 2: the three ODE solvers on problems with known answers (ARCHITECTURE
// rule 13: "CVODE vs odeint", "event time on a ramp"), their contract (hard
// stops, roots, reset, errors), and the classic stiff problems against the
// reference states published with the Test Set for IVP Solvers.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fjord/error.hpp"
#include "glacier/ode.hpp"
#include "bench/stiff_problems.hpp"

using namespace fjord::glacier;
using namespace fjord::bench;  // the classic stiff problems

namespace {

const std::vector<SolverKind> all_kinds = {SolverKind::cvode, SolverKind::rosenbrock4, SolverKind::dopri5};

SolverOptions options_for(int size, double rtol, double atol) {
    SolverOptions o;
    o.rtol = rtol;
    o.atol = Vector::Constant(size, atol);
    return o;
}

Vector vec(std::initializer_list<double> v) {
    Vector out(static_cast<Eigen::Index>(v.size()));
    Eigen::Index i = 0;
    for (double x : v) out(i++) = x;
    return out;
}

// y' = -k .* y: y = y0 .* exp(-k t).
OdeSystem decay(const Vector& rates) {
    OdeSystem s;
    s.size = static_cast<int>(rates.size());
    s.rhs = [rates](double, ConstVectorView y, VectorView f) { f = -rates.cwiseProduct(y); };
    s.jacobian = [rates](double, ConstVectorView, MatrixView j) { j.diagonal() = -rates; };
    return s;
}

// y1' = y2, y2' = -y1: from (1, 0), y = (cos t, -sin t).
OdeSystem oscillator() {
    OdeSystem s;
    s.size = 2;
    s.rhs = [](double, ConstVectorView y, VectorView f) {
        f(0) = y(1);
        f(1) = -y(0);
    };
    s.jacobian = [](double, ConstVectorView, MatrixView j) {
        j(0, 1) = 1;
        j(1, 0) = -1;
    };
    return s;
}

// One advance from t0 to t_end that must not stop at a root.
Vector solve(SolverKind kind, const OdeSystem& system, const SolverOptions& options, const Vector& y0, double t_end,
             SolverStats* stats = nullptr) {
    auto solver = make_solver(kind, system, options, 0.0, y0);
    double t = 0;
    Vector y;
    std::vector<int> roots;
    REQUIRE(solver->advance(t_end, t, y, roots) == StepOutcome::reached_stop);
    REQUIRE(t == t_end);
    if (stats) *stats = solver->stats();
    return y;
}

// max_i |y_i - ref_i| / max(|ref_i|, scale_i): relative where a component is
// large, absolute below its scale (the measure of coupling/odebench.hpp).
// A loop, not Eigen's maxCoeff, whose AVX-512 code trips a false
// -Wmaybe-uninitialized in GCC 12 with -march=native.
double mixed_error(const Vector& y, const Vector& ref, const Vector& scale) {
    double worst = 0;
    for (Eigen::Index i = 0; i < y.size(); ++i)
        worst = std::max(worst, std::abs(y(i) - ref(i)) / std::max(std::abs(ref(i)), scale(i)));
    return worst;
}

}  // namespace

TEST_CASE("each solver matches the exact solution of linear decay", "[glacier][solver]") {
    const Vector rates = vec({1, 3});
    const Vector y0 = vec({1, 2});
    const Vector exact = vec({std::exp(-2.0), 2 * std::exp(-6.0)});
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        const Vector y = solve(kind, decay(rates), options_for(2, 1e-9, 1e-12), y0, 2.0);
        CHECK(mixed_error(y, exact, Vector::Constant(2, 1e-12)) < 1e-6);
    }
    SECTION("rosenbrock4 with a difference Jacobian, asked for or for want of one") {
        SolverOptions o = options_for(2, 1e-9, 1e-12);
        o.analytic_jacobian = false;
        CHECK(mixed_error(solve(SolverKind::rosenbrock4, decay(rates), o, y0, 2.0), exact, Vector::Constant(2, 1e-12)) <
              1e-6);
        OdeSystem no_jacobian = decay(rates);
        no_jacobian.jacobian = nullptr;
        CHECK(mixed_error(solve(SolverKind::rosenbrock4, no_jacobian, options_for(2, 1e-9, 1e-12), y0, 2.0), exact,
                          Vector::Constant(2, 1e-12)) < 1e-6);
    }
}

TEST_CASE("each solver matches the exact solution of the harmonic oscillator", "[glacier][solver]") {
    const double t_end = 10;
    const Vector exact = vec({std::cos(t_end), -std::sin(t_end)});
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        const Vector y = solve(kind, oscillator(), options_for(2, 1e-10, 1e-12), vec({1, 0}), t_end);
        CHECK(mixed_error(y, exact, Vector::Ones(2)) < 1e-6);  // absolute: |y| <= 1
    }
}

// A right-hand side that depends on t: rosenbrock4 needs dF/dt, and odeint
// 1.74's coefficient d4 has the wrong sign (glacier/odeint_solver.cpp). With
// it this took 45 000 steps at rtol 1e-10 and missed by 2e-7; fixed, ~460.
TEST_CASE("each solver matches the exact solution of a time-forced problem", "[glacier][solver]") {
    OdeSystem s;
    s.size = 1;
    // y' = -(y - cos t) - sin t, y(0) = 1: y = cos t.
    s.rhs = [](double t, ConstVectorView y, VectorView f) { f(0) = -(y(0) - std::cos(t)) - std::sin(t); };
    s.jacobian = [](double, ConstVectorView, MatrixView j) { j(0, 0) = -1; };
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        SolverStats stats;
        const Vector y = solve(kind, s, options_for(1, 1e-10, 1e-13), vec({1}), 3.0, &stats);
        CHECK(std::abs(y(0) - std::cos(3.0)) < 1e-8);
        CHECK(stats.steps < 2000);
    }
}

TEST_CASE("each solver locates the root of exp(-t) - 1/2 at ln 2", "[glacier][solver]") {
    OdeSystem s = decay(vec({1}));
    s.root_count = 1;
    s.roots = [](double, ConstVectorView y, VectorView g) { g(0) = y(0) - 0.5; };
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        auto solver = make_solver(kind, s, options_for(1, 1e-10, 1e-12), 0.0, vec({1}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        REQUIRE(solver->advance(2.0, t, y, roots) == StepOutcome::root_found);
        CHECK(std::abs(t - std::log(2.0)) / std::log(2.0) < 1e-8);
        CHECK(std::abs(y(0) - 0.5) < 1e-8);
        CHECK(roots == std::vector<int>{-1});
        // A stop just past the root lies inside the step CVODE took beyond it.
        const double t_near = t + 1e-3;
        REQUIRE(solver->advance(t_near, t, y, roots) == StepOutcome::reached_stop);
        CHECK(t == t_near);
        CHECK(y(0) == Approx(std::exp(-t_near)).epsilon(1e-8));
        // The root just returned does not fire again.
        REQUIRE(solver->advance(2.0, t, y, roots) == StepOutcome::reached_stop);
        CHECK(t == 2.0);
        CHECK(roots == std::vector<int>{0});
        CHECK(std::abs(y(0) - std::exp(-2.0)) < 1e-8);
        CHECK(solver->stats().root_evals > 0);
    }
}

TEST_CASE("root directions select upward or downward crossings", "[glacier][solver]") {
    const double pi = std::acos(-1.0);
    // g = y1 = cos t crosses downward at pi/2 and upward at 3 pi/2.
    const auto first_root = [&](SolverKind kind, int direction) {
        OdeSystem s = oscillator();
        s.root_count = 1;
        s.roots = [](double, ConstVectorView y, VectorView g) { g(0) = y(0); };
        s.root_directions = {direction};
        auto solver = make_solver(kind, s, options_for(2, 1e-10, 1e-12), 0.0, vec({1, 0}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        REQUIRE(solver->advance(6.0, t, y, roots) == StepOutcome::root_found);
        return std::make_pair(t, roots.at(0));
    };
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        const auto up = first_root(kind, +1);
        CHECK(up.first == Approx(1.5 * pi).epsilon(1e-8));
        CHECK(up.second == +1);
        const auto down = first_root(kind, -1);
        CHECK(down.first == Approx(0.5 * pi).epsilon(1e-8));
        CHECK(down.second == -1);
        const auto both = first_root(kind, 0);
        CHECK(both.first == Approx(0.5 * pi).epsilon(1e-8));
    }
}

TEST_CASE("several root functions fire in time order, equal ones together", "[glacier][solver]") {
    const double pi = std::acos(-1.0);
    OdeSystem s = oscillator();
    s.root_count = 3;
    // y1 = cos t falls through 0 at pi/2; y2 + 0.9 = 0.9 - sin t at asin(0.9) first.
    s.roots = [](double, ConstVectorView y, VectorView g) {
        g(0) = y(0);
        g(1) = y(1) + 0.9;
        g(2) = y(0);
    };
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        auto solver = make_solver(kind, s, options_for(2, 1e-10, 1e-12), 0.0, vec({1, 0}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        REQUIRE(solver->advance(3.0, t, y, roots) == StepOutcome::root_found);
        CHECK(t == Approx(std::asin(0.9)).epsilon(1e-8));
        CHECK(roots == std::vector<int>{0, -1, 0});
        REQUIRE(solver->advance(3.0, t, y, roots) == StepOutcome::root_found);
        CHECK(t == Approx(0.5 * pi).epsilon(1e-8));
        CHECK(roots == std::vector<int>{-1, 0, -1});
        REQUIRE(solver->advance(3.0, t, y, roots) == StepOutcome::root_found);
        CHECK(t == Approx(pi - std::asin(0.9)).epsilon(1e-8));
        CHECK(roots == std::vector<int>{0, +1, 0});
        CHECK(solver->advance(3.0, t, y, roots) == StepOutcome::reached_stop);
    }
}

TEST_CASE("a root function zero at the start does not fire there", "[glacier][solver]") {
    OdeSystem s = decay(vec({1}));
    s.root_count = 1;
    s.roots = [](double, ConstVectorView y, VectorView g) { g(0) = y(0) - 1; };
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        auto solver = make_solver(kind, s, options_for(1, 1e-8, 1e-10), 0.0, vec({1}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        CHECK(solver->advance(1.0, t, y, roots) == StepOutcome::reached_stop);
    }
}

TEST_CASE("reset after a jump continues from the new state", "[glacier][solver]") {
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        auto solver = make_solver(kind, decay(vec({1})), options_for(1, 1e-9, 1e-12), 0.0, vec({1}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        solver->advance(1.0, t, y, roots);
        const SolverStats before = solver->stats();
        solver->reset(1.0, 2 * y);
        const SolverStats after_reset = solver->stats();
        CHECK(after_reset.steps == before.steps);
        CHECK(after_reset.rhs_evals >= before.rhs_evals);
        REQUIRE(solver->advance(2.0, t, y, roots) == StepOutcome::reached_stop);
        CHECK(y(0) == Approx(2 * std::exp(-2.0)).epsilon(1e-7));
        CHECK(solver->stats().steps > before.steps);  // statistics keep accumulating
    }
}

TEST_CASE("advance stops exactly at t_stop and never evaluates past it", "[glacier][solver]") {
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        double latest = -1;  // the latest time any function of the system was evaluated at
        OdeSystem s = oscillator();
        const auto rhs = s.rhs;
        s.rhs = [&latest, rhs](double t, ConstVectorView y, VectorView f) {
            latest = std::max(latest, t);
            rhs(t, y, f);
        };
        s.root_count = 1;
        s.roots = [&latest](double t, ConstVectorView y, VectorView g) {
            latest = std::max(latest, t);
            g(0) = y(0) - 2;  // never zero
        };
        auto solver = make_solver(kind, s, options_for(2, 1e-6, 1e-9), 0.0, vec({1, 0}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        for (double t_stop : {0.1, 0.35, 0.35, 1.0, 3.7, 10.0}) {
            REQUIRE(solver->advance(t_stop, t, y, roots) == StepOutcome::reached_stop);
            CHECK(t == t_stop);
            CHECK(latest <= t_stop);
        }
        CHECK(y(0) == Approx(std::cos(10.0)).margin(1e-4));
        CHECK_THROWS_AS(solver->advance(5.0, t, y, roots), fjord::NumericalError);
    }
}

TEST_CASE("max_step_s bounds the internal step", "[glacier][solver]") {
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        SolverOptions o = options_for(1, 1e-4, 1e-6);
        o.max_step_s = 0.01;
        SolverStats stats;
        solve(kind, decay(vec({1})), o, vec({1}), 1.0, &stats);
        CHECK(stats.steps >= 100);
    }
}

TEST_CASE("a throwing system function reaches the caller as its own exception", "[glacier][solver]") {
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        OdeSystem s = decay(vec({1}));
        s.rhs = [](double t, ConstVectorView y, VectorView f) {
            if (t > 0.5) throw std::domain_error("rhs past 0.5");
            f = -y;
        };
        auto solver = make_solver(kind, s, options_for(1, 1e-6, 1e-9), 0.0, vec({1}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        CHECK_THROWS_WITH(solver->advance(1.0, t, y, roots), "rhs past 0.5");

        OdeSystem r = decay(vec({1}));
        r.root_count = 1;
        r.roots = [](double, ConstVectorView, VectorView) { throw std::domain_error("root function"); };
        auto with_roots = make_solver(kind, r, options_for(1, 1e-6, 1e-9), 0.0, vec({1}));
        CHECK_THROWS_AS(with_roots->advance(1.0, t, y, roots), std::domain_error);
    }
}

TEST_CASE("a non-finite right-hand side becomes a NumericalError", "[glacier][solver]") {
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        OdeSystem s = decay(vec({1}));
        s.rhs = [](double t, ConstVectorView y, VectorView f) { f(0) = t > 0.5 ? std::nan("") : -y(0); };
        SolverOptions o = options_for(1, 1e-6, 1e-9);
        o.max_steps = 2000;
        auto solver = make_solver(kind, s, o, 0.0, vec({1}));
        double t = 0;
        Vector y;
        std::vector<int> roots;
        CHECK_THROWS_AS(solver->advance(1.0, t, y, roots), fjord::NumericalError);
    }
}

TEST_CASE("unusable systems and options are rejected at construction", "[glacier][solver]") {
    for (SolverKind kind : all_kinds) {
        INFO(solver_name(kind));
        CHECK_THROWS_AS(make_solver(kind, decay(vec({1, 2})), options_for(1, 1e-6, 1e-9), 0.0, vec({1, 1})),
                        std::invalid_argument);
        CHECK_THROWS_AS(make_solver(kind, decay(vec({1})), options_for(1, 1e-6, 0.0), 0.0, vec({1})),
                        std::invalid_argument);
    }
}

TEST_CASE("CVODE with the analytic and the difference-quotient Jacobian agree", "[glacier][solver]") {
    for (const StiffProblem& p : {hires(), van_der_pol()}) {
        INFO(p.name);
        SolverOptions o;
        o.rtol = 1e-8;
        o.atol = stiff_atol(p, o.rtol);
        SolverStats analytic_stats, difference_stats;
        const Vector analytic = solve(SolverKind::cvode, p.system, o, p.y0, p.t_end, &analytic_stats);
        o.analytic_jacobian = false;
        const Vector difference = solve(SolverKind::cvode, p.system, o, p.y0, p.t_end, &difference_stats);
        CHECK(mixed_error(difference, analytic, p.atol_scale) < 1e-5);
        CHECK(mixed_error(difference, p.reference, p.atol_scale) < 1e-5);
        CHECK(analytic_stats.jac_evals > 0);
        CHECK(difference_stats.jac_evals > 0);
        // Each difference-quotient Jacobian costs size right-hand sides.
        CHECK(difference_stats.rhs_evals - analytic_stats.rhs_evals > difference_stats.jac_evals);
    }
}

// Bounds: the mixed error (relative to each component, absolute below its
// atol scale, glacier/stiff_problems.hpp) measured at rtol 1e-8 with CVODE
// 6.4 (Robertson 5e-8, Van der Pol 7e-7, HIRES 4e-7, Oregonator 7e-7),
// times about 10.
TEST_CASE("CVODE reproduces the published reference states of the stiff test problems", "[glacier][solver]") {
    const std::vector<std::pair<StiffProblem, double>> cases = {
        {robertson(), 5e-7}, {van_der_pol(), 7e-6}, {hires(), 4e-6}, {oregonator(), 7e-6}};
    for (const auto& [p, bound] : cases) {
        INFO(p.name);
        REQUIRE(p.reference.size() == p.system.size);
        SolverOptions o;
        o.rtol = 1e-8;
        o.atol = stiff_atol(p, o.rtol);
        const Vector y = solve(SolverKind::cvode, p.system, o, p.y0, p.t_end);
        CHECK(mixed_error(y, p.reference, p.atol_scale) < bound);
    }
}

// Measured at rtol 1e-8: HIRES 1e-10, Robertson 5e-10 (rosenbrock4 is more
// accurate than CVODE at equal rtol); bound 1e-8.
TEST_CASE("rosenbrock4 reproduces the published reference states of HIRES and Robertson", "[glacier][solver]") {
    for (const StiffProblem& p : {hires(), robertson()}) {
        INFO(p.name);
        SolverOptions o;
        o.rtol = 1e-8;
        o.atol = stiff_atol(p, o.rtol);
        const Vector y = solve(SolverKind::rosenbrock4, p.system, o, p.y0, p.t_end);
        CHECK(mixed_error(y, p.reference, p.atol_scale) < 1e-8);
    }
}
