"""Reliability of the CLI: concurrent runs, hostile or invalid inputs, damaged files, full disks, output
paths that would destroy inputs. Each test asserts an exit code of docs/testing.md and a one-line message."""

import json
import os
import resource
import signal
import subprocess
import time

import numpy as np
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


# ------------------------------------------------------------------------- invalid values: exit 2, never abort

BAD_OUTPUT = [("store_fields", "yes"), ("store_fields", 1), ("store_fields", None), ("field_window", "10um"),
              ("field_window", -1e-6), ("field_window", 0), ("field_window", {"sweep": [1e-6, 2e-6]}),
              ("field_window", {"value": 3, "unit": "parsec"})]


@pytest.mark.parametrize("key,value", BAD_OUTPUT)
def test_an_invalid_output_value_is_an_input_error_in_every_command(tmp_path, key, value):
    m = one_case_manifest()
    m["output"] = {key: value}
    path = write_manifest(tmp_path, m)
    for cmd in (["validate"], ["cases"], ["run", "-q", "-o", str(tmp_path / "r.h5")],
                ["solve", "-o", str(tmp_path / "s.h5")]):
        p = run(cmd[0], str(path), *cmd[1:], check=2)
        assert f"{path}: /output/{key}" in p.stderr, (cmd, p.stderr)
    assert not (tmp_path / "r.h5").exists() and not (tmp_path / "s.h5").exists()


@pytest.mark.parametrize("where,value", [("mortar/youngs_modulus", 1e308), ("mortar/youngs_modulus", 1e-300),
                                         ("brick/length", 1e308), ("mortar/bed_thickness", 1.0),
                                         ("brick/youngs_modulus", 1e308)])
def test_homogenize_on_an_absurd_cell_says_why(tmp_path, where, value):
    with open(os.path.join(SRC, "examples", "materials", "nacre.json")) as f:
        mat = json.load(f)
    group, key = where.split("/")
    mat[group][key] = value
    path = write_manifest(tmp_path, mat, "mat.json")
    p = run("homogenize", str(path), check=2)
    assert p.stderr.startswith(f"error: {path}: (document): material"), p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr


def damaged_copies(tmp_path, good):
    data = good.read_bytes()
    (tmp_path / "text.h5").write_text("not HDF5 at all\n")
    (tmp_path / "truncated.h5").write_bytes(data[:3000])
    flipped = bytearray(data)
    for i in range(800, len(flipped), 97):
        flipped[i] ^= 0xFF
    (tmp_path / "flipped.h5").write_bytes(bytes(flipped))
    return [tmp_path / n for n in ("text.h5", "truncated.h5", "flipped.h5")]


def test_report_and_inspect_on_a_damaged_file_print_one_line(tmp_path):
    path = write_manifest(tmp_path, one_case_manifest())
    good = tmp_path / "good.h5"
    run("run", str(path), "-o", str(good), "-q", check=0)
    for bad in damaged_copies(tmp_path, good):
        for cmd in (["inspect", str(bad)], ["inspect", str(bad), "--json"],
                    ["report", str(bad), "-o", str(tmp_path / "rep")]):
            p = run(*cmd, check=2)
            no_traceback(p)
            assert len(p.stderr.strip().splitlines()) == 1, (cmd, p.stderr)
            assert str(bad) in p.stderr
        assert not (tmp_path / "rep").exists()


# ----------------------------------------------------------------------------------------------- hostile JSON


@pytest.mark.parametrize("text", ["[" * 100000 + "]" * 100000, '{"a":' * 100000 + "1" + "}" * 100000],
                         ids=["arrays", "objects"])
def test_deep_nesting_is_refused_by_every_reader(tmp_path, text):
    path = write_manifest(tmp_path, text, "deep.json")
    for cmd in ("validate", "cases", "homogenize", "pd", "calibrate", "run", "solve"):
        p = run(cmd, str(path), check=2)
        assert "at most 200 levels of nested objects and arrays" in p.stderr, (cmd, p.stderr[-300:])


