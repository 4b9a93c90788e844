"""`toughness pd` end to end: the examples (shrunk), the HDF5 they write, and clear errors for bad input."""
import copy
import json
import os

import h5py
import numpy as np
import pytest

from conftest import SRC, run


def example(name):
    with open(os.path.join(SRC, "examples", "pd", name)) as f:
        return json.load(f)


def small_plate():
    d = example("plate-tension.json")
    d["grid"]["hi"] = [0.01, 0.01]
    d["grid"]["dx"] = {"value": 0.25, "unit": "mm"}
    d["regions"] = {"top": {"lo": [-1, 0.00925], "hi": [1, 1]}, "bottom": {"lo": [-1, -1], "hi": [1, 0.00075]}}
    d["precracks"] = [{"from": [-0.001, 0.005], "to": [0.003, 0.005]}]
    d["boundary_conditions"][0]["value"] = [None, 1.0]
    d["boundary_conditions"][1]["value"] = [None, -1.0]
    d["run"] = {"integrator": "verlet", "steps": 400, "output_every": 20}
    return d


def write(tmp_path, doc, name="in.json"):
    p = tmp_path / name
    p.write_text(json.dumps(doc))
    return p


def test_plate_runs_breaks_bonds_and_writes_histories_and_fields(tmp_path):
    inp = write(tmp_path, small_plate())
    out = tmp_path / "plate.h5"
    p = run("pd", str(inp), "-o", str(out), "--json", check=0)
    s = json.loads(p.stdout)
    assert s["points"] == 40 * 40 and s["bonds_cut_by_precracks"] > 0
    assert s["time_step"] <= s["stable_time_step"]
    assert s["broken_bonds"] > s["bonds_cut_by_precracks"], "the pulled plate should crack"
    with h5py.File(out) as f:
        h = f["history"]
        assert h["time"].attrs["unit"] == "s" and h["top/reaction_y"].attrs["unit"] == "N"
        t = h["time"][:]
        assert len(t) == 400 // 20 + 1 and np.all(np.diff(t) > 0)
        # The grips move apart at up to 1 m/s each: their mean displacement follows the ramp.
        uy = h["top/displacement_y"][:]
        assert uy[-1] == pytest.approx(1.0 * (t[-1] - 0.5 * 5e-6), rel=1e-9)
        # Equal and opposite grip reactions (a symmetric specimen about y = 5 mm).
        assert np.allclose(h["top/reaction_y"][:], -h["bottom/reaction_y"][:], rtol=1e-6, atol=1e-9)
        # The crack runs from the notch tip along +x.
        tip = h["crack_tip"][:]
        assert np.nanmax(tip) > 0.004
        d = f["fields/damage"][:]
        assert d.shape == (1600,) and d.max() <= 1.0 and d.min() >= 0.0
        inp_res = json.loads(f.attrs["input"])
        assert inp_res["material"]["poisson_ratio"] == pytest.approx(1 / 3)
        assert json.loads(f["summary"].attrs["json"])["broken_bonds"] == s["broken_bonds"]


def test_same_input_twice_is_bitwise_identical_and_thread_independent(tmp_path):
    inp = write(tmp_path, small_plate())
    outs = []
    for k, threads in enumerate(("1", "2", "2")):
        out = tmp_path / f"r{k}.h5"
        run("pd", str(inp), "-o", str(out), "-t", threads, check=0)
        with h5py.File(out) as f:
            outs.append((f["fields/ux"][:], f["fields/uy"][:], f["history/kinetic_energy"][:]))
    for a, b in zip(outs[0], outs[1]):
        assert np.array_equal(a, b)
    for a, b in zip(outs[1], outs[2]):
        assert np.array_equal(a, b)


def test_adr_strip_reaches_equilibrium_every_load_step(tmp_path):
    d = example("strip-adr.json")
    d["grid"]["hi"] = [0.01, 0.002]
    d["regions"]["right"] = {"lo": [0.00925, -1], "hi": [1, 1]}
    d["run"]["load_steps"] = 3
    inp = write(tmp_path, d)
    out = tmp_path / "strip.h5"
    s = json.loads(run("pd", str(inp), "-o", str(out), "--json", check=0).stdout)
    assert s["all_steps_converged"]
    with h5py.File(out) as f:
        R = f["history/right/reaction_x"][:]
        lf = f["history/load_factor"][:]
        assert np.all(f["history/relative_residual"][:] <= 1e-6)
    # Elastic: the reaction is proportional to the load factor, up to the geometric nonlinearity of the
    # exact bond stretch, O(strain) = 1e-3.
    assert R / lf == pytest.approx(np.full(3, R[-1]), rel=2e-3)
    assert R[-1] > 0


