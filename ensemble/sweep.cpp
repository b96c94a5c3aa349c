#include "ensemble/sweep.hpp"

#include <sys/stat.h>

#include <ostream>

#include "ensemble/collect.hpp"
#include "ensemble/members.hpp"
#include "ensemble/runner.hpp"
#include "ensemble/slurm.hpp"
#include "ensemble/sweep_file.hpp"
#include "fjord/error.hpp"
#include "io/atomic_file.hpp"

namespace fjord::ensemble {
namespace {

namespace fs = std::filesystem;

// DIR/members.tsv, refusing a directory that holds another sweep's list:
// its members' files would be taken for this sweep's. A list that runs the
// same members (same_members) is kept as it is.
void write_members(const fs::path& dir, const MemberList& list) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir))
        throw InputError(std::string("cannot create the sweep directory ") + dir.string() + (ec ? std::string(": ") + ec.message() : std::string()));
    const fs::path file = dir / "members.tsv";
    if (fs::exists(file)) {
        if (same_members(read_members_tsv(file), list)) return;
        throw InputError(file.string() +
                         " lists other members (another sweep file, or this one changed): give another output "
                         "directory, or move that one away");
    }
    io::write_file_atomically(file, members_tsv(list), "member list");
}

}  // namespace

int run_sweep(const SweepOptions& o) {
    const SweepConfig sweep = load_sweep(o.file);
    if (o.slurm_dir && o.out_dir)
        throw InputError("--slurm DIR is the sweep's directory: leave out --out (or give the same directory to --slurm)");
    std::optional<fs::path> dir = o.slurm_dir ? o.slurm_dir : o.out_dir;
    if (!dir && !sweep.out_dir.empty()) dir = sweep.out_dir;
    if (!dir) throw InputError(o.file.string() + ": no output directory: set sweep.out_dir, or give --out DIR");
    const fs::path abs = fs::weakly_canonical(fs::absolute(*dir));
    const MemberList list = expand_members(sweep, abs);
    write_members(abs, list);
    std::ostream& out = *o.out;
    if (o.slurm_dir) {
        const fs::path script = abs / "sweep.sbatch";
        // The tasks run the program by its absolute path (/proc/self/exe resolved).
        io::write_file_atomically(script, sbatch_script(sweep, list, fs::canonical(o.program), abs), "SLURM script");
        fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                        fs::perm_options::add);
        out << "wrote " << (abs / "members.tsv").string() << " (" << list.members.size() << " members) and "
            << script.string() << "\nsubmit: sbatch " << shell_quote(script.string())
            << "\nthen:   fjord sweep collect " << shell_quote(abs.string()) << "\n";
        return 0;
    }
    out << "sweep " << o.file.string() << ": " << list.members.size() << " members in " << abs.string() << ", "
        << o.jobs << " at a time" << std::endl;
    const RunReport report = run_members(list, {}, {o.program, abs, o.jobs, o.stop_requested, &out});
    out << report.text(list, abs);
    return report.exit_code();
}

int collect_sweep(const CollectOptions& o) {
    const fs::path dir = fs::weakly_canonical(fs::absolute(o.dir));
    std::ostream& out = *o.out;
    int status = 0;
    if (o.rerun) {
        const Summary before = summarise(dir);
        std::vector<std::size_t> which;
        for (const SummaryRow& r : before.rows)
            if (r.status != MemberStatus::complete) which.push_back(r.member->index);
        if (which.empty()) {
            out << "every member is complete: nothing to run again\n";
        } else {
            out << "running " << which.size() << " members that are not complete, " << o.jobs << " at a time"
                << std::endl;
            const RunReport report = run_members(before.list, which, {o.program, dir, o.jobs, o.stop_requested, &out});
            out << report.text(before.list, dir);
            status = report.exit_code();
        }
    }
    const Summary summary = summarise(dir);
    write_summary(summary, dir);
    out << summary.text() << "wrote " << (dir / "summary.csv").string() << " and " << (dir / "summary.h5").string()
        << "\n";
    return status;
}

}  // namespace fjord::ensemble
