// Hard cases for the DEM's numerical stability: scenes at the edge of what
// the derived step and the blow-up checks (melange/dem.hpp, dem_step.cpp)
// were made for. Each either stays stable, judged on measured speeds,
// energies and overlaps against bounds from the physics of the scene, or
// stops with a BlowUp naming the problem.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <cmath>
#include <string>
#include <vector>

#include "fjord/error.hpp"
#include "melange/calving.hpp"
#include "melange/dem.hpp"
#include "melange/diagnostics.hpp"
#include "melange/laws/bond.hpp"
#include "melange/scene/channel.hpp"

using namespace fjord::melange;

namespace {

// Elastic energy stored in the intact bonds [J]: F_n^2/(2 k_n A) + F_s^2/(2
// k_s A) + M^2/(2 beta k_n I_b) per bond (laws/bond.hpp). Under maxwell the
// stored loads are the spring's of the spring-dashpot series, under
// kelvin_voigt the parallel spring's: in both the elastic energy.
double bond_energy_J(const Melange& m, const DemParams& p) {
    const BondList& b = m.bonds();
    const Elements& e = m.elements();
    double energy = 0.0;
    for (std::size_t k = 0; k < b.size(); ++k) {
        const laws::BondStiffness s = laws::bond_stiffness(
            p.bond, laws::bond_geometry(p.bond, e.radius_m[b.i[k]], e.radius_m[b.j[k]], m.sea_ice_thickness_m()));
        energy += b.normal_N[k] * b.normal_N[k] / (2.0 * s.normal_N_m) + b.shear_N[k] * b.shear_N[k] / (2.0 * s.shear_N_m) +
                  b.moment_N_m[k] * b.moment_N_m[k] / (2.0 * s.bending_N_m);
    }
    return energy;
}

double mechanical_energy_J(const Melange& m, const DemParams& p) {
    return kinetic_energy_J(m.elements()) + bond_energy_J(m, p);
}

const char* damping_name(laws::BondDamping d) { return d == laws::BondDamping::maxwell ? "maxwell" : "kelvin_voigt"; }

// ---------------------------------------------------------------------------
// Case 1: a 10 m iceberg (20 m thick) bonded by 2.5 m sea ice to a 500 m one
// (200 m thick), 2 m apart: mass ratio (500^2 200) / (10^2 20) = 25000 (2500
// by area alone). The bond's stiffness is set by the small berg's half
// width, its modes by the small berg's mass: omega_n = sqrt(k_n A / m) ~ 124
// rad/s, against ~0.8 rad/s for the big berg, so the derived step must be
// set by the small one whatever the big one's mass.

constexpr double k_ice_m = 2.5;
constexpr double k_small_r = 10.0, k_small_t = 20.0, k_big_r = 500.0, k_big_t = 200.0, k_gap = 2.0;

// The pair, big one id 0 at the origin, small one id 1 down-fjord of it.
MelangeState unequal_pair(Kind small_kind = Kind::iceberg) {
    MelangeState s;
    s.elements.add(0.0, 0.0, k_big_r, k_big_t, 917.0, Kind::iceberg);
    s.elements.add(k_big_r + k_gap + k_small_r, 0.0, k_small_r, k_small_t, 917.0, small_kind);
    s.elements.update_derived();
    s.bonds.add(0, 1);
    s.sea_ice_thickness_m = k_ice_m;
    s.next_id = 2;
    return s;
}

double small_mass_kg() { return disk_mass_kg(k_small_r, k_small_t, 917.0); }

struct Ringing {
    double dt_s = 0, energy0_J = 0, max_energy_J = 0, end_energy_J = 0, max_speed_m_s = 0;
    std::size_t bonds_left = 0;
    BondCounters broken;
};

// Advances one step at a time for `duration_s`, recording the largest
// mechanical energy and speed after the start.
Ringing ring(Melange& m, const DemParams& p, double duration_s) {
    Ringing r;
    r.dt_s = m.dt_s();
    r.energy0_J = r.max_energy_J = mechanical_energy_J(m, p);
    const double end = m.time_s() + duration_s;
    while (m.time_s() < end) {
        m.advance(1);
        r.max_energy_J = std::max(r.max_energy_J, mechanical_energy_J(m, p));
        r.max_speed_m_s = std::max(r.max_speed_m_s, max_speed_m_s(m.elements()));
    }
    r.end_energy_J = mechanical_energy_J(m, p);
    r.bonds_left = m.bonds().size();
    r.broken = m.bond_counters();
    return r;
}

}  // namespace

