#!/usr/bin/python3
"""Plot a glacier-only fjord result file: calving-front and grounding-line
position; the mélange force on the terminus (filtered, unfiltered and the
calving threshold when the file has them); the forcing (sea-ice thickness and
frontal melt rate, each on its own axis, when the file has them); calving
events (a rug of event times and the count per model year); grounding-line ice
speed with the buttressing factor. Also prints the number of calving events in
each model year (1..N). A file without /events is plotted with no events.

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
SERIES = ("time_s", "L_m", "front_x_m", "theta", "F_filtered_N_m", "u_g_m_s")
OPTIONAL = ("F_melange_N_m", "critical_force_N_m", "sea_ice_thickness_m", "frontal_melt_m_per_day")  # when present
EVENTS = ("time_s",)  # the other /events columns (width_m, length_m, thickness_m) are not plotted


def read(f, group, names):
    return {n: np.asarray(f[f"{group}/{n}"][...], dtype=float).ravel() for n in names
            if isinstance(f.get(f"{group}/{n}"), h5py.Dataset)}


def load(path):
    with open_result(path, ()) as f:
        if not isinstance(f.get("glacier"), h5py.Group):
            raise ResultError(f"{path} has no /glacier group (a run without the glacier model?); "
                              "plot it with tools/plot_run.py")
        missing = [f"/glacier/{n}" for n in SERIES if not isinstance(f.get(f"glacier/{n}"), h5py.Dataset)]
        if missing:
            raise ResultError(f"{path} lacks {', '.join(missing)}; is it a glacier fjord result file?")
        g = read(f, "glacier", SERIES + OPTIONAL)
        ev = read(f, "events", EVENTS) if "events/time_s" in f else {"time_s": np.empty(0)}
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


def headroom(ax, bottom=None):
    """Room above the curves for a one-row legend."""
    low, high = ax.get_ylim() if bottom is None else (bottom, ax.get_ylim()[1])
    ax.set_ylim(low, low + (high - low) * 1.3)


def plot_forcing(ax, t, g):
    """Sea-ice thickness (left axis) and frontal melt rate (right axis), those the file has."""
    ax.set_title("Forcing: sea ice and frontal melt")
    lines = []
    if "sea_ice_thickness_m" in g:
        lines += ax.plot(t, g["sea_ice_thickness_m"], color="tab:cyan", lw=1.2, label="sea-ice thickness")
        ax.set_ylabel("sea-ice thickness (m)", color="tab:cyan")
        headroom(ax, bottom=0.0)
    if "frontal_melt_m_per_day" in g:
        melt = ax.twinx() if lines else ax
        lines += melt.plot(t, g["frontal_melt_m_per_day"], color="tab:orange", lw=1.2, label="frontal melt rate")
        melt.set_ylabel("frontal melt (m/day)", color="tab:orange")
        headroom(melt, bottom=0.0)
    ax.legend(lines, [line.get_label() for line in lines], fontsize="small", loc="upper center", ncol=2)


def plot(g, ev, counts, title, out):
    t = g["time_s"] / YEAR_S
    forcing = "sea_ice_thickness_m" in g or "frontal_melt_m_per_day" in g
    fig, axes = plt.subplots(4 + forcing, 1, figsize=(10, 12 + 2.5 * forcing), sharex=True, constrained_layout=True,
                           gridspec_kw={"height_ratios": [1, 1] + [0.7] * forcing + [1, 1]})
    fig.suptitle(title)
    front, force, events, speed = axes[0], axes[1], axes[-2], axes[-1]

    front.plot(t, g["front_x_m"] / 1e3, color="tab:blue", lw=1, label="calving front")
    front.plot(t, g["L_m"] / 1e3, color="tab:brown", lw=1, label="grounding line")
    front.set_ylabel("position (km)")
    front.set_title("Terminus")
    front.legend(fontsize="small", loc="best")

    if "F_melange_N_m" in g:
        force.plot(t, g["F_melange_N_m"] / 1e6, color="tab:blue", lw=0.5, alpha=0.35, label="F (unfiltered)")
    force.plot(t, g["F_filtered_N_m"] / 1e6, color="tab:blue", lw=1.2, label="F (filtered)")
    if "critical_force_N_m" in g:
        force.plot(t, g["critical_force_N_m"] / 1e6, color="tab:red", ls="--", lw=1, label="critical force")
    force.set_ylabel("mélange force (MN/m)")
    force.set_title("Mélange force on the terminus")
    headroom(force)
    force.legend(fontsize="small", loc="upper center", ncol=3)
    if forcing:
        plot_forcing(axes[2], t, g)

    bars = events.bar(np.arange(counts.size) + 0.5, counts, width=0.9, color="tab:gray", alpha=0.5,
                     label="events per model year")
    events.bar_label(bars, fontsize="small")
    events.set_ylabel("events per year")
    events.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
    events.set_ylim(0, max(1, counts.max()) * 1.6)  # headroom for the rug band above the bars
    events.vlines(ev["time_s"] / YEAR_S, 0.82, 0.97, transform=events.get_xaxis_transform(), color="black", lw=0.5)
    events.set_title(f"Calving events ({ev['time_s'].size} in total; ticks: event times)")
    if ev["time_s"].size == 0:
        events.text(0.5, 0.5, "no calving events", transform=events.transAxes, ha="center")

    speed.plot(t, g["u_g_m_s"] * 86400.0, color="tab:green", lw=1)
    speed.set_ylabel("u_g (m/day)", color="tab:green")
    theta = speed.twinx()
    theta.plot(t, g["theta"], color="tab:purple", lw=1)
    theta.set_ylabel("buttressing factor θ (-)", color="tab:purple")
    speed.set_title("Grounding-line ice speed and buttressing factor")
    speed.set_xlabel("time (model years of 365 d)")
    speed.xaxis.set_major_locator(matplotlib.ticker.MultipleLocator(1.0))
    speed.set_xlim(min(t.min(), 0.0), max(t.max(), counts.size))
    for a in axes:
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
