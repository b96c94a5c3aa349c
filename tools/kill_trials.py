#!/usr/bin/python3
"""Kill a run with SIGKILL at random moments, check what it leaves, resume it.

Runs a scenario once to the end (the reference, no checkpoints), then
TRIALS times again with a checkpoint every CHECKPOINT of simulated time,
each killed with SIGKILL after a random wall time. After each kill:
  - if the run had begun its result, the .partial must open, say
    status = running, and its /series rows must be a prefix of the
    reference's, bit for bit (same scenario, seed and threads);
  - a killed run that had not begun its result leaves nothing behind;
  - a fresh run to the same --out must be refused at once, naming what is
    in the way (the .partial, or the checkpoint);
  - if a checkpoint exists, `fjord run --resume` must complete the run, and
    its result must equal the reference dataset for dataset, bit for bit
    (fjord compare: all but the run log, the summary and the scenario text,
    which differs in output.path).
Prints one line per trial and a summary; exit status 1 if any check fails.

    /usr/bin/python3 tools/kill_trials.py [--fjord build/fjord] [--trials 10] [--seed 1]
        [--scenario scenarios/summer_calving.toml] [--set key=value ...] [--checkpoint 300s]
        [--dir /tmp/kill_trials]

The default scenario is shortened to 1 simulated hour with 1 thread (about
15 s of building the scene, 15 s of running on this machine).
"""
import argparse
import pathlib
import random
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

SERIES = ("time_s", "buttressing_force_N_m", "kinetic_energy_J", "terminus_x_m")


def run_args(a, out, checkpoint=False):
    args = [a.fjord, "run", a.scenario, "--out", str(out), "--threads", "1"]
    if checkpoint:
        args += ["--checkpoint-every-simulated", a.checkpoint]
    for s in a.set:
        args += ["--set", s]
    return args


def series(path):
    with h5py.File(path, "r") as f:
        status = f["config"].attrs.get("status")
        status = status.decode() if isinstance(status, bytes) else status
        rows = {n: np.asarray(f[f"series/{n}"][...]) for n in SERIES} if "series" in f else None
    return status, rows


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--fjord", default="build/fjord")
    p.add_argument("--scenario", default="scenarios/summer_calving.toml")
    p.add_argument("--set", action="append", default=None)
    p.add_argument("--trials", type=int, default=10)
    p.add_argument("--checkpoint", default="300s", help="simulated time between checkpoints")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--dir", type=pathlib.Path, default=pathlib.Path("/tmp/kill_trials"))
    a = p.parse_args(argv)
    if a.set is None:
        a.set = ["run.end_time_s=3600.0", "output.snapshot_interval_s=600.0"]
    shutil.rmtree(a.dir, ignore_errors=True)
    a.dir.mkdir(parents=True)
    reference = a.dir / "reference.h5"
    t0 = time.monotonic()
    proc = subprocess.Popen(run_args(a, reference), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    begun_s = None  # when the result was begun (after the scene is built)
    while proc.poll() is None:
        if begun_s is None and reference.with_name(reference.name + ".partial").exists():
            begun_s = time.monotonic() - t0
        time.sleep(0.05)
    if proc.returncode != 0:
        sys.exit(f"the reference run failed (exit {proc.returncode})")
    full_s = time.monotonic() - t0
    begun_s = begun_s if begun_s is not None else 0.0
    _, ref = series(reference)
    rng = random.Random(a.seed)
    failures = 0
    for k in range(a.trials):
        out = a.dir / f"trial{k}.h5"
        partial = out.with_name(out.name + ".partial")
        # One trial in five is killed while the scene is built; the others at a
        # random point of the loop, timed from when this trial begun its result
        # (the machine is shared: the reference's timing is only a guide).
        early = rng.random() < 0.2
        fraction = rng.uniform(0.05, 1.0) if early else rng.uniform(0.02, 0.9)
        start = time.monotonic()
        proc = subprocess.Popen(run_args(a, out, True), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = start + fraction * begun_s if early else None
        while proc.poll() is None:
            now = time.monotonic()
            if deadline is None and partial.exists():
                deadline = now + fraction * (full_s - begun_s)
            if deadline is not None and now >= deadline:
                break
            time.sleep(0.01)
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            note = f"killed after {time.monotonic() - start:.1f} s"
        else:
            note = "finished before the kill"
        problems = []
        if out.exists():
            status, rows = series(out)
            if status != "complete":
                problems.append(f"{out.name} exists with status {status!r}")
            line = f"complete result ({note})"
        elif partial.exists():
            try:
                status, rows = series(partial)
            except OSError as e:
                problems.append(f"the .partial does not open: {e}")
                status, rows = None, None
            if status is not None and status != "running":
                problems.append(f"status {status!r}, expected 'running'")
            n = 0 if rows is None else rows["time_s"].size
            if rows is not None:
                for name in SERIES:
                    if not np.array_equal(rows[name], ref[name][:n]):
                        problems.append(f"/series/{name} is not a prefix of the reference's")
            line = f"{note}: .partial opens, {n} of {ref['time_s'].size} series rows, a prefix"
            # The next run to this --out is refused at once, naming the .partial.
            again = subprocess.run(run_args(a, out), capture_output=True, text=True, timeout=60)
            if again.returncode != 2 or ".partial' exists" not in again.stderr:
                problems.append(f"a fresh run was not refused (exit {again.returncode})")
            checkpoint = out.with_name(out.name + ".ckpt")
            if checkpoint.exists():
                resumed = subprocess.run([a.fjord, "run", "--resume", str(checkpoint), "--out", str(out)],
                                         capture_output=True, text=True)
                if resumed.returncode != 0:
                    problems.append(f"--resume failed (exit {resumed.returncode}): {resumed.stderr.strip()[-300:]}")
                else:
                    cmp = subprocess.run([a.fjord, "compare", str(reference), str(out)], capture_output=True, text=True)
                    differing = [l for l in cmp.stdout.splitlines() if l.startswith("/") and
                                 not l.startswith("/config/scenario_toml:")]
                    if differing:
                        problems.append("the resumed result differs from the reference: " + "; ".join(differing[:3]))
                    line += "; resumed to the end, equal to the reference"
            else:
                line += "; killed before its first checkpoint: nothing to resume"
        else:
            line = f"{note}: before the result was begun, nothing left"
        status_text = "ok" if not problems else "FAILED: " + "; ".join(problems)
        failures += bool(problems)
        print(f"trial {k + 1}: {line} -> {status_text}")
    print(f"{a.trials} trials, {failures} failed (reference run {full_s:.1f} s, its result begun after {begun_s:.1f} s; "
          f"{ref['time_s'].size} series rows)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
