// Right-hand sides and Jacobians transcribed from the Test Set for IVP Solvers
// 2.4 (Mazzia & Magherini, Bari 2008), problem files rober.f, vdpol.f,
// hires.f, orego.f (subroutines feval, jeval, init, solut). Reference final
// states: computed there with RADAU/RADAU5 in quadruple precision
// (uround = 1.01e-19, rtol = atol = 1.1e-18; for OREGO atol = 1.1e-40).
#include "bench/stiff_problems.hpp"

namespace fjord::bench {

using glacier::ConstVectorView;
using glacier::MatrixView;
using glacier::VectorView;
namespace {

const char* const test_set = "Test Set for IVP Solvers 2.4 (Mazzia & Magherini, Bari 2008), solut()";

Vector values(std::initializer_list<double> v) {
    Vector out(static_cast<Eigen::Index>(v.size()));
    Eigen::Index i = 0;
    for (double x : v) out(i++) = x;
    return out;
}

}  // namespace

StiffProblem robertson() {
    StiffProblem p;
    p.name = "robertson";
    p.system.size = 3;
    p.system.rhs = [](double, ConstVectorView y, VectorView f) {
        f(0) = -0.04 * y(0) + 1e4 * y(1) * y(2);
        f(1) = 0.04 * y(0) - 1e4 * y(1) * y(2) - 3e7 * y(1) * y(1);
        f(2) = 3e7 * y(1) * y(1);
    };
    p.system.jacobian = [](double, ConstVectorView y, MatrixView j) {
        j(0, 0) = -0.04;
        j(0, 1) = 1e4 * y(2);
        j(0, 2) = 1e4 * y(1);
        j(1, 0) = 0.04;
        j(1, 1) = -1e4 * y(2) - 6e7 * y(1);
        j(1, 2) = -1e4 * y(1);
        j(2, 1) = 6e7 * y(1);
        j(2, 0) = j(2, 2) = 0;
    };
    p.y0 = values({1, 0, 0});
    p.t_end = 1e11;
    // y2 peaks at 3.6e-5 while y1 + y3 = 1, so y2 gets a floor 1e6 times
    // smaller: atol = rtol * (1e-6, 1e-12, 1e-6).
    p.atol_scale = values({1e-6, 1e-12, 1e-6});
    p.reference = values({0.2083340149701255e-07, 0.8333360770334713e-13, 0.9999999791665050e+00});
    p.reference_source = test_set;
    return p;
}

StiffProblem van_der_pol() {
    constexpr double eps = 1e-6;
    StiffProblem p;
    p.name = "vanderpol";
    p.system.size = 2;
    p.system.rhs = [](double, ConstVectorView y, VectorView f) {
        f(0) = y(1);
        f(1) = ((1 - y(0) * y(0)) * y(1) - y(0)) / eps;
    };
    p.system.jacobian = [](double, ConstVectorView y, MatrixView j) {
        j(0, 0) = 0;
        j(0, 1) = 1;
        j(1, 0) = (-2 * y(0) * y(1) - 1) / eps;
        j(1, 1) = (1 - y(0) * y(0)) / eps;
    };
    p.y0 = values({2, 0});
    p.t_end = 2;
    // Both components are O(1) on the slow manifold: atol = rtol, as in the
    // test set (scalar tolerances) and Hairer & Wanner's VDPOL runs.
    p.atol_scale = values({1, 1});
    p.reference = values({0.1706167732170483e+01, -0.8928097010247975e+00});
    p.reference_source = test_set;
    return p;
}

StiffProblem hires() {
    // Rate constants as named in the test set's hires.f.
    constexpr double k1 = 1.71, k2 = 0.43, k3 = 8.32, k4 = 0.69, k5 = 0.035, k6 = 8.32, k7 = 280, k8 = 0.69, k9 = 0.69,
                     oks = 0.0007;
    StiffProblem p;
    p.name = "hires";
    p.system.size = 8;
    p.system.rhs = [=](double, ConstVectorView y, VectorView f) {
        f(0) = -k1 * y(0) + k2 * y(1) + k6 * y(2) + oks;
        f(1) = k1 * y(0) - (k2 + k3) * y(1);
        f(2) = -(k6 + k1) * y(2) + k2 * y(3) + k5 * y(4);
        f(3) = k3 * y(1) + k1 * y(2) - (k4 + k2) * y(3);
        f(4) = -(k5 + k1) * y(4) + k2 * (y(5) + y(6));
        f(5) = -k7 * y(5) * y(7) + k8 * y(3) + k1 * y(4) - k2 * y(5) + k8 * y(6);
        f(6) = k7 * y(5) * y(7) - (k2 + k8 + k9) * y(6);
        f(7) = -f(6);
    };
    p.system.jacobian = [=](double, ConstVectorView y, MatrixView j) {
        j.setZero();
        j(0, 0) = -k1, j(0, 1) = k2, j(0, 2) = k6;
        j(1, 0) = k1, j(1, 1) = -(k2 + k3);
        j(2, 2) = -(k6 + k1), j(2, 3) = k2, j(2, 4) = k5;
        j(3, 1) = k3, j(3, 2) = k1, j(3, 3) = -(k4 + k2);
        j(4, 4) = -(k5 + k1), j(4, 5) = k2, j(4, 6) = k2;
        j(5, 3) = k8, j(5, 4) = k1, j(5, 5) = -k7 * y(7) - k2, j(5, 6) = k8, j(5, 7) = -k7 * y(5);
        j(6, 5) = k7 * y(7), j(6, 6) = -(k2 + k8 + k9), j(6, 7) = k7 * y(5);
        j(7, 5) = -k7 * y(7), j(7, 6) = k2 + k8 + k9, j(7, 7) = -k7 * y(5);
    };
    p.y0 = values({1, 0, 0, 0, 0, 0, 0, 0.0057});
    p.t_end = 321.8122;
    // Components range over 1e-5..1 and end near 1e-3: atol = 1e-4 rtol
    // keeps the test nearly relative for all but the smallest values.
    p.atol_scale = Vector::Constant(8, 1e-4);
    p.reference = values({0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4, 0.1175651343283149e-2,
                          0.2386356198831331e-2, 0.6238968252742796e-2, 0.2849998395185769e-2, 0.2850001604814231e-2});
    p.reference_source = test_set;
    return p;
}

StiffProblem oregonator() {
    StiffProblem p;
    p.name = "oregonator";
    p.system.size = 3;
    p.system.rhs = [](double, ConstVectorView y, VectorView f) {
        f(0) = 77.27 * (y(1) + y(0) * (1 - 8.375e-6 * y(0) - y(1)));
        f(1) = (y(2) - (1 + y(0)) * y(1)) / 77.27;
        f(2) = 0.161 * (y(0) - y(2));
    };
    p.system.jacobian = [](double, ConstVectorView y, MatrixView j) {
        j(0, 0) = 77.27 * (1 - 2 * 8.375e-6 * y(0) - y(1));
        j(0, 1) = 77.27 * (1 - y(0));
        j(0, 2) = 0;
        j(1, 0) = -y(1) / 77.27;
        j(1, 1) = -(1 + y(0)) / 77.27;
        j(1, 2) = 1 / 77.27;
        j(2, 0) = 0.161;
        j(2, 1) = 0;
        j(2, 2) = -0.161;
    };
    p.y0 = values({1, 2, 3});
    p.t_end = 360;
    // The concentrations stay near or above 1 (y1 up to 1e5, y3 to 3e4):
    // atol = 1e-4 rtol keeps the test relative.
    p.atol_scale = Vector::Constant(3, 1e-4);
    p.reference = values({0.1000814870318523e+01, 0.1228178521549917e+04, 0.1320554942846706e+03});
    p.reference_source = test_set;
    return p;
}

std::vector<StiffProblem> stiff_problems() { return {robertson(), van_der_pol(), hires(), oregonator()}; }

Vector stiff_atol(const StiffProblem& problem, double rtol) { return rtol * problem.atol_scale; }

}  // namespace fjord::bench
