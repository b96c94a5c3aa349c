#!/usr/bin/python3
"""A year (or more) of a coupled run with surrogate phases
(scenarios/seasonal_cycle.toml, thin_winter.toml): prints events per month,
the seasonal front excursion, the annual mean front position, the winter
events and the exported iceberg volume, and plots on one time axis the sea
ice, the force handed to the glacier (DEM or surrogate) with F_crit, which
model stood for the mélange, the front position and the exported volume,
with the events as vertical lines.

    /usr/bin/python3 tools/plot_seasonal.py results/seasonal_cycle.h5 [--out results/seasonal_cycle.png]
    /usr/bin/python3 tools/plot_seasonal.py results/seasonal_cycle.h5 results/thin_winter.h5   # the comparison table

Months are 365-day-calendar months counted from the sea-ice cycle's
start_day_of_year (the scenario's melange.sea_ice.seasonal). Winter is
December to April. The default output is the (first) result path with .png
in place of .h5.
"""
import argparse
import pathlib
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")  # no display needed: scripts run on servers and in CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fjord_result import ResultError, open_result  # noqa: E402
from plot_coupled import column  # noqa: E402  (a dataset as floats, no "-0")

DAY_S = 86400.0
MONTH_DAYS = np.array([31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31])
MONTH_START = np.concatenate([[0], np.cumsum(MONTH_DAYS)[:-1]])
MONTHS = ("Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec")
WINTER = {11, 0, 1, 2, 3}  # December to April


def load(path):
    with open_result(path, ("glacier", "coupling", "events", "config"),
                     "a coupled fjord result file (glacier + melange.model = dem)") as f:
        cfg = tomllib.loads(f["config/scenario_toml"][()].decode())
        g = {n: column(f, f"glacier/{n}") for n in ("time_s", "front_x_m", "critical_force_N_m",
                                                    "sea_ice_thickness_m")}
        c = {n: column(f, f"coupling/{n}") for n in ("time_s", "melange_force_N_m", "melange_model")}
        ev = column(f, "events/time_s")
        s = {n: column(f, f"series/{n}") for n in ("time_s", "volume_exported_m3", "icebergs_exported")} \
            if "series" in f else None
    start = cfg["melange"]["sea_ice"]["seasonal"]["start_day_of_year"]
    return {"cfg": cfg, "start_day": start, "glacier": g, "coupling": c, "events": ev, "series": s,
            "end_s": cfg["run"]["end_time_s"]}


def month_of(start_day, t_s):
    day = np.mod(start_day + np.asarray(t_s) / DAY_S, 365.0)
    return np.searchsorted(MONTH_START, day, side="right") - 1


def summary(r):
    """The headline numbers of one run."""
    g, c = r["glacier"], r["coupling"]
    months = month_of(r["start_day"], r["events"])
    per_month = np.bincount(months, minlength=12)
    front = g["front_x_m"]
    # Time-weighted: the glacier rows are evenly spaced.
    dem_share = 1.0 - np.sum(np.diff(c["time_s"], prepend=0.0) * c["melange_model"]) / c["time_s"][-1]
    exported = r["series"]["volume_exported_m3"][-1] if r["series"] is not None and r["series"]["time_s"].size else 0.0
    count = r["series"]["icebergs_exported"][-1] if r["series"] is not None and r["series"]["time_s"].size else 0.0
    return {
        "events": r["events"].size,
        "per_month": per_month,
        "winter_events": int(sum(per_month[m] for m in WINTER)),
        "excursion_m": float(front.max() - front.min()),
        "mean_front_km": float(np.mean(front) / 1e3),
        "max_ice_m": float(g["sea_ice_thickness_m"].max()),
        "max_dem_force_N_m": float(np.max(c["melange_force_N_m"][c["melange_model"] == 0], initial=0.0)),
        "max_surrogate_force_N_m": float(np.max(c["melange_force_N_m"][c["melange_model"] == 1], initial=0.0)),
        "F_crit_N_m": float(np.median(g["critical_force_N_m"])),
        "dem_share": float(dem_share),
        "exported_m3": float(exported),
        "exported_count": float(count),
    }