TEST_CASE("hard case: a 10 m iceberg bonded to a 500 m one, released from a stretch", "[melange][hard]") {
    for (const laws::BondDamping damping : {laws::BondDamping::maxwell, laws::BondDamping::kelvin_voigt}) {
        INFO("bond damping " << damping_name(damping));
        DemParams p;
        p.bond.damping_model = damping;
        // The stretch as stored loads (the bond law is incremental: its loads
        // are its deformation since it formed): tension at 0.5 of the tensile
        // strength, shear at 0.3 of the shear strength and bending at 0.2 of
        // the tensile strength, so every mode rings and the combined tension
        // plus bending stress (0.7) stays below the strengths.
        MelangeState s = unequal_pair();
        const laws::BondGeometry g = laws::bond_geometry(p.bond, k_small_r, k_big_r, k_ice_m);
        s.bonds.normal_N[0] = -0.5 * p.bond.tensile_strength_Pa * g.area_m2;
        s.bonds.shear_N[0] = 0.3 * p.bond.shear_strength_Pa * g.area_m2;
        s.bonds.moment_N_m[0] = 0.2 * p.bond.tensile_strength_Pa * g.second_moment_m4 / g.half_width_m;
        Melange m(std::move(s), p, 1, false);
        const double ratio = m.elements().mass_kg[m.index_of(0)] / m.elements().mass_kg[m.index_of(1)];
        const Ringing r = ring(m, p, 20.0);
        // All stored energy in the small berg's translation is the fastest
        // it can move (the big berg takes 1/25000 of the momentum).
        const double speed_bound = std::sqrt(2.0 * r.energy0_J / small_mass_kg());
        WARN(damping_name(damping) << ": mass ratio " << ratio << ", dt " << r.dt_s << " s (" << m.max_timestep().reason
                                   << "), E0 " << r.energy0_J << " J, max E " << r.max_energy_J << " J, end E "
                                   << r.end_energy_J << " J, max speed " << r.max_speed_m_s << " m/s, bound "
                                   << speed_bound << " m/s, bonds " << r.bonds_left);
        CHECK(ratio == Approx(25000.0));
        // The step is the small berg's (~4 ms; the big one alone would allow 0.86 s).
        CHECK(m.max_timestep().element == 1);
        // Energy only leaves (bond damping, drag): an unstable mode would
        // grow without bound; the 10 % allow Verlet's bounded energy error at
        // half the stability limit (measured: none above E0).
        CHECK(r.max_energy_J <= 1.1 * r.energy0_J);
        // Both damping models ring a 0.05 s mode down within a second.
        CHECK(r.end_energy_J < 1e-3 * r.energy0_J);
        CHECK(r.max_speed_m_s <= 1.05 * speed_bound);
        CHECK(r.bonds_left == 1);  // the loads stay below the strengths: the bond holds
    }
}

