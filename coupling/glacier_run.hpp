#pragma once
// `fjord run` for glacier-only scenarios (melange.model = surrogate,
// prescribed or none): the glacier runs with its mélange stand-in, writes
// /glacier/* every output.glacier_interval_s and /events/* for every calving
// event, and prints the number of events in each model year.
#include "coupling/run.hpp"
#include "coupling/scenario.hpp"
#include "glacier/glacier_model.hpp"

namespace fjord::coupling {

RunSummary run_glacier_scenario(const ScenarioConfig& cfg);

// The glacier of a scenario at t = 0, ready to advance.
std::unique_ptr<glacier::GlacierModel> make_glacier(const ScenarioConfig& cfg);

// Events per 365-day model year, year 1 first, over [0, end_time_s].
std::vector<std::size_t> events_per_year(const std::vector<glacier::CalvingEventRecord>& events, double end_time_s);

}  // namespace fjord::coupling
