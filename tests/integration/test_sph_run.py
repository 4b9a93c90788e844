"""`toughness sph` end to end: the SPH solid on a peridynamic grid through the PD input, its integrators,
records and files, against the continuum and against conservation, and clear errors for what it lacks."""
import json
import os

import h5py
import numpy as np
import pytest

from conftest import SRC, run


def example(name):
    with open(os.path.join(SRC, "examples", "pd", name)) as f:
        return json.load(f)


def write(tmp_path, doc, name="in.json"):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def test_strip_in_tension_carries_the_continuum_reaction(tmp_path):
    """The plane-strain strip of examples/pd/sph-strip-adr.json (4 x 20 mm, dx = 0.25 mm): bands of three
    columns at each end, the left held in x, the right pulled 20 um, lateral contraction free. The grips
    are rigid in x, so the strain is uniform between their inner particles, L = 18.75 mm apart, and the
    reaction is E / (1 - nu^2) B H delta / L = 937.7 N; where the gauge ends is uncertain by a spacing
    (0.7 %), and the hourglass control and the strip's edges move it a little more: 2 % (measured -1.0 %)."""
    out = tmp_path / "strip.h5"
    p = run("sph", os.path.join(SRC, "examples", "pd", "sph-strip-adr.json"), "-o", str(out), "--json", check=0)
    s = json.loads(p.stdout)
    assert s["model"] == "sph" and s["all_steps_converged"]
    E, nu, B, H, delta, L = 200e9, 0.3, 1e-3, 4e-3, 2e-5, 18.75e-3
    expected = E / (1 - nu * nu) * B * H * delta / L
    with h5py.File(out) as f:
        R = f["history/right/reaction_x"][:]
        lf = f["history/load_factor"][:]
        assert R[-1] == pytest.approx(-expected, rel=0.02) or R[-1] == pytest.approx(expected, rel=0.02)
        # linear elastic: the reaction grows in proportion to the load
        assert np.allclose(R[1:] / lf[1:], R[-1], rtol=1e-4)
        assert f["fields/ux"][:].max() == pytest.approx(delta, rel=1e-9)
    assert os.path.exists(tmp_path / "strip.xdmf")


def test_free_strip_conserves_energy_under_verlet(tmp_path):
    """A free strip set ringing by a linear velocity field: velocity Verlet at 0.8 of the stable step keeps
    kinetic plus stored energy within 0.1 % of the initial kinetic energy (the scheme is conservative;
    the error is O(dt^2)), and the linear field's momentum stays zero."""
    d = example("sph-strip-adr.json")
    d["regions"] = {}
    d.pop("boundary_conditions")
    d.pop("observe")
    d["initial_velocity"] = [{"value": [0, 0], "gradient": [[20.0, 0.0], [0.0, -6.0]], "origin": [0.01, 0.002]}]
    d["run"] = {"integrator": "verlet", "steps": 600, "output_every": 20}
    out = tmp_path / "ring.h5"
    run("sph", str(write(tmp_path, d)), "-o", str(out), "--json", check=0)
    with h5py.File(out) as f:
        ke, se = f["history/kinetic_energy"][:], f["history/strain_energy"][:]
        total = ke + se
        assert se.max() > 0.5 * ke[0], "the strip must exchange kinetic and strain energy"
        assert np.abs(total - total[0]).max() < 1e-3 * ke[0]
        vx = f["fields/vx"][:]
        assert abs(vx.sum()) < 1e-9 * np.abs(vx).sum()


@pytest.mark.parametrize("mutate,pointer", [
    (lambda d: d["material"].update({"fracture_energy": 10.0}), "/material/fracture_energy"),
    (lambda d: d["grid"].update({"horizon_factor": 3.0}), "/grid/horizon_factor"),
    (lambda d: d["material"].update({"smoothing_factor": 0.5}), "/material/smoothing_factor"),
    (lambda d: d["material"].pop("poisson_ratio"), "/material/poisson_ratio"),
    (lambda d: d["material"].update({"model": "pmb", "poisson_ratio": 0.25}) or d["material"].pop("smoothing_factor"),
     "/material/model"),
    (lambda d: d["run"].update({"device": "cuda"}), "/run/device"),
    (lambda d: d["grid"].update({"dimension": "plane_stress"}) or d["material"].update({"poisson_ratio": 0.5}),
     "/material/poisson_ratio"),
    (lambda d: d["material"].update({"influence": "constant"}), "/material/influence"),
])
def test_what_sph_lacks_is_a_clear_error(tmp_path, mutate, pointer):
    d = example("sph-strip-adr.json")
    mutate(d)
    p = run("sph", str(write(tmp_path, d)), "-o", str(tmp_path / "x.h5"), check=2)
    assert pointer in p.stderr, p.stderr
    assert not (tmp_path / "x.h5").exists()


def test_pd_input_keys_of_sph_only_are_refused_for_pmb(tmp_path):
    d = example("strip-adr.json")
    d["material"]["hourglass"] = 0.2
    p = run("pd", str(write(tmp_path, d)), "-o", str(tmp_path / "x.h5"), check=2)
    assert "/material/hourglass" in p.stderr and "SPH only" in p.stderr


