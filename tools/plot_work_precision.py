#!/usr/bin/python3
"""Work-precision diagram from the CSV that `fjord odebench` writes: one panel
per problem, achieved error (x, log) against wall time per run (y, log), one
line per solver with a marker at each relative tolerance (labelled with its
exponent). Failed rows are left out; the legend counts them.

    /usr/bin/python3 tools/plot_work_precision.py results/odebench.csv results/odebench.png

CSV columns used: problem, solver, rtol, error, wall_s, status ("ok" or
"failed: <reason>").
"""
import csv
import math
import pathlib
import sys

USAGE = "usage: /usr/bin/python3 tools/plot_work_precision.py <odebench.csv> <output.png>"
REQUIRED = ("problem", "solver", "rtol", "error", "wall_s", "status")
# An error of exactly 0 cannot sit on a log axis; it is drawn here instead.
ERROR_FLOOR = 1e-17


class CsvError(Exception):
    """The CSV cannot be plotted; the message says why."""


def read_rows(path):
    """Per problem, per solver: lists of (error, wall_s, rtol) and a failure count."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
        if missing:
            raise CsvError(f"{path}: missing column(s) {', '.join(missing)}; is this an odebench CSV?")
        problems = {}
        for row in reader:
            solvers = problems.setdefault(row["problem"], {})
            entry = solvers.setdefault(row["solver"], {"points": [], "failed": 0})
            if row["status"] != "ok":
                entry["failed"] += 1
                continue
            error = max(float(row["error"]), ERROR_FLOOR)
            entry["points"].append((error, float(row["wall_s"]), float(row["rtol"])))
    if not problems:
        raise CsvError(f"{path}: no rows")
    return problems


def draw(problems, png):
    import matplotlib

    matplotlib.use("Agg")  # no display needed: scripts run on servers and in CI
    import matplotlib.pyplot as plt

    names = list(problems)
    cols = min(2, len(names))
    rows = math.ceil(len(names) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6.0 * cols, 4.5 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        for solver, entry in problems[name].items():
            if solver == "reference":
                continue
            points = sorted(entry["points"], key=lambda p: -p[2])  # loose to tight tolerance
            label = solver + (f" ({entry['failed']} failed)" if entry["failed"] else "")
            if not points:
                ax.plot([], [], marker="o", linestyle="-", label=label)
                continue
            errors, walls, rtols = zip(*points)
            (line,) = ax.plot(errors, walls, marker="o", linestyle="-", label=label)
            for e, w, r in points:
                ax.annotate(f"{math.log10(r):.0f}", (e, w), textcoords="offset points", xytext=(3, 3),
                            fontsize=7, color=line.get_color())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(name)
        ax.set_xlabel("achieved error (mixed relative)")
        ax.set_ylabel("wall time per run [s]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    for ax in list(axes.flat)[len(names):]:
        ax.set_visible(False)
    fig.suptitle("work-precision (marker labels: log10 rtol)")
    fig.tight_layout()
    fig.savefig(png, dpi=120)


def main(argv):
    if len(argv) != 3:
        print(USAGE, file=sys.stderr)
        return 2
    csv_path, png_path = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    if not csv_path.is_file():
        print(f"error: {csv_path} not found (run `fjord odebench` first)\n{USAGE}", file=sys.stderr)
        return 2
    try:
        problems = read_rows(csv_path)
    except (CsvError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        draw(problems, png_path)
    except ImportError as e:
        print(f"error: {e}; install python3-matplotlib", file=sys.stderr)
        return 3
    print(f"wrote {png_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
