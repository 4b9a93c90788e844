#!/usr/bin/env python3
"""Time and peak memory of `toughness validate` on large sweeps (docs/manifest.md, "at most 100,000 cases").

Usage: validate_large.py [path/to/toughness] [cases ...]   (default build/toughness, 10^4 10^5 10^6)

Each manifest is examples/campaigns/quickstart.json with its SENT swept over n/1000 heights x 1000 a/W;
the table gives wall seconds, peak resident memory and microseconds per case, one run each.
"""
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def manifest(cases):
    with open(os.path.join(ROOT, "examples/campaigns/quickstart.json")) as f:
        m = json.load(f)
    per = 1000 if cases >= 1000 else cases
    s = m["specimens"][0]
    s["height"] = {"range": {"start": 40, "stop": 100, "num": cases // per, "unit": "um"}}
    s["a_over_w"] = {"range": {"start": 0.2, "stop": 0.6, "num": per}}
    return m


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/toughness")
    sizes = [int(float(x)) for x in sys.argv[2:]] or [10**4, 10**5, 10**6]
    print("| cases | seconds | peak MB | us per case |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            path = os.path.join(tmp, f"sweep{n}.json")
            with open(path, "w") as f:
                json.dump(manifest(n), f)
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            t0 = time.perf_counter()
            r = subprocess.run([binary, "validate", path, "--allow-large"], capture_output=True, text=True)
            dt = time.perf_counter() - t0
            peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            if r.returncode != 0:
                sys.exit(f"validate failed on {n} cases: {r.stderr.strip()}")
            mb = max(peak, before) / 1024.0  # the largest child so far: sizes run in increasing order
            print(f"| {n} | {dt:.2f} | {mb:.0f} | {1e6 * dt / n:.2f} |")


if __name__ == "__main__":
    main()
