#!/usr/bin/python3
"""Per-point table and diagram of a buttressing sweep collected by `fjord sweep collect DIR`.

Reads DIR/summary.csv (one row per member), groups the members that differ
only in their seed into points, and prints for each point (a markdown table):
the mean over the seeds of the members' window-mean force, the standard error
of that mean from the spread of the seeds (sd / sqrt(n)), the same relative to
the mean, the largest block standard error of a member, how many members are
at a steady state (collect's steady_state) and their wall time. Writes
DIR/buttressing_sweep.png: the force against sea-ice thickness, one line per
channel shape and landfast setting, error bars the seeds' standard error.

    /usr/bin/python3 tools/plot_sweep_summary.py results/buttressing_sweep
"""
import argparse
import csv
import math
import pathlib
import sys


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir", type=pathlib.Path, help="the sweep directory (holds summary.csv)")
    parser.add_argument("--output", type=pathlib.Path, help="image (default DIR/buttressing_sweep.png)")
    args = parser.parse_args()
    summary = args.dir / "summary.csv"
    if not summary.exists():
        sys.exit(f"error: no {summary}: run `fjord sweep collect {args.dir}` first")
    with open(summary, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"error: {summary} has no members")
    fixed = {"index", "member", "seed", "status", "last_exit_status"}
    first_output = list(rows[0].keys()).index("buttressing_force_mean_N_m")
    keys = [k for k in list(rows[0].keys())[:first_output] if k not in fixed]
    points = {}
    for r in rows:
        points.setdefault(tuple(r[k] for k in keys), []).append(r)

    header = keys + ["seeds complete", "force [N/m]", "+- seeds [N/m]", "rel. error", "max block error [N/m]",
                     "steady", "wall per member [s]"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    lines = {}
    total_wall = 0.0
    for point, members in points.items():
        done = [m for m in members if m["status"] == "complete"]
        forces = [number(m["buttressing_force_mean_N_m"]) for m in done]
        walls = [number(m["wall_time_s"]) for m in members if not math.isnan(number(m["wall_time_s"]))]
        total_wall += sum(walls)
        n = len(forces)
        mean = sum(forces) / n if n else math.nan
        se = math.sqrt(sum((x - mean) ** 2 for x in forces) / (n - 1) / n) if n > 1 else math.nan
        block = max((number(m["buttressing_force_stderr_N_m"]) for m in done), default=math.nan)
        steady = sum(1 for m in done if m["steady_state"] == "1")
        rel = se / abs(mean) if n > 1 and mean != 0 else math.nan
        wall = sum(walls) / len(walls) if walls else math.nan
        cells = list(point) + [f"{n}/{len(members)}", f"{mean:.3g}", f"{se:.2g}", f"{100 * rel:.0f} %",
                               f"{block:.2g}", f"{steady}/{n}", f"{wall:.0f}"]
        print("| " + " | ".join(cells) + " |")
        thickness_key = next((k for k in keys if k.endswith("thickness_m")), None)
        if thickness_key is not None and n:
            label = ", ".join(f"{k.split('/')[-1].split('.')[-1]}={v}" for k, v in zip(keys, point) if k != thickness_key)
            lines.setdefault(label, []).append((number(point[keys.index(thickness_key)]), mean, se))
    print(f"\n{len(rows)} members in {len(points)} points; wall time of the members summed: {total_wall:.0f} s")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, pts in sorted(lines.items()):
        pts.sort()
        ax.errorbar([p[0] for p in pts], [p[1] / 1e6 for p in pts],
                    yerr=[0 if math.isnan(p[2]) else p[2] / 1e6 for p in pts], marker="o", capsize=3, label=label)
    ax.set_xlabel("sea-ice thickness [m]")
    ax.set_ylabel("window-mean buttressing force [MN/m]")
    ax.set_title("buttressing force against sea ice (mean of the seeds, +- their standard error)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    out = args.output or args.dir / "buttressing_sweep.png"
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