TEST_CASE("hard case: a 10 m iceberg bonded to a 500 m one, kicked away: the bond holds or breaks cleanly",
          "[melange][hard]") {
    for (const laws::BondDamping damping : {laws::BondDamping::maxwell, laws::BondDamping::kelvin_voigt}) {
        for (const double kick_m_s : {0.02, 0.2}) {
            INFO("bond damping " << damping_name(damping) << ", kick " << kick_m_s << " m/s");
            DemParams p;
            p.bond.damping_model = damping;
            MelangeState s = unequal_pair();
            // away from the big berg, 30 degrees off the line of centres: the
            // bond is loaded in tension, shear and bending at once
            s.elements.vx_m_s[1] = kick_m_s * std::cos(0.5236);
            s.elements.vy_m_s[1] = kick_m_s * std::sin(0.5236);
            Melange m(std::move(s), p, 1, false);
            // A fresh start: the bond is unloaded, as given (the pair has not moved yet).
            CHECK(m.bonds().normal_N[0] == 0.0);
            CHECK(m.bonds().shear_N[0] == 0.0);
            const double kinetic0 = 0.5 * small_mass_kg() * kick_m_s * kick_m_s;
            const Ringing r = ring(m, p, 20.0);
            WARN(damping_name(damping) << " kick " << kick_m_s << ": dt " << r.dt_s << " s, KE0 " << kinetic0 << " J, E0 " << r.energy0_J
                                       << " J, max E " << r.max_energy_J << " J, end E " << r.end_energy_J
                                       << " J, max speed " << r.max_speed_m_s << " m/s, bonds " << r.bonds_left
                                       << ", broken t/c/s " << r.broken.broken_tension << "/"
                                       << r.broken.broken_compression << "/" << r.broken.broken_shear);
            // The kick's energy is all there is (bound as for the stretch).
            CHECK(r.energy0_J == Approx(kinetic0).epsilon(1e-9));
            CHECK(r.max_energy_J <= 1.1 * kinetic0);
            CHECK(r.max_speed_m_s <= 1.05 * kick_m_s);
            // The bond holds what it can store: (sigma_t A)^2 / (2 k_n A) =
            // 1.4e4 J in tension, 5.3e3 J in shear. 0.02 m/s (1.2e3 J) is
            // below both; 0.2 m/s (1.2e5 J) above both: it breaks, once, and
            // the small berg leaves no faster than it was kicked.
            if (kick_m_s < 0.1) {
                CHECK(r.bonds_left == 1);
                CHECK(r.end_energy_J < 1e-3 * kinetic0);
            } else {
                CHECK(r.bonds_left == 0);
                CHECK(r.broken.broken_tension + r.broken.broken_compression + r.broken.broken_shear == 1);
                CHECK(r.end_energy_J <= kinetic0);
            }
        }
    }
}

TEST_CASE("hard case: a 10 m iceberg bonded to a 500 m one, pulled at a prescribed speed and released",
          "[melange][hard]") {
    for (const laws::BondDamping damping : {laws::BondDamping::maxwell, laws::BondDamping::kelvin_voigt}) {
        INFO("bond damping " << damping_name(damping));
        DemParams p;
        p.bond.damping_model = damping;
        MelangeState s = unequal_pair(Kind::calving);
        const double pull_m_s = 2e-4;
        s.elements.vx_m_s[1] = pull_m_s;
        Melange m(std::move(s), p, 1, false);
        const double dt_pull = m.dt_s();
        const std::string why_pull = m.max_timestep().reason;
        while (m.time_s() < 1.0) m.advance(1);
        // While the small berg is prescribed, the big one alone sets the step
        // (0.8 s), longer than the Maxwell relaxation time 1/lambda = 0.4 s:
        // the stored tension is then below what the continuous law gives
        // (measured: 1.8e6 N against k v / lambda (1 - e^-lambda t) = 6.5e6
        // N). Stable, but not resolved; the step bound does not include it.
        const double load = m.bonds().size() ? m.bonds().normal_N[0] : 0.0;
        end_calving(m.elements(), {m.index_of(1)});
        m.changed();
        const Ringing r = ring(m, p, 20.0);
        WARN(damping_name(damping) << " pull: dt while pulled " << dt_pull << " s (" << why_pull << "), load at release "
                                   << load << " N, dt released " << r.dt_s << " s, E0 " << r.energy0_J << " J, max E "
                                   << r.max_energy_J << " J, end E " << r.end_energy_J << " J, max speed "
                                   << r.max_speed_m_s << " m/s, bonds " << r.bonds_left);
        // After the release energy only leaves, and the small berg moves no
        // faster than the stored energy and the pull allow.
        CHECK(r.max_energy_J <= 1.1 * r.energy0_J);
        CHECK(r.max_speed_m_s <= 1.05 * std::sqrt(2.0 * r.energy0_J / small_mass_kg()) + pull_m_s);
        CHECK(r.bonds_left == 1);
        CHECK(r.dt_s < 0.01);  // released, the small berg sets the step again
    }
}

