#!/usr/bin/python3
"""Cost against size: `fjord bench` on built scenes of about 1e3 .. 1e6 elements.

    /usr/bin/python3 tools/bench_size.py [--fjord build/fjord] [--out results/bench_size]
        [--sizes 1e3 1e4 1e5 1e6] [--threads 2 1] [--particle-steps 2e8]

The scene is bench/size_scene.toml with its mélange made as long as the
target element count needs (the count follows from the truncated log-normal
of its radii, the packing fraction and the channel width, as the builder
draws it). Each size is built once by `fjord run` (a 0.05 s run writing
output.state_path; its wall time is the build column, which also holds the
few steps and the writing), then `fjord bench` times DEM steps on that state
with each thread count: steps = particle-steps / elements, at least 100.
bytes/element is bench's own measurement (resident-set growth over the
elements, coupling/process_memory.hpp). Prints a table and writes
<out>/bench_size.csv and <out>/bench_size.png (log-log).
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENE = os.path.join(ROOT, "bench", "size_scene.toml")


def toml_value(text, section, key, overrides, default=None):
    """A number of the scene file or of --set (flat sections only: enough for size_scene.toml)."""
    if f"{section}.{key}" in overrides:
        return float(overrides[f"{section}.{key}"])
    current = None
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("["):
            current = line.strip("[]")
        elif "=" in line and current == section:
            k, v = (s.strip() for s in line.split("=", 1))
            if k == key:
                return float(v)
    if default is not None:
        return default
    raise SystemExit(f"{SCENE} has no {section}.{key}")


def phi(x):
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


def mean_disk_area_m2(r_min, r_max, mu, sd):
    """pi E[r^2] of the log-normal truncated to [r_min, r_max] (MODEL.md §1)."""
    a, b = math.log(r_min), math.log(r_max)
    inside = phi((b - mu) / sd) - phi((a - mu) / sd)
    shifted = phi((b - mu - 2 * sd * sd) / sd) - phi((a - mu - 2 * sd * sd) / sd)
    return math.pi * math.exp(2 * mu + 2 * sd * sd) * shifted / inside


def melange_length_m(elements, text, overrides):
    """The melange_length_m whose icebergs number `elements`: the builder fills
    from the terminus front (head + wall_radius_m) to melange_length_m."""
    def value(section, key, default=None):
        return toml_value(text, section, key, overrides, default)
    area = mean_disk_area_m2(value("melange.initial", "radius_min_m"), value("melange.initial", "radius_max_m"),
                             value("melange.initial", "log_radius_mean"), value("melange.initial", "log_radius_sd"))
    packing = value("melange.initial", "packing_fraction")
    width = value("melange.channel", "width_m")
    return elements * area / (packing * width) + value("melange.channel", "wall_radius_m", 100.0)


def fields(line):
    return {k: v for k, v in re.findall(r"(\w+)=(\S+)", line)}


def run(cmd, log):
    log.write("$ " + " ".join(cmd) + "\n")
    log.flush()
    start = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.monotonic() - start
    log.write(p.stdout + f"(exit {p.returncode}, {wall:.1f} s)\n")
    log.flush()
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stdout[-2000:]}")
    return p.stdout, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fjord", default=os.path.join(ROOT, "build", "fjord"))
    ap.add_argument("--out", default=os.path.join(ROOT, "results", "bench_size"))
    ap.add_argument("--sizes", nargs="+", type=float, default=[1e3, 1e4, 1e5, 1e6])
    ap.add_argument("--threads", nargs="+", type=int, default=[2, 1])
    ap.add_argument("--particle-steps", type=float, default=2e8, help="timed particle-steps per bench run")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a further scenario key for every run (e.g. melange.initial.packing_fraction=0.75)")
    ap.add_argument("--no-plot", action="store_true")
    args = ap.parse_args()
    overrides = dict(kv.split("=", 1) for kv in args.set)
    os.makedirs(args.out, exist_ok=True)
    text = open(SCENE).read()
    log = open(os.path.join(args.out, "bench_size.log"), "w")
    rows = []
    for n in args.sizes:
        length = melange_length_m(n, text, overrides)
        tag = f"{n:.0e}".replace("+", "")
        state = os.path.abspath(os.path.join(args.out, f"scene_{tag}.state.h5"))
        sets = args.set + ["melange.initial.melange_length_m=%.1f" % length,
                           "melange.channel.length_m=%.1f" % (length + 1000)]
        build_cmd = [args.fjord, "run", SCENE, "--out", os.path.join(args.out, f"scene_{tag}.h5"),
                     "--set", "run.end_time_s=0.05", "--set", f'output.state_path="{state}"']
        for s in sets:
            build_cmd += ["--set", s]
        _, build_wall = run(build_cmd, log)
        for t in args.threads:
            bench_cmd = [args.fjord, "bench", "--scene", SCENE, "--threads", str(t), "--set",
                         f'melange.initial.state_file="{state}"']
            for s in sets:
                bench_cmd += ["--set", s]
            # steps from the target count; the real count is in bench's line
            steps = max(100, int(args.particle_steps / n))
            out, _ = run(bench_cmd + ["--steps", str(steps)], log)
            f = fields(out.splitlines()[0])
            row = {
                "target": int(n), "threads": t, "elements": int(f["elements"]), "contacts": int(f["contacts"]),
                "bonds": int(f["bonds"]), "steps": int(f["steps"]),
                "particle_steps_per_s": float(f["particle_steps_per_s"]),
                "wall_s": float(f["steps"]) * float(f["elements"]) / float(f["particle_steps_per_s"]),
                "bytes_per_element": float(f["bytes_per_element"]), "peak_rss_bytes": int(f["peak_rss_bytes"]),
                "build_run_s": build_wall, "state_read_s": float(f["build_s"]), "dt_s": float(f["dt_s"]),
                "melange_length_m": length,
            }
            rows.append(row)
            print("{elements:>9} elements {threads} thr: {particle_steps_per_s:.3g} particle-steps/s, "
                  "{bytes_per_element:.0f} B/element, build {build_run_s:.1f} s".format(**row), flush=True)
        os.remove(state)
    csv_path = os.path.join(args.out, "bench_size.csv")
    with open(csv_path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print()
    print("| elements | contacts | bonds | threads | steps | particle-steps/s | wall s | bytes/element | "
          "peak RSS MB | build s |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['elements']} | {r['contacts']} | {r['bonds']} | {r['threads']} | {r['steps']} | "
              f"{r['particle_steps_per_s']:.3g} | {r['wall_s']:.1f} | {r['bytes_per_element']:.0f} | "
              f"{r['peak_rss_bytes'] / 1e6:.0f} | {r['build_run_s']:.1f} |")
    print(f"\nCSV: {csv_path}")
    if args.no_plot:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for t in args.threads:
        sel = [r for r in rows if r["threads"] == t]
        x = [r["elements"] for r in sel]
        a.loglog(x, [r["particle_steps_per_s"] for r in sel], "o-", label=f"{t} thread{'s' if t > 1 else ''}")
        b.loglog(x, [r["bytes_per_element"] for r in sel], "o-", label=f"{t} thread{'s' if t > 1 else ''}")
    a.set_xlabel("elements")
    a.set_ylabel("particle-steps / s")
    a.set_title("DEM step rate (fjord bench)")
    b.set_xlabel("elements")
    b.set_ylabel("bytes / element (resident-set growth)")
    b.set_title("memory per element")
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    png = os.path.join(args.out, "bench_size.png")
    fig.savefig(png, dpi=120)
    print(f"PNG: {png}")


if __name__ == "__main__":
    main()
