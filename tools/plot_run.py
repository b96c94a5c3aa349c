#!/usr/bin/python3
"""Plot one fjord result file, with the panels its data supports:

  - buttressing force on the terminus over time: the raw series (light) and a
    centred running mean over 5 % of the run (dark);
  - width-averaged along-fjord velocity profiles at a few evenly spaced times;
  - for runs with sea ice (thickness > 0 or bonds at some time): the intact
    and cumulative broken bonds (by mode), and the sea-ice thickness when it
    varies (a constant one is given in the title);
  - plan views of the mélange at the first, middle and last snapshot: disks to
    scale coloured by speed (one colour bar), walls grey, terminus red,
    calving elements outlined in red, sea-ice bonds as thin white lines.

A glacier-only result (no /series, but /glacier) is handed to plot_glacier.py;
a coupled result (both) is drawn as above and also by plot_coupled.py, to
the output path with _coupled before .png.

    /usr/bin/python3 tools/plot_run.py runs/x.h5 [-o runs/x.png]

The default output is the result path with .png in place of .h5.
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed: scripts run on servers and in CI
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from fjord_result import ResultError, open_result  # noqa: E402

SERIES = ("time_s", "buttressing_force_N_m", "sea_ice_thickness_m", "bond_count",
          "bonds_broken_tension", "bonds_broken_compression", "bonds_broken_shear")  # each optional
BROKEN = SERIES[4:]
PROFILES = ("x_m", "time_s", "vx_m_s")
SNAPSHOT = ("x_m", "y_m", "radius_m", "kind")  # needed to draw a snapshot; vx/vy_m_s and bonds optional
ICEBERG, WALL, TERMINUS, CALVING = 0, 1, 2, 3  # /snapshots/NNNNNN/kind codes
PROFILE_COUNT, PLAN_COUNT = 6, 3
MEAN_FRACTION = 0.05  # running-mean window of the force, as a fraction of the series rows
FIG_WIDTH_IN = 12.0


def read(group, names):
    return {n: group[n][...] for n in names if isinstance(group.get(n), h5py.Dataset)}


def evenly_spaced_rows(count_available, count_wanted):
    if count_available == 0:
        return np.array([], dtype=int)
    return np.unique(np.linspace(0, count_available - 1, count_wanted).round().astype(int))


def load_snapshots(f):
    """First, middle and last drawable snapshot: dicts of arrays plus time_s."""
    group = f.get("snapshots")
    if not isinstance(group, h5py.Group):
        return []
    groups = [g for _, g in sorted(group.items())  # NNNNNN names sort in time order
              if isinstance(g, h5py.Group) and all(isinstance(g.get(n), h5py.Dataset) for n in SNAPSHOT)]
    snaps = []
    for row in evenly_spaced_rows(len(groups), PLAN_COUNT):
        g = groups[row]
        s = read(g, SNAPSHOT + ("vx_m_s", "vy_m_s", "bonds"))
        s["time_s"] = float(g.attrs.get("time_s", np.nan))
        snaps.append(s)
    return snaps


def load(path):
    with open_result(path, ()) as f:
        series = f.get("series")
        data = {
            "series": read(series, SERIES) if isinstance(series, h5py.Group) else {},
            "profiles": read(f["profiles"], PROFILES) if isinstance(f.get("profiles"), h5py.Group) else {},
            "snapshots": load_snapshots(f),
            "glacier": isinstance(f.get("glacier"), h5py.Group),
            "complete": "config" in f and f["config"].attrs.get("complete", 0) == 1,
        }
    if len(data["profiles"]) < len(PROFILES) or data["profiles"]["time_s"].size == 0:
        data["profiles"] = {}  # incomplete or empty: no panel
    return data


def time_unit(t_end_s):
    """(divisor, label) for a time axis: hours from 2 h on, minutes below."""
    return (3600.0, "h") if t_end_s >= 7200.0 else (60.0, "min")


def running_mean(y, window):
    """Centred mean over `window` rows (fewer at the ends), ignoring NaNs."""
    ok = np.isfinite(y)
    total = np.concatenate([[0.0], np.cumsum(np.where(ok, y, 0.0))])
    count = np.concatenate([[0], np.cumsum(ok)])
    i = np.arange(y.size)
    lo, hi = np.clip(i - window // 2, 0, y.size), np.clip(i + window // 2 + 1, 0, y.size)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (total[hi] - total[lo]) / (count[hi] - count[lo])


def no_data(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def plot_force(ax, s):
    ax.set_title("Buttressing force on the terminus")
    ax.set_ylabel("buttressing force (kN/m)")
    ax.grid(alpha=0.3)
    t, force = s.get("time_s", np.empty(0)), s.get("buttressing_force_N_m")
    if force is None or t.size == 0 or force.size != t.size:
        return no_data(ax, "no force series")
    div, unit = time_unit(t[-1])
    window = max(1, int(round(MEAN_FRACTION * t.size))) | 1  # odd, so that it is centred
    span_s = window * (t[-1] - t[0]) / max(t.size - 1, 1)
    span = f"{span_s / 60:.3g} min" if span_s < 7200.0 else f"{span_s / 3600:.3g} h"
    mean = running_mean(force, window)
    # Impacts give short spikes far above the mean: clip them so that the mean stays readable.
    top = 1.2 * max(np.nanpercentile(force, 99), 2.0 * np.nanmax(mean))
    peak, clipped = np.nanmax(force), np.nanmax(force) > top > 0
    ax.plot(t / div, force / 1e3, color="tab:blue", alpha=0.3, lw=0.6,
            label=f"raw (spikes clipped; highest {peak / 1e3:.3g} kN/m)" if clipped else "raw")
    ax.plot(t / div, mean / 1e3, color="tab:blue", lw=1.5,
            label=f"running mean, {window} rows ({span}, {100 * MEAN_FRACTION:.0f} % of the run)")
    if clipped:
        ax.set_ylim(min(np.nanmin(force), 0.0) / 1e3 - 0.03 * top / 1e3, top / 1e3)
    ax.set_xlabel(f"time ({unit})")
    ax.legend(fontsize="small", loc="upper left")


def plot_profiles(ax, p):
    ax.set_title("Width-averaged mélange velocity")
    ax.set_xlabel("distance along the fjord (km)")
    ax.set_ylabel("along-fjord velocity (m/s)")
    ax.grid(alpha=0.3)
    rows = evenly_spaced_rows(len(p["time_s"]) if p else 0, PROFILE_COUNT)
    if not rows.size:
        return no_data(ax, "no profiles")
    div, unit = time_unit(p["time_s"][-1])
    for colour, row in zip(plt.cm.viridis(np.linspace(0.0, 0.9, rows.size)), rows):
        ax.plot(p["x_m"] / 1e3, p["vx_m_s"][row], color=colour, label=f"{p['time_s'][row] / div:.3g} {unit}")
    ax.legend(title="time", fontsize="small")  # NaN bins (no ice) leave gaps


def has_sea_ice(s):
    return any(np.any(s.get(n, 0) > 0) for n in ("sea_ice_thickness_m", "bond_count") + BROKEN)


def plot_sea_ice(ax_h, ax_b, s):
    """Thickness on ax_h (None when the thickness is constant: the bonds title gives it) and bonds on ax_b."""
    div, unit = time_unit(s["time_s"][-1])
    t = s["time_s"] / div
    h = s.get("sea_ice_thickness_m")
    if ax_h is not None:
        ax_h.plot(t, h, color="tab:cyan")
        ax_h.set_title("Sea-ice thickness")
        ax_h.set_ylabel("thickness (m)")
        ax_h.set_ylim(bottom=0)
    if "bond_count" in s:
        ax_b.plot(t, s["bond_count"], color="tab:blue", label="intact")
    broken = [n for n in BROKEN if n in s]
    if broken:
        ax_b.plot(t, np.sum([s[n] for n in broken], axis=0), color="tab:red", ls="--", label="broken (cumulative)")
        for n, colour in zip(broken, ("tab:orange", "tab:purple", "tab:green")):
            if np.any(s[n] > 0):
                ax_b.plot(t, s[n], color=colour, lw=1, ls=":", label=f"broken in {n.rsplit('_', 1)[1]}")
    constant = f" (sea ice {h[0]:.3g} m throughout)" if ax_h is None and h is not None else ""
    ax_b.set_title("Sea-ice bonds" + constant)
    ax_b.set_ylabel("bonds")
    if ax_b.lines:
        ax_b.legend(fontsize="small")
    for ax in (ax_h, ax_b):
        if ax is not None:
            ax.set_xlabel(f"time ({unit})")
            ax.grid(alpha=0.3)


def plan_extent_km(snaps):
    """(x0, x1, y0, y1) holding every disk of the drawn snapshots, with a small margin."""
    x = np.concatenate([np.r_[s["x_m"] - s["radius_m"], s["x_m"] + s["radius_m"]] for s in snaps]) / 1e3
    y = np.concatenate([np.r_[s["y_m"] - s["radius_m"], s["y_m"] + s["radius_m"]] for s in snaps]) / 1e3
    if x.size == 0:
        return 0.0, 1.0, -0.5, 0.5
    pad = 0.02 * max(x.max() - x.min(), y.max() - y.min(), 1e-3)
    return x.min() - pad, x.max() + pad, y.min() - pad, y.max() + pad


def speed(s):
    if "vx_m_s" in s and "vy_m_s" in s:
        return np.hypot(s["vx_m_s"], s["vy_m_s"])
    return np.full(s["x_m"].shape, np.nan)


def plot_plan(ax, s, norm, extent, unit):
    x, y, d = s["x_m"] / 1e3, s["y_m"] / 1e3, 2.0 * s["radius_m"] / 1e3
    kind = s["kind"].astype(int)
    ice = (kind == ICEBERG) | (kind == CALVING)

    def disks(mask, **style):
        ax.add_collection(EllipseCollection(d[mask], d[mask], 0.0, units="xy", offsets=np.c_[x[mask], y[mask]],
                                            offset_transform=ax.transData, **style))

    disks(kind == WALL, facecolors="0.6", edgecolors="none")
    disks(kind == TERMINUS, facecolors="tab:red", edgecolors="none")
    v = speed(s)[ice]
    colour = dict(array=v, cmap="viridis", norm=norm) if np.isfinite(v).any() else dict(facecolors="lightsteelblue")
    disks(ice, edgecolors=np.where(kind[ice] == CALVING, "tab:red", "none"), linewidths=0.8, **colour)
    bonds = np.asarray(s.get("bonds", np.empty((0, 2))), dtype=int).reshape(-1, 2)
    bonds = bonds[(bonds >= 0).all(axis=1) & (bonds < x.size).all(axis=1)]
    if bonds.size:
        ax.add_collection(LineCollection(np.stack([np.c_[x[bonds[:, 0]], y[bonds[:, 0]]],
                                                   np.c_[x[bonds[:, 1]], y[bonds[:, 1]]]], axis=1),
                                         colors="white", linewidths=0.6))
    div, label = unit
    ax.set_title(f"t = {s['time_s'] / div:.3g} {label}: {ice.sum()} ice elements, {len(bonds)} bonds",
                 fontsize="medium", loc="left")
    ax.set_xlim(extent[:2])
    ax.set_ylim(extent[2:])
    ax.set_aspect("equal")
    ax.set_ylabel("y (km)")


def plot(data, title, out):
    s, snaps = data["series"], data["snapshots"]
    ice_row = "time_s" in s and s["time_s"].size > 0 and has_sea_ice(s)
    extent = plan_extent_km(snaps) if snaps else None
    # Plan views: full width, their height from the aspect of the fjord (+ room for title and ticks).
    plan_h = (FIG_WIDTH_IN - 1.8) * (extent[3] - extent[2]) / (extent[1] - extent[0]) + 0.6 if snaps else 0.0
    heights = [3.6] + [3.0] * ice_row + [plan_h] * len(snaps)
    fig = plt.figure(figsize=(FIG_WIDTH_IN, sum(heights) + 0.8 + 0.5 * bool(snaps)), layout="constrained")
    fig.suptitle(title if data["complete"] else f"{title} (incomplete run)")
    grid = fig.add_gridspec(len(heights), 2, height_ratios=heights)
    force = s.get("buttressing_force_N_m", np.empty(0)).size > 0
    top = [(plot_force, s)] * force + [(plot_profiles, data["profiles"])] * bool(data["profiles"])
    for k, (draw, arg) in enumerate(top or [(plot_force, s)]):  # no empty panel unless there is nothing
        draw(fig.add_subplot(grid[0, k] if len(top) == 2 else grid[0, :]), arg)
    if ice_row:
        h = s.get("sea_ice_thickness_m", np.zeros(1))
        if np.ptp(h) > 0:
            plot_sea_ice(fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1]), s)
        else:
            plot_sea_ice(None, fig.add_subplot(grid[1, :]), s)
    if snaps:
        speeds = np.concatenate([speed(p)[(p["kind"] == ICEBERG) | (p["kind"] == CALVING)] for p in snaps])
        vmax = np.nanmax(speeds) if np.isfinite(speeds).any() else 1.0
        norm = matplotlib.colors.Normalize(0.0, vmax if vmax > 0 else 1.0)
        unit = time_unit(max(p["time_s"] for p in snaps))
        axes = [fig.add_subplot(grid[1 + ice_row + k, :]) for k in range(len(snaps))]
        for ax, p in zip(axes, snaps):
            plot_plan(ax, p, norm, extent, unit)
        axes[-1].set_xlabel("x, distance along the fjord (km)")
        fig.colorbar(matplotlib.cm.ScalarMappable(norm, "viridis"), ax=axes, shrink=0.6, aspect=40,
                     label="iceberg speed (m/s)")
        key = ["grey: walls", "red: terminus"]
        key += ["red rings: calving"] * any(np.any(p["kind"] == CALVING) for p in snaps)
        key += ["white lines: sea-ice bonds"] * any(np.size(p.get("bonds", ())) > 0 for p in snaps)
        axes[0].annotate(", ".join(key),
                         xy=(1.0, 1.0), xycoords="axes fraction", ha="right", va="bottom", fontsize="small")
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
        data = load(args.result)
        if not data["series"] and not data["profiles"] and not data["snapshots"]:
            if data["glacier"]:  # a glacier-only run
                import plot_glacier
                return plot_glacier.main([str(args.result), "--out", str(out)])
            raise ResultError(f"{args.result} holds none of /series, /profiles, /snapshots, /glacier; "
                              "is it a fjord result file?")
        plot(data, args.result.name, out)
    except ResultError as e:
        print(f"plot_run.py: error: {e}", file=sys.stderr)
        return 1
    print(out)
    if data["glacier"]:  # a coupled run: both models on one time axis as well
        import plot_coupled
        return plot_coupled.main([str(args.result), "--out", str(out.with_name(out.stem + "_coupled.png"))])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