@pytest.mark.parametrize("num", ["18446744073709551616", "1e9", "-1", "2.5", "0"])
def test_a_range_with_an_impossible_count_is_refused(tmp_path, num):
    text = json.dumps(small_manifest()).replace('"num": 6', '"num": ' + num)
    path = write_manifest(tmp_path, text)
    p = run("validate", str(path), check=2)
    assert f"{path}: /specimens/0/a_over_w/range/num: expected a positive integer" in p.stderr, p.stderr


# ------------------------------------------------------------------------------ accepted but wrong inputs


def with_duplicate_top_key(doc):
    key = next(iter(doc))
    return json.dumps(doc)[:-1] + f', "{key}": ' + json.dumps(doc[key]) + "}", key


@pytest.mark.parametrize("example,cmd", [("campaigns/quickstart.json", "validate"),
                                         ("materials/nacre.json", "homogenize"),
                                         ("pd/plate-tension.json", "pd"),
                                         ("calibration/mortar-modulus.json", "validate"),
                                         ("calibration/mortar-modulus.json", "calibrate")])
def test_a_duplicate_key_is_refused_in_every_input_kind(tmp_path, example, cmd):
    with open(os.path.join(SRC, "examples", example)) as f:
        doc = json.load(f)
    text, key = with_duplicate_top_key(doc)
    path = write_manifest(tmp_path, text, os.path.basename(example))
    p = run(cmd, str(path), "-o", str(tmp_path / "out.h5"), check=2) if cmd in ("pd", "calibrate") else \
        run(cmd, str(path), check=2)
    assert f'{path}: /{key}: expected each key once in an object, found key "{key}" again' in p.stderr, p.stderr
    assert not (tmp_path / "out.h5").exists()


def test_a_nested_duplicate_key_names_its_path(tmp_path):
    text = json.dumps(small_manifest()).replace('"poisson_ratio": 0.35', '"poisson_ratio": 0.35, "poisson_ratio": 0.3')
    path = write_manifest(tmp_path, text)
    p = run("validate", str(path), check=2)
    assert f"{path}: /materials/0/mortar/poisson_ratio: expected each key once" in p.stderr, p.stderr


@pytest.mark.parametrize("angle,ok", [(30, False), (-7, False), (6.0, True), ({"value": 720, "unit": "deg"}, True)])
def test_a_bare_angle_beyond_one_turn_is_refused(tmp_path, angle, ok):
    m = one_case_manifest()
    m["specimens"][0]["orientation"] = angle
    path = write_manifest(tmp_path, m)
    p = run("validate", str(path), check=0 if ok else 2)
    if not ok:
        assert f"{path}: /specimens/0/orientation: expected an angle in radians in [-2 pi, 2 pi]" in p.stderr, p.stderr


# ------------------------------------------------------------------------------------- non-finite results


def test_a_non_finite_result_is_a_failed_case_and_reruns_still_assemble(tmp_path):
    m = small_manifest(n_crack=2, heights=(8e-6,))
    m["loading"]["opening"] = 1e308
    path = write_manifest(tmp_path, m)
    out = tmp_path / "r.h5"
    p = run("run", str(path), "-o", str(out), "-q", check=1)
    rows = json.loads(run("inspect", str(out), "--json", check=0).stdout)["summary"]
    assert [r["status"] for r in rows] == ["failed", "failed"]
    assert all("non-finite result" in r["message"] for r in rows), rows
    run("run", str(path), "-o", str(out), "-q", check=1)  # a rerun skips them and assembles again


# --------------------------------------------------------------------------------- output paths refused


def test_an_output_that_is_the_input_or_a_folder_is_refused_before_any_work(tmp_path):
    path = write_manifest(tmp_path, one_case_manifest())
    before = path.read_bytes()
    pd_input = tiny_pd_input(tmp_path)
    folder = tmp_path / "folder"
    folder.mkdir()
    env = {"TOUGHNESS_TEST_FAIL_CASES": "0"}  # a case that ran would leave a part behind
    for cmd, inp in (("run", path), ("solve", path), ("pd", pd_input)):
        for out in (inp, folder):
            p = run(cmd, str(inp), "-o", str(out), env=env, check=2)
            assert ("is the input file" if out == inp else "is a directory") in p.stderr, (cmd, p.stderr)
    assert path.read_bytes() == before
    assert not list(tmp_path.glob("*.parts")) and not list(folder.iterdir())
    p = run("report", str(path), "-o", str(path), check=2)
    assert "is not a folder" in p.stderr and path.read_bytes() == before


