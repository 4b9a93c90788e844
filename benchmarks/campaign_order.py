#!/usr/bin/env python3
"""Wall time of one campaign run with its cases taken largest first against manifest order.

Usage: campaign_order.py [--bin build/toughness] [--jobs 2] [MANIFEST]
(default: examples/campaigns/toughness-is-a-property.json). Each order runs once into its own temporary
results file, alternately, so both see the same machine; prints a Markdown table."""
import argparse
import os
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("manifest", nargs="?", default=os.path.join(root, "examples/campaigns/toughness-is-a-property.json"))
ap.add_argument("--bin", default=os.path.join(root, "build/toughness"))
ap.add_argument("--jobs", type=int, default=2)
a = ap.parse_args()

rows = []
with tempfile.TemporaryDirectory() as tmp:
    for name, extra in (("largest first", []), ("manifest order", ["--manifest-order"])):
        out = os.path.join(tmp, name.replace(" ", "-") + ".h5")
        t0 = time.monotonic()
        p = subprocess.run([a.bin, "run", a.manifest, "-o", out, "-j", str(a.jobs), "-q", *extra],
                           capture_output=True, text=True)
        if p.returncode not in (0, 1):
            sys.exit(f"{name}: exit {p.returncode}\n{p.stderr}")
        rows.append((name, time.monotonic() - t0))
print(f"| order | wall time (s), -j {a.jobs} | / largest first |")
print("|---|---|---|")
for name, t in rows:
    print(f"| {name} | {t:.1f} | {t / rows[0][1]:.3f} |")
