#!/usr/bin/python3
"""Plot a coupled fjord result file (glacier + DEM) on one time axis: sea-ice
thickness; the DEM's buttressing force (the series and the mean force handed
to the glacier at each exchange), the glacier's filtered force and F_crit;
the sea-ice bond count; the calving-front position; event times as vertical
lines in every panel. Prints one line per event: time, force and bonds just
before and an hour after, icebergs inserted, and the first event after the
sea ice began to thin with the count of events in the next 24 hours.

    /usr/bin/python3 tools/plot_coupled.py results/spring_cascade.h5 [--out results/spring_cascade.png]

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

HOUR_S = 3600.0
REQUIRED = ("series", "glacier", "coupling", "events")


def column(f, path):
    return np.asarray(f[path][...], dtype=float).ravel() + 0.0  # + 0.0: no "-0" in the table


def load(path):
    with open_result(path, REQUIRED, "a coupled fjord result file (glacier.model = two_stage | level0 with "
                                     "melange.model = dem)") as f:
        s = {n: column(f, f"series/{n}") for n in ("time_s", "buttressing_force_N_m", "bond_count",
                                                   "sea_ice_thickness_m")}
        g = {n: column(f, f"glacier/{n}") for n in ("time_s", "front_x_m", "F_filtered_N_m", "critical_force_N_m")}
        c = {n: column(f, f"coupling/{n}") for n in ("time_s", "melange_force_N_m")}
        ev = {n: column(f, f"events/{n}") for n in ("time_s", "force_before_N_m", "bonds_before",
                                                    "force_after_1h_N_m", "bonds_after_1h", "icebergs_inserted")}
    return s, g, c, ev


def report(s, ev):
    """The event table and the first event after thinning began."""
    lines = []
    for k, t in enumerate(ev["time_s"]):
        lines.append(f"event {k + 1} at {t / HOUR_S:.3f} h: force {ev['force_before_N_m'][k]:.4g} -> "
                     f"{ev['force_after_1h_N_m'][k]:.4g} N/m (1 h later), bonds {ev['bonds_before'][k]:.0f} -> "
                     f"{ev['bonds_after_1h'][k]:.0f}, {ev['icebergs_inserted'][k]:.0f} icebergs inserted")
    h = s["sea_ice_thickness_m"]
    thinning = np.nonzero(h < h[0] - 1e-9)[0]
    if thinning.size:
        t0 = s["time_s"][thinning[0]]
        after = ev["time_s"][ev["time_s"] >= t0]
        if after.size:
            n24 = int(np.count_nonzero((after > after[0]) & (after <= after[0] + 24 * HOUR_S)))
            lines.append(f"thinning began at {t0 / HOUR_S:.3f} h; first event after it at "
                         f"{after[0] / HOUR_S:.3f} h ({(after[0] - t0) / HOUR_S:.3f} h later); "
                         f"{n24} events in the next 24 h")
        else:
            lines.append(f"thinning began at {t0 / HOUR_S:.3f} h; no event after it")
    lines.append(f"{ev['time_s'].size} events in all")
    return "\n".join(lines)


def plot(s, g, c, ev, out):
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    t = s["time_s"] / HOUR_S
    ax[0].plot(t, s["sea_ice_thickness_m"], color="tab:blue")
    ax[0].set_ylabel("sea ice [m]")
    ax[1].plot(t, s["buttressing_force_N_m"], color="0.7", lw=0.6, label="DEM force (series)")
    ax[1].step(c["time_s"] / HOUR_S, c["melange_force_N_m"], where="pre", color="tab:orange",
               label="mean over each exchange (F_m)")
    ax[1].plot(g["time_s"] / HOUR_S, g["F_filtered_N_m"], color="tab:green", label="glacier's filtered F")
    ax[1].plot(g["time_s"] / HOUR_S, g["critical_force_N_m"], color="tab:red", ls="--", label="F_crit")
    ax[1].set_yscale("symlog", linthresh=1e3)
    ax[1].set_ylabel("force [N/m]")
    ax[1].legend(fontsize=8, loc="best")
    ax[2].plot(t, s["bond_count"], color="tab:purple")
    ax[2].set_ylabel("sea-ice bonds")
    ax[3].plot(g["time_s"] / HOUR_S, (g["front_x_m"] - g["front_x_m"][0]), color="k")
    ax[3].set_ylabel("front - front(0) [m]")
    ax[3].set_xlabel("time [h]")
    for a in ax:
        for te in ev["time_s"]:
            a.axvline(te / HOUR_S, color="tab:red", lw=0.5, alpha=0.6)
    ax[0].set_title(f"coupled run: {ev['time_s'].size} calving events (red lines)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("result", type=pathlib.Path)
    p.add_argument("--out", type=pathlib.Path)
    a = p.parse_args(argv)
    out = a.out or a.result.with_suffix(".png")
    try:
        s, g, c, ev = load(a.result)
    except ResultError as e:
        print(f"plot_coupled.py: {e}", file=sys.stderr)
        return 2
    print(report(s, ev))
    plot(s, g, c, ev, out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
