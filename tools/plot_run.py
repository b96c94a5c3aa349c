#!/usr/bin/python3
"""Plot one fjord result file: buttressing force over time, width-averaged
along-fjord velocity profiles at a few evenly spaced times and, for runs with
sea ice (files with /series/bond_count), the number of bonds over time.

    /usr/bin/python3 tools/plot_run.py runs/x.h5 [-o runs/x.png]

The default output is the result path with .png in place of .h5.
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed: scripts run on servers and in CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fjord_result import ResultError, open_result  # noqa: E402

REQUIRED = (
    "series/time_s",
    "series/buttressing_force_N_m",
    "profiles/x_m",
    "profiles/time_s",
    "profiles/vx_m_s",
)
# Written by runs with sea-ice bonds; files from before bonds existed lack them.
OPTIONAL = (
    "series/bond_count",
    "series/bonds_broken_tension",
    "series/bonds_broken_compression",
    "series/bonds_broken_shear",
)
PROFILE_COUNT = 6


def load(path):
    with open_result(path, REQUIRED) as f:
        data = {name: f[name][...] for name in REQUIRED + OPTIONAL if name in f}
        data["complete"] = "config" in f and f["config"].attrs.get("complete", 0) == 1
    return data


def evenly_spaced_rows(count_available, count_wanted=PROFILE_COUNT):
    return np.unique(np.linspace(0, count_available - 1, count_wanted).round().astype(int))


def plot_force(ax, data):
    t_h = data["series/time_s"] / 3600.0
    ax.plot(t_h, data["series/buttressing_force_N_m"] / 1e3, color="tab:blue")
    ax.set_xlabel("time (h)")
    ax.set_ylabel("buttressing force (kN/m)")
    ax.set_title("Buttressing force on the terminus")
    ax.grid(alpha=0.3)
    if t_h.size == 0:
        ax.text(0.5, 0.5, "no series rows", transform=ax.transAxes, ha="center")


def plot_profiles(ax, data):
    x_km = data["profiles/x_m"] / 1e3
    times = data["profiles/time_s"]
    vx = data["profiles/vx_m_s"]
    rows = evenly_spaced_rows(len(times)) if len(times) else []
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, max(len(rows), 1)))
    for colour, row in zip(colours, rows):
        ax.plot(x_km, vx[row], color=colour, label=f"{times[row] / 3600.0:.1f} h")  # NaN bins leave gaps
    ax.set_xlabel("distance along the fjord (km)")
    ax.set_ylabel("along-fjord velocity (m/s)")
    ax.set_title("Width-averaged mélange velocity")
    ax.grid(alpha=0.3)
    if len(rows):
        ax.legend(title="time", fontsize="small")
    else:
        ax.text(0.5, 0.5, "no profiles", transform=ax.transAxes, ha="center")


def plot_bonds(ax, data):
    t_h = data["series/time_s"] / 3600.0
    ax.plot(t_h, data["series/bond_count"], color="tab:blue", label="intact")
    broken = [data[name] for name in OPTIONAL[1:] if name in data]
    if broken:
        ax.plot(t_h, np.sum(broken, axis=0), color="tab:red", linestyle="--", label="broken (cumulative)")
    ax.set_xlabel("time (h)")
    ax.set_ylabel("sea-ice bonds")
    ax.set_title("Sea-ice bonds")
    ax.grid(alpha=0.3)
    if t_h.size == 0:
        ax.text(0.5, 0.5, "no series rows", transform=ax.transAxes, ha="center")
    else:
        ax.legend(fontsize="small")


def plot(data, title, out):
    bonds = "series/bond_count" in data
    fig, axes = plt.subplots(3 if bonds else 2, 1, figsize=(8, 12 if bonds else 8), constrained_layout=True)
    fig.suptitle(title if data["complete"] else f"{title} (incomplete run)")
    plot_force(axes[0], data)
    plot_profiles(axes[1], data)
    if bonds:
        plot_bonds(axes[2], data)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("result", type=pathlib.Path, help="result file (.h5) written by `fjord run`")
    parser.add_argument("-o", "--output", type=pathlib.Path, help="image to write (default: RESULT with .png)")
    args = parser.parse_args(argv)
    out = args.output or args.result.with_suffix(".png")
    try:
        plot(load(args.result), args.result.name, out)
    except ResultError as e:
        print(f"plot_run.py: error: {e}", file=sys.stderr)
        return 1
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
