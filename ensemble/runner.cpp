#include "ensemble/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <deque>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fjord/output_names.hpp"

namespace fjord::ensemble {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// fjord run's status after a stop request and its checkpoint (main.cpp).
constexpr int k_stopped_status = 75;

void write_all(int fd, const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0) throw std::runtime_error("cannot write a sweep log");
        done += static_cast<std::size_t>(n);
    }
}

std::string now_text() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
    return buf;
}

std::string last_line(const fs::path& file) {
    std::ifstream in(file);
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    return last;
}

struct Running {
    std::size_t index;
    std::unique_ptr<ChildProcess> child;
    Clock::time_point start;
    bool resumed;
};

}  // namespace

std::vector<std::string> member_arguments(const MemberList& list, const Member& m, const fs::path& dir) {
    const fs::path out = result_path(dir, m);
    const fs::path ckpt = checkpoint_path_of(out);
    if (fs::exists(ckpt)) return {"run", "--resume", ckpt.string(), "--checkpoint-every", list.checkpoint_every};
    std::vector<std::string> args{"run", list.base.string(), "--out", out.string(), "--checkpoint-every",
                                  list.checkpoint_every};
    for (const std::string& s : m.sets) {
        args.push_back("--set");
        args.push_back(s);
    }
    return args;
}

std::size_t RunReport::count(Outcome o) const {
    std::size_t n = 0;
    for (const MemberRun& r : runs) n += r.outcome == o;
    return n;
}

int RunReport::exit_code() const {
    if (count(Outcome::failed) > 0) return 1;
    if (count(Outcome::stopped) > 0) return k_stopped_status;
    return 0;
}

std::string RunReport::text(const MemberList& list, const fs::path& dir) const {
    std::ostringstream out;
    out << "sweep " << dir.string() << ": " << runs.size() << " members: " << count(Outcome::complete) << " ran to completion, "
        << count(Outcome::skipped) << " already complete (skipped), " << count(Outcome::failed) << " failed, "
        << count(Outcome::stopped) << " stopped\n";
    for (const MemberRun& r : runs) {
        if (r.outcome != Outcome::failed && r.outcome != Outcome::stopped) continue;
        const Member& m = list.members[r.index];
        out << "  " << m.name << ": ";
        if (r.outcome == Outcome::stopped && r.wall_s == 0)
            out << "not started";
        else
            out << (r.outcome == Outcome::failed ? "failed, " : "stopped, ") << r.status.text() << ", log "
                << log_path(dir, m).string();
        if (!r.last_log_line.empty()) out << "\n      " << r.last_log_line;
        out << "\n";
    }
    if (count(Outcome::stopped) > 0)
        out << "stopped members continue from their checkpoints when the sweep runs again\n";
    return out.str();
}

RunReport run_members(const MemberList& list, const std::vector<std::size_t>& which, const RunnerOptions& options) {
    std::vector<std::size_t> indices = which;
    if (indices.empty())
        for (const Member& m : list.members) indices.push_back(m.index);
    RunReport report;
    std::deque<std::size_t> queue;
    for (const std::size_t i : indices) {
        const Member& m = list.members.at(i);
        if (fs::exists(result_path(options.dir, m)))
            report.runs.push_back({i, Outcome::skipped, {}, 0, {}});
        else
            queue.push_back(i);
    }
    std::ostream* progress = options.progress;
    const std::size_t total = queue.size();
    std::size_t finished = 0;
    std::vector<Running> running;
    bool stopping = false;
    const auto start = [&](std::size_t i) {
        const Member& m = list.members[i];
        const fs::path out = result_path(options.dir, m);
        const FileDescriptor log = open_for_append(log_path(options.dir, m));
        const fs::path partial = partial_path_of(out);
        const bool resumed = fs::exists(checkpoint_path_of(out));
        if (!resumed && fs::exists(partial)) {
            fs::path old = partial;
            old += ".old";
            fs::rename(partial, old);
            write_all(log.get(), std::string("# fjord sweep: no checkpoint; moved the unfinished ") + partial.string() + " to " +
                                     old.string() + " and started again\n");
        }
        const std::vector<std::string> args = member_arguments(list, m, options.dir);
        std::error_code ec;  // the log names the binary itself, not /proc/self/exe
        const fs::path shown = fs::canonical(options.program, ec);
        std::string command = ec ? options.program.string() : shown.string();
        for (const std::string& a : args) command += std::string(" '") + a + "'";
        write_all(log.get(), std::string("# fjord sweep ") + now_text() + ": " + command + "\n");
        running.push_back({i, std::make_unique<ChildProcess>(options.program, args, log.get()), Clock::now(), resumed});
        if (progress) *progress << "started " << m.name << (resumed ? " (resuming its checkpoint)" : "") << std::endl;
    };
    while (!queue.empty() || !running.empty()) {
        if (!stopping && options.stop_requested && options.stop_requested()) {
            stopping = true;
            for (Running& r : running) r.child->terminate();
            if (progress) *progress << "stop requested: the running members write their checkpoints" << std::endl;
        }
        while (!stopping && !queue.empty() && static_cast<int>(running.size()) < options.jobs) {
            start(queue.front());
            queue.pop_front();
        }
        bool any = false;
        for (auto it = running.begin(); it != running.end();) {
            const std::optional<ExitStatus> s = it->child->poll();
            if (!s) {
                ++it;
                continue;
            }
            any = true;
            const Member& m = list.members[it->index];
            MemberRun r{it->index, Outcome::failed, *s,
                        std::chrono::duration<double>(Clock::now() - it->start).count(), {}};
            const bool published = fs::exists(result_path(options.dir, m));
            if (s->code == 0 && published) r.outcome = Outcome::complete;
            else if (s->code == k_stopped_status) r.outcome = Outcome::stopped;
            if (r.outcome == Outcome::failed) r.last_log_line = last_line(log_path(options.dir, m));
            std::ofstream(attempts_path(options.dir, m), std::ios::app)
                << (it->resumed ? "resume" : "fresh") << "\t" << s->code << "\t" << r.wall_s << "\n";
            ++finished;
            if (progress) {
                *progress << "[" << finished << "/" << total << "] " << m.name << ": ";
                if (r.outcome == Outcome::complete) *progress << "complete";
                if (r.outcome == Outcome::stopped) *progress << "stopped after its checkpoint";
                if (r.outcome == Outcome::failed)
                    *progress << "FAILED, " << s->text() << ", log " << log_path(options.dir, m).string();
                *progress << " (" << r.wall_s << " s)" << std::endl;
            }
            report.runs.push_back(std::move(r));
            it = running.erase(it);
        }
        if (stopping) {
            for (const std::size_t i : queue) report.runs.push_back({i, Outcome::stopped, {k_stopped_status, false, 0}, 0, {}});
            queue.clear();
        }
        if (!any && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::sort(report.runs.begin(), report.runs.end(), [](const MemberRun& a, const MemberRun& b) { return a.index < b.index; });
    return report;
}

}  // namespace fjord::ensemble
