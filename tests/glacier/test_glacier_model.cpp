// The glacier facade with its events (GLACIER.md §7): the calving period
// without mélange, no events under a strong mélange, the first event on a
// force ramp, no double firing, the runaway guard, mass conservation over six
// years, level-0 mode, and CVODE against odeint on the continuous variant.
#include <catch2/catch.hpp>

#include <cmath>

#include "coupling/models.hpp"
#include "fjord/error.hpp"
#include "glacier/glacier_model.hpp"

using namespace fjord::glacier;
using GlacierForcing = fjord::config::ForcingConfig;
using fjord::forcing::SeaIceMode;
using fjord::forcing::StandInKind;

namespace {

constexpr double day = 86400.0;
constexpr double year = 365.0 * day;

GlacierParams jakobshavn_no_side_drag() {
    GlacierParams p = glacier_preset("jakobshavn-like");
    p.terminus.side_drag = false;
    return p;
}

NumericsParams tight(SolverKind kind = SolverKind::cvode, double rtol = 1e-8) {
    NumericsParams n;
    n.solver = kind;
    n.rtol = rtol;
    return n;
}

GlacierForcing prescribed(std::vector<double> t, std::vector<double> F) {
    GlacierForcing f;
    f.stand_in.kind = StandInKind::prescribed;
    f.stand_in.time_s = std::move(t);
    f.stand_in.force_N_m = std::move(F);
    return f;
}

// The glacier under the drivers of a stand-in forcing (coupling/models.hpp).
struct Glacier : GlacierModel {
    Drivers drivers;
    Glacier(const GlacierParams& p, const GlacierForcing& f, const NumericsParams& n, const GlacierState& s)
        : GlacierModel(p, n, s), drivers(fjord::coupling::stand_in_drivers(f)) {
        set_drivers(drivers);
    }
    void advance(double t_s) { GlacierModel::advance(t_s, drivers); }
};

GlacierState start(const GlacierParams& p, const GlacierForcing& f, const InitialGlacier& init) {
    return initial_state(p, fjord::coupling::stand_in_drivers(f).melange_force_N_m(0.0), init);
}

// The seasonal scene: surrogate mélange on the default sea-ice cycle, summer melt.
GlacierForcing seasonal_forcing() {
    GlacierForcing f;
    f.stand_in.kind = StandInKind::surrogate;
    f.sea_ice.mode = SeaIceMode::seasonal;
    f.melt.peak_m_per_day = 2.0;
    return f;
}

}  // namespace

TEST_CASE("without mélange the front calves every l_b / u_g", "[glacier][events]") {
    for (const SolverKind kind : {SolverKind::cvode, SolverKind::rosenbrock4}) {
        INFO(solver_name(kind));
        const GlacierParams p = jakobshavn_no_side_drag();
        const GlacierForcing f;  // no mélange
        Glacier g(p, f, tight(kind), start(p, f, {}));
        const GlacierDiagnostics d = g.diagnostics();
        const double period = d.iceberg_length_m / d.u_g_m_s;
        CHECK(period / day == Approx(6.60).epsilon(1e-3));
        g.advance(40.0 * day);
        REQUIRE(g.events().size() == 6);
        for (std::size_t k = 0; k < g.events().size(); ++k)
            CHECK(g.events()[k].time_s == Approx((k + 1) * period).epsilon(1e-6));
        CHECK(g.events()[0].length_m == Approx(0.31 * d.h_g_m));
        CHECK(g.events()[0].width_m == 4000.0);
    }
}

TEST_CASE("a mélange at twice the critical force holds every iceberg", "[glacier][events]") {
    GlacierParams p = jakobshavn_no_side_drag();
    p.calving.critical_force = CriticalForce::direct;
    const GlacierForcing f = prescribed({0.0}, {2.0 * p.calving.critical_force_N_m});
    Glacier g(p, f, tight(), start(p, f, {}));
    const double speed = g.diagnostics().u_g_m_s;  // below 40 m/day: the mélange buttresses
    g.advance(60.0 * day);
    CHECK(g.events().empty());
    CHECK(g.diagnostics().extension_length_m == Approx(60.0 * day * speed).epsilon(3e-3));
}

