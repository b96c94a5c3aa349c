#pragma once
// Internal to the scenario loader: the resource bounds (common/fjord/limits.hpp)
// of the counts that follow from the keys alone, checked with the cross-key
// checks, before any work.
#include <string>
#include <vector>

#include "config/scenario.hpp"

namespace fjord::config::detail {

// One message per count above its limit, naming the keys, the count, the
// limit and the fix; only the counts of the models the run uses.
std::vector<std::string> resource_problems(const ScenarioConfig& c);

// Expected number of icebergs the builder draws for an area of `area_m2` at
// `packing_fraction`, from the size distribution truncated to its window
// (the mean of r^2 of the truncated log-normal, in closed form).
double expected_iceberg_count(const melange::SizeDistribution& s, double area_m2, double packing_fraction);

}  // namespace fjord::config::detail
