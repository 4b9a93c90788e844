#!/usr/bin/env python3
"""One campaign on the threads of one process against the MPI task farm, and the farm's overhead per case.

Usage: mpi_farm.py [--bin build/toughness] [--cores 2] [MANIFEST]
(default: examples/campaigns/toughness-is-a-property.json). Runs, one after the other on this machine,
each into its own temporary results file:
  threads     toughness run -j CORES
  1 rank      mpirun -np 1 toughness run -j CORES        (the launcher, no farm: one rank runs alone)
  N ranks     mpirun -np CORES toughness run -j 1        (rank 0 schedules, stores and solves in one slot)
and prints a Markdown table of wall times and their ratios to the threads run, the farm's mean time per
remote case outside the solve (sending, queueing, receiving; `run --json`'s farm.overhead_per_case) and
that overhead relative to the median case's solve time (the summary's wall_time).

Then it measures what rank 0 alone does per case, the store's cost: `toughness merge` of the threads run
(each case copied into a part and verified, as rank 0 writes a received result) and one assembly of the
results file (a resumed run with nothing left to solve), and projects a campaign of --project cases of
this mix on --nodes nodes of --node-cores cores from those figures (second table, assumptions below it)."""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import h5py

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("manifest", nargs="?", default=os.path.join(root, "examples/campaigns/toughness-is-a-property.json"))
ap.add_argument("--bin", default=os.path.join(root, "build/toughness"))
ap.add_argument("--cores", type=int, default=2)
ap.add_argument("--project", type=int, default=10000, help="cases of the projected campaign")
ap.add_argument("--nodes", type=int, default=64)
ap.add_argument("--node-cores", type=int, nargs="+", default=[16, 64])
a = ap.parse_args()
mpirun = shutil.which("mpirun")
if not mpirun:
    sys.exit("mpirun not found (Debian: openmpi-bin)")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")

configs = [("threads", [], ["-j", str(a.cores)]),
           ("1 rank", [mpirun, "-np", "1"], ["-j", str(a.cores)]),
           (f"{a.cores} ranks", [mpirun, "-np", str(a.cores)], ["-j", "1"])]
rows = []
with tempfile.TemporaryDirectory() as tmp:
    for name, launcher, jobs in configs:
        out = os.path.join(tmp, name.replace(" ", "-") + ".h5")
        t0 = time.monotonic()
        p = subprocess.run([*launcher, a.bin, "run", a.manifest, "-o", out, "-q", "--json", *jobs],
                           capture_output=True, text=True, env=env)
        wall = time.monotonic() - t0
        if p.returncode not in (0, 1):
            sys.exit(f"{name}: exit {p.returncode}\n{p.stderr}")
        s = json.loads(p.stdout)
        with h5py.File(out, "r") as f:
            median = statistics.median(float(t) for t in f["summary"]["wall_time"])
        rows.append((name, wall, s["done"], s.get("farm"), median))
        if name == "threads":
            with h5py.File(out, "r") as f:
                solve_times = [float(t) for t in f["summary"]["wall_time"]]
            threads_out = out
    t0 = time.monotonic()
    subprocess.run([a.bin, "merge", threads_out, "-o", os.path.join(tmp, "merged.h5")], check=True,
                   capture_output=True)
    store_per_case = (time.monotonic() - t0) / len(solve_times)
    t0 = time.monotonic()
    subprocess.run([a.bin, "run", a.manifest, "-o", threads_out, "-q"], capture_output=True)
    assembly = time.monotonic() - t0
print("| run | wall time (s) | / threads | cases done | remote cases | overhead per remote case (ms) | / median case "
      "| result message (kB) |")
print("|---|---|---|---|---|---|---|---|")
for name, wall, done, farm, median in rows:
    if farm:
        o = farm["overhead_per_case"]
        extra = (f"{farm['remote_cases']} | {1e3 * o:.2f} | {o / median * 100:.3f} % (median {median:.2f} s) | "
                 f"{farm['bytes_per_case'] / 1e3:.0f}")
    else:
        extra = "- | - | - | -"
    print(f"| {name} | {wall:.1f} | {wall / rows[0][1]:.3f} | {done} | {extra} |")

# The projection: slots = nodes x cores (one case per core, as measured); each case takes the measured
# solve time of a case of this mix drawn in turn; rank 0 stores every result in turn (store_per_case) and
# reassembles the results file at every checkpoint, which grows with the cases stored.
n = a.project
mean = statistics.fmean(solve_times)
longest = max(solve_times)
overhead = next((r[3]["overhead_per_case"] for r in rows if r[3]), 0.0)
assembly_per_case = assembly / len(solve_times)
print()
print(f"Projection of {n} cases of this mix on {a.nodes} nodes (measured here: mean case {mean:.2f} s on one "
      f"core, longest {longest:.2f} s, farm overhead {1e3 * overhead:.2f} ms per case, store {1e3 * store_per_case:.2f} "
      f"ms per case, assembly {1e3 * assembly_per_case:.3f} ms per stored case)")
print()
print("| cores per node | slots | solve time / slots (s) | + tail (longest case) | checkpoint stall | "
      "rank 0 store busy (s) | final assembly (s) | projected wall time (min) | limited by |")
print("|---|---|---|---|---|---|---|---|---|")
for cores in a.node_cores:
    slots = a.nodes * cores
    compute = n * (mean + overhead) / slots
    # a checkpoint reassembles the k cases stored so far, holding up the recording of results meanwhile;
    # checkpoints are 30 s apart, or ten times the last assembly's duration when that is longer
    t_asm = assembly_per_case * n / 2  # the mean assembly over the run
    stall = t_asm / (max(30.0, 10.0 * t_asm) + t_asm)
    solvers = (compute + longest) / (1.0 - stall)
    store = n * store_per_case
    final_assembly = n * assembly_per_case
    wall = max(solvers, store) + final_assembly
    limit = "solvers" if solvers >= store else "rank 0's store"
    print(f"| {cores} | {slots} | {compute:.1f} | {compute + longest:.1f} | {100 * stall:.1f} % | {store:.1f} | "
          f"{final_assembly:.1f} | {wall / 60:.1f} | {limit} |")
print()
print("Assumptions: cases cost what they cost here (same cores), one case per core, the campaign's cost mix "
      "repeated; the farm's overhead per case does not grow with the ranks (rank 0's one communication thread "
      "answers in turn: it must decode fewer results per second than 1 / overhead); rank 0 stores results one "
      "at a time; the store and the assembly scale linearly with the cases, as measured at this size.")