TEST_CASE("on a force ramp the first event comes at (F_a - F_crit) / r", "[glacier][events]") {
    GlacierParams p = jakobshavn_no_side_drag();
    p.calving.critical_force = CriticalForce::direct;
    p.terminus.force_filter_time_s = 0.0;  // F = F_m: the ramp itself
    const double F_a = 1.5e7, rate = 1e7 / (10.0 * day), F_crit = p.calving.critical_force_N_m;
    const GlacierForcing f = prescribed({0.0, 20.0 * day}, {F_a, F_a - rate * 20.0 * day});
    InitialGlacier init;
    init.extension_length_m = 2.0 * 0.31 * 852.0;  // two icebergs ready
    Glacier g(p, f, tight(), start(p, f, init));
    g.advance(5.5 * day);
    REQUIRE(g.events().size() >= 2);
    const double expected = (F_a - F_crit) / rate;
    CHECK(std::fabs(g.events()[0].time_s - expected) / expected < 1e-8);
    // No double firing: the next event waits for the refractory time, then
    // fires as g3 crosses zero; never two at one root.
    CHECK(g.events()[1].time_s - g.events()[0].time_s == Approx(p.calving.refractory_time_s).epsilon(1e-8));
    for (std::size_t k = 1; k < g.events().size(); ++k)
        CHECK(g.events()[k].time_s - g.events()[k - 1].time_s >= p.calving.refractory_time_s * (1.0 - 1e-9));
}

TEST_CASE("the runaway guard stops a chattering front with a clear message", "[glacier][events]") {
    GlacierParams p = jakobshavn_no_side_drag();
    p.calving.refractory_time_s = 1.0;
    const GlacierForcing f;
    InitialGlacier init;
    init.extension_length_m = 1000.0 * 0.31 * 852.0;
    Glacier g(p, f, tight(SolverKind::cvode, 1e-6), start(p, f, init));
    using Catch::Matchers::Contains;
    CHECK_THROWS_AS(g.advance(day), fjord::NumericalError);
    Glacier again(p, f, tight(SolverKind::cvode, 1e-6), start(p, f, init));
    CHECK_THROWS_WITH(again.advance(day), Contains("runaway calving") && Contains("refractory_time_s") &&
                                              Contains("max_events_per_day"));
}

TEST_CASE("mass is conserved over six seasonal years with events", "[glacier][verification]") {
    const GlacierParams p = glacier_preset("jakobshavn-like");
    const GlacierForcing f = seasonal_forcing();
    Glacier g(p, f, tight(), start(p, f, {}));
    g.advance(6.0 * year);
    INFO(g.events().size() << " events");
    CHECK(g.events().size() > 100);
    const GlacierState s = g.state();
    CHECK(s.melted_m2 > 0.0);
    CHECK(std::fabs(g.mass_residual_m2()) / g.initial_volume_m2() < 1e-7);
}

TEST_CASE("level 0 freezes the glacier and calves at the prescribed speed", "[glacier][events]") {
    GlacierParams p = jakobshavn_no_side_drag();
    p.mode = GlacierMode::level0;
    p.terminus.level0_speed_m_s = 20.0 / day;
    const GlacierForcing f;
    const GlacierState s0 = start(p, f, {});
    Glacier g(p, f, tight(), s0);
    g.advance(30.0 * day);
    CHECK(g.state().H_m == s0.H_m);
    CHECK(g.state().L_m == s0.L_m);
    REQUIRE(g.events().size() == 2);
    CHECK(g.events()[0].time_s == Approx(0.31 * 852.0 / (20.0 / day)).epsilon(1e-3));
}

TEST_CASE("CVODE and odeint agree on the continuous variant", "[glacier][verification]") {
    GlacierParams p = glacier_preset("jakobshavn-like");
    p.calving.variant = CalvingVariant::continuous;
    const GlacierForcing f = seasonal_forcing();
    const double rtol = 1e-8;
    auto run = [&](SolverKind kind) {
        Glacier g(p, f, tight(kind, rtol), start(p, f, {}));
        g.advance(2.0 * year);
        return pack(g.state());
    };
    const Vector ref = run(SolverKind::cvode);
    // Both agree to a small multiple of rtol (global, not local, error).
    struct Bound {
        SolverKind kind;
        double relative;
    };
    for (const Bound b : {Bound{SolverKind::dopri5, 100.0 * rtol}, Bound{SolverKind::rosenbrock4, 100.0 * rtol}}) {
        INFO(solver_name(b.kind));
        const Vector y = run(b.kind);
        for (int i = 0; i < 4; ++i) {
            INFO("slot " << i << ": " << y[i] << " vs " << ref[i]);
            CHECK(std::fabs(y[i] - ref[i]) <= b.relative * std::fabs(ref[i]) + 1e-6);
        }
    }
}

