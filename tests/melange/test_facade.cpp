// The DEM facade's exchange interface: advance_to splits without changing
// a bit, insert then remove leaves the rest of the scene bit-identical,
// ids are stable, the interval mean force is the mean of the steps' forces,
// and sea ice followed at every step does not depend on where the run stops.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "melange/dem.hpp"
#include "melange/diagnostics.hpp"
#include "melange/scene/channel.hpp"
#include "melange/scene/scene.hpp"
#include "tests/support/small_scene.hpp"

using namespace fjord::melange;
using fjord::testing::small_scene;
using fjord::testing::params;

namespace {

template <class A>
bool same(const A& a, const A& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

bool same_elements(const Elements& a, const Elements& b) {
    return same(a.x_m, b.x_m) && same(a.y_m, b.y_m) && same(a.vx_m_s, b.vx_m_s) && same(a.vy_m_s, b.vy_m_s) &&
           same(a.angle_rad, b.angle_rad) && same(a.omega_rad_s, b.omega_rad_s) && same(a.radius_m, b.radius_m) &&
           same(a.fx_N, b.fx_N) && same(a.fy_N, b.fy_N) && same(a.torque_N_m, b.torque_N_m) && same(a.kind, b.kind) &&
           same(a.id, b.id);
}

bool same_bonds(const BondList& a, const BondList& b) {
    return same(a.i, b.i) && same(a.j, b.j) && same(a.normal_N, b.normal_N) && same(a.shear_N, b.shear_N) &&
           same(a.moment_N_m, b.moment_N_m);
}

}  // namespace

TEST_CASE("advance_to in one call or many gives the same state bit for bit", "[melange][facade][threads]") {
    for (const auto damping : {laws::BondDamping::maxwell, laws::BondDamping::kelvin_voigt})
        for (const int threads : {1, 2}) {
            INFO(threads << " threads, bond damping " << static_cast<int>(damping));
            Melange one(small_scene(), params(damping), threads, false);
            Melange many(small_scene(), params(damping), threads, false);
            one.advance_to(120.0);
            for (const double t : {0.0, 3.3, 17.0, 17.0, 40.0, 41.7, 99.0, 120.0}) many.advance_to(t);
            CHECK(one.time_s() == many.time_s());
            CHECK(one.counters().steps == many.counters().steps);
            CHECK(one.bonds().size() > 0);
            CHECK(same_elements(one.elements(), many.elements()));
            CHECK(same_bonds(one.bonds(), many.bonds()));
        }
}

// Bonds break while the terminus rams the pack: dropping broken bonds at the
// end of each call must not move the threads' share of the bond list.
TEST_CASE("advance_to splits exactly while bonds break", "[melange][facade][threads]") {
    MelangeState s0 = small_scene();
    for (std::size_t i = 0; i < s0.elements.size(); ++i)
        if (s0.elements.kind[i] == Kind::terminus) s0.elements.vx_m_s[i] = 3.0;
    for (const auto damping : {laws::BondDamping::maxwell, laws::BondDamping::kelvin_voigt}) {
        Melange one(s0, params(damping), 2, false);
        Melange many(s0, params(damping), 2, false);
        one.advance_to(30.0);
        for (double t = 0.7; t < 30.0; t += 0.7) many.advance_to(t);
        many.advance_to(30.0);
        const BondCounters broken = one.bond_counters();
        INFO("bond damping " << static_cast<int>(damping) << ": " << broken.broken_tension << " "
                             << broken.broken_compression << " " << broken.broken_shear << " broken");
        CHECK(broken.broken_tension + broken.broken_compression + broken.broken_shear > 10);
        CHECK(same_elements(one.elements(), many.elements()));
        CHECK(same_bonds(one.bonds(), many.bonds()));
    }
}

TEST_CASE("advance_to lands on the DEM's time grid nearest the time asked for", "[melange][facade]") {
    DemParams p = params();
    Melange frozen(small_scene(), p, 1, false);
    frozen.advance_to(0.0);  // the refreeze due at the start: the bonded step
    p.dt_s = 0.5 * frozen.dt_s();  // a fixed step: one grid from t = 0
    Melange m(small_scene(), p, 1, false);
    const double dt = m.dt_s();
    m.advance_to(10.0);
    CHECK(std::fabs(m.time_s() - 10.0) <= 0.5 * dt);
    CHECK(m.time_s() == Approx(std::round(10.0 / dt) * dt).epsilon(1e-12));
}

TEST_CASE("the interval force is the mean of the steps' forces", "[melange][facade]") {
    Melange whole(small_scene(), params(), 1, false);
    Melange stepwise(small_scene(), params(), 1, false);
    whole.advance_to(0.0);  // the refreeze due at the start
    stepwise.advance_to(0.0);
    const IntervalDiagnostics d = whole.advance_to(5.0);
    double impulse = 0.0, duration = 0.0;  // the mean is over time: steps weighted by their dt
    for (std::uint64_t k = 0; k < d.steps; ++k) {
        const double dt = stepwise.dt_s();
        stepwise.advance(1);
        impulse += dt * buttressing_force_N_m(stepwise.elements(), stepwise.terminus_width_m());
        duration += dt;
    }
    REQUIRE(d.steps > 100);
    CHECK(d.terminus_width_m == 1200.0);
    CHECK(std::fabs(d.mean_buttressing_force_N_m) > 0.0);
    CHECK(d.mean_buttressing_force_N_m == Approx(impulse / duration).epsilon(1e-12));
}

TEST_CASE("insert then remove of an iceberg leaves the rest of the scene bit-identical", "[melange][facade][threads]") {
    Melange ref(small_scene(), params(), 2, false);
    Melange m(small_scene(), params(), 2, false);
    ref.advance_to(30.0);
    m.advance_to(30.0);
    const std::vector<fjord::ElementId> ids =
        m.insert({NewElement{2200.0, 0.0, 50.0, 100.0, 917.0, 0.0, 0.0, Kind::iceberg}});
    REQUIRE(ids.size() == 1);
    CHECK(ids[0] == ref.state().next_id);
    CHECK(m.elements().size() == ref.elements().size() + 1);
    CHECK(m.index_of(ids[0]) == ref.elements().size());
    m.remove(ids);
    CHECK(same_elements(ref.elements(), m.elements()));
    CHECK(same_bonds(ref.bonds(), m.bonds()));
    // The far-away iceberg touches nothing: with it in the scene for a while,
    // the others move exactly as without it.
    m.insert({NewElement{2200.0, 0.0, 50.0, 100.0, 917.0, 0.0, 0.0, Kind::iceberg}});
    ref.advance_to(60.0);
    m.advance_to(60.0);
    CHECK_THROWS_AS(m.remove({ids[0]}), std::invalid_argument);  // gone already: ids are never reused
    m.remove({ids[0] + 1});
    CHECK(same_elements(ref.elements(), m.elements()));
    CHECK(same_bonds(ref.bonds(), m.bonds()));
}

TEST_CASE("removing an iceberg takes its bonds and contacts, and re-indexes the rest", "[melange][facade]") {
    Melange m(small_scene(), params(), 1, false);
    m.advance_to(10.0);
    const std::size_t before = m.bonds().size();
    REQUIRE(before > 0);
    const std::size_t victim = m.bonds().i[before / 2];  // a bonded iceberg
    const fjord::ElementId id = m.elements().id[victim];
    std::size_t its_bonds = 0;
    for (std::size_t k = 0; k < m.bonds().size(); ++k)
        its_bonds += m.bonds().i[k] == victim || m.bonds().j[k] == victim;
    REQUIRE(its_bonds > 0);
    m.remove({id});
    CHECK(m.index_of(id) == m.elements().size());
    CHECK(m.bonds().size() == before - its_bonds);
    for (std::size_t k = 0; k < m.bonds().size(); ++k) CHECK(m.bonds().i[k] < m.bonds().j[k]);
    m.advance_to(20.0);  // and the run goes on
    CHECK(m.time_s() > 19.0);
}

TEST_CASE("ids travel with their elements through sorting and saved states", "[melange][facade]") {
    Scene s;
    s.elements.add(300.0, 0.0, 10.0, 20.0, 917.0, Kind::iceberg);
    s.elements.add(100.0, 0.0, 10.0, 20.0, 917.0, Kind::iceberg);
    s.elements.add(200.0, 0.0, 10.0, 20.0, 917.0, Kind::iceberg);
    s.bonds.push_back({0, 2});
    sort_along_fjord(s);
    CHECK(std::vector<fjord::ElementId>(s.elements.id.begin(), s.elements.id.end()) ==
          std::vector<fjord::ElementId>{1, 2, 0});
    const auto bond = s.bonds.front();  // ids 0 and 2, now at 2 and 1
    CHECK(std::min(bond[0], bond[1]) == 1);
    CHECK(std::max(bond[0], bond[1]) == 2);
    Melange m(small_scene(), params(), 1, false);
    m.advance_to(5.0);
    const std::vector<fjord::ElementId> added = m.insert({NewElement{2200.0, 0.0, 50.0, 100.0}});
    Melange again(m.state(), params(), 1);
    CHECK(same(again.elements().id, m.elements().id));
    CHECK(again.insert({NewElement{2250.0, 300.0, 20.0, 40.0}}).front() == added.front() + 1);
}

TEST_CASE("sea ice followed at every step does not depend on where advance_to stops", "[melange][facade][threads]") {
    const auto thickness = [](double t) { return 1.0 - 0.004 * t; };  // thinning 0.4 % per second
    Melange one(small_scene(), params(), 2, false);
    Melange many(small_scene(), params(), 2, false);
    for (Melange* m : {&one, &many}) {
        m->advance_to(0.0);
        m->follow_sea_ice_thickness(thickness);
    }
    one.advance_to(50.0);
    for (const double t : {7.0, 13.0, 31.0, 50.0}) many.advance_to(t);
    CHECK(one.sea_ice_thickness_m() == Approx(thickness(one.time_s())).epsilon(1e-12));
    CHECK(same_elements(one.elements(), many.elements()));
    CHECK(same_bonds(one.bonds(), many.bonds()));
}

TEST_CASE("set_terminus moves the terminus line to a front position and speed", "[melange][facade]") {
    Melange m(small_scene(), params(), 1, false);
    m.advance_to(10.0);
    const double front = terminus_x_m(m.elements());
    m.set_terminus(front - 30.0, 0.02);  // a step back (a calved block leaves a gap)
    CHECK(terminus_x_m(m.elements()) == Approx(front - 30.0));
    m.advance_to(20.0);
    CHECK(terminus_x_m(m.elements()) == Approx(front - 30.0 + 0.02 * 10.0).margin(0.02 * m.dt_s()));
    for (std::size_t i = 0; i < m.elements().size(); ++i)
        if (m.elements().kind[i] == Kind::terminus) CHECK(m.elements().vx_m_s[i] == 0.02);
}
