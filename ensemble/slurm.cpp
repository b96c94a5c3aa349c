#include "ensemble/slurm.hpp"

#include <algorithm>

namespace fjord::ensemble {
namespace {

// An #SBATCH line is parsed by sbatch, not by bash: a path goes there only
// when it needs no quoting at all.
bool plain_path(const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](char ch) {
        return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '/' ||
               ch == '.' || ch == '_' || ch == '-' || ch == '+';
    });
}

// The part of the script that is the same for every sweep: pick the
// member's line, skip a complete member, resume or start it, pass the
// SIGTERM on, record the attempt, requeue after a checkpoint.
constexpr const char* k_task_body = R"bash(task=${SLURM_ARRAY_TASK_ID:?run this script with sbatch: it is a job array}
line=$(awk -F '\t' -v i="$task" '$1 == i' "$dir/members.tsv")
if [ -z "$line" ]; then
  echo "fjord sweep: no member $task in $dir/members.tsv" >&2
  exit 2
fi
IFS=$'\t' read -r -a fields <<< "$line"
name=${fields[1]}
out="$dir/$name.h5"
log="$dir/$name.log"
if [ -e "$out" ]; then
  echo "fjord sweep: $name is complete ($out)"
  exit 0
fi
if [ -e "$out.ckpt" ]; then
  kind=resume
  cmd=("$fjord" run --resume "$out.ckpt" --checkpoint-every "$checkpoint_every")
else
  kind=fresh
  # fjord run refuses to start over a .partial: one without a checkpoint is of no use
  if [ -e "$out.partial" ]; then mv -f -- "$out.partial" "$out.partial.old"; fi
  cmd=("$fjord" run "$base" --out "$out" --checkpoint-every "$checkpoint_every")
  for s in "${fields[@]:2}"; do cmd+=(--set "$s"); done
fi
printf '# fjord sweep %s: job %s, task %s on %s: %s\n' "$(date -u '+%F %T UTC')" \
  "${SLURM_ARRAY_JOB_ID:-?}" "$task" "$(hostname)" "${cmd[*]}" >> "$log"
cd "$dir" || exit 1
start=$EPOCHREALTIME
"${cmd[@]}" >> "$log" 2>&1 &
pid=$!
# --signal=B:TERM@300 reaches this shell only: pass it to fjord run, which
# writes "$out.ckpt" and exits 75. wait returns early when the trap runs;
# then wait again for fjord's own status.
trapped=0
trap 'trapped=1; kill -TERM "$pid" 2>/dev/null' TERM
status=0
wait "$pid" || status=$?
while [ "$trapped" = 1 ] && [ "$status" -gt 128 ]; do
  trapped=0
  status=0
  wait "$pid" || status=$?
done
wall=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.3f", b - a }')
printf '%s\t%s\t%s\n' "$kind" "$status" "$wall" >> "$dir/$name.attempts.tsv"
if [ "$status" -eq 75 ]; then
  # Stopped after its checkpoint: the requeued task finds "$out.ckpt" and
  # continues with: fjord run --resume "$out.ckpt"
  echo "fjord sweep: $name stopped after its checkpoint; requeueing task $task"
  scontrol requeue "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}"
  exit 0
fi
if [ "$status" -ne 0 ]; then echo "fjord sweep: $name failed with exit status $status; log $log" >&2; fi
exit "$status"
)bash";

}  // namespace

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (const char ch : s) {
        if (ch == '\'')
            out += "'\\''";
        else
            out += ch;
    }
    return out + "'";
}

std::string sbatch_script(const SweepConfig& sweep, const MemberList& list, const std::filesystem::path& fjord,
                          const std::filesystem::path& dir) {
    int cpus = 1;
    for (const Member& m : list.members) cpus = std::max(cpus, m.threads);
    if (sweep.slurm.cpus_per_task) cpus = *sweep.slurm.cpus_per_task;
    const std::size_t n = list.members.size();
    std::string s = "#!/bin/bash\n";
    s += std::string("# fjord sweep ") + sweep.file.string() + ": " + std::to_string(n) +
         " members, one job-array task each (written by fjord sweep --slurm).\n";
    s += std::string("# Submit: sbatch ") + shell_quote((dir / "sweep.sbatch").string()) +
         "   (sbatch --array=0-" + std::to_string(n - 1) + "%8 ... runs at most 8 at a time)\n";
    s += std::string("# Then: fjord sweep collect ") + shell_quote(dir.string()) + "\n";
    s += std::string("#SBATCH --job-name=") + sweep.slurm.job_name + "\n";
    s += std::string("#SBATCH --array=0-") + std::to_string(n - 1) + "\n";
    s += std::string("#SBATCH --time=") + sweep.slurm.time + "\n";
    s += std::string("#SBATCH --cpus-per-task=") + std::to_string(cpus) + "\n";
    s += "#SBATCH --ntasks=1\n";
    if (!sweep.slurm.mem.empty()) s += std::string("#SBATCH --mem=") + sweep.slurm.mem + "\n";
    if (!sweep.slurm.partition.empty()) s += std::string("#SBATCH --partition=") + sweep.slurm.partition + "\n";
    if (plain_path(dir.string())) s += std::string("#SBATCH --output=") + dir.string() + "/slurm-%A_%a.out\n";
    s += "#SBATCH --open-mode=append\n";
    s += "#SBATCH --signal=B:TERM@300\n";
    s += "#SBATCH --requeue\n";
    s += "set -u\n";
    s += std::string("fjord=") + shell_quote(fjord.string()) + "\n";
    s += std::string("dir=") + shell_quote(dir.string()) + "\n";
    s += std::string("base=") + shell_quote(list.base.string()) + "\n";
    s += std::string("checkpoint_every=") + shell_quote(list.checkpoint_every) + "\n";
    s += k_task_body;
    return s;
}

}  // namespace fjord::ensemble
