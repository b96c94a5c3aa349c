// fjord: command-line parsing only; the work is in coupling/, config/, io/ and ensemble/.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/signals.hpp"
#include "bench/errbench.hpp"
#include "bench/odebench.hpp"
#include "bench/odebench_glacier.hpp"
#include "coupling/fit_surrogate.hpp"
#include "coupling/run.hpp"
#include "ensemble/process.hpp"
#include "ensemble/sweep.hpp"
#include "config/scenario.hpp"
#include "fjord/error.hpp"
#include "fjord_version.hpp"
#include "io/export_liggghts.hpp"
#include "io/atomic_file.hpp"
#include "io/result_file.hpp"

namespace {

namespace fs = std::filesystem;
using fjord::config::ScenarioConfig;

// Command-line values become overrides, so they are validated and echoed
// like file keys (an empty --out is refused by output.path's check). A path
// goes in as a TOML string, escaped: quotes, tabs and backslashes stay its own.
std::vector<std::string> with_cli(std::vector<std::string> sets, const std::optional<std::string>& out,
                                  const std::optional<int>& threads) {
    if (out) sets.push_back("output.path=" + fjord::config::toml_string(*out));
    if (threads) sets.push_back("run.threads=" + std::to_string(*threads));
    return sets;
}

// `--scene` is a scenario file, or a LIGGGHTS data file wrapped in the default scenario.
ScenarioConfig bench_config(const std::string& scene, std::vector<std::string> sets) {
    if (scene.empty() || std::filesystem::path(scene).extension() == ".toml")
        return scene.empty() ? fjord::config::load_scenario_text("", ".", sets)
                             : fjord::config::load_scenario(scene, sets);
    sets.insert(sets.begin(), "melange.initial.liggghts_data=\"" + std::filesystem::absolute(scene).string() + "\"");
    return fjord::config::load_scenario_text("", ".", sets);
}

// Exit status of a run stopped by SIGTERM or SIGINT after its checkpoint
// (EX_TEMPFAIL of sysexits.h: "try again later", here with --resume).
constexpr int stopped_status = 75;
// Exit status of fjord rerun and fjord compare when the results differ.
constexpr int differs_status = 4;

// "30min", "2h", "90s", "1.5h" [s]; `days` is set for "2d" (simulated
// time in --checkpoint-every). InputError for anything else.
double duration_s(const std::string& text, const char* option, bool* days = nullptr) {
    std::size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    const std::string unit = text.substr(used);
    double scale = 0.0;
    if (unit == "s") scale = 1.0;
    if (unit == "min") scale = 60.0;
    if (unit == "h") scale = 3600.0;
    if (unit == "d") scale = 86400.0;
    if (used == 0 || scale == 0.0 || !(value > 0.0) || !std::isfinite(value))
        throw fjord::InputError(std::string(option) + " " + text +
                                ": give a positive duration with a unit, s, min, h or d (e.g. 30min, 2h, 2d)");
    if (days) *days = unit == "d";
    return value * scale;
}

// The run's checkpoint options from the command line.
fjord::coupling::RunOptions checkpoint_options(const std::string& every, const std::string& every_simulated) {
    fjord::coupling::RunOptions o;
    if (!every.empty()) {
        bool days = false;
        const double s = duration_s(every, "--checkpoint-every", &days);
        (days ? o.checkpoint_every_simulated_s : o.checkpoint_every_wall_s) = s;
    }
    if (!every_simulated.empty()) o.checkpoint_every_simulated_s = duration_s(every_simulated, "--checkpoint-every-simulated");
    return o;
}

// The scenario of a checkpoint, with what the command line adds, which
// must change nothing (a resumed run is the same run): a scenario file
// given beside --resume, --set, --out, --threads.
ScenarioConfig resumed_config(const fjord::io::Checkpoint& c, const std::string& resume, const std::string& scenario,
                              const std::vector<std::string>& sets) {
    const ScenarioConfig cfg = fjord::coupling::scenario_of(c, resume);
    const ScenarioConfig asked = scenario.empty() ? fjord::config::load_scenario_text(c.config.scenario_toml, ".", sets)
                                                  : fjord::config::load_scenario(scenario, sets);
    if (asked.resolved_toml != cfg.resolved_toml)
        throw fjord::InputError("--resume " + resume +
                                ": the scenario or the command-line values differ from the checkpoint's run (fjord "
                                "check shows each resolved); a checkpoint continues only its own run, so leave them "
                                "out or give that run's own");
    return cfg;
}

}  // namespace