def test_k_field_ring_relaxes_below_the_imposed_field_energy(tmp_path):
    d = example("kfield-lps.json")
    d["grid"]["lo"], d["grid"]["hi"] = [-0.002, -0.002], [0.002, 0.002]
    d["regions"]["ring"] = {"lo": [-0.0017, -0.0017], "hi": [0.0017, 0.0017], "outside": True}
    d["run"]["load_steps"] = 2
    relaxed = json.loads(run("pd", str(write(tmp_path, d, "a.json")), "-o", str(tmp_path / "a.h5"), "--json",
                             check=0).stdout)
    assert relaxed["all_steps_converged"]
    # The same field imposed on every point: the minimum-energy principle puts the relaxed energy below it,
    # and close to it (the Williams field is the continuum solution).
    d["regions"]["ring"]["outside"] = False
    d["regions"]["ring"]["lo"], d["regions"]["ring"]["hi"] = [-1, -1], [1, 1]
    imposed = json.loads(run("pd", str(write(tmp_path, d, "b.json")), "-o", str(tmp_path / "b.h5"), "--json",
                             check=0).stdout)
    assert relaxed["final_strain_energy"] <= imposed["final_strain_energy"]
    assert relaxed["final_strain_energy"] == pytest.approx(imposed["final_strain_energy"], rel=0.05)
    # Linear in K^2: doubling K_I quadruples the energy.
    d["regions"]["ring"] = {"lo": [-0.0017, -0.0017], "hi": [0.0017, 0.0017], "outside": True}
    d["boundary_conditions"][0]["KI"] = 2e5
    doubled = json.loads(run("pd", str(write(tmp_path, d, "c.json")), "-o", str(tmp_path / "c.h5"), "--json",
                             check=0).stdout)
    assert doubled["final_strain_energy"] == pytest.approx(4 * relaxed["final_strain_energy"], rel=1e-3)


def test_k_field_needs_a_2d_grid(tmp_path):
    d = example("kfield-lps.json")
    d["grid"] = {"dimension": "3d", "lo": [0, 0, 0], "hi": [0.001, 0.001, 0.001], "dx": 0.0001}
    p = run("pd", str(write(tmp_path, d)), "-o", str(tmp_path / "x.h5"), "--json")
    assert p.returncode == 2
    assert any(e["pointer"] == "/boundary_conditions/0/type" for e in json.loads(p.stdout)["errors"])


@pytest.mark.parametrize("mutate, pointer", [
    (lambda d: d["grid"].update(horizon_factor=0.5), "/grid/horizon_factor"),
    (lambda d: d["grid"].update(dx=0), "/grid/dx"),
    (lambda d: d["grid"].update(dx=0.0003), "/grid/hi/0"),
    (lambda d: d["material"].update(poisson_ratio=0.3), "/material/poisson_ratio"),
    (lambda d: d["material"].update(model="lsp"), "/material/model"),
    (lambda d: d["material"].update(fracture_energy=-1), "/material/fracture_energy"),
    (lambda d: d["material"].update(fracture_energy=0), "/material/fracture_energy"),
    (lambda d: d["run"].update(time_step=1e-6), "/run/time_step"),
    (lambda d: d["boundary_conditions"][0].update(region="tpo"), "/boundary_conditions/0/region"),
    (lambda d: d.update(precrack=[]), "/precrack"),
])
def test_bad_input_is_a_clear_error_before_any_work(tmp_path, mutate, pointer):
    d = small_plate()
    mutate(d)
    inp = write(tmp_path, d)
    out = tmp_path / "never.h5"
    p = run("pd", str(inp), "-o", str(out), "--json")
    assert p.returncode == 2, p.stdout + p.stderr
    errs = json.loads(p.stdout)["errors"]
    assert any(e["pointer"] == pointer for e in errs), errs
    assert not out.exists()


