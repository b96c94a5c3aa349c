#pragma once
// Sweep files (fjord sweep SWEEP.toml): an ensemble of runs of one base
// scenario, as plain validated structs (ARCHITECTURE rule 4, like scenario
// files). Schema:
//
//     [sweep]
//     base = "buttressing_vs_sea_ice.toml"   # the scenario, relative to this file (required)
//     out_dir = "results/sweep"              # where members write, relative to the working directory
//     seeds = [1, 2, 3]                      # run.seed of each member (required, >= 1 seed)
//     checkpoint_every = "30min"             # fjord run --checkpoint-every of each member
//     average_from_s = 1.5e6                 # collect: the force's averaging window starts here
//                                            # (simulated s; default: half-way through each run)
//     [set]                                  # scenario key = one value, the same for every member
//     "melange.time_scale.mode" = "fixed"
//     [values]                               # scenario key = list of values (required, >= 1 key)
//     "melange.sea_ice.thickness_m" = [0.0, 0.5, 1.0]
//     melange.channel.shape = ["straight", "narrowed"]   # dotted keys read the same
//     [slurm]                                # fjord sweep --slurm only; every key optional
//     time = "04:00:00"  cpus_per_task = 2  mem = "4G"  partition = "compute"  job_name = "sweep"
//
// The members are the cartesian product of the [values] lists (in file
// order, the first key varying slowest), times the seeds (fastest).
// Unknown keys are errors naming the key; each value is checked at load
// against its scenario key's own rule (type, range, words: config's
// key_rules()), each message naming the key, the value and what is allowed.
// Cross-key checks need a whole member: expand_members (members.hpp) loads
// each member's scenario.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fjord::ensemble {

// One swept scenario key and its values, each as TOML text ("0.5",
// "\"narrowed\"", "true", "[0.0, 1.0]"), the text a --set takes.
struct SweptKey {
    std::string key;
    std::vector<std::string> values;
    std::string units;  // from the key's meaning ("[m]" -> "m"); "1" without one, "text" for non-numbers
    bool numeric = false;  // every value a number (the summary stores them as float64)
};

// [slurm]: SBATCH resources. Empty text: not written (the cluster's default).
struct SlurmResources {
    std::string time = "04:00:00";  // --time: [days-]hours:minutes:seconds, or minutes
    std::optional<int> cpus_per_task;  // default: the largest run.threads of the members
    std::string mem;                // --mem: a size with K, M, G or T (e.g. 4G)
    std::string partition;
    std::string job_name;           // default: the sweep file's stem
};

struct SweepConfig {
    std::filesystem::path file;      // the sweep file, absolute
    std::filesystem::path base;      // the base scenario, absolute
    std::filesystem::path out_dir;   // as given (relative to the working directory); may be empty
    std::vector<std::uint64_t> seeds;
    std::string checkpoint_every = "30min";
    std::optional<double> average_from_s;  // start of collect's averaging window
    std::vector<std::string> fixed;  // [set]: key=value (TOML text), in file order, before the swept keys
    std::vector<SweptKey> keys;      // in file order
    SlurmResources slurm;
};

// Throws fjord::InputError listing every problem (file problems in line order).
SweepConfig load_sweep(const std::filesystem::path& file);
SweepConfig load_sweep_text(const std::string& toml_text, const std::filesystem::path& file);

}  // namespace fjord::ensemble