namespace {

// ---------------------------------------------------------------------------
// Case 3: a calving block pushed at 5 m/s into a packed mélange frozen into
// 1.5 m of landfast sea ice. A 600 m wide channel (wall disks along both
// sides), a terminus line of ten 30 m disks across it at x < 0, and 12 rows
// of icebergs (18-20 m, 30 m thick) on a hexagonal lattice of 40 m spacing
// in front of it: surface gaps 0-4 m, so every neighbour pair and the outer
// icebergs and the walls freeze together. The far end is open water.
constexpr double k_width = 600.0, k_lattice = 40.0;
constexpr std::size_t k_rows = 12;

struct PackedScene {
    Elements elements;
    std::size_t icebergs = 0;
};

PackedScene packed_scene() {
    PackedScene s;
    Elements& e = s.elements;
    const double half = 0.5 * k_width;
    for (double x = -100.0; x <= 600.0; x += 50.0)
        for (const double side : {-1.0, 1.0}) e.add(x, side * (half + 25.0), 25.0, 30.0, 917.0, Kind::wall);
    for (double y = -half + 30.0; y < half; y += 60.0) e.add(-30.0, y, 30.0, 30.0, 917.0, Kind::terminus);
    // deterministic radii in [18, 20] m (a linear congruential sequence)
    std::uint32_t seed = 12345;
    const auto radius = [&] {
        seed = seed * 1664525u + 1013904223u;
        return 18.0 + 2.0 * static_cast<double>(seed >> 8) / static_cast<double>(1u << 24);
    };
    const double row_step = k_lattice * std::sqrt(3.0) / 2.0;
    for (std::size_t row = 0; row < k_rows; ++row) {
        const double x = 21.0 + static_cast<double>(row) * row_step;
        const double offset = row % 2 == 0 ? 0.0 : 0.5 * k_lattice;
        for (double y = -half + 21.0 + offset; y <= half - 21.0; y += k_lattice) {
            e.add(x, y, radius(), 30.0, 917.0, Kind::iceberg);
            ++s.icebergs;
        }
    }
    e.update_derived();
    return s;
}

// Largest overlap of any two elements over the smaller radius (all pairs:
// the scene is small).
double max_overlap_fraction(const Elements& e) {
    double worst = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i)
        for (std::size_t j = i + 1; j < e.size(); ++j) {
            if (e.kind[i] != Kind::iceberg && e.kind[j] != Kind::iceberg) continue;
            const double overlap = e.radius_m[i] + e.radius_m[j] - std::hypot(e.x_m[i] - e.x_m[j], e.y_m[i] - e.y_m[j]);
            worst = std::max(worst, overlap / std::min(e.radius_m[i], e.radius_m[j]));
        }
    return worst;
}

}  // namespace

