#!/usr/bin/env python3
"""Throughput and overhead of `toughness calibrate` on one calibration file (default: the size-effect
example), printed as a table:

- a fresh calibration with -j 1 and one with -j 2 (each into its own store): wall time, evaluations,
  cases solved, evaluations per minute, and the speed-up from one to two cores;
- the calibration layer's overhead per evaluation against the cases' own time: the -j 1 run's wall time
  less the summed wall time of the cases it solved (from their stored parts), per evaluation, and a
  replay of the finished -j 2 run (every case read back from the store: pure layer cost).

  /usr/bin/python3 benchmarks/calibration.py [--file examples/calibration/mortar-size-effect.json]
                                              [--toughness build/toughness] [--jobs 1 2]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

try:
    import h5py
except ImportError:
    sys.exit("needs h5py: run with /usr/bin/python3 (Debian's python3-h5py)")


def calibrate(binary, file, out, jobs):
    t0 = time.perf_counter()
    p = subprocess.run([binary, "calibrate", file, "-o", out, "-j", str(jobs), "--json", "-q"],
                       capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"calibrate failed ({p.returncode}):\n{p.stderr}")
    return wall, json.loads(p.stdout)


def case_seconds(parts_dir):
    total = 0.0
    for name in os.listdir(parts_dir):
        if name.endswith(".h5"):
            with h5py.File(os.path.join(parts_dir, name), "r") as f:
                total += float(f["case"].attrs["wall_time"])
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--file", default="examples/calibration/mortar-size-effect.json")
    ap.add_argument("--toughness", default="build/toughness")
    ap.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        last = None
        for j in args.jobs:
            out = os.path.join(tmp, f"j{j}.h5")
            wall, r = calibrate(args.toughness, args.file, out, j)
            cases = case_seconds(out + ".parts")
            rows.append((j, wall, r, cases))
            last = out
        replay_wall, replay = calibrate(args.toughness, args.file, last, args.jobs[-1])
    print(f"calibration {args.file}")
    print(f"{'jobs':>4} {'wall [s]':>9} {'evals':>6} {'cases':>6} {'evals/min':>9} {'case time [s]':>13} "
          f"{'layer/eval [ms]':>15} {'overhead':>8}  best")
    for j, wall, r, cases in rows:
        ev = r["evaluations"]
        layer = (wall * j - cases) / ev if j == 1 else float("nan")
        over = (wall * j - cases) / cases if j == 1 else float("nan")
        best = ", ".join(f"{p['name']}={p['value']:.5g}" for p in r["parameters"])
        print(f"{j:>4} {wall:>9.1f} {ev:>6} {r['cases_solved']:>6} {60 * ev / wall:>9.1f} {cases:>13.1f} "
              f"{1e3 * layer:>15.1f} {100 * over:>7.2f}%  {best}")
    if len(rows) > 1:
        lo, hi = min(rows, key=lambda row: row[0]), max(rows, key=lambda row: row[0])
        j_lo, w_lo, j_hi, w_hi = lo[0], lo[1], hi[0], hi[1]
        print(f"speed-up from {j_lo} to {j_hi} jobs: {w_lo / w_hi:.2f}x")
    ev = replay["evaluations"]
    print(f"replay of the last run: {replay_wall:.2f} s for {ev} evaluations ({replay['cases_solved']} cases solved, "
          f"{replay['cases_reused']} read back): {1e3 * replay_wall / ev:.1f} ms per evaluation")
    same = replay["parameters"] == rows[-1][2]["parameters"]
    print(f"replay result bitwise equal to the run: {same}")


if __name__ == "__main__":
    main()
