"""The toughness program end to end: exit codes, validation output, resume after SIGKILL, failures."""

import json
import os
import re
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

from conftest import BIN, SRC, run, small_manifest


def summary_without_timing(path):
    with h5py.File(path, "r") as f:
        s = f["summary"][:]
    names = [n for n in s.dtype.names if n not in ("wall_time", "peak_memory")]
    return names, s[names]


def test_every_subcommand_has_help_with_an_example():
    for sub in ("run", "validate", "cases", "solve", "homogenize", "pd", "calibrate", "report", "export", "inspect",
                "version"):
        p = run(sub, "--help", check=0)
        assert "Usage" in p.stdout or "usage" in p.stdout.lower()
        if sub != "version":
            assert "Example" in p.stdout, sub


def test_version_json_lists_every_library():
    v = json.loads(run("version", "--json", check=0).stdout)
    assert v["model_version"] and v["toughness"]
    libs = v["libraries"]
    assert set(libs) == {"compiler", "eigen", "hdf5", "cholmod", "blas", "nlopt", "mpi", "cuda"}
    for name in ("eigen", "hdf5", "cholmod", "nlopt"):
        assert re.fullmatch(r"\d+\.\d+\.\d+", libs[name]), (name, libs[name])
    assert libs["compiler"].split()[0] in ("GNU", "Clang") and libs["blas"]
    assert (libs["mpi"] != "") == v["mpi"] and (libs["cuda"] != "") == v["cuda"]
    # the running HDF5 is the one h5py reads the files with, on a Debian machine
    assert libs["hdf5"] == h5py.version.hdf5_version


def test_every_results_file_records_its_command_line_host_and_libraries(tmp_path, manifest):
    out = tmp_path / "with space.h5"
    run("run", str(manifest), "-o", str(out), "-q", "-j", "1", check=0)
    with h5py.File(out, "r") as f:
        line = f.attrs["command_line"]
        libs = json.loads(f.attrs["libraries"])
        host = f.attrs["host"]
    assert line.endswith(f"run {manifest} -o '{out}' -q -j 1"), line  # shell-quoted where needed
    assert host == os.uname().nodename
    assert libs == json.loads(run("version", "--json", check=0).stdout)["libraries"]


def test_validate_reports_every_error_with_its_path(tmp_path):
    m = small_manifest()
    m["specimens"][0]["height"] = {"sweep": [8e-6, -1.0]}
    m["specimens"][0]["widht"] = 1
    m["loading"]["opening"] = {"sweep": []}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(m))
    p = run("validate", str(path), "--json", check=2)
    out = json.loads(p.stdout)
    assert out["valid"] is False
    pointers = {e["pointer"] for e in out["errors"]}
    assert "/specimens/0/height/sweep/1" in pointers
    assert "/specimens/0/widht" in pointers
    assert "/loading/opening/sweep" in pointers
    assert any("did you mean" in e["found"] for e in out["errors"])
    # the text form names the file and the path, and run refuses to start
    p = run("run", str(path), "-o", str(tmp_path / "r.h5"), check=2)
    assert f"{path}: /specimens/0/height/sweep/1: expected" in p.stderr
    assert not (tmp_path / "r.h5").exists()


def test_validate_and_cases_on_the_quickstart():
    q = os.path.join(SRC, "examples", "campaigns", "quickstart.json")
    out = json.loads(run("validate", q, "--json", check=0).stdout)
    assert out["valid"] and out["cases"] == 20
    cases = json.loads(run("cases", q, "--json", check=0).stdout)
    assert len(cases) == 20 and len({c["id"] for c in cases}) == 20


