#pragma once
// The glacier problems of `fjord odebench` (coupling/odebench.hpp):
//  - glacier-events-1yr: the Jakobshavn-like glacier of
//    scenarios/glacier_seasonal.toml (surrogate mélange on the seasonal sea-ice
//    cycle, summer melt) for one year with calving events;
//  - glacier-continuous-10yr: the same forcing for ten years with the
//    continuous calving variant.
// Each solver runs the whole GlacierModel (stops at forcing changes, roots,
// event maps, restarts); the error is taken on the final (H, L, V_e, F) and
// the running mass totals against CVODE at rtol 1e-11.
#include <vector>

#include "bench/odebench.hpp"

namespace fjord::bench {

std::vector<BenchCase> glacier_bench_cases();

}  // namespace fjord::bench