def test_another_campaign_into_an_existing_results_file_needs_force(tmp_path):
    first = one_case_manifest()
    second = one_case_manifest()
    second["campaign"]["name"] = "other"
    out = tmp_path / "r.h5"
    run("run", str(write_manifest(tmp_path, first, "a.json")), "-o", str(out), "-q", check=0)
    b = write_manifest(tmp_path, second, "b.json")
    p = run("run", str(b), "-o", str(out), "-q", check=2)
    assert 'holds the results of campaign "small", not "other"' in p.stderr, p.stderr
    p = run("solve", str(b), "-o", str(out), check=2)
    run("run", str(b), "-o", str(out), "-q", "--force", check=0)
    assert json.loads(run("inspect", str(out), "--json", check=0).stdout)["provenance"]["campaign"] == "other"
    text = tmp_path / "notes.h5"
    text.write_text("my notes")
    p = run("run", str(b), "-o", str(text), "-q", check=2)
    assert "is not a toughness results file" in p.stderr and text.read_text() == "my notes"


# ------------------------------------------------------------------------------------------ smaller ones


@pytest.mark.parametrize("shard", ["0/2/3", "1/x", " 1/2", "-0/2", "2/2", "0/0"])
def test_a_malformed_shard_is_refused(tmp_path, manifest, shard):
    p = run("run", str(manifest), "-o", str(tmp_path / "r.h5"), "--shard", shard, check=2)
    assert f'--shard: expected i/N with 0 <= i < N, found "{shard}"' in p.stderr
    assert not (tmp_path / "r.h5.parts").exists()


@pytest.mark.parametrize("name", ["", "a\u0000b"], ids=["empty", "nul"])
def test_an_empty_or_nul_campaign_name_is_refused(tmp_path, name):
    m = one_case_manifest()
    m["campaign"]["name"] = name
    p = run("validate", str(write_manifest(tmp_path, m)), check=2)
    assert "/campaign/name: expected a " in p.stderr, p.stderr
    assert "\0" not in p.stderr


def test_a_missing_file_or_a_folder_reads_alike_in_every_command(tmp_path):
    missing, folder = tmp_path / "missing.json", tmp_path / "folder"
    folder.mkdir()
    for cmd in ("validate", "cases", "run", "solve", "homogenize", "pd", "calibrate", "report", "inspect"):
        for path, found in ((missing, "no such file"), (folder, "a directory")):
            p = run(cmd, str(path), check=2)
            assert p.stderr.startswith(f"error: {path}: (document): expected a "), (cmd, p.stderr)
            assert f", found {found}" in p.stderr.splitlines()[0], (cmd, p.stderr)


# ------------------------------------------------------------------------------------------------ full disk


def under_file_size_limit(limit):
    """preexec_fn: a file size limit (ulimit -f) with SIGXFSZ ignored, so a write past it fails with EFBIG
    as on a full disk, without root or a small file system."""
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def run_limited(limit, *args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=300,
                          preexec_fn=under_file_size_limit(limit))


def leftovers(folder):
    return [p.name for p in folder.rglob("*") if ".tmp" in p.name or ".assembling." in p.name
            or ".writing." in p.name or ".partial-" in p.name]


