// A hard case for the DEM's stability through the scenario loader: the
// original study's imported state as it is (overlaps kept), as `fjord run`
// builds it (coupling/models.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "config/scenario.hpp"
#include "coupling/models.hpp"
#include "melange/diagnostics.hpp"
#include "melange/laws/contact.hpp"
#include "tests/support/shared_data.hpp"

using namespace fjord::melange;

TEST_CASE("hard case: the study's imported state with its overlaps kept", "[coupling][hard]") {
    if (!fjord::testing::shared_data_file("fjordbond_lgberg_mbtr0_dmax10.init")) return;
    const fjord::config::ScenarioConfig cfg =
        fjord::config::load_scenario(FJORD_SOURCE_DIR "/scenarios/terminus_advance_straight.toml",
                                     {"melange.initial.overlap_policy=\"keep\"", "run.threads=1"});
    Melange m = fjord::coupling::make_melange(cfg, [](const std::string&) {});
    const Elements& e = m.elements();
    // The elastic energy stored in the initial overlaps: the integral of the
    // contact law's elastic force K_n h f(s) x over each overlap (laws/contact.hpp).
    // With damping and drag only taking energy (and the terminus at 40
    // m/day doing little work in 30 s), no iceberg can ever carry more.
    double deepest = 0.0, stored_J = 0.0;
    fjord::ElementId deepest_id = fjord::no_element;
    for (std::size_t i = 0; i < e.size(); ++i)
        for (std::size_t j = i + 1; j < e.size(); ++j) {
            if (e.kind[i] != Kind::iceberg && e.kind[j] != Kind::iceberg) continue;
            const double overlap = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[i] - e.x_m[j], e.y_m[i] - e.y_m[j]);
            if (!(overlap > 0.0)) continue;
            if (overlap > deepest) deepest = overlap, deepest_id = e.kind[i] == Kind::iceberg ? e.id[i] : e.id[j];
            const double r_star = e.radius_m[i] * e.radius_m[j] / (e.radius_m[i] + e.radius_m[j]);
            const double h = std::min(e.thickness_m[i], e.thickness_m[j]);
            constexpr int n = 200;  // midpoint rule; the integrand is smooth
            for (int k = 0; k < n; ++k) {
                const double x = (k + 0.5) * overlap / n;
                stored_J += cfg.melange.dem.contact.normal_modulus_Pa * laws::contact_scale_m(x, r_star, h) * x * overlap / n;
            }
        }
    double max_kinetic_J = 0.0, fastest_kinetic_J = 0.0;
    double max_speed = 0.0, at_s = 0.0;
    fjord::ElementId fastest = fjord::no_element;
    std::string refused;
    try {
        while (m.time_s() < 30.0) {
            m.advance_to(m.time_s() + 0.5);
            const Elements& s = m.elements();
            max_kinetic_J = std::max(max_kinetic_J, kinetic_energy_J(s));
            for (std::size_t i = 0; i < s.size(); ++i)
                if (s.kind[i] == Kind::iceberg && std::hypot(s.vx_m_s[i], s.vy_m_s[i]) > max_speed)
                    max_speed = std::hypot(s.vx_m_s[i], s.vy_m_s[i]), fastest = s.id[i], at_s = m.time_s(),
                    fastest_kinetic_J = 0.5 * s.mass_kg[i] * max_speed * max_speed;
        }
    } catch (const BlowUp& b) {
        refused = b.what();
    }
    WARN("deepest initial overlap " << deepest << " m (iceberg id " << deepest_id << "), elastic energy of all initial overlaps "
                                    << stored_J << " J, dt " << m.dt_s() << " s, max speed " << max_speed << " m/s (id "
                                    << fastest << " at t = " << at_s << " s, " << fastest_kinetic_J
                                    << " J), max kinetic energy " << max_kinetic_J << " J"
                                    << (refused.empty() ? "" : ", refused: " + refused));
    CHECK(deepest > 5.0);  // the state as it is: the ~9 m overlap is there
    if (!refused.empty()) {
        // a refusal must name the element
        CHECK_THAT(refused, Catch::Contains("id "));
        return;
    }
    // Stable: the overlap's energy is released, not multiplied. The 5 %
    // allow the terminus' work and Verlet's bounded energy error.
    CHECK(max_kinetic_J <= 1.05 * stored_J);
    CHECK(fastest_kinetic_J <= 1.05 * stored_J);
    // and so far below the blow-up guard's 50 m/s
    CHECK(max_speed < 0.5 * cfg.melange.dem.speed_limit_m_s);
}
