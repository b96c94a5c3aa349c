#pragma once
// `fjord run` and `fjord bench`: the one run loop (run.cpp) for every kind
// of run, its progress line, output and summary.
#include <cstddef>
#include <string>

#include "config/scenario.hpp"

namespace fjord::coupling {

struct RunSummary {
    double simulated_s = 0, wall_s = 0, particle_steps_per_s = 0;
    std::size_t steps = 0, elements = 0, snapshots = 0;
    std::string text;  // the end summary: a few aligned lines
};

// Runs the scenario and writes the result to cfg.output.path (atomically: see io/result_file.hpp).
RunSummary run_scenario(const config::ScenarioConfig& cfg);

struct BenchResult {
    double particle_steps_per_s = 0, wall_s = 0;
    std::size_t elements = 0, contacts = 0, bonds = 0, steps = 0;
    int threads = 0;
    std::string line() const;  // particle_steps_per_s=<x> elements=<N> contacts=<C> bonds=<B> threads=<T> steps=<S>
};

// Times `steps` DEM steps (after a short warm-up) on the scenario's initial scene, without output.
BenchResult bench_scenario(const config::ScenarioConfig& cfg, std::size_t steps);

// Events per 365-day model year, year 1 first, over [0, end_time_s].
std::vector<std::size_t> events_per_year(const std::vector<double>& event_times_s, double end_time_s);

}  // namespace fjord::coupling