def test_a_run_that_diverges_is_an_error_not_a_result(tmp_path):
    """Moduli off by hundreds of orders of magnitude (a unit slip) overflow the relaxation: the run must
    end with exit 2 naming the material, write no results, and not report NaN as zero reactions."""
    d = example("sph-strip-adr.json")
    d["material"]["youngs_modulus"] = 1e300
    d["run"] = {"integrator": "adr", "load_steps": 1, "max_iterations": 200}
    p = run("sph", str(write(tmp_path, d)), "-o", str(tmp_path / "x.h5"), check=2)
    assert "/material" in p.stderr and "non-finite" in p.stderr
    assert not (tmp_path / "x.h5").exists()


def cohesive_strip(steps=24, pull=24e-6):
    """The strip of sph-strip-adr.json cut across at mid-length by a cohesive line, pulled apart."""
    d = example("sph-strip-adr.json")
    d["material"].update({"fracture_energy": 1000.0, "cohesive_strength": 105e6})
    d["cohesive_lines"] = [{"from": [0.01, -0.001], "to": [0.01, 0.005]}]
    d["boundary_conditions"][2]["value"] = [pull, None]
    d["run"] = {"integrator": "adr", "load_steps": steps, "tolerance": 1e-6}
    return d


def test_cohesive_line_separates_with_its_strength_and_work(tmp_path):
    """A strip (4 x 20 mm, B = 1 mm, E = 200 GPa) held by 16 cohesive pairs across x = 10 mm
    (G0 = 1000 J/m^2, sigma_c = 105 MPa, so l_ch = E' G0 / sigma_c^2 = 20 mm: the bar's elastic stretch at the
    peak, 9 um, is short of the softening range wc - w0 = 19 um, so there is no snap-back and the
    quasi-static path is followed), pulled 24 um in 24 ADR steps. Uniform tension loads every pair alike:
    the reaction peaks at sigma_c H B = 420 N (sampled at whole steps of the load: 2 %), falls to zero once
    the pairs separate (wc = 2 G0 / sigma_c = 19 um), and the dissipated energy is G0 H B = 4 mJ (every
    pair's work to separation, and a trace in the shear springs). The grip's work, the trapezoid of
    the reaction over its displacement, matches it within the trapezoid's error at the two kinks (3 %;
    measured: peak -0.6 %, work -0.2 %); every step converges, those after separation too."""
    out = tmp_path / "cut.h5"
    p = run("sph", str(write(tmp_path, cohesive_strip())), "-o", str(out), "--json", check=0)
    s = json.loads(p.stdout)
    assert s["all_steps_converged"]
    with h5py.File(out) as f:
        R = np.abs(f["history/right/reaction_x"][:])
        U = f["history/right/displacement_x"][:]
        D = f["history/dissipated_energy"][:]
        broken = f["history/broken_bonds"][:]
        max_damage, crack_tip = f["history/max_damage"][:], f["history/crack_tip"][:]
        se = f["history/strain_energy"][:]
    G0, sc, H, B = 1000.0, 105e6, 4e-3, 1e-3
    assert R.max() == pytest.approx(sc * H * B, rel=0.02)
    assert R[-1] < 1e-3 * R.max()
    # the normal law's G0 H B, plus the shear springs' share: the corner pin makes the contraction a little
    # uneven across the line (measured 1.5e-6 of the total)
    assert D[-1] == pytest.approx(G0 * H * B, rel=1e-4)
    # a separated pair breaks the grid's bonds across its stretch of the line: the crack observer sees it
    assert broken[0] == 0 and broken[-1] > 16
    assert max_damage[-1] >= 0.35 and np.isfinite(crack_tip[-1])
    assert np.all(np.diff(D) >= -1e-15)  # dissipation only grows
    work = np.sum(0.5 * (R[1:] + R[:-1]) * np.diff(U)) + 0.5 * R[0] * U[0]
    assert work == pytest.approx(D[-1] + se[-1], rel=0.03)


@pytest.mark.parametrize("mutate, pointer", [
    (lambda d: d["material"].pop("cohesive_strength"), "/material"),
    (lambda d: d.pop("cohesive_lines"), "/material/fracture_energy"),
    (lambda d: d["cohesive_lines"][0].update({"to": [0.012, 0.005]}), "/cohesive_lines/0"),
    (lambda d: d["cohesive_lines"][0].update({"from": [0.010125, -0.001], "to": [0.010125, 0.005]}), "/cohesive_lines"),
    (lambda d: d["material"].update({"cohesive_strength": 5e9}), "/material/cohesive_strength"),
    (lambda d: d["material"].update({"critical_stretch": 0.01}), "/material/critical_stretch"),
    (lambda d: d["cohesive_lines"][0].update({"to": [0.01, -0.001]}), "/cohesive_lines/0"),
    (lambda d: d["cohesive_lines"][0].update({"from": [0.03, 0.0], "to": [0.03, 0.004]}), "/cohesive_lines/0"),
])
def test_cohesive_inputs_are_clear_errors(tmp_path, mutate, pointer):
    """Each cohesive key without the others, a diagonal line, a line along a row of points (it crosses no
    pair), a strength at which a pair cannot soften before it separates, a critical stretch, a line of no
    length and one outside the grid: exit 2 naming the key, from `validate` as from the run."""
    d = cohesive_strip(steps=2)
    mutate(d)
    path = str(write(tmp_path, d))
    p = run("sph", path, "-o", str(tmp_path / "x.h5"), check=2)
    assert pointer in p.stderr, p.stderr
    v = run("validate", path, check=2)
    assert pointer in v.stderr + v.stdout