def test_a_full_disk_during_a_run_keeps_earlier_results_and_leaves_no_partial_file(tmp_path, manifest):
    out = tmp_path / "r.h5"
    run("run", str(manifest), "-o", str(out), "-q", check=0)
    before = out.read_bytes()
    # the parts fit, the assembled file does not
    p = run_limited(300_000, "run", str(manifest), "-o", str(out), "-q", "--force")
    assert p.returncode == 3, p.stderr
    assert "cannot write" in p.stderr and "results stored before are intact" in p.stderr, p.stderr
    no_traceback(p)
    assert out.read_bytes() == before and not leftovers(tmp_path)
    # not even a part fits: no part is renamed into place
    fresh = tmp_path / "fresh.h5"
    for jobs in ("1", "2"):
        p = run_limited(40_000, "run", str(manifest), "-o", str(fresh), "-q", "-j", jobs)
        assert p.returncode == 3, p.stderr
        assert "File too large" in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr
        assert not fresh.exists() and not list((tmp_path / "fresh.h5.parts").iterdir()) and not leftovers(tmp_path)


@pytest.fixture
def small_tmpfs(tmp_path):
    """A 4 MB tmpfs (a real full disk: ENOSPC, not EFBIG), mounted where the test runs as root and the
    kernel allows it (CI's fresh Debian machine); skipped elsewhere, the ulimit test above covers the rest."""
    mnt = tmp_path / "small-disk"
    mnt.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(mnt)],
                                           capture_output=True).returncode != 0:
        pytest.skip("mounting a tmpfs needs root and a kernel that allows it here")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


def test_a_full_tmpfs_ends_run_and_pd_with_exit_3_keeping_earlier_results(small_tmpfs, tmp_path, manifest):
    out = small_tmpfs / "r.h5"
    small = write_manifest(tmp_path, one_case_manifest(), "one.json")
    run("run", str(small), "-o", str(out), "-q", check=0)
    before = out.read_bytes()
    # fill the rest of the disk, then run the larger campaign into it
    fd = os.open(small_tmpfs / "filler", os.O_WRONLY | os.O_CREAT)
    try:
        while os.write(fd, b"\0" * 4096) > 0:
            pass
    except OSError:
        pass
    os.close(fd)
    p = run("run", str(manifest), "-o", str(small_tmpfs / "big.h5"), "-q")
    # refused by the free-space estimate before the first case, or by a failed write: exit 3 either way
    assert p.returncode == 3, p.stderr
    assert "cannot write" in p.stderr or "No space left on device" in p.stderr, p.stderr
    no_traceback(p)
    assert out.read_bytes() == before and not (small_tmpfs / "big.h5").exists() and not leftovers(small_tmpfs)
    p = run("pd", str(tiny_pd_input(tmp_path)), "-o", str(small_tmpfs / "p.h5"))
    assert p.returncode == 3 and ("No space left on device" in p.stderr or "cannot write" in p.stderr), p.stderr
    assert not (small_tmpfs / "p.h5").exists() and not leftovers(small_tmpfs)


def tiny_pd_input(tmp_path):
    """The ADR strip of the examples on an 80-point grid in two load steps (milliseconds; 25 kB of output)."""
    with open(os.path.join(SRC, "examples", "pd", "strip-adr.json")) as f:
        d = json.load(f)
    d["grid"]["dx"] = {"value": 1, "unit": "mm"}
    d["regions"] = {"left": {"lo": [-1, -1], "hi": [0.0015, 1]}, "right": {"lo": [0.0185, -1], "hi": [1, 1]},
                    "corner": {"lo": [-1, -1], "hi": [0.001, 0.001]}}
    d["run"]["load_steps"] = 2
    return write_manifest(tmp_path, d, "tiny-pd.json")


def test_a_full_disk_in_solve_pd_and_report_exits_3_without_a_partial_output(tmp_path):
    case = write_manifest(tmp_path, one_case_manifest())
    p = run_limited(40_000, "solve", str(case), "-o", str(tmp_path / "s.h5"))
    assert p.returncode == 3 and "cannot write" in p.stderr, p.stderr
    pd_out = tmp_path / "p.h5"
    p = run_limited(10_000, "pd", str(tiny_pd_input(tmp_path)), "-o", str(pd_out))
    assert p.returncode == 3 and "File too large" in p.stderr, p.stderr
    assert not pd_out.exists()
    good = tmp_path / "good.h5"
    run("run", str(case), "-o", str(good), "-q", check=0)
    p = run_limited(30_000, "report", str(good), "-o", str(tmp_path / "rep"))
    assert p.returncode == 3 and "cannot write the report" in p.stderr, p.stderr
    no_traceback(p)
    assert not (tmp_path / "rep").exists() and not leftovers(tmp_path)


