#pragma once
// The local runner of a sweep: each member is a separate `fjord run`
// process, `jobs` at a time. A member with a result (<name>.h5, which fjord
// run writes only when complete) is skipped, so running a sweep again
// resumes it; a member with a checkpoint (<name>.h5.ckpt) continues from it
// (fjord run --resume); a .partial that a run left without a checkpoint is
// moved aside to <name>.h5.partial.old (fjord run refuses to start over
// one) and the member starts again. Each attempt appends its output to
// <name>.log and a line to <name>.attempts.tsv; a member that fails is
// reported with its exit status, its log and the log's last line, and the
// others go on.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "ensemble/members.hpp"
#include "ensemble/process.hpp"

namespace fjord::ensemble {

struct RunnerOptions {
    std::filesystem::path program;  // the fjord binary (running_program() in the program itself)
    std::filesystem::path dir;      // the sweep's directory, absolute
    int jobs = 1;                   // members at a time
    // Polled between member checks; true once: each running member gets
    // SIGTERM (it writes its checkpoint and exits 75), none is started.
    std::function<bool()> stop_requested;
    std::ostream* progress = nullptr;  // a line per member started and ended
};

enum class Outcome { skipped, complete, failed, stopped };

struct MemberRun {
    std::size_t index = 0;
    Outcome outcome = Outcome::skipped;
    ExitStatus status;
    double wall_s = 0;
    std::string last_log_line;  // of a failed member
};

struct RunReport {
    std::vector<MemberRun> runs;  // in member order
    std::size_t count(Outcome o) const;
    // 0 all complete, 1 some failed (how many is in the text), 75 stopped by a signal.
    int exit_code() const;
    std::string text(const MemberList& list, const std::filesystem::path& dir) const;
};

// Runs the members of `which` (indices into list.members; empty: all).
RunReport run_members(const MemberList& list, const std::vector<std::size_t>& which, const RunnerOptions& options);

// The command line (without the program) that runs or continues member m.
std::vector<std::string> member_arguments(const MemberList& list, const Member& m, const std::filesystem::path& dir);

}  // namespace fjord::ensemble
