// `fjord odebench`: measure, print, write CSV, plot, headline (coupling/odebench.hpp).
#include "bench/odebench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <system_error>

#include "fjord/error.hpp"
#include "fjord/output_names.hpp"

namespace fjord::bench {

using glacier::SolverKind;
using glacier::Vector;

namespace {

// One measured (or failed) run: a line of the table and of the CSV.
struct BenchRow {
    std::string problem;
    std::string solver;
    double rtol = 0;
    bool ok = false;
    double error = 0;
    double wall_s = 0;
    glacier::SolverStats stats;
    std::string status;  // "ok" or "failed: <reason>"
};

// A run shorter than this is repeated and the mean taken, so the figure is
// not timer noise; a longer one runs once.
constexpr std::chrono::milliseconds min_timed_total{20};
constexpr long max_repeats = 10000;

BenchRun timed_run(const BenchCase& c, SolverKind kind, double rtol) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    BenchRun first = c.run(kind, rtol);
    long repeats = 1;
    while (clock::now() - start < min_timed_total && repeats < max_repeats) {
        c.run(kind, rtol);
        ++repeats;
    }
    first.wall_s = std::chrono::duration<double>(clock::now() - start).count() / static_cast<double>(repeats);
    return first;
}

// One line: CSV fields and table cells must not break across lines.
std::string one_line(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    return text;
}

BenchRow measure(const BenchCase& c, SolverKind kind, double rtol, const Vector& reference) {
    BenchRow row;
    row.problem = c.problem;
    row.solver = glacier::solver_name(kind);
    row.rtol = rtol;
    const auto start = std::chrono::steady_clock::now();
    try {
        const BenchRun run = timed_run(c, kind, rtol);
        row.ok = true;
        row.error = mixed_error(run.final_state, reference, c.error_scale);
        row.wall_s = run.wall_s;
        row.stats = run.stats;
        row.status = "ok";
    } catch (const std::exception& e) {
        row.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        row.status = "failed: " + one_line(e.what());
    }
    return row;
}

std::string format(const char* pattern, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, pattern, value);
    return buffer;
}

std::string table_line(const BenchRow& r) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "%-12s %-12s %8.0e  ", r.problem.c_str(), r.solver.c_str(), r.rtol);
    std::string line = buffer;
    if (!r.ok) return line + r.status;
    std::snprintf(buffer, sizeof buffer, "%10.2e %11.3e %10ld %9ld %9ld", r.error, r.wall_s, r.stats.rhs_evals,
                  r.stats.jac_evals, r.stats.steps);
    return line + buffer;
}

const char* const table_header =
    "problem      solver           rtol       error      wall_s  rhs_evals jac_evals     steps";

std::string csv_quoted(const std::string& text) {
    std::string out = "\"";
    for (char ch : text) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return out + "\"";
}

std::string csv_line(const BenchRow& r) {
    std::string line = r.problem + "," + r.solver + "," + format("%.3e", r.rtol) + ",";
    if (r.ok) {
        line += format("%.6e", r.error) + "," + format("%.6e", r.wall_s) + "," + std::to_string(r.stats.rhs_evals) +
                "," + std::to_string(r.stats.jac_evals) + "," + std::to_string(r.stats.steps) + "," +
                std::to_string(r.stats.failed_steps);
    } else {
        line += "," + format("%.6e", r.wall_s) + ",,,,";
    }
    return line + "," + csv_quoted(r.status);
}

// Written under "<path>.partial" and renamed when complete, so a CSV at
// `path` is never a half-written one.
void write_csv(const std::filesystem::path& path, const std::vector<BenchRow>& rows) {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    const std::filesystem::path partial = partial_path_of(path);
    {
        std::ofstream file(partial);
        if (!file) throw std::runtime_error("odebench: cannot open " + partial.string() + " for writing");
        file << "problem,solver,rtol,error,wall_s,rhs_evals,jac_evals,steps,failed_steps,status\n";
        for (const BenchRow& r : rows) file << csv_line(r) << "\n";
        file.close();
        if (!file) throw std::runtime_error("odebench: writing " + partial.string() + " failed");
    }
    std::filesystem::rename(partial, path);
}