# -------------------------------------------------------------------------------------------- huge sweeps


@pytest.mark.parametrize("nums,expected", [((100000, 2), "200000 cases"), ((100000, 100000, 100000), "1000000000000000 cases")])
def test_a_huge_sweep_is_counted_and_refused_before_it_is_expanded(tmp_path, nums, expected):
    m = one_case_manifest()
    keys = ["a_over_w", "height", "thickness"]
    ranges = [(0.2, 0.6), (8e-6, 9e-6), (1.0, 2.0)]
    for key, num, (lo, hi) in zip(keys, nums, ranges):
        m["specimens"][0][key] = {"range": {"start": lo, "stop": hi, "num": num}}
    path = write_manifest(tmp_path, m)
    t0 = time.time()
    p = run("validate", str(path), check=2)
    assert time.time() - t0 < 5
    assert "expected at most 100000 cases (--allow-large for more), found" in p.stderr and expected in p.stderr, p.stderr
    p = run("validate", str(write_manifest(tmp_path, one_case_manifest(), "small.json")), "--allow-large", check=0)


# ------------------------------------------------------------------------------------------- damaged parts


def damage(part, how):
    """Damages one part file the way a bad disk, a bad copy or a stray command would."""
    import h5py

    if how == "header":
        data = bytearray(part.read_bytes())
        data[0:8] = b"\x00garbage"
        part.write_bytes(bytes(data))
    elif how == "directory":
        part.unlink()
        part.mkdir()
    else:
        with h5py.File(part, "r+") as f:
            names = []
            f["case"].visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
            if how == "zeroed":
                d = f["case"][names[0]]
                d[...] = np.zeros(d.shape)
            elif how == "deleted":
                del f["case"][names[0]]
            elif how == "json":
                f["case"].attrs["summary"] = "{not json"


def test_damaged_parts_are_detected_and_rerun_with_a_warning(tmp_path):
    import h5py

    m = small_manifest(n_crack=6, heights=(8e-6,))
    path = write_manifest(tmp_path, m)
    ref, out = tmp_path / "ref.h5", tmp_path / "r.h5"
    run("run", str(path), "-o", str(ref), "-q", check=0)
    run("run", str(path), "-o", str(out), "-q", check=0)
    parts = sorted((tmp_path / "r.h5.parts").glob("*.h5"))
    kinds = ["zeroed", "deleted", "json", "header", "directory"]
    for part, how in zip(parts, kinds):
        damage(part, how)
    p = run("run", str(path), "-o", str(out), check=0)
    for part in parts[:len(kinds)]:
        assert f"warning: case {part.stem}: its stored part is damaged" in p.stderr, p.stderr
    assert f"{len(kinds)} to run" in p.stderr, p.stderr

    def table(f):
        with h5py.File(f, "r") as h:
            s = h["summary"][:]
        return s[[n for n in s.dtype.names if n not in ("wall_time", "peak_memory")]]
    assert (table(ref) == table(out)).all()


# ------------------------------------------------------------------------------------ signals and warnings


def read_stderr_for(proc, seconds):
    """What proc writes on stderr within `seconds` (proc keeps running)."""
    import select
    fd, got, end = proc.stderr.fileno(), b"", time.time() + seconds
    while time.time() < end:
        ready, _, _ = select.select([fd], [], [], max(0.0, end - time.time()))
        if not ready:
            break
        chunk = os.read(fd, 4096)
        if not chunk:
            break
        got += chunk
    return got.decode()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGHUP])
