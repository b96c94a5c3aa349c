#!/usr/bin/python3
"""Plot a glacier-only fjord result file: calving-front and grounding-line
position, filtered mélange force (with the calving threshold and sea-ice
thickness when the file has them), calving events (a rug of event times and the
count per model year) and grounding-line ice speed with the buttressing factor.
Also prints the number of calving events in each model year (1..N).

    /usr/bin/python3 tools/plot_glacier.py runs/glacier.h5 [--out runs/glacier.png]

The default output is the result path with .png in place of .h5.
"""
import argparse
import pathlib
import sys

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")  # no display needed: scripts run on servers and in CI
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fjord_result import ResultError, open_result  # noqa: E402

YEAR_S = 365.0 * 86400.0
SERIES = ("time_s", "H_m", "L_m", "front_x_m", "extension_m", "theta", "F_filtered_N_m", "u_g_m_s")
OPTIONAL = ("F_melange_N_m", "critical_force_N_m", "sea_ice_thickness_m")  # plotted when present
EVENTS = ("time_s", "width_m", "length_m", "thickness_m")


def load(path):
    names = [f"glacier/{n}" for n in SERIES] + [f"events/{n}" for n in EVENTS]
    with open_result(path, names, "a glacier-only fjord result file") as f:
        g = {n: np.asarray(f["glacier/" + n][...], dtype=float).ravel() for n in SERIES + OPTIONAL
             if isinstance(f.get("glacier/" + n), h5py.Dataset)}
        ev = {n: np.asarray(f["events/" + n][...], dtype=float).ravel() for n in EVENTS}
        config = f.get("config")
        complete = config is not None and config.attrs.get("complete", 1) == 1
    bad = [f"/glacier/{n} ({v.size})" for n, v in g.items() if v.size != g["time_s"].size]
    bad += [f"/events/{n} ({v.size})" for n, v in ev.items() if v.size != ev["time_s"].size]
    if bad:
        raise ResultError(f"{path}: lengths differ from their time_s ({g['time_s'].size} glacier rows, "
                          f"{ev['time_s'].size} events): {', '.join(bad)}")
    if g["time_s"].size == 0:
        raise ResultError(f"{path} has no /glacier rows")
    return g, ev, complete


def events_per_year(g, ev):
    """Counts for model years 1..N, year k covering [(k-1), k) * 365 d; N spans the run."""
    years = max(1, int(np.ceil(g["time_s"].max() / YEAR_S - 1e-9)))
    index = np.clip(np.floor(ev["time_s"] / YEAR_S).astype(int), 0, years - 1)
    return np.bincount(index, minlength=years)


def plot(g, ev, counts, title, out):
    t = g["time_s"] / YEAR_S
    fig, ax = plt.subplots(4, 1, figsize=(10, 12), sharex=True, constrained_layout=True)
    fig.suptitle(title)

    ax[0].plot(t, g["front_x_m"] / 1e3, color="tab:blue", lw=1, label="calving front")
    ax[0].plot(t, g["L_m"] / 1e3, color="tab:brown", lw=1, label="grounding line")
    ax[0].set_ylabel("position (km)")
    ax[0].set_title("Terminus")
    ax[0].legend(fontsize="small", loc="best")

    if "F_melange_N_m" in g:
        ax[1].plot(t, g["F_melange_N_m"] / 1e6, color="tab:blue", lw=0.5, alpha=0.35, label="F (unfiltered)")
    ax[1].plot(t, g["F_filtered_N_m"] / 1e6, color="tab:blue", lw=1.2, label="F (filtered)")
    if "critical_force_N_m" in g:
        ax[1].plot(t, g["critical_force_N_m"] / 1e6, color="tab:red", ls="--", lw=1, label="critical force")
    ax[1].set_ylabel("mélange force (MN/m)")
    ax[1].set_title("Mélange force on the terminus")
    handles, labels = ax[1].get_legend_handles_labels()
    if "sea_ice_thickness_m" in g:
        ice = ax[1].twinx()
        ice.plot(t, g["sea_ice_thickness_m"], color="tab:cyan", lw=1, label="sea-ice thickness")
        ice.set_ylabel("sea-ice thickness (m)", color="tab:cyan")
        h, lab = ice.get_legend_handles_labels()
        handles, labels = handles + h, labels + lab
    for a in [ax[1]] + ([ice] if "sea_ice_thickness_m" in g else []):
        low, high = a.get_ylim()
        a.set_ylim(low, low + (high - low) * 1.3)  # room for the legend above the curves
    ax[1].legend(handles, labels, fontsize="small", loc="upper center", ncol=len(labels))

    bars = ax[2].bar(np.arange(counts.size) + 0.5, counts, width=0.9, color="tab:gray", alpha=0.5,
                     label="events per model year")
    ax[2].bar_label(bars, fontsize="small")
    ax[2].set_ylabel("events per year")
    ax[2].yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    ax[2].set_ylim(0, max(1, counts.max()) * 1.6)  # headroom for the rug band above the bars
    ax[2].vlines(ev["time_s"] / YEAR_S, 0.82, 0.97, transform=ax[2].get_xaxis_transform(), color="black", lw=0.5)
    ax[2].set_title(f"Calving events ({ev['time_s'].size} in total; ticks: event times)")
    if ev["time_s"].size == 0:
        ax[2].text(0.5, 0.5, "no calving events", transform=ax[2].transAxes, ha="center")

    ax[3].plot(t, g["u_g_m_s"] * 86400.0, color="tab:green", lw=1)
    ax[3].set_ylabel("u_g (m/day)", color="tab:green")
    theta = ax[3].twinx()
    theta.plot(t, g["theta"], color="tab:purple", lw=1)
    theta.set_ylabel("buttressing factor θ (-)", color="tab:purple")
    ax[3].set_title("Grounding-line ice speed and buttressing factor")
    ax[3].set_xlabel("time (model years of 365 d)")
    ax[3].xaxis.set_major_locator(matplotlib.ticker.MultipleLocator(1.0))
    ax[3].set_xlim(min(t.min(), 0.0), max(t.max(), counts.size))
    for a in ax:
        a.grid(alpha=0.3)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("result", type=pathlib.Path, help="result file (.h5) of a glacier-only `fjord run`")
    parser.add_argument("-o", "--out", "--output", dest="out", type=pathlib.Path,
                        help="image to write (default: RESULT with .png)")
    args = parser.parse_args(argv)
    out = args.out or args.result.with_suffix(".png")
    try:
        g, ev, complete = load(args.result)
    except ResultError as e:
        print(f"plot_glacier.py: error: {e}", file=sys.stderr)
        return 2
    counts = events_per_year(g, ev)
    print("year  events")
    for year, n in enumerate(counts, start=1):
        print(f"{year:4d}  {n:6d}")
    print(f"total {counts.sum():6d}")
    plot(g, ev, counts, args.result.name if complete else f"{args.result.name} (incomplete run)", out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
