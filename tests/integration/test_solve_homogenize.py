"""`toughness solve` (one case, any solver) and `toughness homogenize` (effective moduli) end to end."""
import json
import os

import h5py
import pytest

from conftest import SRC, run, small_manifest


def cohesive_case(solver="newton", law="bilinear", **extra):
    m = small_manifest(n_crack=1, heights=(6e-6,))
    m["specimens"][0]["width"] = {"value": 30, "unit": "um"}
    m["specimens"][0]["a_over_w"] = 0.4
    m["materials"][0]["mortar"]["law"] = {"type": law, "strength": {"value": 100, "unit": "MPa"},
                                          "work_of_fracture": {"value": 0.2, "unit": "J/m^2"}}
    m["loading"]["opening"] = {"value": 40, "unit": "nm"}
    m["solver"] = {"type": solver, **extra}
    return m


def test_solve_cohesive_case_records_the_ramp_and_the_initiation(tmp_path):
    case = tmp_path / "case.json"
    case.write_text(json.dumps(cohesive_case()))
    out = tmp_path / "case.h5"
    p = run("solve", str(case), "-o", str(out), "--json", check=0)
    res = json.loads(p.stdout)
    s = res["summary"]
    assert s["P_init"] > 0 and s["peak_load"] >= s["P_init"] * (1 - 1e-12)
    assert s["failed_interfaces"] >= 1
    with h5py.File(out, "r") as f:
        g = f["cases"][res["case"]]
        P = g["curves/reaction"][...]
        lam = g["curves/load_factor"][...]
        assert len(P) == s["load_steps"] + 1 and lam[0] == 0 and (lam[1:] > lam[:-1]).all()
        assert (g["events/kind"][...] == 0).sum() == s["failed_interfaces"]
        damage = g["fields/interface_damage"][...]
        assert damage.max() == 1.0


def test_solve_refuses_a_failing_law_with_the_linear_solver(tmp_path):
    case = tmp_path / "case.json"
    case.write_text(json.dumps(cohesive_case(solver="linear")))
    p = run("solve", str(case), "--json", check=2)
    errors = json.loads(p.stdout)["errors"]
    assert any(e["pointer"].endswith("/solver/type") or "/solver" in e["pointer"] for e in errors), errors


def test_solve_needs_a_case_choice_for_a_campaign(tmp_path):
    m = small_manifest(n_crack=2, heights=(6e-6,))
    case = tmp_path / "two.json"
    case.write_text(json.dumps(m))
    p = run("solve", str(case), check=2)
    assert "--case" in p.stderr
    run("solve", str(case), "--case", "1", "-o", str(tmp_path / "one.h5"), check=0)


def test_bad_law_parameters_are_reported_before_any_work(tmp_path):
    m = cohesive_case()
    m["materials"][0]["mortar"]["law"] = {"type": "bilinear", "strength": {"value": -1, "unit": "MPa"}}
    case = tmp_path / "bad.json"
    case.write_text(json.dumps(m))
    p = run("validate", str(case), "--json", check=2)
    pointers = [e["pointer"] for e in json.loads(p.stdout)["errors"]]
    assert "/materials/0/mortar/law/strength" in pointers


def test_homogenize_reports_moduli_and_closed_forms():
    p = run("homogenize", os.path.join(SRC, "examples/materials/nacre.json"), "--json", check=0)
    r = json.loads(p.stdout)[0]
    for k in ("a11", "a22", "a12", "a66", "E1", "E2", "G12", "nu12"):
        assert k in r
    closed = r["closed_forms_at_0_deg"]
    # bed joints in series, up to the head-gap correction (L - t1)/(L + t1) = 0.990
    assert abs(r["E2"] / closed["E22_bed_joints_in_series"] - 0.990) < 2e-3
    # graded elastic bricks ("auto"): within 0.2 % of the model's continuum limit, which differs from the
    # shear-lag formula by O(t1/L) = 0.5 % (docs/verification.md, "Elastic bricks")
    assert r["segments_graded"] and r["segments"] >= 10
    assert abs(r["E1"] / closed["E11_shear_lag"] - 1) < 0.007
    q = json.loads(run("homogenize", os.path.join(SRC, "examples/materials/nacre.json"), "--json", "--angle", "90",
                       check=0).stdout)[0]
    assert abs(q["E1"] / r["E2"] - 1) < 1e-9


