#!/usr/bin/python3
"""Speed against error diagrams of fjord errbench, one per study (the CSV's name says which).

    /usr/bin/python3 tools/plot_errbench.py results/errbench/quasi_static.csv results/errbench/quasi_static.png
    /usr/bin/python3 tools/plot_errbench.py results/errbench/dynamic.csv results/errbench/dynamic.png
    /usr/bin/python3 tools/plot_errbench.py results/errbench/coupled.csv results/errbench/coupled.png

quasi_static.csv: left, the window-mean buttressing force against the time scale S, with the
standard error of each mean (block averages) as bars and the automatic
controller's point at its mean S. Right: relative error against the
reference (the smallest S) against the speed-up in wall time, with the
combined standard error of the difference as bars.

dynamic.csv (the summer calving event against the DEM step): left, each
measure's relative error against the mean step, the floor (the reference
with 0.1 % more steps per collision: what chaos makes of a tiny change) as a
dashed line per measure; right, the largest error of the four against the
speed-up.

coupled.csv (the spring cascade against the exchange interval and S): left,
the first event's time error and the error in events within 24 h, per
setting; right, the error of the mean DEM force an hour after the events
against the speed-up.
"""
import pathlib
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    rows = list(csv.DictReader(open(csv_path)))
    if not rows:
        sys.exit(f"{csv_path}: no rows")
    study = pathlib.Path(csv_path).stem
    if study == "dynamic":
        return plot_dynamic(rows, png_path)
    if study == "coupled":
        return plot_coupled(rows, png_path)
    channels = sorted({r["channel"] for r in rows})
    fig, (ax_f, ax_e) = plt.subplots(1, 2, figsize=(11, 4.2))
    for i, ch in enumerate(channels):
        colour = f"C{i}"
        fixed = [r for r in rows if r["channel"] == ch and r["setting"] != "auto"]
        auto = [r for r in rows if r["channel"] == ch and r["setting"] == "auto"]
        S = [float(r["time_scale"]) for r in fixed]
        F = [float(r["mean_force_N_m"]) for r in fixed]
        dF = [float(r["stderr_N_m"]) for r in fixed]
        ax_f.errorbar(S, F, yerr=dF, marker="o", color=colour, capsize=3, label=f"{ch}, fixed S")
        for r in auto:
            ax_f.errorbar([float(r["time_scale"])], [float(r["mean_force_N_m"])], yerr=[float(r["stderr_N_m"])],
                          marker="*", markersize=12, color=colour, capsize=3, linestyle="none",
                          label=f"{ch}, auto (mean S)")
        pts = fixed[1:] + auto
        ax_e.errorbar([float(r["speedup"]) for r in pts], [100 * abs(float(r["rel_error"])) for r in pts],
                      yerr=[100 * float(r["rel_stat_error"]) for r in pts], marker="o", color=colour, capsize=3,
                      linestyle="none", label=ch)
        for r in pts:
            ax_e.annotate(r["setting"], (float(r["speedup"]), 100 * abs(float(r["rel_error"]))),
                          textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax_f.set_xscale("log")
    ax_f.set_xlabel("time scale S")
    ax_f.set_ylabel("window-mean buttressing force [N/m]")
    ax_f.legend(fontsize=7)
    ax_e.set_xscale("log")
    ax_e.set_yscale("log")
    ax_e.set_xlabel("speed-up in wall time over the reference")
    ax_e.set_ylabel("|relative error| [%] (bars: standard error)")
    ax_e.legend(fontsize=7)
    fig.suptitle("Quasi-static time scaling: force against S, error against speed-up", fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


DYNAMIC_MEASURES = (("rel_error_peak", "peak width-averaged speed"), ("rel_error_fastest", "fastest iceberg (push)"),
                    ("rel_error_front", "jamming-front speed"), ("rel_error_min_area", "minimum mélange area"))


def plot_dynamic(rows, png_path):
    steps = [r for r in rows if not r["setting"].endswith("_floor")]
    floor = [r for r in rows if r["setting"].endswith("_floor")]
    fig, (ax_e, ax_s) = plt.subplots(1, 2, figsize=(11, 4.2))
    dt = [1e3 * float(r["dt_mean_s"]) for r in steps[1:]]
    for i, (key, label) in enumerate(DYNAMIC_MEASURES):
        err = [max(100 * abs(float(r[key])), 1e-4) for r in steps[1:]]
        ax_e.plot(dt, err, marker="o", color=f"C{i}", label=label)
        for r in floor:
            ax_e.axhline(max(100 * abs(float(r[key])), 1e-4), color=f"C{i}", linestyle="--", linewidth=0.8)
    for r in steps[1:]:
        ax_e.annotate(f"{float(r['steps_per_collision']):g}/coll.", (1e3 * float(r["dt_mean_s"]), 1e-4),
                      textcoords="offset points", xytext=(0, 4), fontsize=7, ha="center")
    ax_e.set_xscale("log")
    ax_e.set_yscale("log")
    ax_e.set_xlabel(f"mean DEM step [ms] (reference {1e3 * float(steps[0]['dt_mean_s']):.3g} ms)")
    ax_e.set_ylabel("|relative error| [%] (dashed: the floor)")
    ax_e.legend(fontsize=7)
    ax_s.plot([float(r["speedup"]) for r in steps[1:]], [100 * float(r["max_abs_rel_error"]) for r in steps[1:]],
              marker="o", linestyle="none")
    for r in floor:
        ax_s.axhline(100 * float(r["max_abs_rel_error"]), color="grey", linestyle="--", linewidth=0.8,
                     label="floor (0.1 % more steps per collision)")
    if floor:
        ax_s.legend(fontsize=7)
    for r in steps[1:]:
        ax_s.annotate(r["setting"], (float(r["speedup"]), 100 * float(r["max_abs_rel_error"])),
                      textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax_s.set_xlabel("speed-up in wall time over the reference")
    ax_s.set_ylabel("largest |relative error| of the four [%]")
    fig.suptitle("Summer calving event: error against the DEM step", fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


def plot_coupled(rows, png_path):
    fig, (ax_e, ax_s) = plt.subplots(1, 2, figsize=(11, 4.2))
    names = [r["setting"] for r in rows]
    x = range(len(rows))
    ax_e.bar([k - 0.2 for k in x], [float(r["error_first_event_s"]) / 60 for r in rows], width=0.4,
             label="first event [min]")
    ax_e.bar([k + 0.2 for k in x], [float(r["error_events_24h"]) for r in rows], width=0.4,
             label="events within 24 h")
    ax_e.set_xticks(list(x), names, fontsize=8)
    ax_e.axhline(0, color="k", linewidth=0.6)
    ax_e.set_ylabel(f"error against {names[0]}")
    ax_e.legend(fontsize=7)
    # (An error is undefined, NaN, where the reference's force is zero and the point's is not.)
    pts = [(r, 100 * float(r["rel_error_force_after_1h"])) for r in rows]
    pts = [(r, e) for r, e in pts if e == e]
    ax_s.plot([float(r["speedup"]) for r, _ in pts], [e for _, e in pts], marker="o", linestyle="none")
    for r, e in pts:
        ax_s.annotate(r["setting"], (float(r["speedup"]), e), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax_s.axhline(0, color="k", linewidth=0.6)
    ax_s.set_xscale("log")
    ax_s.set_xlabel("speed-up in wall time over the reference")
    ax_s.set_ylabel("relative error of the DEM force 1 h after the events [%]")
    fig.suptitle("Spring cascade: error against the exchange interval and the time scale", fontsize=10)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
