// A glacier sitting exactly on its calving threshold (GLACIER.md §3): the
// mélange force held at F_crit, so g2 = (F_crit - F)/F_crit is zero, not
// merely crossing it. Events must stay separated by the refractory time,
// the root must not be found again and again at one time, and the runaway
// guard (glacier.calving.max_events_per_day) must never fire at the default
// settings; just above the threshold nothing calves, just below it calves
// as at the threshold.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "glacier/glacier_model.hpp"

using namespace fjord::glacier;

namespace {

constexpr double day = 86400.0;

// The jakobshavn-like glacier in level-0 mode (H, L frozen): h_g and so
// F_crit (small-angle rotation force) do not move, the threshold is one
// number. Ice arrives at the front at 40 m/day.
GlacierParams frozen_glacier() {
    GlacierParams p = glacier_preset("jakobshavn-like");
    p.mode = GlacierMode::level0;
    p.terminus.level0_speed_m_s = 40.0 / day;
    return p;
}

double critical_force_N_m(const GlacierParams& p) {
    return diagnose(p, {}, initial_state(p, 0.0, {})).critical_force_N_m;
}

Drivers constant_force(double F_N_m) {
    Drivers d;
    d.melange_force_N_m = [F_N_m](double) { return F_N_m; };
    return d;
}

struct Calving {
    std::vector<double> times_s;
    double min_separation_s = 1e300;
    std::size_t most_in_a_day = 0;   // the largest count within any one-day window (the guard's)
    std::size_t guard_window = 0;    // the guard's own window at the end (GlacierAnchor::recent_events_s)
    long steps = 0;
};

// Runs the glacier for `duration_s` under a constant mélange force, from an
// extension of `icebergs` icebergs (l = icebergs l_b) with F(0) = F_m.
// F(0) = F_m unless initial_force_N_m is given (the filtered force then
// relaxes towards F_m over glacier.terminus.force_filter_time_s).
Calving run_at(const GlacierParams& p, double force_N_m, double icebergs, double duration_s,
               double initial_force_N_m = -1.0) {
    const Drivers drivers = constant_force(force_N_m);
    InitialGlacier init;
    init.extension_length_m = icebergs * p.calving.aspect_ratio * diagnose(p, {}, initial_state(p, 0.0, {})).h_g_m;
    GlacierModel g(p, NumericsParams{}, initial_state(p, initial_force_N_m >= 0.0 ? initial_force_N_m : force_N_m, init));
    g.advance(duration_s, drivers);  // the runaway guard would throw from here
    Calving c;
    for (const CalvingEventRecord& e : g.events()) c.times_s.push_back(e.time_s);
    for (std::size_t k = 1; k < c.times_s.size(); ++k)
        c.min_separation_s = std::min(c.min_separation_s, c.times_s[k] - c.times_s[k - 1]);
    for (std::size_t k = 0; k < c.times_s.size(); ++k) {
        const auto end = std::upper_bound(c.times_s.begin(), c.times_s.end(), c.times_s[k] + day);
        c.most_in_a_day = std::max(c.most_in_a_day, static_cast<std::size_t>(end - c.times_s.begin()) - k);
    }
    c.guard_window = g.anchor().recent_events_s.size();
    c.steps = g.stats().steps;
    return c;
}

}  // namespace

TEST_CASE("hard case: a glacier exactly on its calving threshold does not chatter", "[glacier][hard]") {
    const GlacierParams p = frozen_glacier();
    const double F_crit = critical_force_N_m(p);
    // Ten icebergs ready at the start: a cascade at the refractory interval
    // (the most events the AND rule allows), then one event per l_b / u_g
    // (264 m at 40 m/day: 6.6 days) as the front re-advances.
    const double duration = 30.0 * day;
    const Calving at = run_at(p, F_crit, 10.0, duration);
    const Calving below = run_at(p, F_crit * (1.0 - 1e-9), 10.0, duration);
    const Calving above = run_at(p, F_crit * (1.0 + 1e-9), 10.0, duration);
    WARN("F_crit " << F_crit << " N/m; at the threshold " << at.times_s.size() << " events, min separation "
                   << at.min_separation_s << " s, most in a day " << at.most_in_a_day << ", steps " << at.steps
                   << "; below " << below.times_s.size() << " events, steps " << below.steps << "; above "
                   << above.times_s.size() << " events, steps " << above.steps);
    // g2 = 0 counts as reached (>= 0): on the threshold the mélange does
    // not hold the iceberg, as just below it.
    CHECK(at.times_s.size() == below.times_s.size());
    REQUIRE(at.times_s.size() >= 10);
    for (std::size_t k = 0; k < at.times_s.size(); ++k) CHECK(at.times_s[k] == Approx(below.times_s[k]).margin(1.0));
    // the cascade at the refractory interval, never closer (no double firing at one root)
    CHECK(at.min_separation_s >= p.calving.refractory_time_s * (1.0 - 1e-9));
    CHECK(at.times_s[1] - at.times_s[0] == Approx(p.calving.refractory_time_s).epsilon(1e-6));
    // The guard's count: at most one event per refractory time in a day
    // (24 + 1), far below the default guard of 100 per day.
    CHECK(at.most_in_a_day <= 25);
    CHECK(static_cast<double>(at.most_in_a_day) < p.calving.max_events_per_day);
    CHECK(at.guard_window <= 25);
    // A root found again and again at one time would cost solver steps:
    // the threshold run takes no more than twice the steps of the run just
    // below it, which crosses nothing at g2.
    CHECK(at.steps <= 2 * below.steps);
    // Just above the threshold the mélange holds every iceberg.
    CHECK(above.times_s.empty());
}

