"""The MPI task farm: `mpirun -np N toughness run` (and `calibrate`) gives the results of a run on threads,
bit for bit, and a rank killed mid-campaign costs only the cases in flight."""
import json
import os
import shutil
import signal
import subprocess
import time

import h5py
import pytest

from conftest import BIN, run, small_manifest
from test_calibrate import calibration
from test_merge import assert_same_as_single

MPIRUN = shutil.which("mpirun")


def has_farm():
    p = run("version", "--json", check=0)
    return json.loads(p.stdout).get("mpi", False)


pytestmark = pytest.mark.skipif(not (MPIRUN and has_farm()),
                                reason="this build has no MPI task farm (TOUGHNESS_ENABLE_MPI found no MPI library)")

# Open MPI refuses root without these; the test machines run as root in containers.
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1", "OMPI_MCA_rmaps_base_oversubscribe": "1"}


def mpirun(np, *args, env=None, timeout=300, check=None):
    e = dict(os.environ)
    e.update(MPI_ENV)
    e.update(env or {})
    p = subprocess.run([MPIRUN, "-np", str(np), "--oversubscribe", BIN, *args], capture_output=True, text=True,
                       env=e, timeout=timeout)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


@pytest.fixture
def single(tmp_path, manifest):
    out = tmp_path / "threads.h5"
    run("run", str(manifest), "-o", str(out), "-j", "2", check=0)
    return out


@pytest.mark.parametrize("ranks", [2, 3])
def test_farm_equals_threads(tmp_path, manifest, single, ranks):
    out = tmp_path / f"farm{ranks}.h5"
    p = mpirun(ranks, "run", str(manifest), "-o", str(out), "-j", "1", "--json", check=0)
    s = json.loads(p.stdout)
    assert s["done"] == 12 and s["failed"] == 0 and s["exit_code"] == 0
    assert s["farm"]["ranks"] == ranks and s["farm"]["remote_slots"] == ranks - 1
    assert s["farm"]["remote_cases"] >= 1, "no case was solved on another rank"
    assert "task farm:" in p.stderr
    assert_same_as_single(out, single)
    for path in (out, single):  # measured where each case ran: more than the program's own megabytes
        with h5py.File(path, "r") as f:
            assert (f["summary"]["peak_memory"] > 5e6).all(), path


def test_farm_failures_resume_and_exit_codes(tmp_path, manifest, single):
    out = tmp_path / "farm.h5"
    p = mpirun(3, "run", str(manifest), "-o", str(out), "-j", "1", "--json", env={"TOUGHNESS_TEST_FAIL_CASES": "2,7"})
    assert p.returncode == 1, p.stderr
    s = json.loads(p.stdout)
    assert s["failed"] == 2 and sorted(f["index"] for f in s["failures"]) == [2, 7]
    assert "injected failure" in s["failures"][0]["message"]
    p = mpirun(2, "run", str(manifest), "-o", str(out), "--json", check=1)  # resume: the failures stay
    assert json.loads(p.stdout)["ran_now"] == 0
    p = mpirun(2, "run", str(manifest), "-o", str(out), "--retry-failed", "--json", check=0)
    assert json.loads(p.stdout)["ran_now"] == 2
    assert_same_as_single(out, single)
    p = mpirun(2, "run", str(manifest), "-o", str(out), "--force", "--json", check=0)
    assert json.loads(p.stdout)["ran_now"] == 12
    assert_same_as_single(out, single)


def test_bad_input_stops_every_rank(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"campaign": {"name": "x"}}')
    p = mpirun(3, "run", str(bad), "-o", str(tmp_path / "bad.h5"), timeout=60)
    assert p.returncode == 2, p.stderr
    assert "error" in p.stderr


def start_farm(ranks, manifest, out, delay_ms, wait_for_parts):
    """A farm of `ranks` ranks running `manifest` into `out` in the background, every case slowed by
    `delay_ms`, returned once `wait_for_parts` cases are stored (or after two minutes): (process, parts folder)."""
    e = dict(os.environ)
    e.update(MPI_ENV)
    e["TOUGHNESS_TEST_CASE_DELAY_MS"] = str(delay_ms)
    job = subprocess.Popen([MPIRUN, "-np", str(ranks), "--oversubscribe", BIN, "run", str(manifest), "-o", str(out),
                            "-j", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=e, text=True)
    parts = out.parent / (out.name + ".parts")
    deadline = time.time() + 120
    while time.time() < deadline and len(list(parts.glob("*.h5")) if parts.exists() else []) < wait_for_parts:
        time.sleep(0.05)
    return job, parts


def rank_pids(rank):
    """Processes of this test's toughness with OMPI_COMM_WORLD_RANK == rank."""
    out = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/environ", "rb") as f:
                env = f.read().split(b"\0")
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().split(b"\0")[0]
        except OSError:
            continue
        if os.path.basename(cmd) == b"toughness" and f"OMPI_COMM_WORLD_RANK={rank}".encode() in env:
            out.append(int(pid))
    return out


def test_killed_rank_loses_only_its_cases(tmp_path):
    m = small_manifest(n_crack=8, heights=(20e-6, 24e-6))  # 16 cases of about a thousand bricks
    manifest = tmp_path / "kill.json"
    manifest.write_text(json.dumps(m))
    reference = tmp_path / "threads.h5"
    run("run", str(manifest), "-o", str(reference), "-j", "2", check=0)
    out = tmp_path / "farm.h5"
    job, parts = start_farm(3, manifest, out, delay_ms=400, wait_for_parts=4)
    victims = rank_pids(2)
    assert victims, "rank 2 not found"
    for pid in victims:
        os.kill(pid, signal.SIGKILL)
    _, err = job.communicate(timeout=120)
    assert job.returncode != 0, err
    done_before = len(list(parts.glob("*.h5")))
    assert 4 <= done_before < 16, f"{done_before} parts: the kill did not land mid-campaign"
    p = mpirun(3, "run", str(manifest), "-o", str(out), "-j", "1", "--json", check=0)
    s = json.loads(p.stdout)
    assert s["skipped"] == done_before and s["ran_now"] == 16 - done_before
    assert_same_as_single(out, reference)


def test_calibration_over_ranks_equals_one_process(tmp_path):
    path, _ = calibration(tmp_path)
    one = run("calibrate", str(path), "-o", str(tmp_path / "one.h5"), "-j", "2", "--json", check=0)
    farm = mpirun(3, "calibrate", str(path), "-o", str(tmp_path / "farm.h5"), "-j", "1", "--json", check=0)
    a, b = json.loads(one.stdout), json.loads(farm.stdout)
    for key in ("parameters", "objective", "chi2", "evaluations", "cases_solved"):
        assert a[key] == b[key], key


def test_ctrl_c_stops_after_the_cases_in_flight(tmp_path, manifest, single):
    out = tmp_path / "farm.h5"
    job, parts = start_farm(2, manifest, out, delay_ms=700, wait_for_parts=2)
    job.send_signal(signal.SIGINT)  # what Ctrl-C does to mpirun, which passes it on to every rank
    _, err = job.communicate(timeout=60)
    assert "interrupted: stopping after the cases in flight" in err
    assert err.count("interrupted: stopping") == 1, "only rank 0 acknowledges"
    assert "cases done" in err, f"rank 0 did not finish cleanly:\n{err}"
    done = len(list(parts.glob("*.h5")))
    assert 2 <= done < 12
    p = mpirun(2, "run", str(manifest), "-o", str(out), "--json", check=0)
    assert json.loads(p.stdout)["skipped"] == done
    assert_same_as_single(out, single)
