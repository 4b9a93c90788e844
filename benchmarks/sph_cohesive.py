#!/usr/bin/env python3
"""Cost of initiation by cohesive pairs (docs/physics.md section 6.3) beside the two intact solves of the
energy route, on the self-similar sequence of the verification test (l_ch / dx = 9.3 held).

Usage: sph_cohesive.py [--bin build/toughness] [--type senb] [--spacings 2,1,0.5] [--threads 1]
Each case runs once through `toughness solve --json`; prints a Markdown table of particles, pairs, the
intact solves' and the cohesive ramp's wall time (ligament cut, factorisation, 2 m substitutions,
Newton), the Newton iterations and G_init / G0."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--bin", default=os.path.join(root, "build/toughness"))
ap.add_argument("--type", default="senb")
ap.add_argument("--spacings", default="2,1,0.5", help="grid spacings in um")
ap.add_argument("--threads", type=int, default=1)
a = ap.parse_args()

E_plane, G0 = 70e9 / (1 - 0.25**2), 10.0
print(f"| {a.type} W = 60 um: dx (um) | particles | pairs | intact solves (s) | cohesive ramp (s) | Newton iterations | G_init / G0 |")
print("|---|---|---|---|---|---|---|")
with tempfile.TemporaryDirectory() as tmp:
    for dx in (float(v) for v in a.spacings.split(",")):
        sigma_c = (E_plane * G0 / (9.33 * dx * 1e-6)) ** 0.5  # l_ch = 9.33 dx
        case = {"campaign": {"name": "cohesive-cost"},
                "materials": [{"name": "glass", "model": "sph",
                               "sph": {"youngs_modulus": 70e9, "poisson_ratio": 0.25, "grid_spacing": dx * 1e-6,
                                       "critical_energy_release_rate": G0, "cohesive_strength": sigma_c}}],
                "specimens": [{"name": "s", "type": a.type, "width": 60e-6, "a_over_w": 0.47}],
                "loading": {"opening": 5e-8}}
        path = os.path.join(tmp, f"case-{dx}.json")
        with open(path, "w") as f:
            json.dump(case, f)
        p = subprocess.run([a.bin, "solve", path, "-o", path + ".h5", "--json", "-t", str(a.threads)],
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"dx {dx}: exit {p.returncode}\n{p.stderr}")
        r = json.loads(p.stdout)
        s, st = r["summary"], r["solver"]
        print(f"| {dx:g} | {s['n_points']:.0f} | {st['cohesive_pairs']} | {sum(st['solve_seconds']):.2f} | "
              f"{st['cohesive_seconds']:.2f} | {st['cohesive_newton_iterations']} | {s['G_init_over_G0']:.4f} |")
