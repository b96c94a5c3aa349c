#!/usr/bin/python3
"""The error of one sweep's setting against a reference sweep, member by member and point by point.

Both directories are collected sweeps (`fjord sweep collect DIR` wrote
DIR/summary.csv). Members are matched by their swept values and seed; a
member of OTHER without a complete match in REFERENCE is left out (so OTHER
may be a larger sweep, e.g. the headline sweep against a reference of two of
its points). For each matched member: both window means with their block
standard errors, the relative difference with its error, and the difference
in combined standard errors. For each point (the members that differ only in
their seed): the mean of the seeds' window means in each sweep with the
standard error of the seeds (sd / sqrt(n)), and the same comparison. Prints
markdown tables.

    /usr/bin/python3 tools/compare_sweeps.py REFERENCE OTHER
    e.g. /usr/bin/python3 tools/compare_sweeps.py results/buttressing_step_reference results/buttressing_sweep
"""
import argparse
import csv
import math
import pathlib
import sys

def read(directory):
    path = pathlib.Path(directory) / "summary.csv"
    if not path.is_file():
        sys.exit(f"{path}: not found (run `fjord sweep collect {directory}` first)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "buttressing_force_mean_N_m" not in rows[0]:
        sys.exit(f"{path}: not a sweep summary (no buttressing_force_mean_N_m column)")
    # The swept keys are the columns between `member` and `seed`.
    header = list(rows[0].keys())
    keys = header[header.index("member") + 1:header.index("seed")]
    return keys, [r for r in rows if r["status"] == "complete"]


def seed_mean(values):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else math.nan
    return mean, sd / math.sqrt(n)


def difference(ref, ref_se, other, other_se):
    """Relative difference (other - ref) / ref in %, its error in %, and the difference in combined errors."""
    rel = (other - ref) / ref
    rel_se = math.hypot(other_se / ref, other * ref_se / ref ** 2)
    combined = math.hypot(ref_se, other_se)
    return 100 * rel, 100 * rel_se, (other - ref) / combined if combined > 0 else math.nan


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("reference")
    parser.add_argument("other")
    a = parser.parse_args()
    ref_keys, ref_rows = read(a.reference)
    other_keys, other_rows = read(a.other)
    if set(ref_keys) != set(other_keys):
        sys.exit(f"the sweeps vary different keys: {ref_keys} and {other_keys}")
    key = lambda r: tuple(r[k] for k in ref_keys)
    reference = {(key(r), r["seed"]): r for r in ref_rows}
    pairs = [(reference[(key(r), r["seed"])], r) for r in other_rows if (key(r), r["seed"]) in reference]
    if not pairs:
        sys.exit("no complete member of the second sweep has a complete match in the reference")
    mean = lambda r: float(r["buttressing_force_mean_N_m"])
    se = lambda r: float(r["buttressing_force_stderr_N_m"])
    print(f"reference {a.reference}, other {a.other}: {len(pairs)} matched members")
    print()
    print("| member | seed | reference [N/m] | other [N/m] | difference | in combined standard errors |")
    print("|---|---|---|---|---|---|")
    points = {}
    for ref, other in pairs:
        rel, rel_se, z = difference(mean(ref), se(ref), mean(other), se(other))
        name = ", ".join(f"{k.split('.')[-1]} {v}" for k, v in zip(ref_keys, key(ref)))
        print(f"| {name} | {ref['seed']} | {mean(ref):.4g} +- {se(ref):.2g} | {mean(other):.4g} +- {se(other):.2g} "
              f"| {rel:+.1f} % +- {rel_se:.1f} % | {z:+.2f} |")
        points.setdefault(name, ([], []))
        points[name][0].append(mean(ref))
        points[name][1].append(mean(other))
    print()
    print("| point | seeds | reference [N/m] | other [N/m] | difference | in combined standard errors |")
    print("|---|---|---|---|---|---|")
    for name, (refs, others) in points.items():
        rm, rs = seed_mean(refs)
        om, os_ = seed_mean(others)
        rel, rel_se, z = difference(rm, rs, om, os_)
        if len(refs) < 2:  # one seed: no spread of seeds, so no error of the point
            print(f"| {name} | 1 | {rm:.4g} | {om:.4g} | {rel:+.1f} % | - |")
            continue
        print(f"| {name} | {len(refs)} | {rm:.4g} +- {rs:.2g} | {om:.4g} +- {os_:.2g} | {rel:+.1f} % +- {rel_se:.1f} % "
              f"| {z:+.2f} |")


if __name__ == "__main__":
    main()
