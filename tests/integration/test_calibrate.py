"""`toughness calibrate` end to end: bad calibration files are refused with the file and JSON path before
any case runs; a calibration killed with SIGKILL and rerun replays what it stored and ends bitwise where
an uninterrupted one ends; the report reads the result; the shipped examples validate."""

import json
import os
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from conftest import BIN, SRC, run


def base_manifest():
    """Two SENT cases with an elastic-brittle mortar: initiation load and compliance from one linear
    solve each (tens of milliseconds)."""
    return {
        "campaign": {"name": "cal-base"},
        "materials": [{"name": "m",
                       "brick": {"length": {"value": 5, "unit": "um"}, "thickness": {"value": 0.5, "unit": "um"}},
                       "mortar": {"youngs_modulus": {"value": 4, "unit": "GPa"}, "poisson_ratio": 0.35,
                                  "bed_thickness": {"value": 25, "unit": "nm"},
                                  "law": {"type": "linear", "strength": {"value": 100, "unit": "MPa"}}}}],
        "specimens": [{"name": "S", "type": "sent", "width": {"value": 30, "unit": "um"},
                       "height": {"value": 12, "unit": "um"}, "a_over_w": {"sweep": [0.25, 0.4]}}],
        "loading": {"opening": {"value": 50, "unit": "nm"}},
        "solver": {"type": "linear"},
        "output": {"store_fields": False},
    }


def calibration(tmp_path, **optimizer):
    base = tmp_path / "base.json"
    base.write_text(json.dumps(base_manifest()))
    # data: the model's own values at strength 100 MPa and E_m = 4 GPa, from `toughness run`
    truth = tmp_path / "truth.h5"
    run("run", str(base), "-o", str(truth), "-q", check=0)
    with h5py.File(truth, "r") as f:
        s = f["summary"][:]
    # cases select by the requested a/W of the manifest (the summary holds the a/W actually cut)
    ref = [{"specimen": "S", "where": {"/specimen/a_over_w": requested}, "quantity": q, "value": float(row[q]),
            "sigma_rel": 0.01}
           for requested, row in zip((0.25, 0.4), s) for q in ("P_init", "compliance")]
    doc = {"name": "cli-cal", "base": "base.json",
           "parameters": [{"name": "strength", "pointers": ["/materials/0/mortar/law/strength"], "unit": "MPa",
                           "lower": 10, "upper": 1000, "start": 40, "scale": "log"},
                          {"name": "mortar", "pointers": ["/materials/0/mortar/youngs_modulus"], "unit": "GPa",
                           "lower": 0.5, "upper": 20, "start": 9, "scale": "log"}],
           "reference": ref,
           "optimizer": {"algorithm": "LN_BOBYQA", "max_evaluations": 80, **optimizer}}
    path = tmp_path / "cal.json"
    path.write_text(json.dumps(doc))
    return path, doc


def test_calibrate_recovers_and_reports(tmp_path):
    path, _ = calibration(tmp_path)
    out = tmp_path / "cal.h5"
    p = run("calibrate", str(path), "-o", str(out), "--json", check=0)
    r = json.loads(p.stdout)
    values = {q["name"]: q["value"] for q in r["parameters"]}
    assert abs(values["strength"] / 100 - 1) < 5e-3
    assert abs(values["mortar"] / 4 - 1) < 5e-3
    assert "[eval " in p.stderr and "ETA" in p.stderr  # progress
    with h5py.File(out, "r") as f:
        assert f["calibration/evaluations/objective"].shape[0] == r["evaluations"]
        assert f["calibration/uncertainty/correlation"].shape == (2, 2)
        assert len(f["summary"]) == 2  # the best evaluation's cases
    rep = tmp_path / "report"
    run("report", str(out), "-o", str(rep), check=0)
    for stem in ("objective", "model_data", "traces", "correlation", "geometry"):
        assert (rep / f"{stem}.png").exists(), stem
    assert (rep / "cases" / "index.html").exists()