def test_the_first_interrupt_is_acknowledged_at_once_and_the_run_stops_cleanly(tmp_path, manifest, sig):
    out = tmp_path / "r.h5"
    # each case takes at least 3 s, so an answer within one second cannot come from the case's end
    env = dict(os.environ, TOUGHNESS_TEST_CASE_DELAY_MS="3000")
    proc = subprocess.Popen([BIN, "run", str(manifest), "-o", str(out), "-j", "1", "-q"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.time() + 30
        while not (tmp_path / "r.h5.lock").exists() and time.time() < deadline:
            time.sleep(0.02)
        time.sleep(0.3)
        proc.send_signal(sig)
        early = read_stderr_for(proc, 1.0)
        assert "interrupted: stopping after the cases in flight" in early, early
        assert proc.poll() is None  # still finishing the case in flight
        rest = proc.communicate(timeout=60)[1].decode()
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, rest
    run("run", str(manifest), "-o", str(out), "-q", check=0)  # resumes


def ramp_manifest(solver):
    m = one_case_manifest()
    if solver["type"] != "linear":
        m["materials"][0]["mortar"]["law"] = {"type": "bilinear", "strength": {"value": 50, "unit": "MPa"},
                                              "work_of_fracture": 0.5}
    m["solver"] = solver
    return m


@pytest.mark.parametrize("solver,pointer", [
    ({"type": "linear", "tangent": "full"}, "/solver/tangent"),
    ({"type": "linear", "max_increment": 0.05}, "/solver/max_increment"),
    ({"type": "fire", "tangent": "low_rank"}, "/solver/tangent"),
    ({"type": "newton", "crack_advance": 1e-6}, "/solver/crack_advance"),
])
def test_an_option_the_solver_ignores_is_warned_about(tmp_path, solver, pointer):
    path = write_manifest(tmp_path, ramp_manifest(solver))
    p = run("validate", str(path), check=0)
    assert f"warning: {path}: {pointer}: ignored" in p.stderr, p.stderr
    data = json.loads(run("validate", str(path), "--json", check=0).stdout)
    assert [w for w in data["warnings"] if w.startswith(pointer + ": ignored")], data


def test_options_that_apply_give_no_warning(tmp_path):
    path = write_manifest(tmp_path, ramp_manifest(
        {"type": "newton", "tangent": "full", "initiation": "crack_advance", "crack_advance": 1e-6,
         "stop": "load_drop"}))
    p = run("validate", str(path), check=0)
    assert "warning" not in p.stderr, p.stderr


def test_max_iterations_is_honoured_by_fire(tmp_path):
    """FIRE needs thousands of moves per load step: a cap of 5 must leave the ramp unable to converge,
    while the default (a million) lets it reach initiation."""
    capped = write_manifest(tmp_path, ramp_manifest({"type": "fire", "max_iterations": 5}), "capped.json")
    p = run("solve", str(capped), "-o", str(tmp_path / "c.h5"), "--json")
    assert p.returncode != 0 or not json.loads(p.stdout)["solver"]["completed"], p.stdout[-2000:]


@pytest.mark.parametrize("dx,expected", [("1 nm", "a grid of at most 2^31 - 1 points"),
                                         ("1 um", "a grid that fits in this machine's memory")])
def test_a_pd_grid_too_fine_for_the_machine_is_refused_before_it_is_built(tmp_path, dx, expected):
    doc = json.loads(open(os.path.join(SRC, "examples", "pd", "plate-tension.json")).read())
    value, unit = dx.split()
    doc["grid"]["dx"] = {"value": float(value), "unit": unit}
    path = write_manifest(tmp_path, doc, "pd.json")
    for args in (["validate", str(path)], ["pd", str(path), "-o", str(tmp_path / "o.h5")]):
        t0 = time.time()
        p = run(*args, check=2)
        assert time.time() - t0 < 10, args
        assert f"{path}: /grid/dx: expected {expected}" in p.stderr, p.stderr
    assert not (tmp_path / "o.h5").exists()


@pytest.mark.parametrize("key,value", [("youngs_modulus", 1e308), ("density", 1e-300)])
def test_a_pd_material_without_a_stable_time_step_is_an_input_error(tmp_path, key, value):
    doc = json.loads(open(os.path.join(SRC, "examples", "pd", "plate-tension.json")).read())
    doc["grid"]["dx"] = {"value": 1, "unit": "mm"}
    doc["material"][key] = value
    doc["run"]["steps"] = 20
    path = write_manifest(tmp_path, doc, "pd.json")
    p = run("pd", str(path), "-o", str(tmp_path / "o.h5"), check=2)
    assert f"{path}: /material: expected moduli and density with a positive, finite stable time step" in p.stderr, \
        p.stderr
    assert not (tmp_path / "o.h5").exists()


# ----------------------------------------------------------------------- case sizes and implausible values


def pd_campaign(dx_um):
    m = json.loads(open(os.path.join(SRC, "examples", "campaigns", "pd-reference.json")).read())
    m["materials"][0]["peridynamics"]["grid_spacing"] = {"value": dx_um, "unit": "um"}
    m["specimens"] = [m["specimens"][0]]
    return m


@pytest.mark.parametrize("kind", ["brick", "pd"])
def test_a_case_too_large_for_the_machine_is_refused_by_validate_and_run(tmp_path, kind):
    if kind == "brick":  # 200 mm meant as 200 um: billions of bricks
        m = one_case_manifest()
        m["specimens"][0]["width"] = {"value": 200, "unit": "mm"}
        m["specimens"][0]["height"] = {"value": 100, "unit": "mm"}
        where = "/specimens/0/width: expected a specimen whose lattice fits in this machine's memory"
    else:  # a 1 nm grid on a 60 um SE(B) inside a campaign
        m = pd_campaign(0.001)
        where = "/materials/0/peridynamics/grid_spacing: expected a grid that fits in this machine's memory"
    path = write_manifest(tmp_path, m)
    for args in (["validate", str(path)], ["run", str(path), "-o", str(tmp_path / "o.h5"), "-q"]):
        t0 = time.time()
        p = run(*args, check=2)
        assert time.time() - t0 < 10, args
        assert where in p.stderr, p.stderr
        assert "GiB" in p.stderr, p.stderr
    assert not (tmp_path / "o.h5").exists()


def test_validate_reports_the_largest_case_with_its_particles_and_memory(tmp_path):
    m = one_case_manifest()
    m["specimens"][0]["width"] = {"sweep": [{"value": 40, "unit": "um"}, {"value": 80, "unit": "um"}]}
    path = write_manifest(tmp_path, m)
    p = run("validate", str(path), "--json", check=0)
    largest = json.loads(p.stdout)["largest_case"]
    assert largest["index"] == 1 and largest["unit"] == "bricks", largest
    # 80 um x 8 um over one brick period (5.025 um x 0.525 um): 243 bricks
    assert 230 < largest["particles"] < 260, largest
    assert largest["bytes"] == pytest.approx(12e3 * largest["particles"])
    p = run("validate", str(path), check=0)
    assert "Largest case: 243 bricks, about 3 MB (case 1:" in p.stdout, p.stdout
    p = run("validate", str(write_manifest(tmp_path, pd_campaign(2), "pd.json")), "--json", check=0)
    assert json.loads(p.stdout)["largest_case"]["unit"] == "points"


@pytest.mark.parametrize("kind", ["manifest", "pd"])
def test_a_bare_modulus_of_kilopascals_is_warned_about(tmp_path, kind):
    if kind == "manifest":
        m = one_case_manifest()
        m["materials"][0]["mortar"]["youngs_modulus"] = 4000
        pointer = "/materials/0/mortar/youngs_modulus"
    else:
        m = json.loads(open(os.path.join(SRC, "examples", "pd", "plate-tension.json")).read())
        m["material"]["youngs_modulus"] = 72000
        pointer = "/material/youngs_modulus"
    path = write_manifest(tmp_path, m)
    p = run("validate", str(path), check=0)
    assert f"warning: {path}: {pointer}: a bare number is in Pa: " in p.stderr, p.stderr
    # with its unit, or a plausible bare value, nothing is said
    if kind == "manifest":
        m["materials"][0]["mortar"]["youngs_modulus"] = 4e9
    else:
        m["material"]["youngs_modulus"] = {"value": 72, "unit": "GPa"}
    assert "warning" not in run("validate", str(write_manifest(tmp_path, m, "ok.json")), check=0).stderr
