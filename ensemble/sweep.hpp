#pragma once
// The two commands of fjord sweep, so that app/main.cpp only parses:
//   fjord sweep SWEEP.toml [--out DIR] [--jobs N]   runs the members locally
//   fjord sweep SWEEP.toml --slurm DIR              writes DIR/members.tsv and DIR/sweep.sbatch
//   fjord sweep collect DIR [--rerun] [--jobs N]    DIR/summary.csv and DIR/summary.h5
// Each returns the program's exit status: 0 done, 1 members failed, 75
// stopped by a signal (members keep their checkpoints); bad input throws
// fjord::InputError (status 2).
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>

namespace fjord::ensemble {

struct SweepOptions {
    std::filesystem::path file;
    std::optional<std::filesystem::path> out_dir;    // overrides sweep.out_dir
    std::optional<std::filesystem::path> slurm_dir;  // write the job array there instead of running
    int jobs = 1;
    std::filesystem::path program;   // the fjord binary members run (the script names it resolved)
    std::function<bool()> stop_requested;
    std::ostream* out = nullptr;     // what the command prints
};

int run_sweep(const SweepOptions& o);

struct CollectOptions {
    std::filesystem::path dir;
    bool rerun = false;              // run the members that are not complete first
    int jobs = 1;
    std::filesystem::path program;
    std::function<bool()> stop_requested;
    std::ostream* out = nullptr;
};

int collect_sweep(const CollectOptions& o);

}  // namespace fjord::ensemble