def test_kill_then_rerun_replays_to_the_same_result(tmp_path):
    path, _ = calibration(tmp_path)
    reference = json.loads(run("calibrate", str(path), "-o", str(tmp_path / "ref.h5"), "--json", "-q", check=0).stdout)

    out = tmp_path / "killed.h5"
    env = dict(os.environ, TOUGHNESS_TEST_CASE_DELAY_MS="100")
    proc = subprocess.Popen([BIN, "calibrate", str(path), "-o", str(out), "-q", "-j", "1"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    parts = tmp_path / "killed.h5.parts"
    deadline = time.time() + 120
    while time.time() < deadline:
        if parts.exists() and len([p for p in parts.iterdir() if p.suffix == ".h5"]) >= 12:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    stored = len([p for p in parts.iterdir() if p.suffix == ".h5"])
    assert stored >= 12

    again = json.loads(run("calibrate", str(path), "-o", str(out), "--json", "-q", check=0).stdout)
    assert again["cases_reused"] == stored
    assert again["cases_solved"] < reference["cases_solved"]
    assert again["cases_solved"] + again["cases_reused"] == reference["cases_solved"]
    # bitwise: the JSON numbers print with round-trip precision
    for key in ("parameters", "objective", "chi2", "evaluations", "starts", "correlation", "singular_values"):
        assert again[key] == reference[key], key


@pytest.mark.parametrize("pointer,value,where", [
    ("/parameters/0/upper", 5, "/parameters/0/upper"),
    ("/parameters/0/start", 5000, "/parameters/0/start"),
    ("/optimizer/algorithm", "LN_BOBYQUA", "/optimizer/algorithm"),
    ("/parameters/1/pointers/0", "/materials/0/mortar/young_modulus", "/parameters/1/pointers/0"),
    ("/reference/0/sigma_rel", -0.01, "/reference/0/sigma_rel"),
    ("/reference/1/value", -1.0, "/reference/1/value"),
    ("/reference/0/unit", "J/m^2", "/reference/0/unit"),
    ("/reference/2/specimen", "T", "/reference/2"),
    ("/parameters/0/unit", "um", "/parameters/0/unit"),
])
def test_bad_calibration_files_exit_2_before_any_work(tmp_path, pointer, value, where):
    path, doc = calibration(tmp_path)
    parts = pointer.strip("/").split("/")
    target = doc
    for p in parts[:-1]:
        target = target[int(p)] if isinstance(target, list) else target[p]
    last = parts[-1]
    target[int(last) if isinstance(target, list) else last] = value
    path.write_text(json.dumps(doc))
    out = tmp_path / "bad.h5"
    for cmd in (["validate", str(path)], ["calibrate", str(path), "-o", str(out)]):
        p = run(*cmd, check=2)
        assert str(path) in p.stderr and where in p.stderr, p.stderr
    assert not (tmp_path / "bad.h5.parts").exists() or not any((tmp_path / "bad.h5.parts").iterdir())
    assert not out.exists()


def test_shipped_calibration_examples_validate():
    for name in ("mortar-modulus", "mortar-size-effect", "pmb-senb"):
        f = os.path.join(SRC, "examples", "calibration", f"{name}.json")
        v = json.loads(run("validate", f, "--json", check=0).stdout)
        assert v["valid"] and v["kind"] == "calibration"


@pytest.mark.parametrize("kind", ["missing", "huge", "folder"])
def test_a_reference_csv_that_cannot_be_read_is_refused_like_every_input(tmp_path, kind):
    path, doc = calibration(tmp_path)
    csv = tmp_path / "data.csv"
    if kind == "huge":  # past the 64 MiB cap of every reader; sparse, so nothing is written
        with open(csv, "wb") as f:
            f.truncate(65 << 20)
    elif kind == "folder":
        csv.mkdir()
    doc["reference"] = {"file": "data.csv"}
    path.write_text(json.dumps(doc))
    p = run("validate", str(path), check=2)
    expected = {"missing": "no such file", "huge": "more than 64 MiB", "folder": "a directory"}[kind]
    assert "/reference/file" in p.stderr and expected in p.stderr, p.stderr
