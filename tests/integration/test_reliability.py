"""Reliability of the CLI: concurrent runs, hostile or invalid inputs, damaged files, full disks, output
paths that would destroy inputs. Each test asserts an exit code of docs/testing.md and a one-line message."""

import json
import os
import subprocess
import time

import pytest

from conftest import BIN, SRC, run, small_manifest


def write_manifest(tmp_path, m, name="m.json"):
    path = tmp_path / name
    path.write_text(json.dumps(m) if not isinstance(m, str) else m)
    return path


def one_case_manifest():
    m = small_manifest()
    m["specimens"][0]["height"] = {"value": 8, "unit": "um"}
    m["specimens"][0]["a_over_w"] = 0.3
    return m


def no_traceback(p):
    assert "Traceback" not in p.stderr and "HDF5-DIAG" not in p.stderr, p.stderr


# ------------------------------------------------------------------------------------------ the store lock


def test_a_second_run_on_the_same_results_file_is_refused(tmp_path, manifest):
    out = tmp_path / "r.h5"
    env = dict(os.environ, TOUGHNESS_TEST_CASE_DELAY_MS="300")
    first = subprocess.Popen([BIN, "run", str(manifest), "-o", str(out), "-j", "1", "-q"], env=env,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 30
        while not (tmp_path / "r.h5.lock").exists() and time.time() < deadline:
            time.sleep(0.02)
        t0 = time.time()
        second = run("run", str(manifest), "-o", str(out), "-j", "2", "-q", check=2)
        assert time.time() - t0 < 10
        assert "in use by another toughness process" in second.stderr, second.stderr
        assert f"pid {first.pid}" in second.stderr, second.stderr
    finally:
        _, err = first.communicate(timeout=120)
    assert first.returncode == 0, err
    # the lock goes with the process: the next run resumes normally
    run("run", str(manifest), "-o", str(out), "-q", check=0)
