#pragma once
// fjord sweep --slurm DIR: a SLURM job-array script, one array task per
// member of DIR/members.tsv (task i runs the member of index i).
//
// Checkpoints: SLURM sends the batch shell SIGTERM 300 s before the time
// limit (--signal=B:TERM@300); the script passes it on to fjord run, which
// writes <out>.ckpt and exits 75; the script then requeues its own task
// (scontrol requeue), and the requeued task, finding the checkpoint,
// continues with fjord run --resume <out>.ckpt. A task whose result exists
// exits at once, so submitting the script again runs only what is left.
#include <filesystem>
#include <string>

#include "ensemble/members.hpp"
#include "ensemble/sweep_file.hpp"

namespace fjord::ensemble {

// s quoted for bash: 'text', with each ' written as '\''.
std::string shell_quote(const std::string& s);

// The script. fjord: the program the tasks run (absolute); dir: absolute.
std::string sbatch_script(const SweepConfig& sweep, const MemberList& list, const std::filesystem::path& fjord,
                          const std::filesystem::path& dir);

}  // namespace fjord::ensemble
