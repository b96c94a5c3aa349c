#pragma once
// `fjord run` and `fjord bench`: the one run loop (run.cpp) for every kind
// of run, its progress line, output and summary.
#include <cstddef>
#include <functional>
#include <string>

#include "config/scenario.hpp"
#include "io/checkpoint.hpp"
#include "io/compare.hpp"

namespace fjord::coupling {

struct RunSummary {
    double simulated_s = 0, wall_s = 0, particle_steps_per_s = 0;
    std::size_t steps = 0, elements = 0, snapshots = 0;
    std::string text;  // the end summary: a few aligned lines
    // The run stopped at a request after writing its checkpoint (the result
    // stays .partial; fjord run --resume goes on from there).
    bool stopped = false;
};

// What the run loop is asked between its passes (fjord run's signals).
enum class Request { none, checkpoint, checkpoint_and_stop };

// Checkpoints (io/checkpoint.hpp) go to <output.path>.ckpt, between two
// passes of the loop, replacing the previous one; the finished run removes
// its checkpoint once the result is published.
struct RunOptions {
    double checkpoint_every_wall_s = 0.0;       // 0: never
    double checkpoint_every_simulated_s = 0.0;  // 0: never
    std::function<Request(double t_s)> requests;  // polled after every pass (ending at t_s); empty: none
    // A checkpoint to continue (its scenario is cfg: scenario_of), appending
    // to its result's .partial; the result is then bit for bit the
    // uninterrupted run's (same threads), apart from wall-clock fields and
    // the run log, which says where the run was resumed.
    const io::Checkpoint* resume = nullptr;
};

// Runs the scenario and writes the result to cfg.output.path (atomically: see io/result_file.hpp).
RunSummary run_scenario(const config::ScenarioConfig& cfg, const RunOptions& options = {});

// The scenario a checkpoint was written by, for run_scenario's resume.
// InputError, naming the fix, if this program is not the one that wrote it
// (another version could not continue it bit for bit), or if
// checkpoint_path is not <output.path>.ckpt of that scenario seen from the
// working directory (output paths are relative to it).
config::ScenarioConfig scenario_of(const io::Checkpoint& checkpoint, const std::filesystem::path& checkpoint_path);

struct BenchResult {
    double particle_steps_per_s = 0, wall_s = 0;
    double dt_s = 0;                    // the step at the end (it follows the scene)
    double time_scale = 1;              // melange.time_scale.value when fixed, else 1
    double simulated_s_per_wall_s = 0;  // simulated time (time_scale x dt per step) of the timed steps over their wall time
    std::size_t elements = 0, contacts = 0, bonds = 0, steps = 0;
    std::uint64_t step_changes = 0;     // times dt changed during the timed steps
    std::string step_limit;             // the stable step at the end and what sets it
    int threads = 0;
    double build_s = 0;  // wall time of building (or importing) the scene and the model
    // The growth of the resident set from before the scene was built to after
    // the timed steps, over the elements (process_memory.hpp): what one
    // element costs in memory, lists and buffers included. Small scenes give
    // noise (pages of the allocator and the thread pool).
    double bytes_per_element = 0;
    std::uint64_t peak_resident_bytes = 0;  // the process's peak, scene building included
    // particle_steps_per_s=<x> elements=<N> contacts=<C> bonds=<B> threads=<T> steps=<S>
    // dt_s=<dt> simulated_s_per_wall_s=<r> step_changes=<n> build_s=<b>
    // bytes_per_element=<m> peak_rss_bytes=<p> (new fields go at the end: scripts parse the line)
    std::string line() const;
};

// Times `steps` DEM steps (after a short warm-up) on the scenario's initial scene, without output.
BenchResult bench_scenario(const config::ScenarioConfig& cfg, std::size_t steps);

// `fjord rerun FILE.h5`: the scenario recorded in FILE run again (its
// resolved scenario: seed, threads and every key as they were) to `out`,
// without a state file, and the two results compared dataset by dataset.
struct Rerun {
    RunSummary summary;
    io::Comparison comparison;
    std::string note;  // e.g. that FILE was written by another program version
};
Rerun rerun(const std::filesystem::path& result, const std::filesystem::path& out);

// Events per 365-day model year, year 1 first, over [0, end_time_s].
std::vector<std::size_t> events_per_year(const std::vector<double>& event_times_s, double end_time_s);

}  // namespace fjord::coupling
