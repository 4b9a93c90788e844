#!/usr/bin/env python3
"""The same 3D peridynamic problems in LAMMPS (pair_style peri/pmb, peri/lps) and in toughness, side by side.

For each law (PMB; LPS with LAMMPS's influence function 1/|xi|) and each box shape: an identical
simple-cubic lattice (points at cell centres), moduli, horizon delta = 3 dx, point volumes, partial-volume
rule (LAMMPS's: neighbours within delta, linear ramp over delta +- dx/2), initial velocity field (a linear
field with dilatation, shear and rotation), time step and number of steps; no bond breaks. Compares the
kinetic-energy history and the final displacements, and reports ns per bond visit for one and two threads
(toughness) or MPI ranks (LAMMPS), all in one run, interleaved. Installs Debian's lammps when missing.

  /usr/bin/python3 benchmarks/pd_vs_lammps.py [--shapes 40x40x40,15x18x100] [--laws pmb,lps] [--steps 100]
      [--field mixed|dilatation|uniaxial|shear] [--repeat 2]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError:
    sys.exit("needs numpy and h5py: run with /usr/bin/python3 (Debian's python3-numpy, python3-h5py)")

E = 72e9
NU = 0.25  # PMB's own Poisson's ratio; LPS is given the same, so that both solve the same elastic problem
RHO = 2440.0
# delta = 3 dx, nudged up so that neighbours at exactly 3 dx are inside in both codes' floating point
# (LAMMPS's own decks use 0.0015001 for dx = 0.0005 for the same reason).
M = 3.0001
# Initial velocity gradients [1/s]. "mixed" (the default) has dilatation, shear and rotation, so that every
# part of the family is exercised; the others isolate one mode.
FIELDS = {
    "mixed": [[100.0, 50.0, 0.0], [20.0, -50.0, 30.0], [0.0, 10.0, 80.0]],
    "dilatation": [[100.0, 0.0, 0.0], [0.0, 100.0, 0.0], [0.0, 0.0, 100.0]],
    "uniaxial": [[100.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]],
    "shear": [[0.0, 100.0, 0.0], [100.0, 0.0, 0.0], [0.0, 0.0, 0.0]],
}
GRAD = FIELDS["mixed"]


def ensure_lammps():
    if shutil.which("lmp"):
        return
    if os.geteuid() != 0:
        sys.exit("LAMMPS (lmp) is missing; install it with: apt-get install -y lammps")
    print("installing Debian's lammps ...", flush=True)
    subprocess.run(["apt-get", "install", "-y", "-q", "lammps"], check=True, stdout=subprocess.DEVNULL)


def lammps_deck(shape, dx, law, delta, dt, steps, every, origin):
    L = [k * dx for k in shape]
    vx = "+".join(f"({GRAD[0][k]})*({a}-({origin[k]}))" for k, a in enumerate("xyz"))
    vy = "+".join(f"({GRAD[1][k]})*({a}-({origin[k]}))" for k, a in enumerate("xyz"))
    vz = "+".join(f"({GRAD[2][k]})*({a}-({origin[k]}))" for k, a in enumerate("xyz"))
    return f"""units si