def test_homogenize_validates_like_a_manifest(tmp_path):
    bad = json.load(open(os.path.join(SRC, "examples/materials/nacre.json")))
    bad["overlap"] = 1.5
    del bad["brick"]["thickness"]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    p = run("homogenize", str(path), "--json", check=2)
    pointers = [e["pointer"] for e in json.loads(p.stdout)["errors"]]
    assert "/overlap" in pointers and "/brick/thickness" in pointers


def test_homogenize_segments_are_rigid_auto_or_at_least_three(tmp_path):
    m = json.load(open(os.path.join(SRC, "examples/materials/nacre.json")))
    for segments, code in ((2, 2), ("aut", 2), (3, 0), (64, 0), (65, 2), (1, 0)):
        m["brick"]["segments"] = segments
        path = tmp_path / "m.json"
        path.write_text(json.dumps(m))
        p = run("homogenize", str(path), "--json", check=code)
        if code == 0:
            r = json.loads(p.stdout)[0]
            assert r["segments"] == segments and not r["segments_graded"]


@pytest.mark.parametrize("solver", ["fire", "monte_carlo"])
def test_a_ramp_runs_fire_or_monte_carlo_on_the_cuda_device(tmp_path, solver):
    """`"device": "cuda"` in the solver runs the ramp's FIRE or Monte Carlo solves on the GPU: a build
    without CUDA refuses it before running, naming the key and how to build with CUDA; a CUDA build on a
    machine without a GPU fails the case with one line; Newton on the device is refused either way."""
    case = tmp_path / "case.json"
    case.write_text(json.dumps(cohesive_case(solver=solver, device="cuda")))
    out = tmp_path / "case.h5"
    version = json.loads(run("version", "--json", check=0).stdout)
    if not version["cuda"]:
        p = run("solve", str(case), "-o", str(out), check=2)
        assert "/solver/device" in p.stderr and "TOUGHNESS_ENABLE_CUDA=ON" in p.stderr
        assert not out.exists()
    elif solver == "fire":  # (a Monte Carlo ramp takes minutes even on a GPU)
        p = run("solve", str(case), "-o", str(out), "--json", check=None)
        if p.returncode != 0:
            p = run("inspect", str(out), check=None)
            assert "no CUDA device" in p.stdout + p.stderr
        else:  # a GPU: the ramp reaches a first failure at the host FIRE ramp's load, to its step control
            dev = json.loads(p.stdout)["summary"]
            case.write_text(json.dumps(cohesive_case(solver=solver)))
            host = json.loads(run("solve", str(case), "-o", str(tmp_path / "h.h5"), "--json").stdout)["summary"]
            assert dev["failed_interfaces"] >= 1
            assert dev["P_init"] == pytest.approx(host["P_init"], rel=0.05)
    case.write_text(json.dumps(cohesive_case(solver="newton", device="cuda")))
    p = run("solve", str(case), check=2)
    assert "/solver/device" in p.stderr
    case.write_text(json.dumps(cohesive_case(solver=solver, device="gpu")))
    p = run("solve", str(case), check=2)
    assert "/solver/device" in p.stderr and "did you mean" in p.stderr


def test_a_peridynamic_case_of_a_campaign_stays_on_the_host(tmp_path):
    """A campaign's peridynamic cases are linear solves: `"device": "cuda"` is refused for them, before
    running, in any build (the device loops run through toughness pd)."""
    with open(os.path.join(SRC, "examples", "campaigns", "pd-reference.json")) as f:
        m = json.load(f)
    m.setdefault("solver", {})["device"] = "cuda"
    path = tmp_path / "pd.json"
    path.write_text(json.dumps(m))
    p = run("validate", str(path), check=2)
    assert "/solver/device" in p.stderr and "peridynamic" in p.stderr