def test_explicit_unstable_step_runs_only_with_the_override(tmp_path):
    d = small_plate()
    d["run"].update(time_step=6e-8, steps=5, allow_unstable_time_step=True)
    inp = write(tmp_path, d)
    run("pd", str(inp), "-o", str(tmp_path / "o.h5"), check=0)


def test_help_teaches(tmp_path):
    p = run("pd", "--help", check=0)
    assert "docs/pd-input.md" in p.stdout and "Example" in p.stdout


def test_report_of_a_pd_run_draws_energies_reactions_crack_and_maps(tmp_path):
    inp = write(tmp_path, small_plate())
    out = tmp_path / "plate.h5"
    run("pd", str(inp), "-o", str(out), check=0)
    rep = tmp_path / "report"
    run("report", str(out), "-o", str(rep), check=0)
    for stem in ("energies", "reactions", "crack", "damage", "energy_density"):
        assert (rep / f"{stem}.png").stat().st_size > 1000, stem
        assert (rep / f"{stem}.pdf").exists()
    page = (rep / "index.html").read_text()
    assert "Peridynamic simulation plate-tension" in page and "broken_bonds" in page


def test_a_bad_dx_is_one_error_not_a_cascade(tmp_path):
    d = small_plate()
    d["grid"]["dx"] = {"value": 0.25, "unit": "mmm"}
    p = run("pd", str(write(tmp_path, d)), "-o", str(tmp_path / "x.h5"), "--json")
    assert p.returncode == 2
    errs = json.loads(p.stdout)["errors"]
    assert [e["pointer"] for e in errs] == ["/grid/dx/unit"], errs


def adr_strip():
    """The ADR example strip, shortened: 3 load steps."""
    d = example("strip-adr.json")
    d["grid"]["hi"] = [0.01, 0.002]
    d["regions"]["right"] = {"lo": [0.00925, -1], "hi": [1, 1]}
    d["run"]["load_steps"] = 3
    return d


@pytest.mark.parametrize("integrator", ["verlet", "adr"])
def test_the_cuda_device_needs_a_cuda_build_and_a_gpu(tmp_path, integrator):
    """`"device": "cuda"` runs the device-resident Verlet or ADR loop; a build without CUDA refuses it
    before running, naming the key and how to build with CUDA, and a CUDA build on a machine without a GPU
    stops with one line. Either way nothing is written."""
    d = small_plate() if integrator == "verlet" else adr_strip()
    d["run"]["device"] = "cuda"
    out = tmp_path / "x.h5"
    p = run("pd", str(write(tmp_path, d)), "-o", str(out))
    version = json.loads(run("version", "--json", check=0).stdout)
    if not version["cuda"]:
        assert p.returncode == 2
        assert "/run/device" in p.stderr and "TOUGHNESS_ENABLE_CUDA=ON" in p.stderr
    elif p.returncode != 0:
        assert "no CUDA device" in p.stderr and p.stderr.count("\n") <= 2
    else:  # a GPU: the device run breaks the same bonds as the host's and, for ADR, converges alike
        d["run"]["device"] = "cpu"
        host = json.loads(run("pd", str(write(tmp_path, d, "cpu.json")), "-o", str(tmp_path / "c.h5"), "--json",
                              check=0).stdout)
        with h5py.File(out, "r") as f:
            dev = json.loads(f["summary"].attrs["json"])
            assert dev["broken_bonds"] == host["broken_bonds"]
            assert json.loads(f.attrs["input"])["run"]["device"] == "cuda"
            if integrator == "adr":
                assert dev["all_steps_converged"] and host["all_steps_converged"]
                with h5py.File(tmp_path / "c.h5", "r") as g:
                    R, Rh = f["history/right/reaction_x"][:], g["history/right/reaction_x"][:]
                    assert np.allclose(R, Rh, rtol=1e-5, atol=0), (R, Rh)
    if p.returncode != 0:
        assert not out.exists()
    d["run"]["device"] = "gpu"
    p = run("pd", str(write(tmp_path, d, "gpu.json")), "-o", str(out), check=2)
    assert "/run/device" in p.stderr and "did you mean" in p.stderr