int main(int argc, char** argv) {
    fjord::io::disable_hdf5_exit_cleanup();
    CLI::App app{"fjord: iceberg mélange (DEM) and glacier terminus simulation"};
    app.require_subcommand(0, 1);
    app.set_version_flag("--version", std::string("fjord ") + FJORD_VERSION);

    std::string scenario, out, scene, result;
    std::vector<std::string> sets;
    int threads = 0;
    std::size_t steps = 20000;

    std::string resume, checkpoint_every, checkpoint_every_simulated;
    CLI::App* run = app.add_subcommand("run", "run a scenario and write its result file");
    run->add_option("scenario", scenario, "scenario file (TOML); with --resume optional (it must be the checkpoint's)");
    run->add_option("--resume", resume, "continue the run of this checkpoint (<result>.ckpt), appending to its result");
    run->add_option("--checkpoint-every", checkpoint_every,
                    "write <result>.ckpt every this much wall-clock time (30min, 2h) or simulated time (2d)");
    run->add_option("--checkpoint-every-simulated", checkpoint_every_simulated,
                    "write <result>.ckpt every this much simulated time (s, min, h, d)");
    CLI::Option* run_out = run->add_option("--out", out, "result file (HDF5); overrides output.path");
    run->add_option("--set", sets, "override a scenario key: key=value (repeat --set for more)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    CLI::Option* run_threads =
        run->add_option("--threads", threads, "threads; overrides run.threads")->check(CLI::Range(1, 1024));

    std::string rerun_out, compare_a, compare_b;
    CLI::App* rerun = app.add_subcommand("rerun", "run a result's recorded scenario again and compare the results");
    rerun->add_option("file", result, "result file (HDF5)")->required();
    rerun->add_option("--out", rerun_out, "where the new result goes (default: <file stem>.rerun.h5)");
    CLI::App* compare = app.add_subcommand("compare", "compare two result files dataset by dataset");
    compare->add_option("first", compare_a, "result file (HDF5)")->required();
    compare->add_option("second", compare_b, "result file (HDF5)")->required();

    std::string sweep_file, sweep_out, sweep_slurm, collect_dir;
    int jobs = 1;
    bool collect_rerun = false;
    CLI::App* sweep = app.add_subcommand("sweep", "run an ensemble of a scenario (a sweep file), or write it as a SLURM job array");
    sweep->require_subcommand(0, 1);
    sweep->add_option("sweep_file", sweep_file, "sweep file (TOML): base scenario, [values] to sweep, seeds");
    CLI::Option* sweep_out_option = sweep->add_option("--out", sweep_out, "the sweep's directory; overrides sweep.out_dir");
    CLI::Option* sweep_slurm_option =
        sweep->add_option("--slurm", sweep_slurm, "write DIR/members.tsv and DIR/sweep.sbatch (a job array) instead of running");
    sweep->add_option("--jobs", jobs, "members run at a time")->check(CLI::Range(1, 1024));
    CLI::App* collect = sweep->add_subcommand("collect", "summarise a sweep's results: DIR/summary.csv and DIR/summary.h5");
    collect->add_option("dir", collect_dir, "the sweep's directory (it holds members.tsv)")->required();
    collect->add_flag("--rerun", collect_rerun, "first run the members that are not complete (from their checkpoints)");
    collect->add_option("--jobs", jobs, "members run at a time (with --rerun)")->check(CLI::Range(1, 1024));

    CLI::App* info = app.add_subcommand("info", "describe a result file");
    info->add_option("file", result, "result file (HDF5)")->required();

    std::string export_input, export_out;
    std::size_t snapshot = 0;
    CLI::App* export_liggghts = app.add_subcommand(
        "export-liggghts", "write a LIGGGHTS data file from a result file's snapshot or a state file");
    export_liggghts->add_option("input", export_input, "result file or state file (HDF5)")->required();
    export_liggghts->add_option("out", export_out, "LIGGGHTS data file to write (replaced only when complete)")
        ->required();
    CLI::Option* snapshot_option =
        export_liggghts->add_option("--snapshot", snapshot, "snapshot index from 0 (default: the last)");

    CLI::App* bench = app.add_subcommand("bench", "time DEM steps on a scene, without output");
    bench->add_option("--scene", scene, "scenario file (.toml) or LIGGGHTS data file (default: the default scenario)");
    bench->add_option("--steps", steps, "timed steps")->check(CLI::PositiveNumber);
    bench->add_option("--set", sets, "override a scenario key: key=value (repeat --set for more)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    CLI::Option* bench_threads =
        bench->add_option("--threads", threads, "threads; overrides run.threads")->check(CLI::Range(1, 1024));

    std::string prefix;
    bool markdown = false;
    CLI::App* keys = app.add_subcommand("keys", "list every scenario key with its default, range and meaning");
    keys->add_option("prefix", prefix, "only the keys that start with this (e.g. melange.sea_ice)");
    keys->add_flag("--markdown", markdown, "as the Markdown page docs/keys.md");

    CLI::App* check = app.add_subcommand("check", "validate a scenario and print it resolved (every key's value)");
    check->add_option("scenario", scenario, "scenario file (TOML)")->required();
    check->add_option("--set", sets, "override a scenario key: key=value (repeat --set for more)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

    std::vector<std::string> fit_results;
    double fit_window_s = 1500.0;
    std::string fit_out;
    CLI::App* fit = app.add_subcommand("fit-surrogate",
                                       "fit the surrogate melange force law F_m(h_si) to DEM result files");
    fit->add_option("results", fit_results, "result files of DEM runs at several sea-ice thicknesses")->required();
    fit->add_option("--window-s", fit_window_s, "average over the last this many seconds of each /series [s]")
        ->check(CLI::PositiveNumber);
    fit->add_option("--out", fit_out, "write the [melange.surrogate] fragment to this TOML file");

    fjord::bench::OdebenchOptions ode;
    ode.tools_dir = std::filesystem::path(FJORD_SOURCE_DIR) / "tools";
    bool no_plot = false;
    CLI::App* odebench = app.add_subcommand("odebench", "work-precision report of the ODE solvers (table, CSV, PNG)");
    odebench->add_option("--problem", ode.problems, "run only these problems (repeat for more; default: all)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    odebench->add_option("--csv", ode.csv_path, "CSV file of the rows");
    odebench->add_option("--png", ode.png_path, "work-precision diagram");
    odebench->add_flag("--no-plot", no_plot, "do not run tools/plot_work_precision.py");

    // fjord errbench: one study per run; an option of another study is refused.
    fjord::bench::ErrbenchOptions err;
    fjord::bench::DynamicErrbenchOptions dyn;
    fjord::bench::CoupledErrbenchOptions cpl;
    std::vector<double> err_scales;
    int err_threads = 2;
    std::filesystem::path err_scenario, err_out = "results/errbench";
    std::string err_study;
    bool err_no_auto = false, err_no_plot = false;
    CLI::App* errbench = app.add_subcommand(
        "errbench", "speed against error: quasi-static time scaling, DEM step of a calving event, coupled cascade");
    errbench->add_option("study", err_study, "quasi-static | dynamic | coupled")
        ->required()
        ->check(CLI::IsMember({"quasi-static", "dynamic", "coupled"}));
    CLI::Option* o_scales =
        errbench
            ->add_option("--scales", err_scales,
                         "quasi-static, coupled: fixed time scales S (quasi-static: the smallest is the reference)")
            ->expected(1, 100)
            ->check(CLI::Range(1.0, 1e4));
    CLI::Option* o_no_auto =
        errbench->add_flag("--no-auto", err_no_auto, "quasi-static, coupled: no point under the automatic controller");
    const std::vector<CLI::Option*> quasi_static_only = {
        errbench->add_option("--channels", err.channels, "quasi-static: channel shapes")
            ->expected(1, 2)
            ->check(CLI::IsMember({"straight", "narrowed"})),
        errbench->add_option("--sea-ice-m", err.sea_ice_m, "quasi-static: landfast sea-ice thickness [m]")
            ->check(CLI::Range(0.0, 10.0)),
        errbench->add_option("--settle-days", err.settle_days, "quasi-static: bonded loading before the window [days]")
            ->check(CLI::NonNegativeNumber),
        errbench->add_option("--window-days", err.window_days, "quasi-static: averaging window [days]")
            ->check(CLI::PositiveNumber),
        errbench->add_option("--blocks", err.blocks, "quasi-static: blocks for the standard error")->check(CLI::Range(2, 1000))};
    const std::vector<CLI::Option*> dynamic_only = {
        errbench
            ->add_option("--steps-per-collision", dyn.steps_per_collision,
                         "dynamic: melange.steps_per_collision of each point; the most is the reference")
            ->expected(1, 100)
            ->check(CLI::Range(1.0, 1000.0)),
        errbench->add_option("--dt-safety", dyn.dt_safety, "dynamic: melange.dt_safety of every point")
            ->check(CLI::Range(0.01, 1.0))};
    const std::vector<CLI::Option*> coupled_only = {
        errbench
            ->add_option("--exchange-factors", cpl.exchange_factors,
                         "coupled: factors on coupling.dt_min_s and dt_max_s; the smallest is the reference")
            ->expected(1, 100)
            ->check(CLI::Range(0.01, 100.0))};
    errbench->add_option("--threads", err_threads, "DEM threads")->check(CLI::Range(1, 1024));
    errbench->add_option("--scenario", err_scenario,
                         "base scenario (default: scenarios/buttressing_vs_sea_ice.toml, summer_calving.toml, "
                         "spring_cascade.toml)");
    errbench->add_option("--out", err_out, "directory of the runs, the CSV and the PNG");
    errbench->add_flag("--no-plot", err_no_plot, "do not run tools/plot_errbench.py");

    // Parse errors exit as input errors (status 2, the documented code);
    // --help and --version print and exit 0.
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "fjord: input error: %s (fjord --help lists the commands and options)\n", e.what());
        return 2;
    }
    if (*run && scenario.empty() && resume.empty()) {
        std::fprintf(stderr, "fjord: input error: run needs a scenario file or --resume CHECKPOINT\n");
        return 2;
    }
    if (*sweep && !*collect && sweep_file.empty()) {
        std::fprintf(stderr, "fjord: input error: sweep needs a sweep file (or: fjord sweep collect DIR)\n");
        return 2;
    }
    const auto given = [](const CLI::Option* o) { return o != nullptr && o->count() > 0; };
    const std::optional<int> threads_given =
        given(run_threads) || given(bench_threads) ? std::optional<int>(threads) : std::nullopt;
    try {
        if (*run) {
            const std::optional<std::string> out_given = given(run_out) ? std::optional<std::string>(out) : std::nullopt;
            fjord::coupling::RunOptions options = checkpoint_options(checkpoint_every, checkpoint_every_simulated);
            std::optional<fjord::io::Checkpoint> checkpoint;
            if (!resume.empty()) checkpoint = fjord::io::read_checkpoint(resume);
            const std::vector<std::string> cli = with_cli(sets, out_given, threads_given);
            const ScenarioConfig cfg = checkpoint ? resumed_config(*checkpoint, resume, scenario, cli)
                                                  : fjord::config::load_scenario(scenario, cli);
            options.resume = checkpoint ? &*checkpoint : nullptr;
            fjord::app::SignalWatcher signals;
            options.requests = [&signals](double) { return signals.take(); };
            const auto summary = fjord::coupling::run_scenario(cfg, options);
            std::cout << summary.text << "\n";
            if (summary.stopped) return stopped_status;
        } else if (*rerun) {
            const fs::path out = rerun_out.empty() ? fs::path(result).replace_extension(".rerun.h5") : fs::path(rerun_out);
            const fjord::coupling::Rerun r = fjord::coupling::rerun(result, out);
            std::cout << r.summary.text << "\n" << r.note << "compared with " << result << ":\n" << r.comparison.text();
            if (!r.comparison.identical()) return differs_status;
        } else if (*compare) {
            const fjord::io::Comparison c = fjord::io::compare_results(compare_a, compare_b);
            std::cout << c.text();
            if (!c.identical()) return differs_status;
        } else if (*collect) {
            fjord::app::SignalWatcher signals;
            return fjord::ensemble::collect_sweep(
                {collect_dir, collect_rerun, jobs, fjord::ensemble::running_program(),
                 [&signals] { return signals.take() == fjord::coupling::Request::checkpoint_and_stop; }, &std::cout});
        } else if (*sweep) {
            fjord::app::SignalWatcher signals;
            fjord::ensemble::SweepOptions o;
            o.file = sweep_file;
            if (given(sweep_out_option)) o.out_dir = sweep_out;
            if (given(sweep_slurm_option)) o.slurm_dir = sweep_slurm;
            o.jobs = jobs;
            o.program = fjord::ensemble::running_program();
            o.stop_requested = [&signals] { return signals.take() == fjord::coupling::Request::checkpoint_and_stop; };
            o.out = &std::cout;
            return fjord::ensemble::run_sweep(o);
        } else if (*info) {
            std::cout << fjord::io::describe_result(result);
        } else if (*export_liggghts) {
            const std::optional<std::size_t> which =
                snapshot_option->count() > 0 ? std::optional<std::size_t>(snapshot) : std::nullopt;
            std::cout << fjord::io::export_liggghts(export_input, export_out, which) << "\n";
        } else if (*bench) {
            spdlog::set_level(spdlog::level::warn);
            const ScenarioConfig cfg = bench_config(scene, with_cli(sets, std::nullopt, threads_given));
            const fjord::coupling::BenchResult r = fjord::coupling::bench_scenario(cfg, steps);
            std::cout << r.line() << "\nstep limit " << r.step_limit << "\n";
        } else if (*check) {
            std::cout << fjord::config::load_scenario(scenario, sets).resolved_toml;
        } else if (*keys) {
            std::cout << fjord::config::describe_keys(prefix, markdown);
        } else if (*fit) {
            const auto report = fjord::coupling::fit_surrogate_to_results(
                std::vector<std::filesystem::path>(fit_results.begin(), fit_results.end()), fit_window_s);
            std::cout << report.table << "\n" << report.toml;
            if (!fit_out.empty()) {
                fjord::io::write_file_atomically(fit_out, report.toml, "surrogate fragment");
                std::cout << "wrote " << fit_out << "\n";
            }
        } else if (*errbench) {
            const auto refuse = [&](const std::vector<CLI::Option*>& options, const std::string& study) {
                for (const CLI::Option* opt : options)
                    if (opt->count() > 0 && err_study != study)
                        throw fjord::InputError("fjord errbench " + err_study + ": " + opt->get_name() +
                                                " belongs to the " + study + " study; leave it out");
            };
            refuse(quasi_static_only, "quasi-static");
            refuse(dynamic_only, "dynamic");
            refuse(coupled_only, "coupled");
            if (err_study == "dynamic") refuse({o_scales, o_no_auto}, "quasi-static or coupled");
            const std::filesystem::path scenarios = std::filesystem::path(FJORD_SOURCE_DIR) / "scenarios";
            const std::filesystem::path tools = std::filesystem::path(FJORD_SOURCE_DIR) / "tools";
            const auto setup = [&](fjord::bench::ErrbenchCommon& o, const char* default_scenario) {
                o.threads = err_threads;
                o.scenario = err_scenario.empty() ? scenarios / default_scenario : err_scenario;
                o.out_dir = err_out;
                o.tools_dir = tools;
                o.plot = !err_no_plot;
            };
            if (err_study == "dynamic") {
                setup(dyn, "summer_calving.toml");
                return fjord::bench::run_errbench_dynamic(dyn, std::cout);
            }
            if (err_study == "coupled") {
                setup(cpl, "spring_cascade.toml");
                if (o_scales->count() > 0) cpl.scales = err_scales;
                cpl.automatic = !err_no_auto;
                return fjord::bench::run_errbench_coupled(cpl, std::cout);
            }
            setup(err, "buttressing_vs_sea_ice.toml");
            if (o_scales->count() > 0) err.scales = err_scales;
            err.automatic = !err_no_auto;
            return fjord::bench::run_errbench(err, std::cout);
        } else if (*odebench) {
            ode.plot = !no_plot;
            std::vector<fjord::bench::BenchCase> cases = fjord::bench::glacier_bench_cases();
            for (auto& c : fjord::bench::stiff_bench_cases()) cases.push_back(std::move(c));
            return fjord::bench::run_odebench(ode, cases, std::cout);
        } else {
            std::cout << app.help();
            return 2;
        }
    } catch (const fjord::InputError& e) {
        std::fprintf(stderr, "fjord: input error: %s\n", e.what());
        return 2;
    } catch (const fjord::NumericalError& e) {
        std::fprintf(stderr, "fjord: numerical error: %s\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fjord: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