def test_kill_mid_run_then_resume_gives_the_uninterrupted_summary(tmp_path, manifest):
    reference = tmp_path / "reference.h5"
    run("run", str(manifest), "-o", str(reference), "-j", "1", "-q", check=0)

    killed = tmp_path / "killed.h5"
    env = dict(os.environ, TOUGHNESS_TEST_CASE_DELAY_MS="150")
    proc = subprocess.Popen([BIN, "run", str(manifest), "-o", str(killed), "-j", "1", "-q"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    parts = tmp_path / "killed.h5.parts"
    deadline = time.time() + 60
    while time.time() < deadline:
        if parts.exists() and len([p for p in parts.iterdir() if p.suffix == ".h5"]) >= 4:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    n_before = len([p for p in parts.iterdir() if p.suffix == ".h5"])
    assert 4 <= n_before < 12, n_before

    p = run("run", str(manifest), "-o", str(killed), "-j", "2", check=0)
    assert f"{n_before} already recorded" in p.stderr
    names_a, a = summary_without_timing(reference)
    names_b, b = summary_without_timing(killed)
    assert names_a == names_b
    assert len(a) == 12
    assert np.array_equal(a, b)

    # a third run does nothing; --force reruns everything
    p = run("run", str(manifest), "-o", str(killed), check=0)
    assert "12 already recorded, 0 to run" in p.stderr
    p = run("run", str(manifest), "-o", str(killed), "--force", check=0)
    assert "12 to run" in p.stderr


def test_a_failing_case_is_recorded_and_the_campaign_goes_on(tmp_path, manifest):
    out = tmp_path / "r.h5"
    p = run("run", str(manifest), "-o", str(out), env={"TOUGHNESS_TEST_FAIL_CASES": "3"}, check=1)
    assert "case 3" in p.stderr and "failed" in p.stderr
    with h5py.File(out, "r") as f:
        s = f["summary"][:]
        status = [x.decode() for x in s["status"]]
        assert status.count("done") == 11 and status[3] == "failed"
        assert "injected failure" in s["message"][3].decode()
        assert f.attrs["n_failed"] == 1
    # failed cases are kept on a plain rerun and retried on request
    run("run", str(manifest), "-o", str(out), check=1)
    run("run", str(manifest), "-o", str(out), "--retry-failed", check=0)


def test_inspect_shows_summary_and_one_case(tmp_path, manifest):
    out = tmp_path / "r.h5"
    run("run", str(manifest), "-o", str(out), "-q", check=0)
    data = json.loads(run("inspect", str(out), "--json", check=0).stdout)
    assert data["provenance"]["n_done"] == 12
    first = data["summary"][0]["id"]
    case = json.loads(run("inspect", str(out), first, "--json", check=0).stdout)
    assert case["status"] == "done"
    assert "interface_energy" in case["datasets"]["fields"]
    assert run("inspect", str(out), "0000000000000000").returncode == 2



def test_inspect_names_a_case_by_row_index_and_lists_failures_with_their_reasons(tmp_path, manifest):
    out = tmp_path / "r.h5"
    run("run", str(manifest), "-o", str(out), "-q", env=dict(os.environ, TOUGHNESS_TEST_FAIL_CASES="3"), check=1)
    rows = json.loads(run("inspect", str(out), "--json", check=0).stdout)["summary"]
    by_index = json.loads(run("inspect", str(out), "5", "--json", check=0).stdout)
    assert by_index["id"] == rows[5]["id"] and by_index == json.loads(run("inspect", str(out), rows[5]["id"], "--json",
                                                                          check=0).stdout)
    table = run("inspect", str(out), check=0).stdout
    header = next(line for line in table.splitlines() if line.startswith("index"))
    for column in ("a_over_w", "G_init", "K_init", "G_energy"):  # the swept values and both toughnesses
        assert column in header, header
    assert "not done:" in table and "injected failure" in table.split("not done:")[1]
    for bad in ("12", "-1", "1.5", "abc"):  # 12 cases: indices 0..11
        p = run("inspect", str(out), bad, check=2)
        assert "index" in p.stderr, p.stderr


def test_inspect_reads_a_pd_results_file(tmp_path):
    out = tmp_path / "strip.h5"
    run("pd", os.path.join(SRC, "examples", "pd", "strip-adr.json"), "-o", str(out), check=0)
    text = run("inspect", str(out), check=0).stdout
    assert "toughness pd results" in text and "integrator = adr" in text and "history:" in text
    data = json.loads(run("inspect", str(out), "--json", check=0).stdout)
    assert data["summary"]["integrator"] == "adr"
    assert data["history"][""]["load_factor"] == data["history"][""]["step"] >= 2


def test_ctrl_c_stops_cleanly_with_finished_cases_saved(tmp_path, manifest):
    out = tmp_path / "r.h5"
    env = dict(os.environ, TOUGHNESS_TEST_CASE_DELAY_MS="150")
    proc = subprocess.Popen([BIN, "run", str(manifest), "-o", str(out), "-j", "1"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    parts = tmp_path / "r.h5.parts"
    deadline = time.time() + 60
    while time.time() < deadline and not (parts.exists() and any(p.suffix == ".h5" for p in parts.iterdir())):
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 130, err
    assert "interrupted" in err
    with h5py.File(out, "r") as f:  # a complete, readable file with the finished cases
        n = len(f["summary"])
        assert 1 <= n < 12 and f.attrs["n_done"] == n
    run("run", str(manifest), "-o", str(out), check=0)


def dcb_manifest():
    m = small_manifest(n_crack=1)
    m["specimens"] = [{"name": "DCB", "type": "dcb", "length": {"value": 150, "unit": "um"},
                       "arm_height": {"value": 6, "unit": "um"}, "a_over_h": {"sweep": [4, 8]}}]
    return m


def dcb_cohesive_manifest():
    """One DCB (a/h = 6) with a bilinear mortar (100 MPa, 0.2 J/m^2), opened by 2 um."""
    m = dcb_manifest()
    m["specimens"][0]["a_over_h"] = 6
    m["materials"][0]["mortar"]["law"] = {"type": "bilinear", "strength": {"value": 100, "unit": "MPa"},
                                          "work_of_fracture": {"value": 0.2, "unit": "J/m^2"}}
    m["loading"]["opening"] = {"value": 2, "unit": "um"}
    return m


def test_dcb_campaign_gives_three_g_routes(tmp_path):
    path = tmp_path / "dcb.json"
    path.write_text(json.dumps(dcb_manifest()))
    out = tmp_path / "dcb.h5"
    run("run", str(path), "-o", str(out), "-q", check=0)
    import h5py
    with h5py.File(out) as f:
        s = f["summary"][:]
        spread = json.loads(f["summary"].attrs["spread"])
    assert len(s) == 2 and all(x.decode() == "done" for x in s["status"])
    for r in s:
        assert r["G_energy"] > 0 and abs(r["G_compliance"] / r["G_energy"] - 1) < 0.1
        assert r["G_beam"] > 0 and r["E1_effective"] > 0
    # a longer crack at fixed opening releases less (G ~ delta^2 / a^4 for beams)
    order = np.argsort(s["a_over_h"])
    assert s["G_energy"][order][1] < s["G_energy"][order][0]
    assert spread["G_energy"]["all"]["n"] == 2
    # The report draws G by every route against crack length (DCB rows have no a/W)
    rep = tmp_path / "rep"
    run("report", str(out), "-o", str(rep), check=0)
    assert (rep / "g_routes.png").stat().st_size > 5000
    assert "Spread across cases" in (rep / "index.html").read_text()


def test_dcb_initiation_criteria_peak_load_and_crack_advance(tmp_path):
    m = dcb_cohesive_manifest()
    out = {}
    for crit in ["first_failure", "peak_load", "crack_advance"]:
        m["solver"] = {"type": "newton", "initiation": crit, "stop": "load_drop"}
        if crit == "crack_advance":
            m["solver"]["crack_advance"] = {"value": 5, "unit": "um"}
        path = tmp_path / f"{crit}.json"
        path.write_text(json.dumps(m))
        p = run("solve", str(path), "-o", str(tmp_path / f"{crit}.h5"), "--json", check=0)
        out[crit] = json.loads(p.stdout)["summary"]
    ff, pk, ca = out["first_failure"], out["peak_load"], out["crack_advance"]
    # the same ramp, three initiation states: the peak load is the largest P; the advance criterion's
    # state has a crack advance below 5 um and the ramp went on past it
    assert pk["P_init"] == pk["peak_load"] and pk["P_init"] >= ff["P_init"] * (1 - 1e-12)
    assert abs(pk["G_init"] - pk["G_peak"]) <= 1e-12 * pk["G_peak"]
    assert ca["crack_advance_init"] < 5e-6 <= ca["final_crack_advance"]
    assert ca["P_init"] <= pk["peak_load"] * (1 + 1e-12)
    # a criterion that needs the ramp past the first failure with stop = first_failure is an input error
    m["solver"] = {"type": "newton", "initiation": "peak_load"}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(m))
    p = run("validate", str(path), "--json")
    assert p.returncode == 2
    assert any("/solver/stop" in e["pointer"] for e in json.loads(p.stdout)["errors"]), p.stdout


def test_dcb_errors_name_their_fields(tmp_path):
    m = dcb_manifest()
    m["specimens"][0]["a_over_h"] = 30  # 180 um crack in a 150 um beam
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(m))
    p = run("validate", str(path), "--json")
    assert p.returncode == 2
    assert any(e["pointer"].endswith("/a_over_h") for e in json.loads(p.stdout)["errors"]), p.stdout


# The full tangent is not among them: on the pinned DCB it stalls at the smallest increment past the peak
# (lambda = 0.065) before any joint fails.
@pytest.mark.parametrize("tangent", ["condensed", "low_rank"])
def test_dcb_cohesive_ramp_initiates_at_the_crack_tip(tmp_path, tangent):
    m = dcb_cohesive_manifest()
    m["solver"] = {"type": "newton", "tangent": tangent}
    path = tmp_path / "dcbr.json"
    path.write_text(json.dumps(m))
    out = tmp_path / "dcbr.h5"
    p = run("solve", str(path), "-o", str(out), "--json", check=0)
    s = json.loads(p.stdout)["summary"]
    assert s["P_init"] > 0 and s["peak_load"] >= s["P_init"] * (1 - 1e-12)
    # the first interface to fail is the bed joint just ahead of the pre-crack, on the crack line
    assert s["first_failure_x"] >= s["crack_length"] - 1e-9
    assert abs(s["first_failure_y"] - s["arm_height"]) < 1e-6
    # Initiation toughness by the elastic compliance route at P_init. docs/physics.md section 4: along a DCB's
    # bed joint G_init approaches the mortar's work of fracture (0.2 J/m^2); the first complete failure
    # comes once the cohesive zone ahead of the tip has formed. Measured with the pins: 1.13 Gamma with the
    # condensed tangent (the failure in the unstable jump after the peak, lambda = 0.0590), 1.14 Gamma with
    # the low-rank tangent (lambda = 0.0589). At a/h = 6 the cohesive zone is not small against the arm,
    # which puts G_init above Gamma; asserted within 0.9 .. 1.4 Gamma.
    assert 0.9 * 0.2 < s["G_init"] < 1.4 * 0.2
    assert s["K_init"] > 0 and s["G_peak"] >= s["G_init"] * (1 - 1e-12)
