// The glacier cases of the work-precision report; what they are in odebench_glacier.hpp.
#include "bench/odebench_glacier.hpp"

#include "config/scenario.hpp"
#include "coupling/models.hpp"
#include "fjord/units.hpp"
#include "glacier/glacier_model.hpp"

namespace fjord::bench {
namespace {

using glacier::SolverKind;

// The surrogate mélange on the seasonal sea-ice cycle, with summer melt.
config::ForcingConfig seasonal_forcing() {
    config::ForcingConfig f;
    f.stand_in.kind = forcing::StandInKind::surrogate;
    f.sea_ice.mode = forcing::SeaIceMode::seasonal;
    f.melt.peak_m_per_day = 2.0;
    return f;
}

BenchRun run_glacier(const glacier::GlacierParams& p, double years, SolverKind kind, double rtol) {
    const glacier::Drivers d = coupling::stand_in_drivers(seasonal_forcing());
    glacier::NumericsParams n;
    n.solver = kind;
    n.rtol = rtol;
    glacier::GlacierModel g(p, n, glacier::initial_state(p, d.melange_force_N_m(0.0), {}));
    g.advance(years * units::seconds_per_year, d);
    return BenchRun{glacier::pack(g.state()), g.stats(), 0.0};
}

BenchCase glacier_case(const char* name, glacier::CalvingVariant variant, double years) {
    glacier::GlacierParams p = glacier::glacier_preset("jakobshavn-like");
    p.calving.variant = variant;
    BenchCase c;
    c.problem = name;
    c.solvers = {SolverKind::cvode, SolverKind::rosenbrock4, SolverKind::dopri5};
    c.rtols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
    c.error_scale = glacier::slot_scales(p, glacier::steady_state(p));  // the scales of the tolerances
    c.run = [p, years](SolverKind kind, double rtol) { return run_glacier(p, years, kind, rtol); };
    c.reference = [p, years] { return run_glacier(p, years, SolverKind::cvode, 1e-11); };
    return c;
}

}  // namespace

std::vector<BenchCase> glacier_bench_cases() {
    return {glacier_case("glacier-events-1yr", glacier::CalvingVariant::event, 1.0),
            glacier_case("glacier-continuous-10yr", glacier::CalvingVariant::continuous, 10.0)};
}

}  // namespace fjord::bench