// Per solver, the cheapest measured run whose error is <= target (no
// interpolation between tolerances), fastest first.
std::vector<const BenchRow*> cheapest_per_solver(const std::vector<BenchRow>& rows, const std::string& problem,
                                                 double target) {
    std::vector<const BenchRow*> best;
    for (const BenchRow& r : rows) {
        if (r.problem != problem || !r.ok || !(r.error <= target)) continue;
        auto same = std::find_if(best.begin(), best.end(), [&](const BenchRow* b) { return b->solver == r.solver; });
        if (same == best.end())
            best.push_back(&r);
        else if (r.wall_s < (*same)->wall_s)
            *same = &r;
    }
    std::sort(best.begin(), best.end(), [](const BenchRow* a, const BenchRow* b) { return a->wall_s < b->wall_s; });
    return best;
}

void print_headlines(const std::vector<BenchRow>& rows, const std::vector<std::string>& problems, std::ostream& out) {
    out << "\nat equal achieved error (per solver the cheapest run reaching it; no interpolation):\n";
    for (const std::string& problem : problems) {
        for (double target : {1e-4, 1e-7}) {
            const auto best = cheapest_per_solver(rows, problem, target);
            out << "  " << problem << ", error <= " << format("%.0e", target) << ": ";
            if (best.empty()) {
                out << "no solver reaches it\n";
                continue;
            }
            out << best[0]->solver << " fastest, " << format("%.3e", best[0]->wall_s) << " s (rtol "
                << format("%.0e", best[0]->rtol) << ")";
            if (best.size() == 1) {
                out << "; no other solver reaches it\n";
                continue;
            }
            out << ", " << format("%.1f", best[1]->wall_s / best[0]->wall_s) << "x faster than " << best[1]->solver
                << " (" << format("%.3e", best[1]->wall_s) << " s, rtol " << format("%.0e", best[1]->rtol) << ")\n";
        }
    }
}

std::vector<const BenchCase*> selected(const std::vector<BenchCase>& cases, const std::vector<std::string>& names) {
    std::vector<const BenchCase*> chosen;
    for (const BenchCase& c : cases)
        if (names.empty() || std::find(names.begin(), names.end(), c.problem) != names.end()) chosen.push_back(&c);
    for (const std::string& name : names) {
        if (std::any_of(cases.begin(), cases.end(), [&](const BenchCase& c) { return c.problem == name; })) continue;
        std::string known;
        for (const BenchCase& c : cases) known += (known.empty() ? "" : ", ") + c.problem;
        throw InputError("odebench: no problem named '" + name + "'; the problems are: " + known);
    }
    return chosen;
}

// The reference, or a row saying why there is none.
bool reference_of(const BenchCase& c, Vector& reference, std::vector<BenchRow>& rows, std::ostream& out) {
    try {
        reference = c.reference().final_state;
        if (reference.size() != c.error_scale.size())
            throw std::runtime_error("reference state and error scale differ in size");
        return true;
    } catch (const std::exception& e) {
        BenchRow row;
        row.problem = c.problem;
        row.solver = "reference";
        row.status = "failed: " + one_line(e.what());
        out << table_line(row) << "\n";
        rows.push_back(row);
        return false;
    }
}

}  // namespace

double mixed_error(const Vector& y, const Vector& reference, const Vector& error_scale) {
    if (y.size() != reference.size() || y.size() != error_scale.size())
        throw std::invalid_argument("mixed_error: state, reference and scale differ in size");
    double worst = 0;
    // A loop, not Eigen's maxCoeff, whose AVX-512 code trips a false
    // -Wmaybe-uninitialized in GCC 12 with -march=native.
    for (Eigen::Index i = 0; i < y.size(); ++i)
        worst = std::max(worst, std::abs(y(i) - reference(i)) / std::max(std::abs(reference(i)), error_scale(i)));
    return worst;
}

BenchRun run_stiff_problem(const StiffProblem& problem, SolverKind kind, double rtol, long max_steps) {
    glacier::SolverOptions options;
    options.rtol = rtol;
    options.atol = stiff_atol(problem, rtol);
    options.max_steps = max_steps;
    const auto solver = glacier::make_solver(kind, problem.system, options, problem.t0, problem.y0);
    BenchRun run;
    double t = problem.t0;
    std::vector<int> roots;
    solver->advance(problem.t_end, t, run.final_state, roots);
    run.stats = solver->stats();
    return run;
}

