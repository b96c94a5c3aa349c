// The surrogate law's fit to (thickness, force) points (forcing/surrogate_fit.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "fjord/error.hpp"
#include "forcing/surrogate_fit.hpp"

using namespace fjord::forcing;

TEST_CASE("fit_surrogate recovers a law from its own points", "[forcing][surrogate]") {
    const auto law = [](double h) { return 1e5 + 2e6 * std::pow(h, 1.5); };
    std::vector<SurrogatePoint> pts;
    for (double h : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}) pts.push_back({h, law(h)});
    const SurrogateFit fit = fit_surrogate(pts);
    CHECK(fit.law.open_water_force_N_m == Approx(1e5).epsilon(1e-4));
    CHECK(fit.law.sea_ice_force_N_m == Approx(2e6).epsilon(1e-4));
    CHECK(fit.law.exponent == Approx(1.5).epsilon(1e-4));
    CHECK(fit.law.reference_thickness_m == 1.0);
    CHECK(fit.rms_residual_N_m < 1e-4 * fit.mean_force_N_m);
}

TEST_CASE("fit_surrogate keeps both forces non-negative, as the keys require", "[forcing][surrogate]") {
    // A force that falls with the ice: the best law within the keys' range is a constant.
    const SurrogateFit fit = fit_surrogate({{0.0, 3e5}, {1.0, 2e5}, {2.0, 1e5}});
    CHECK(fit.law.sea_ice_force_N_m >= 0.0);
    CHECK(fit.law.open_water_force_N_m >= 0.0);
    CHECK(fit.law.open_water_force_N_m == Approx(2e5));
    CHECK(fit.rms_residual_N_m == Approx(std::sqrt(2e10 / 3)));
}

TEST_CASE("fit_surrogate refuses too few points and a single thickness", "[forcing][surrogate]") {
    CHECK_THROWS_AS(fit_surrogate({{0.0, 1.0}, {1.0, 2.0}}), fjord::InputError);
    CHECK_THROWS_AS(fit_surrogate({{1.0, 1.0}, {1.0, 2.0}, {1.0, 3.0}}), fjord::InputError);
}