TEST_CASE("hard case: a calving block at 5 m/s into a packed, bonded mélange", "[melange][hard]") {
    DemParams p;
    p.sea_ice.landfast = true;
    PackedScene scene = packed_scene();
    Melange m(std::move(scene.elements), p, 1, {}, 1.5);
    const std::size_t formed = m.refreeze();
    // the bonds by the ids of their ends, and where each sits
    struct Bond {
        fjord::ElementId a, b;
        double x_m, y_m;
    };
    const auto bond_set = [&] {
        std::vector<Bond> out;
        const Elements& e = m.elements();
        for (std::size_t k = 0; k < m.bonds().size(); ++k) {
            const std::uint32_t i = m.bonds().i[k], j = m.bonds().j[k];
            out.push_back({std::min(e.id[i], e.id[j]), std::max(e.id[i], e.id[j]), 0.5 * (e.x_m[i] + e.x_m[j]),
                           0.5 * (e.y_m[i] + e.y_m[j])});
        }
        return out;
    };
    const std::vector<Bond> before = bond_set();
    CalvingEvent ev;
    ev.width_m = 200.0;  // the middle three or four terminus disks
    ev.speed_m_s = 5.0;
    ev.duration_s = 20.0;  // 100 m into a pack of 12 rows (~400 m)
    std::vector<std::size_t> block = start_calving(m.elements(), ev);
    REQUIRE(!block.empty());
    std::vector<fjord::ElementId> block_ids;
    for (const std::size_t i : block) block_ids.push_back(m.elements().id[i]);
    m.changed();
    const double dt_start = m.dt_s();
    double max_speed = 0.0, max_overlap = 0.0, energy_at_stop = 0.0, max_energy_after = 0.0;
    bool stopped = false;
    // when each bond of `before` was first seen broken
    std::vector<double> broken_at(before.size(), -1.0);
    while (m.time_s() < 80.0) {
        m.advance(20);
        const std::vector<Bond> now = bond_set();
        for (std::size_t k = 0; k < before.size(); ++k)
            if (broken_at[k] < 0.0 &&
                std::none_of(now.begin(), now.end(), [&](const Bond& a) { return a.a == before[k].a && a.b == before[k].b; }))
                broken_at[k] = m.time_s();
        max_speed = std::max(max_speed, max_speed_m_s(m.elements()));
        max_overlap = std::max(max_overlap, max_overlap_fraction(m.elements()));
        if (!stopped && m.time_s() >= ev.duration_s) {
            // The block stops where it is (a grounded block), still prescribed.
            for (const fjord::ElementId id : block_ids) m.elements().vx_m_s[m.index_of(id)] = 0.0;
            m.changed();
            stopped = true;
            energy_at_stop = mechanical_energy_J(m, p);
        } else if (stopped) {
            max_energy_after = std::max(max_energy_after, mechanical_energy_J(m, p));
        }
    }
    const double energy_end = mechanical_energy_J(m, p);
    // Where the first bonds broke: distance of each bond's middle from the
    // nearest point of the block's face (x = 0 at the start, |y| <= 100 m).
    const auto from_block = [&](const Bond& b) { return std::hypot(b.x_m, std::max(0.0, std::fabs(b.y_m) - 0.5 * ev.width_m)); };
    std::size_t broken = 0;
    double first_break_s = 1e300, farthest_first_m = 0.0, farthest_early_m = 0.0;
    for (std::size_t k = 0; k < before.size(); ++k)
        if (broken_at[k] >= 0.0) ++broken, first_break_s = std::min(first_break_s, broken_at[k]);
    for (std::size_t k = 0; k < before.size(); ++k) {
        if (broken_at[k] == first_break_s) farthest_first_m = std::max(farthest_first_m, from_block(before[k]));
        if (broken_at[k] >= 0.0 && broken_at[k] <= first_break_s + 1.0)
            farthest_early_m = std::max(farthest_early_m, from_block(before[k]));
    }
    WARN("icebergs " << scene.icebergs << ", bonds formed " << formed << ", dt at start " << dt_start << " s, at end "
                     << m.dt_s() << " s (" << m.max_timestep().reason << "), max speed " << max_speed
                     << " m/s, max overlap fraction " << max_overlap << ", energy at stop " << energy_at_stop
                     << " J, max after " << max_energy_after << " J, at end " << energy_end << " J, broken " << broken
                     << " of " << before.size() << ", first at " << first_break_s
                     << " s up to " << farthest_first_m << " m from the block, within 1 s of it up to "
                     << farthest_early_m << " m");
    CHECK(formed == before.size());
    CHECK(formed > 2 * scene.icebergs);  // a frozen pack: every iceberg holds several bonds
    // A free iceberg hit by the block (a piston of unbounded mass at V) can
    // leave at most at 2V, the elastic rebound; damped contacts and bonds
    // only take energy, and the pack's masses are within a factor 1.25 of
    // each other, too close for a chain of collisions to amplify a speed.
    CHECK(max_speed <= 2.0 * ev.speed_m_s);
    // The blow-up check fires at 0.5 of the smaller radius; the contacts
    // must hold the block far from it (the stiffness at 5 m/s gives ~1 m).
    CHECK(max_overlap < 0.1);
    // After the block stops, energy only leaves: not above its value at the
    // stop (2 % for the energy in the contacts' springs, which is not
    // counted here), and falling.
    CHECK(max_energy_after <= 1.02 * energy_at_stop);
    CHECK(energy_end < 0.9 * energy_at_stop);
    // Bonds break where hit: the first break comes within the first second
    // of the push (5 m of it), in the first two rows in front of the block
    // (2 lattice spacings); within the second after it the breaking has
    // spread through no more than half of the 400 m pack, not jumped to its
    // far end. (Then every bond goes: the block shoves the whole pack, which
    // tears from the walls.)
    CHECK(broken > 0);
    CHECK(first_break_s <= 1.0);
    CHECK(farthest_first_m < 2.0 * k_lattice);
    CHECK(farthest_early_m < 200.0);
}

