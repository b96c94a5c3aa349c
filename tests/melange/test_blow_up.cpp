// Each blow-up check stops the run with a BlowUp whose message names the
// check, the elements by id, the time and a likely cause, and whose ids are
// the elements involved (the run loop writes them into the .partial).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "melange/dem.hpp"

using namespace fjord::melange;
using Catch::Matchers::Contains;

namespace {

// Two free 50 m icebergs, ids 0 and 1, centres `distance` apart along x.
MelangeState pair_at(double distance) {
    MelangeState s;
    s.elements.add(0.0, 0.0, 50.0, 10.0, 917.0, Kind::iceberg);
    s.elements.add(distance, 0.0, 50.0, 10.0, 917.0, Kind::iceberg);
    s.elements.update_derived();
    s.next_id = 2;
    return s;
}

// The BlowUp that advancing throws, or a failed test.
BlowUp blow_up_of(Melange& m, std::size_t steps) {
    try {
        m.advance(steps);
    } catch (const BlowUp& b) {
        return b;
    }
    FAIL("no BlowUp");
    return BlowUp("", {});
}

}  // namespace

TEST_CASE("blow-up: an element faster than the speed limit", "[melange][blow_up]") {
    MelangeState s = pair_at(300.0);
    s.elements.vx_m_s[1] = 80.0;
    Melange m(std::move(s), DemParams{}, 1, false);
    const BlowUp b = blow_up_of(m, 1);
    CHECK_THAT(b.what(), Contains("numerical blow-up at t = ") && Contains("(id 1, iceberg") &&
                             Contains("faster than melange.speed_limit_m_s") && Contains("likely cause: the initial state"));
    CHECK(b.elements == std::vector<fjord::ElementId>{1});
}

TEST_CASE("blow-up: a position, velocity or force that is not finite", "[melange][blow_up]") {
    Melange m(pair_at(300.0), DemParams{}, 1, false);
    m.advance(10);
    m.elements().vy_m_s[0] = std::numeric_limits<double>::quiet_NaN();
    m.changed();
    const BlowUp b = blow_up_of(m, 1);
    CHECK_THAT(b.what(), Contains("(id 0, iceberg") && Contains("not finite"));
    CHECK(b.elements == std::vector<fjord::ElementId>{0});
}

TEST_CASE("blow-up: a contact overlapping beyond a fraction of the smaller radius", "[melange][blow_up]") {
    // 60 % of the radius inside each other; the speed limit lifted so the overlap check is the one that fires.
    DemParams p;
    p.speed_limit_m_s = 1e9;
    Melange m(pair_at(70.0), p, 1, false);
    const BlowUp b = blow_up_of(m, 1);
    CHECK_THAT(b.what(), Contains("the contact of element #0 (id 0") && Contains("and element #1 (id 1") &&
                             Contains("melange.max_overlap_fraction") && Contains("likely cause: the initial state"));
    CHECK(b.elements == std::vector<fjord::ElementId>{0, 1});
}

TEST_CASE("blow-up: an intact bond stretched past any plausible strain", "[melange][blow_up]") {
    // A bond whose stored tension means it was stretched by ~1e20 m.
    MelangeState s = pair_at(105.0);
    s.bonds.add(0, 1);
    s.bonds.normal_N[0] = -1e30;
    s.sea_ice_thickness_m = 1.0;
    DemParams p;
    p.bond.tensile_strength_Pa = std::numeric_limits<double>::infinity();
    p.bond.compressive_strength_Pa = std::numeric_limits<double>::infinity();
    p.bond.shear_strength_Pa = std::numeric_limits<double>::infinity();
    p.speed_limit_m_s = 1e30;
    p.energy_jump_factor = std::numeric_limits<double>::infinity();
    Melange m(std::move(s), p, 1, true);
    const BlowUp b = blow_up_of(m, 1);
    CHECK_THAT(b.what(), Contains("the sea-ice bond of element #0 (id 0") && Contains("melange.max_bond_stretch_fraction"));
    CHECK(b.elements == std::vector<fjord::ElementId>{0, 1});
}

TEST_CASE("blow-up: a jump of the free kinetic energy", "[melange][blow_up]") {
    // Overlapping icebergs at rest push apart: energy out of nothing, far
    // beyond twice what 10 cm/s would give them (the factor lowered to 2 for the test).
    DemParams p;
    p.energy_jump_factor = 2.0;
    p.max_overlap_fraction = 2.0;
    Melange m(pair_at(90.0), p, 1, false);
    const BlowUp b = blow_up_of(m, 2000);
    CHECK_THAT(b.what(), Contains("kinetic energy jumped from") && Contains("melange.energy_jump_factor") &&
                             Contains("the fastest is element"));
    CHECK(b.elements.size() == 1);
}

TEST_CASE("blow-up: no check fires on a quiet pair at the default settings", "[melange][blow_up]") {
    Melange m(pair_at(120.0), DemParams{}, 1, false);
    CHECK_NOTHROW(m.advance(2000));
}