boundary s s s
atom_style peri
atom_modify map array
neighbor {0.5 * dx} bin
lattice sc {dx} origin 0.5 0.5 0.5
region box block 0 {L[0]} 0 {L[1]} 0 {L[2]} units box
create_box 1 box
create_atoms 1 region box
{pair_lines(law, delta)}
set group all density {RHO}
set group all volume {dx ** 3!r}
variable vx atom "{vx}"
variable vy atom "{vy}"
variable vz atom "{vz}"
velocity all set v_vx v_vy v_vz units box
compute kea all ke/atom
compute ket all reduce sum c_kea
fix 1 all nve
timestep {dt!r}
thermo_style custom step c_ket
thermo_modify format float %.15e
thermo {every}
run {steps}
write_dump all custom final.dump id x y z modify sort id format float %.15e
"""


def pair_lines(law, delta):
    """LAMMPS's pair style and coefficients: PMB takes the micromodulus, LPS the bulk and shear moduli;
    s00 = 1 and alpha = 0 so that no bond breaks."""
    if law == "pmb":
        c = 18 * (E / (3 * (1 - 2 * NU))) / (np.pi * delta ** 4)
        return f"pair_style peri/pmb\npair_coeff * * {c!r} {delta!r} 1.0 0.0"
    K, G = E / (3 * (1 - 2 * NU)), E / (2 * (1 + NU))
    return f"pair_style peri/lps\npair_coeff * * {K!r} {G!r} {delta!r} 1.0 0.0"


def run_lammps(workdir, deck, ranks):
    with open(os.path.join(workdir, "in.pmb"), "w") as f:
        f.write(deck)
    cmd = ["lmp", "-in", "in.pmb", "-log", "log.lammps", "-screen", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    subprocess.run(cmd, cwd=workdir, check=True)
    log = open(os.path.join(workdir, "log.lammps")).read()
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+) on", log).group(1))
    rows = re.findall(r"^\s*(\d+)\s+([0-9.eE+-]+)\s*$", log, re.M)
    ke = np.array([float(r[1]) for r in rows])
    partners = None
    m = re.search(r"Peridynamic bonds:\s*\n\s*total # of bonds\s*=\s*(\d+)", log)
    if m:
        partners = int(m.group(1))
    pos = np.loadtxt(os.path.join(workdir, "final.dump"), skiprows=9)
    return loop, ke, pos, partners


def run_toughness(exe, workdir, shape, dx, law, dt, steps, every, origin, threads):
    material = {"model": law, "youngs_modulus": E, "density": RHO}
    if law == "lps":
        material.update({"poisson_ratio": NU, "influence": "inverse_length"})
    inp = {
        "name": f"{law}-peer",
        "grid": {"dimension": "3d", "lo": [0, 0, 0], "hi": [k * dx for k in shape], "dx": dx, "horizon_factor": M,
                 "partial_volume": "lammps"},
        "material": material,
        "initial_velocity": [{"value": [0, 0, 0], "gradient": GRAD, "origin": origin}],
        "run": {"integrator": "verlet", "steps": steps, "time_step": dt, "output_every": every, "fracture": False},
        "output": {"fields": True},
    }
    tag = f"{law}-{'x'.join(map(str, shape))}-{threads}-{every}"
    path = os.path.join(workdir, f"{tag}.json")
    with open(path, "w") as f:
        json.dump(inp, f)
    out = os.path.join(workdir, f"{tag}.h5")
    res = subprocess.run([exe, "pd", path, "-o", out, "-t", str(threads), "--json"], check=True,
                         capture_output=True, text=True)
    summary = json.loads(res.stdout)
    with h5py.File(out) as h:
        ke = h["history/kinetic_energy"][:]
        x = np.stack([h["fields/x"][:], h["fields/y"][:], h["fields/z"][:]], axis=1)
        u = np.stack([h["fields/ux"][:], h["fields/uy"][:], h["fields/uz"][:]], axis=1)
    return summary, ke, x, u


def stable_step(dx, delta):
    """0.8 of the PMB stable step from the toolkit's Gershgorin sum (interior point, LAMMPS partial
    volumes); LPS takes half of it (its row sum is larger), so that both integrate stably."""
    c = 18 * (E / (3 * (1 - 2 * NU))) / (np.pi * delta ** 4)
    s = 0.0
    r = int(M) + 1
    for a in range(-r, r + 1):
        for b in range(-r, r + 1):
            for k in range(-r, r + 1):
                L = dx * np.sqrt(a * a + b * b + k * k)
                if L == 0 or L > delta * (1 + 1e-9):
                    continue
                beta = min(1.0, (delta + 0.5 * dx - L) / dx)
                s += c * beta * dx ** 3 / L
    return 0.8 * np.sqrt(2 * RHO / s)


def compare(exe, w, law, shape, dx, steps, repeat):
    """Accuracy run and interleaved timing runs of one (law, shape); returns the printed lines and rows."""
    delta = M * dx
    dt = stable_step(dx, delta) * (0.5 if law == "lps" else 1.0)
    every = max(1, steps // 10)
    origin = [k * dx / 2 for k in shape]
    name = f"{law}-{'x'.join(map(str, shape))}"
    d = os.path.join(w, f"lmp-history-{name}")
    os.makedirs(d)
    _, ke_l, pos_l, partners = run_lammps(d, lammps_deck(shape, dx, law, delta, dt, steps, every, origin), 1)
    summ, ke_t, x_t, u_t = run_toughness(exe, w, shape, dx, law, dt, steps, every, origin, 1)
    # Timing: output only at the start and the end, so that neither code spends time on observables (the
    # toolkit's history also holds strain energy and damage, each a pass over the bonds).
    times = {}
    for rep in range(repeat):  # interleaved, so that a slow spell of the machine hits all alike
        for ranks in (1, 2):
            d = os.path.join(w, f"lmp{ranks}-{rep}-{name}")
            os.makedirs(d)
            t = run_lammps(d, lammps_deck(shape, dx, law, delta, dt, steps, steps, origin), ranks)[0]
            times[("lammps", ranks)] = min(times.get(("lammps", ranks), 1e300), t)
        for threads in (1, 2):
            t = run_toughness(exe, w, shape, dx, law, dt, steps, steps, origin, threads)[0]["run_seconds"]
            times[("toughness", threads)] = min(times.get(("toughness", threads), 1e300), t)
    slots = 2 * summ["bonds"]
    # LAMMPS's KE is sum m v^2 / 2 with m the density: times the point volume it is the toolkit's.
    ke_l_joule = ke_l * dx ** 3
    k = min(len(ke_l_joule), len(ke_t))
    ke_err = np.max(np.abs(ke_l_joule[:k] - ke_t[:k])) / np.max(np.abs(ke_t[:k]))
    u_l = pos_l[:, 1:4] - x_t  # LAMMPS atoms are created in the same x-fastest order as the toolkit's grid
    order_ok = np.allclose(pos_l[:, 1:4] - u_t, x_t, atol=1e-3 * dx)
    u_err = np.max(np.abs(u_l - u_t)) / np.max(np.abs(u_t))
    hist = " ".join(f"{a:.4f}/{b:.4f}" for a, b in zip(ke_l_joule[:k] / ke_t[0], ke_t[:k] / ke_t[0]))
    lines = [f"{law.upper()} on {'x'.join(map(str, shape))} = {int(np.prod(shape))} points, dt = {dt:.4e} s, "
             f"{steps} steps; bond slots: toughness {slots}, LAMMPS {partners}; kinetic energy to {ke_err:.1e} "
             f"over {k} samples; final displacements to {u_err:.1e} of the largest (order matches: {order_ok})\n"
             f"  kinetic energy / its start, LAMMPS/toughness, every {every} steps: {hist}"]
    rows = []
    for key in [("lammps", 1), ("lammps", 2), ("toughness", 1), ("toughness", 2)]:
        # LAMMPS visits every partner entry once per step; the toolkit also evaluates the initial forces.
        visits = (partners or slots) * steps if key[0] == "lammps" else slots * (steps + 1)
        rows.append((law, "x".join(map(str, shape)), key[0], key[1], times[key], 1e9 * times[key] / visits))
    return lines, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--shapes", default="40x40x40,15x18x100",
                    help="boxes in points per axis, comma-separated (default: the 40^3 cube of 64,000 points and a "
                    "27,000-point bar 15 x 18 points across, long along z)")
    ap.add_argument("--laws", default="pmb,lps", help="pmb, lps or both (default)")
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--field", choices=sorted(FIELDS), default="mixed",
                    help="the initial velocity gradient (default mixed: dilatation, shear and rotation)")
    ap.add_argument("--repeat", type=int, default=2, help="timing runs per configuration, the fastest counts "
                    "(the machines are shared; default 2)")
    ap.add_argument("--toughness", default=os.path.join(os.path.dirname(__file__), "..", "build", "toughness"))
    args = ap.parse_args()
    shapes = [tuple(int(v) for v in sh.split("x")) for sh in args.shapes.split(",")]
    laws = args.laws.split(",")
    if any(len(sh) != 3 or min(sh) < 1 for sh in shapes) or not set(laws) <= {"pmb", "lps"}:
        sys.exit("--shapes takes NXxNYxNZ[,...] and --laws pmb and/or lps")
    global GRAD
    GRAD = FIELDS[args.field]
    ensure_lammps()
    exe = os.path.abspath(args.toughness)
    out_lines, rows = [], []
    with tempfile.TemporaryDirectory() as w:
        for law in laws:
            for shape in shapes:
                lines, r = compare(exe, w, law, shape, 5e-4, args.steps, args.repeat)
                print(lines[0], flush=True)
                out_lines += lines
                rows += r
    print(f"\ntiming: fastest of {args.repeat} interleaved runs each, observables only at the start and the end\n")
    print("| law | points | code | threads/ranks | loop s | ns per bond visit | speed-up vs LAMMPS 1 rank |")
    print("|---|---|---|---|---|---|---|")
    base = {}
    for law, shape, code, nt, t, ns in rows:
        base.setdefault((law, shape), ns)
        print(f"| {law} | {shape} | {code} | {nt} | {t:.3f} | {ns:.2f} | {base[(law, shape)] / ns:.1f}x |")
    ns = {(law, shape, code, nt): v for law, shape, code, nt, _, v in rows}
    for shape in {r[1] for r in rows}:
        for code in ("lammps", "toughness"):
            if ("lps", shape, code, 1) in ns and ("pmb", shape, code, 1) in ns:
                print(f"LPS / PMB per visit, {code}, {shape}, one thread/rank: "
                      f"{ns[('lps', shape, code, 1)] / ns[('pmb', shape, code, 1)]:.2f}")


if __name__ == "__main__":
    main()