TEST_CASE("hard case: the event root on the threshold is located once per crossing", "[glacier][hard]") {
    // The solver alone on the glacier's system (no event map), with g2
    // identically zero: only g1 (l reaching l_b, at 3.3 days from half an
    // iceberg) may cross, once. A root function that is exactly zero must
    // not be reported again and again.
    const GlacierParams p = frozen_glacier();
    const double F_crit = critical_force_N_m(p);
    const Drivers drivers = constant_force(F_crit);
    InitialGlacier init;
    init.extension_length_m = 0.5 * p.calving.aspect_ratio * diagnose(p, {}, initial_state(p, 0.0, {})).h_g_m;
    const GlacierState s0 = initial_state(p, F_crit, init);
    double last_event_s = 0.0;  // g3 crosses upward at the refractory time
    SolverOptions o;
    o.rtol = 1e-6;
    o.atol = 1e-6 * slot_scales(p, s0);
    o.max_step_s = day;
    for (const SolverKind kind : {SolverKind::cvode, SolverKind::rosenbrock4}) {
        INFO(solver_name(kind));
        const auto solver = make_solver(kind, glacier_system(p, &drivers, &last_event_s), o, 0.0, pack(s0));
        double t = 0.0;
        Vector y = pack(s0);
        std::vector<int> roots;
        std::vector<std::array<int, 3>> found;
        std::vector<double> found_at;
        while (t < 10.0 * day && found.size() < 100) {
            if (solver->advance(10.0 * day, t, y, roots) == StepOutcome::root_found) {
                found.push_back({roots[0], roots[1], roots[2]});
                found_at.push_back(t);
            }
        }
        std::size_t g1 = 0, g2 = 0, g3 = 0;
        for (const auto& r : found) g1 += r[0] != 0, g2 += r[1] != 0, g3 += r[2] != 0;
        WARN(solver_name(kind) << ": " << found.size() << " root returns, g1 " << g1 << ", g2 " << g2 << ", g3 " << g3
                               << (found_at.empty() ? "" : ", first at " + std::to_string(found_at[0]) + " s"));
        CHECK(t == 10.0 * day);
        CHECK(g2 == 0);
        CHECK(g1 == 1);
        CHECK(g3 == 1);
        CHECK(found.size() <= 2);
    }
}

TEST_CASE("hard case: a glacier whose threshold moves, and a force that creeps onto it", "[glacier][hard]") {
    SECTION("two-stage: F_crit follows h_g as the grounding line moves, F_m holds its start value") {
        const GlacierParams p = glacier_preset("jakobshavn-like");
        const double F_crit = critical_force_N_m(p);
        const Calving c = run_at(p, F_crit, 10.0, 60.0 * day);
        WARN("two-stage at F_crit(0) = " << F_crit << " N/m: " << c.times_s.size() << " events, min separation "
                                         << c.min_separation_s << " s, most in a day " << c.most_in_a_day);
        CHECK(c.min_separation_s >= p.calving.refractory_time_s * (1.0 - 1e-9));
        CHECK(c.most_in_a_day <= 25);
    }
    SECTION("level 0: the filtered force decays from 2 F_crit towards F_crit, reaching it only to round-off") {
        // F - F_crit = F_crit exp(-t / tau_F) falls below round-off of F_crit
        // after ~37 tau_F (18 days): from then on g2 sits at 0 or one ulp
        // either side. Whatever it does there, the events keep the
        // refractory time and the guard stays silent.
        const GlacierParams p = frozen_glacier();
        const double F_crit = critical_force_N_m(p);
        const Calving c = run_at(p, F_crit, 10.0, 60.0 * day, 2.0 * F_crit);
        WARN("creeping onto F_crit: " << c.times_s.size() << " events"
                                      << (c.times_s.empty() ? "" : ", first at " + std::to_string(c.times_s[0] / day) +
                                                                       " days")
                                      << ", min separation " << c.min_separation_s << " s, most in a day "
                                      << c.most_in_a_day << ", steps " << c.steps);
        CHECK(c.min_separation_s >= p.calving.refractory_time_s * (1.0 - 1e-9));
        CHECK(c.most_in_a_day <= 25);
        // Exactly, F stays above F_crit and nothing calves; the solver's F
        // carries a relative error of order rtol (1e-6), so it may reach F_crit
        // once F - F_crit is that small, not before F - F_crit < 10 rtol F_crit,
        // at tau_F ln(1e5) = 5.8 days (measured: 7.6 days).
        if (!c.times_s.empty()) CHECK(c.times_s[0] >= p.terminus.force_filter_time_s * std::log(1e5));
    }
}
