#pragma once
// Work-precision comparison of the ODE solvers (`fjord odebench`): each case
// is run by each solver at each relative tolerance; a row records the
// achieved error against a tight reference, the wall time and the work
// (right-hand sides, Jacobians, steps). The rows are printed, written as CSV
// and plotted by tools/plot_work_precision.py; per problem, headline lines
// name the fastest solver at equal achieved error.
//
// Error of a run: the mixed relative error
//     max_i |y_i - yref_i| / max(|yref_i|, error_scale_i)
// at the final time: relative for components larger than their scale,
// absolute (in units of the scale) for components near zero, so that a
// component passing through zero cannot make the error infinite.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "glacier/ode.hpp"
#include "bench/stiff_problems.hpp"

namespace fjord::bench {

struct BenchRun {
    glacier::Vector final_state;
    glacier::SolverStats stats;
    // Seconds per run, set by run_odebench (run() may leave it 0): the mean
    // over repeats, a short run being repeated until ~20 ms have passed.
    double wall_s = 0;
};

struct BenchCase {
    std::string problem;
    std::vector<glacier::SolverKind> solvers;
    std::vector<double> rtols;
    glacier::Vector error_scale;
    // One complete integration; an exception makes the row "failed: <what()>".
    std::function<BenchRun(glacier::SolverKind, double rtol)> run;
    // A tight reference, e.g. CVODE at rtol 1e-12, or a published state.
    std::function<BenchRun()> reference;
};

struct OdebenchOptions {
    std::filesystem::path csv_path = "results/odebench.csv";
    std::filesystem::path png_path = "results/odebench.png";
    std::filesystem::path tools_dir;  // holds plot_work_precision.py; empty: "tools"
    bool plot = true;
    std::vector<std::string> problems;  // empty: all
};

// The mixed relative error above; the three vectors have one size.
double mixed_error(const glacier::Vector& y, const glacier::Vector& reference, const glacier::Vector& error_scale);

// One advance of `problem` from t0 to t_end by `kind` with
// atol = rtol * problem.atol_scale and the analytic Jacobian.
BenchRun run_stiff_problem(const StiffProblem& problem, glacier::SolverKind kind, double rtol, long max_steps);

// Robertson, Van der Pol, HIRES and Oregonator (bench/stiff_problems.hpp),
// each by all three solvers at rtol 1e-3 ... 1e-10, against the published
// reference states. dopri5 is explicit and these problems are stiff: its runs
// are capped at 1.5 million steps (a few tenths of a second each); where that
// is not enough (Robertson, Oregonator) the row records the failure.
std::vector<BenchCase> stiff_bench_cases();

// Runs the cases (those named in opt.problems, or all), prints the table and
// the headlines to `out`, writes opt.csv_path (via "<path>.partial", renamed
// when complete) and, if opt.plot, runs /usr/bin/python3
// <tools_dir>/plot_work_precision.py <csv> <png> and reports whether the PNG
// was written. Returns 0, or 1 when the plot was asked for and not written
// (the table and CSV are complete either way). Throws fjord::InputError for a
// problem name no case has, std::runtime_error when the CSV cannot be written.
int run_odebench(const OdebenchOptions& opt, const std::vector<BenchCase>& cases, std::ostream& out);

// Runs /usr/bin/python3 tools_dir/script_name CSV PNG (tools_dir empty:
// "tools"); false, with the reason on out, if the PNG was not drawn.
bool plot_csv(const std::filesystem::path& tools_dir, const std::string& script_name, const std::filesystem::path& csv,
              const std::filesystem::path& png, std::ostream& out);

}  // namespace fjord::bench
