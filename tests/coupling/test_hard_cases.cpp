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
#include "tests/support/shared_data.hpp"

using namespace fjord::melange;

TEST_CASE("hard case: the study's imported state with its overlaps kept", "[coupling][hard]") {
    if (!fjord::testing::shared_data_file("fjordbond_lgberg_mbtr0_dmax10.init")) return;
    const fjord::config::ScenarioConfig cfg =
        fjord::config::load_scenario(FJORD_SOURCE_DIR "/scenarios/terminus_advance_straight.toml",
                                     {"melange.initial.overlap_policy=\"keep\"", "run.threads=1"});
    Melange m = fjord::coupling::make_melange(cfg, [](const std::string&) {});
    const Elements& e = m.elements();
    // the element that starts deepest inside another, and by how much
    double deepest = 0.0;
    fjord::ElementId deepest_id = fjord::no_element;
    for (std::size_t i = 0; i < e.size(); ++i)
        for (std::size_t j = 0; j < e.size(); ++j) {
            if (i == j || e.kind[i] != Kind::iceberg) continue;
            const double overlap = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[i] - e.x_m[j], e.y_m[i] - e.y_m[j]);
            if (overlap > deepest) deepest = overlap, deepest_id = e.id[i];
        }
    double max_speed = 0.0, at_s = 0.0;
    fjord::ElementId fastest = fjord::no_element;
    std::string refused;
    try {
        while (m.time_s() < 30.0) {
            m.advance_to(m.time_s() + 0.5);
            const Elements& s = m.elements();
            for (std::size_t i = 0; i < s.size(); ++i)
                if (s.kind[i] == Kind::iceberg && std::hypot(s.vx_m_s[i], s.vy_m_s[i]) > max_speed)
                    max_speed = std::hypot(s.vx_m_s[i], s.vy_m_s[i]), fastest = s.id[i], at_s = m.time_s();
        }
    } catch (const BlowUp& b) {
        refused = b.what();
    }
    WARN("deepest initial overlap " << deepest << " m (iceberg id " << deepest_id << "), dt " << m.dt_s()
                                    << " s, max speed " << max_speed << " m/s (id " << fastest << " at t = " << at_s
                                    << " s)" << (refused.empty() ? "" : ", refused: " + refused));
    CHECK(deepest > 5.0);
    CHECK(max_speed < 1.0);
}