namespace {

// ---------------------------------------------------------------------------
// Case: an iceberg against the wall ahead of the advancing terminus. A
// straight 1000 m channel lined with the builder's wall disks (r = 100 m,
// 100 m apart: pockets 13 m deep between them) and its terminus line; one
// 18 m iceberg in the pocket 150 m ahead of the head; the terminus advances
// at 0.5 m/s for 400 s (200 m, past the iceberg's start). Returns the largest
// overlap over the smaller radius seen (sampled every 5 s), or infinity if
// the DEM stopped the run as a blow-up.
double wall_pocket_crush(TerminusEdge edge) {
    ChannelParams c;
    c.shape = ChannelShape::straight;
    c.width_m = 1000.0;
    c.length_m = 800.0;
    c.wall_spacing_m = 100.0;
    c.terminus_edge = edge;
    Elements e;
    add_channel_walls(e, c, 917.0);
    add_terminus_line(e, c, 917.0);
    const double r = 18.0, half = 0.5 * c.width_m;
    // touching the two wall disks at x = 100 and 200 m (centres at y = half + 100 m)
    const double y = half + c.wall_radius_m - std::sqrt((r + c.wall_radius_m) * (r + c.wall_radius_m) - 50.0 * 50.0);
    e.add(150.0, y - 0.01, r, 30.0, 917.0, Kind::iceberg);
    e.update_derived();
    DemParams p;
    Melange m(std::move(e), p, 1);
    m.set_terminus_velocity(0.5);
    double worst = 0.0;
    try {
        for (double t = 5.0; t <= 400.0; t += 5.0) {
            m.advance_to(t);
            worst = std::max(worst, max_overlap_fraction(m.elements()));
        }
    } catch (const fjord::NumericalError&) {
        return std::numeric_limits<double>::infinity();
    }
    return worst;
}

}  // namespace

TEST_CASE("hard case: an iceberg against the wall ahead of the terminus is crushed with the edge inside, pushed on with "
          "the edge on the wall",
          "[melange][hard]") {
    const double inside = wall_pocket_crush(TerminusEdge::inside);
    const double wall = wall_pocket_crush(TerminusEdge::wall);
    INFO("largest overlap / radius: edge inside " << inside << ", edge on the wall " << wall);
    CHECK(inside > 0.5);  // the study's deck: wedged into the pocket, a blow-up overlap (or the run refused)
    CHECK(wall < 0.1);    // pushed along the wall and off it: an ordinary contact
}