TEST_CASE("negative thickness and a bad initial state are clear errors", "[glacier][input]") {
    using Catch::Matchers::Contains;
    const GlacierParams p = glacier_preset("jakobshavn-like");
    const GlacierForcing f;
    InitialGlacier init;
    init.H_m = -10.0;
    CHECK_THROWS_WITH(start(p, f, init), Contains("glacier.initial.H_m") && Contains("must be > 0"));
    GlacierState s = start(p, f, {});
    s.H_m = -1.0;
    CHECK_THROWS_AS(Glacier(p, f, NumericsParams{}, s), fjord::InputError);
}

TEST_CASE("advance_to stops at each located event and returns it", "[glacier][events]") {
    const GlacierParams p = jakobshavn_no_side_drag();
    const GlacierForcing f;  // no mélange: an event every l_b / u_g = 6.6 days
    Glacier g(p, f, tight(), start(p, f, {}));
    std::vector<double> times;
    while (g.time_s() < 30.0 * day) {
        const AdvanceResult r = g.advance_to(30.0 * day, g.drivers);
        if (r.event) {
            CHECK(r.time_s == r.event->time_s);
            CHECK(r.event->volume_m2 > 0.0);
            times.push_back(r.time_s);
        } else {
            CHECK(r.time_s == 30.0 * day);
        }
    }
    REQUIRE(times.size() == 4);
    CHECK(g.events().size() == 4);
    CHECK(times[1] - times[0] == Approx(6.60 * day).epsilon(2e-3));
}

// The drivers are live: the force function is read over the interval, so a
// glacier advanced in pieces under drivers that change at the pieces' ends
// sees each piece's force. Split where the solver restarts anyway (at a
// forcing change) the result is identical; split elsewhere (hard stops the
// solver would not take) it agrees to the tolerance.
TEST_CASE("advance_to in one call or many: identical at forcing changes, within tolerance elsewhere",
          "[glacier][facade]") {
    const GlacierParams p = glacier_preset("jakobshavn-like");
    const GlacierForcing f = seasonal_forcing();
    const double end = 1.0 * year;
    Glacier whole(p, f, tight(SolverKind::cvode, 1e-8), start(p, f, {}));
    whole.advance(end);
    Glacier at_changes(p, f, tight(SolverKind::cvode, 1e-8), start(p, f, {}));
    for (double t = 0.0; t < end;) t = std::min(end, at_changes.drivers.next_change_s(t)), at_changes.advance(t);
    CHECK(pack(at_changes.state()) == pack(whole.state()));
    CHECK(at_changes.events().size() == whole.events().size());
    Glacier daily(p, f, tight(SolverKind::cvode, 1e-8), start(p, f, {}));
    for (int k = 1; k <= 365; ++k) daily.advance(k * day);
    const Vector a = pack(daily.state()), b = pack(whole.state());
    for (int i = 0; i < 4; ++i) CHECK(a[i] == Approx(b[i]).epsilon(1e-5));
    CHECK(daily.events().size() == whole.events().size());
}

TEST_CASE("the force driver is read live over the interval", "[glacier][facade]") {
    GlacierParams p = jakobshavn_no_side_drag();
    p.terminus.force_filter_time_s = 0.0;  // F = F_m
    const GlacierForcing f;
    Glacier g(p, f, tight(), start(p, f, {}));
    Drivers strong;
    strong.melange_force_N_m = [&](double) { return 2.0 * p.calving.critical_force_N_m; };
    g.advance_to(20.0 * day, strong);
    CHECK(g.events().empty());  // held: no event under twice the critical force
    CHECK(g.diagnostics().force_N_m == 2.0 * p.calving.critical_force_N_m);
    g.advance(21.0 * day);  // open water again: the long extension calves at once
    CHECK(!g.events().empty());
}