def report(name, s, start_day):
    first = int(month_of(start_day, 0.0))
    order = [(first + k) % 12 for k in range(12)]
    lines = [f"{name}: {s['events']} events; per month " +
             ", ".join(f"{MONTHS[m]} {s['per_month'][m]}" for m in order),
             f"  winter (Dec-Apr) events {s['winter_events']}; front excursion {s['excursion_m']:.0f} m; "
             f"annual mean front {s['mean_front_km']:.4f} km",
             f"  sea ice up to {s['max_ice_m']:.2f} m; F_m handed to the glacier up to {s['max_dem_force_N_m']:.3g} N/m "
             f"(DEM), {s['max_surrogate_force_N_m']:.3g} N/m (surrogate), F_crit {s['F_crit_N_m']:.3g} N/m; "
             f"the DEM stood for the mélange {100 * s['dem_share']:.1f} % of the time",
             f"  exported {s['exported_count']:.0f} icebergs, {s['exported_m3']:.4g} m^3 "
             "(counted while the DEM runs)"]
    return "\n".join(lines)


def comparison(names, sums):
    rows = [("events in the year", lambda s: f"{s['events']}"),
            ("winter events (Dec-Apr)", lambda s: f"{s['winter_events']}"),
            ("annual mean front [km]", lambda s: f"{s['mean_front_km']:.4f}"),
            ("front excursion [m]", lambda s: f"{s['excursion_m']:.0f}"),
            ("largest F_m, DEM [N/m]", lambda s: f"{s['max_dem_force_N_m']:.3g}"),
            ("largest F_m, surrogate [N/m]", lambda s: f"{s['max_surrogate_force_N_m']:.3g}"),
            ("DEM share of the year", lambda s: f"{100 * s['dem_share']:.1f} %"),
            ("icebergs exported", lambda s: f"{s['exported_count']:.0f}"),
            ("volume exported [m^3]", lambda s: f"{s['exported_m3']:.4g}")]
    out = ["| | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    out += [f"| {label} | " + " | ".join(f(s) for s in sums) + " |" for label, f in rows]
    return "\n".join(out)


def plot(r, out):
    g, c, ev = r["glacier"], r["coupling"], r["events"]
    fig, ax = plt.subplots(5, 1, figsize=(10, 11), sharex=True)
    day = g["time_s"] / DAY_S
    ax[0].plot(day, g["sea_ice_thickness_m"], color="tab:blue")
    ax[0].set_ylabel("sea ice [m]")
    ax[1].step(c["time_s"] / DAY_S, c["melange_force_N_m"], where="pre", color="tab:orange", lw=0.7,
               label="F_m handed to the glacier")
    ax[1].plot(day, g["critical_force_N_m"], color="tab:red", ls="--", label="F_crit")
    ax[1].set_yscale("symlog", linthresh=1e3)
    ax[1].set_ylabel("force [N/m]")
    ax[1].legend(fontsize=8, loc="best")
    ax[2].step(c["time_s"] / DAY_S, 1.0 - c["melange_model"], where="pre", color="tab:green", lw=0.7)
    ax[2].set_yticks([0, 1], ["surrogate", "DEM"])
    ax[2].set_ylabel("mélange model")
    ax[3].plot(day, g["front_x_m"] - g["front_x_m"][0], color="k", lw=0.8)
    ax[3].set_ylabel("front - front(0) [m]")
    if r["series"] is not None:
        s = r["series"]
        ax[4].plot(s["time_s"] / DAY_S, s["volume_exported_m3"], ".", ms=2, color="tab:purple")
    ax[4].set_ylabel("exported volume [m^3]")
    ax[4].set_xlabel(f"day of the run (day 0 = day {r['start_day']:.0f} of the year)")
    for a in ax:
        for te in ev:
            a.axvline(te / DAY_S, color="tab:red", lw=0.4, alpha=0.5)
    ax[0].set_title(f"{ev.size} calving events (red lines) in {r['end_s'] / DAY_S:.0f} days")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", type=pathlib.Path, nargs="+")
    p.add_argument("--out", type=pathlib.Path)
    a = p.parse_args(argv)
    try:
        runs = [load(path) for path in a.results]
    except (ResultError, KeyError) as e:
        print(f"plot_seasonal.py: {e}", file=sys.stderr)
        return 2
    sums = [summary(r) for r in runs]
    for path, r, s in zip(a.results, runs, sums):
        print(report(path.stem, s, r["start_day"]))
    if len(runs) > 1:
        print(comparison([path.stem for path in a.results], sums))
    out = a.out or a.results[0].with_suffix(".png")
    plot(runs[0], out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