// dopri5 needs 1.2 million steps for Van der Pol and more than 3 million for
// the Oregonator and (by far) Robertson; at ~0.2 us a step this cap keeps a
// failing attempt to a few tenths of a second.
constexpr long dopri5_max_steps = 1'500'000;
constexpr long implicit_max_steps = 500'000;

std::vector<BenchCase> stiff_bench_cases() {
    std::vector<BenchCase> cases;
    for (const StiffProblem& p : stiff_problems()) {
        BenchCase c;
        c.problem = p.name;
        c.solvers = {SolverKind::cvode, SolverKind::rosenbrock4, SolverKind::dopri5};
        c.rtols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
        c.error_scale = p.atol_scale;
        c.run = [p](SolverKind kind, double rtol) {
            return run_stiff_problem(p, kind, rtol, kind == SolverKind::dopri5 ? dopri5_max_steps : implicit_max_steps);
        };
        c.reference = [p] {
            if (p.reference.size() > 0) return BenchRun{p.reference, {}, 0};
            return run_stiff_problem(p, SolverKind::cvode, 1e-12, implicit_max_steps);
        };
        cases.push_back(std::move(c));
    }
    return cases;
}

int run_odebench(const OdebenchOptions& opt, const std::vector<BenchCase>& cases, std::ostream& out) {
    const std::vector<const BenchCase*> chosen = selected(cases, opt.problems);
    std::vector<BenchRow> rows;
    std::vector<std::string> problems;
    out << table_header << "\n";
    for (const BenchCase* c : chosen) {
        problems.push_back(c->problem);
        Vector reference;
        if (!reference_of(*c, reference, rows, out)) continue;
        for (SolverKind kind : c->solvers) {
            for (double rtol : c->rtols) {
                rows.push_back(measure(*c, kind, rtol, reference));
                out << table_line(rows.back()) << "\n" << std::flush;
            }
        }
    }
    write_csv(opt.csv_path, rows);
    out << "\nwrote " << opt.csv_path.string() << " (" << rows.size() << " rows)\n";
    const bool plotted =
        !opt.plot || plot_csv(opt.tools_dir, "plot_work_precision.py", opt.csv_path, opt.png_path, out);
    print_headlines(rows, problems, out);
    return plotted ? 0 : 1;
}

// For std::system: single quotes, with each ' closed, escaped and reopened.
static std::string shell_quoted(const std::filesystem::path& path) {
    std::string out = "'";
    for (char ch : path.string()) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return out + "'";
}

bool plot_csv(const std::filesystem::path& tools_dir, const std::string& script_name, const std::filesystem::path& csv,
              const std::filesystem::path& png, std::ostream& out) {
    const std::filesystem::path python = "/usr/bin/python3";
    const std::filesystem::path script = (tools_dir.empty() ? std::filesystem::path("tools") : tools_dir) / script_name;
    if (!std::filesystem::exists(python)) {
        out << "plot: not drawn: " << python.string() << " not found (install python3 and python3-matplotlib)\n";
        return false;
    }
    if (!std::filesystem::exists(script)) {
        out << "plot: not drawn: " << script.string() << " not found (wrong tools directory?)\n";
        return false;
    }
    // A stale PNG from an earlier run must not pass for this one.
    std::error_code ignored;
    std::filesystem::remove(png, ignored);
    if (png.has_parent_path()) std::filesystem::create_directories(png.parent_path());
    const std::string command =
        shell_quoted(python) + " " + shell_quoted(script) + " " + shell_quoted(csv) + " " + shell_quoted(png);
    out.flush();  // the script writes to the same terminal
    const int status = std::system(command.c_str());
    if (status != 0 || !std::filesystem::exists(png)) {
        out << "plot: not drawn: the plot script exited with status " << status << " (its message is above); "
            << png.string() << " was not written\n";
        return false;
    }
    out << "plot: wrote " << png.string() << "\n";
    return true;
}

}  // namespace fjord::bench
