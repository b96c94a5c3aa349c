// The glacier cases of the work-precision report; what they are in odebench_glacier.hpp.
#include "coupling/odebench_glacier.hpp"

#include "fjord/units.hpp"
#include "glacier/glacier_model.hpp"

namespace fjord::coupling {
namespace {

using glacier::SolverKind;

constexpr double year_s = 365.0 * units::seconds_per_day;

glacier::GlacierForcing seasonal_forcing() {
    glacier::GlacierForcing f;
    f.melange = glacier::MelangeStandIn::surrogate;
    f.sea_ice.mode = glacier::SeaIceMode::seasonal;
    f.melt.peak_m_per_day = 2.0;
    return f;
}

BenchRun run_glacier(const glacier::GlacierParams& p, double years, SolverKind kind, double rtol) {
    const glacier::GlacierForcing f = seasonal_forcing();
    glacier::NumericsParams n;
    n.solver = kind;
    n.rtol = rtol;
    glacier::GlacierModel g(p, f, n, glacier::initial_state(p, f, {}));
    g.advance(years * year_s);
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

}  // namespace fjord::coupling
