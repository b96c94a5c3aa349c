#!/usr/bin/python3
"""Speed against error of the quasi-static time scaling (fjord errbench quasi-static).

    /usr/bin/python3 tools/plot_errbench.py results/errbench/quasi_static.csv results/errbench/quasi_static.png

Left: the window-mean buttressing force against the time scale S, with the
standard error of each mean (block averages) as bars and the automatic
controller's point at its mean S. Right: relative error against the
reference (the smallest S) against the speed-up in wall time, with the
combined standard error of the difference as bars.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    rows = list(csv.DictReader(open(csv_path)))
    if not rows:
        sys.exit(f"{csv_path}: no rows")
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


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
