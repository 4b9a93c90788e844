"""The mutation suite: every mutant of generate.py through the command that reads its kind of input, and
damaged copies of a real results file through report, inspect and a resumed run.

For every child process: it ends within TIMEOUT seconds under an address-space limit of LIMIT_AS bytes,
by exit (no signal, no abort), with an exit code of docs/testing.md, without a Python traceback, a C++
"terminate called" or an HDF5 stack dump on stderr. An input refused (exit 2) is named by a message
"error: FILE: POINTER: ..." with the file and a JSON path (or "(document)" with a line and column for text
that does not parse), and leaves no output behind."""

import json
import os
import random
import re
import resource
import shutil
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor

import h5py
import pytest

import generate

BIN = os.environ.get("TOUGHNESS_BIN", "toughness")
SRC = generate.SOURCE
TIMEOUT = 20
LIMIT_AS = 2 << 30
WORKERS = 2

# Inputs tried, by kind of input: printed at the end of the session (conftest.py).
TRIED = {}


def limit_child():
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT_AS, LIMIT_AS))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def run(args, cwd, what):
    """Runs the program; returns (rc, stdout, stderr, seconds); rc None when it ran past TIMEOUT."""
    TRIED[what] = TRIED.get(what, 0) + 1
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.monotonic()
    try:
        p = subprocess.run([BIN, *args], cwd=cwd, capture_output=True, timeout=TIMEOUT, preexec_fn=limit_child,
                           env=env)
    except subprocess.TimeoutExpired:
        return None, "", "", time.monotonic() - t0
    dec = lambda b: b.decode("utf-8", "replace")
    return p.returncode, dec(p.stdout), dec(p.stderr), time.monotonic() - t0


def crash_problems(rc, err, allowed):
    """What is wrong with how a child ended, whatever its input: [] when it ended cleanly."""
    if rc is None:
        return [f"ran past {TIMEOUT} s"]
    out = []
    if rc < 0 or rc in (134, 137, 139):
        out.append(f"killed by a signal (rc {rc})")
    elif rc not in allowed:
        out.append(f"exit {rc}, expected one of {sorted(allowed)}")
    for bad in ("Traceback (most recent call last)", "terminate called", "HDF5-DIAG", "Segmentation fault",
                "std::bad_alloc", "what():"):
        if bad in err:
            out.append(f"stderr has {bad!r}")
    return out


ERROR_LINE = re.compile(r"^error: (.*?): (\(document\)|/[^:]*): ", re.M)


def error_pointers(err, files):
    """The JSON pointers of the error lines naming one of `files`."""
    return [p for f, p in ERROR_LINE.findall(err) if f in files]


def related(a, b):
    """True when JSON pointer a is b, lies above it or below it."""
    return a == b or b.startswith(a + "/") or a.startswith(b + "/") or a == "(document)"


def message_problems(m, err, files):
    """What is missing from the messages of a refused mutant."""
    if m["kind"] == "csv":
        # docs/calibration.md: errors in a CSV row name the file and the row
        name = os.path.basename(m["example"])
        if not re.search(rf"^error: .*({re.escape(name)}: data row \d+|: /reference\b)", err, re.M):
            return [f"no line 'error: ...{name}: data row N' or '.../reference...'"]
        return []
    ptrs = error_pointers(err, files)
    if not ptrs:
        return [f"no line 'error: <file>: <JSON pointer>: expected ...' naming {files}"]
    if m["expect"] == "invalid" and m["pointer"] and m["op"] not in ("duplicate-key",):
        if not any(related(p, m["pointer"]) for p in ptrs):
            return [f"no error at, above or below {m['pointer']} (errors at {ptrs})"]
    return []


# ------------------------------------------------------------------------------------------- the mutants

MUTANTS = generate.all_mutants()
KIND_FILES = {}
for m in MUTANTS:
    KIND_FILES.setdefault(m["example"], []).append(m)


def place(m, tmp):
    """Writes mutant m into folder tmp (with the files its example reads); returns (path to pass, files
    an error may name)."""
    rel = m["example"]
    name = os.path.basename(rel)
    if m["kind"] in ("calibration", "csv"):
        for f in os.listdir(os.path.join(generate.EXAMPLES, "calibration")):
            shutil.copy(os.path.join(generate.EXAMPLES, "calibration", f), tmp)
    with open(os.path.join(tmp, name), "wb") as f:
        f.write(m["data"])
    if m["kind"] == "csv":
        # the calibration file that reads this data file
        return "mortar-size-effect.json", {"mortar-size-effect.json", name}
    if m["kind"] == "calibration":
        return name, {name, "mortar-size-effect-base.json", "mortar-size-effect-data.csv"}
    return name, {name}


def check_validate(m, tmp):
    path, files = place(m, tmp)
    problems = []
    cmds = [["validate", path]]
    if m["kind"] == "material":
        cmds.append(["homogenize", path])
    answers = []
    for cmd in cmds:
        rc, out, err, _ = run(cmd, tmp, m["kind"])
        problems += [f"{cmd[0]}: {p}" for p in crash_problems(rc, err, {0, 2})]
        if rc is None:
            break
        if m["expect"] == "invalid" and rc != 2:
            problems.append(f"{cmd[0]}: exit {rc} for an invalid input, expected 2")
        if rc == 2:
            problems += [f"{cmd[0]}: {p}" for p in message_problems(m, err, files)]
        if rc == 0 and cmd[0] == "validate" and ": valid." not in out:
            problems.append("validate: exit 0 without 'valid.'")
        answers.append(rc)
        if problems:
            problems.append("stderr: " + err[-600:])
    leftovers = sorted(set(os.listdir(tmp)) - set(os.listdir(os.path.join(generate.EXAMPLES, "calibration")))
                       - {os.path.basename(m["example"])}) if m["kind"] in ("calibration", "csv") else \
        sorted(set(os.listdir(tmp)) - {os.path.basename(m["example"])})
    if leftovers:
        problems.append(f"left behind: {leftovers}")
    return (problems, answers[0] if answers else None)


def run_all(ms, fn, base):
    """fn(m, folder) for every mutant, WORKERS at a time; returns the (mutant, result) pairs."""
    def one(im):
        i, m = im
        d = os.path.join(base, f"m{i}")
        os.makedirs(d)
        return m, fn(m, d)

    with ThreadPoolExecutor(WORKERS) as ex:
        return list(ex.map(one, enumerate(ms)))


def report(failures):
    lines = [f"{len(failures)} mutants misbehave:"]
    for mid, probs in failures[:25]:
        lines.append(f"- {mid}\n    " + "\n    ".join(probs))
    return "\n".join(lines)


# The outcome of validate for every mutant, for the commands that run: id -> exit code.
VALIDATED = {}


@pytest.mark.parametrize("example", sorted(KIND_FILES))
def test_every_mutant_validates_or_is_refused_with_its_path(example, tmp_path):
    results = run_all(KIND_FILES[example], check_validate, str(tmp_path))
    failures = [(m["id"], probs) for m, (probs, _) in results if probs]
    for m, (_, rc) in results:
        VALIDATED[m["id"]] = rc
    assert not failures, report(failures)
    # the suite cannot pass by refusing everything or accepting everything
    codes = {rc for _, (_, rc) in results}
    assert 2 in codes, "no mutant was refused"


# ------------------------------------------------------------------- the commands that run, on a subset

RUN_SEED = generate.SEED + 1
# Invalid mutants run through the command that would do the work, per example file.
INVALID_RUNS = 6
# Valid mutants actually run, per example file whose cases are quick (each runs to its end).
VALID_RUNS = {"campaigns/dcb-beam-theory.json": 4, "materials/nacre.json": 0, "pd/kfield-lps.json": 1,
              "pd/strip-adr.json": 1}


def work_command(m, path, tmp):
    out = os.path.join(tmp, "out.h5")
    kind = m["kind"]
    if kind == "pd":
        return ["pd", path, "-o", out, "-t", "1"], out
    if kind in ("calibration", "csv"):
        return ["calibrate", path, "-o", out, "-j", "1", "-q"], out
    if kind == "material":
        return ["homogenize", path], None
    return ["solve", path, "--case", "0", "-o", out, "-t", "1"], out


def check_work(m, tmp, want_valid):
    path, files = place(m, tmp)
    before = set(os.listdir(tmp))
    cmds = [work_command(m, path, tmp)]
    if m["kind"] == "manifest" and not want_valid:
        cmds.append((["run", path, "-o", os.path.join(tmp, "run.h5"), "-j", "1", "-q"], os.path.join(tmp, "run.h5")))
    problems = []
    for cmd, out in cmds:
        rc, _, err, _ = run(cmd, tmp, m["kind"] + " " + cmd[0])
        problems += [f"{cmd[0]}: {p}" for p in crash_problems(rc, err, {0, 1, 2} if want_valid else {2})]
        if rc == 2:
            problems += [f"{cmd[0]}: {p}" for p in message_problems(m, err, files)]
            left = sorted(set(os.listdir(tmp)) - before)
            if left:
                problems.append(f"{cmd[0]}: refused, but left behind {left}")
        if rc == 0 and out and not os.path.exists(out):
            problems.append(f"{cmd[0]}: exit 0 without {out}")
        if problems:
            problems.append("stderr: " + err[-600:])
            break
    return problems


@pytest.mark.parametrize("example", sorted(KIND_FILES))
def test_refused_mutants_are_refused_by_the_command_that_runs_them_too(example, tmp_path):
    if not any(m["id"] in VALIDATED for m in KIND_FILES[example]):
        pytest.skip("needs the validate test of this example first")
    bad = [m for m in KIND_FILES[example] if VALIDATED.get(m["id"]) == 2]
    rng = random.Random(f"{RUN_SEED}:{example}")
    pick = rng.sample(bad, min(INVALID_RUNS, len(bad)))
    results = run_all(pick, lambda m, d: check_work(m, d, False), str(tmp_path))
    failures = [(m["id"], p) for m, p in results if p]
    assert not failures, report(failures)


@pytest.mark.parametrize("example", sorted(VALID_RUNS))
def test_valid_mutants_run_to_an_end(example, tmp_path):
    ms = KIND_FILES[example]
    if not any(m["id"] in VALIDATED for m in ms):
        pytest.skip("needs the validate test of this example first")
    good = [m for m in ms if VALIDATED.get(m["id"]) == 0]
    n = VALID_RUNS[example] or len(good)
    rng = random.Random(f"{RUN_SEED}:valid:{example}")
    pick = rng.sample(good, min(n, len(good)))
    assert pick, "no valid mutant to run"
    results = run_all(pick, lambda m, d: check_work(m, d, True), str(tmp_path))
    failures = [(m["id"], p) for m, p in results if p]
    assert not failures, report(failures)


# --------------------------------------------------------------------------------- damaged results files


def tiny_campaign():
    """Four quick cases, from examples/campaigns/quickstart.json made smaller."""
    with open(os.path.join(generate.EXAMPLES, "campaigns", "quickstart.json")) as f:
        m = json.load(f)
    s = m["specimens"][0]
    s["width"] = {"value": 80, "unit": "um"}
    s["height"] = {"sweep": [{"value": 8, "unit": "um"}, {"value": 10, "unit": "um"}]}
    s["a_over_w"] = {"range": {"start": 0.3, "stop": 0.5, "num": 2}}
    return m


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    d = tmp_path_factory.mktemp("campaign")
    (d / "tiny.json").write_text(json.dumps(tiny_campaign()))
    rc, _, err, _ = run(["run", "tiny.json", "-o", "tiny.h5", "-j", "1", "-q"], str(d), "results run")
    assert rc == 0, err
    with h5py.File(d / "tiny.h5", "r") as f:
        ids = sorted(f["cases"].keys())
        objects = []
        f.visititems(lambda name, obj: objects.append(name))
        attrs = sorted(f.attrs.keys())
    return d, ids, objects, attrs


def damaged_copies(d, ids, objects, attrs):
    """(name, function that damages the results file at a path) for every kind of damage, seeded."""
    size = os.path.getsize(d / "tiny.h5")
    rng = random.Random(f"{generate.SEED}:results")
    out = []

    def truncate(n):
        return lambda p: os.truncate(p, n)

    for n in sorted({0, 1, 8, 512, 2048, size // 2, size - 1, *rng.sample(range(size), 6)}):
        out.append((f"truncate {n}", truncate(n)))

    def flip(offs):
        def f(p):
            with open(p, "r+b") as fh:
                for o in offs:
                    fh.seek(o)
                    b = fh.read(1)
                    fh.seek(o)
                    fh.write(bytes([b[0] ^ 0xFF]))
        return f

    for o in sorted(rng.sample(range(size), 12)):
        out.append((f"flip byte {o}", flip([o])))
    for k in range(2):
        offs = sorted(rng.sample(range(size), 64))
        out.append((f"flip 64 bytes (set {k})", flip(offs)))
    for o in [0, 1, 8, 16, 40, 96]:  # the superblock and the root group's header
        out.append((f"flip header byte {o}", flip([o])))

    def delete(name):
        def f(p):
            with h5py.File(p, "r+") as fh:
                del fh[name]
        return f

    chosen = [o for o in objects if "/" not in o] + rng.sample(objects, min(8, len(objects)))
    for name in sorted(set(chosen)):
        out.append((f"delete {name}", delete(name)))

    def set_attr(name, value):
        def f(p):
            with h5py.File(p, "r+") as fh:
                fh.attrs[name] = value
        return f

    def del_attr(name):
        def f(p):
            with h5py.File(p, "r+") as fh:
                del fh.attrs[name]
        return f

    for i, a in enumerate(attrs):
        out.append((f"attribute {a} deleted", del_attr(a)))
        out.append((f"attribute {a} = bad JSON", set_attr(a, "{not json")) if i % 2 else
                   (f"attribute {a} = -1", set_attr(a, -1)))

    def case_attr(name, value):
        def f(p):
            with h5py.File(p, "r+") as fh:
                fh["cases"][ids[0]].attrs[name] = value
        return f

    for i, a in enumerate(("status", "parameters", "summary", "units", "solver_stats", "wall_time", "message")):
        out.append((f"case attribute {a} = bad JSON", case_attr(a, "{not json")) if i % 2 else
                   (f"case attribute {a} = 1e308", case_attr(a, 1e308)))
    return out


def copy_campaign(d, dst):
    shutil.copy(d / "tiny.json", dst / "tiny.json")
    shutil.copy(d / "tiny.h5", dst / "tiny.h5")
    shutil.copytree(d / "tiny.h5.parts", dst / "tiny.h5.parts")


def check_damaged(campaign, k, damage, tmp):
    """The commands that read a results file, on one damaged copy; the slower ones (a resumed run, the
    report's Python) on every fourth and every tenth damage."""
    d, ids, _, _ = campaign
    problems = []
    cmds = [["inspect", "tiny.h5"], ["inspect", "tiny.h5", "--json"], ["inspect", "tiny.h5", ids[0]]]
    if k % 4 == 0:
        cmds.append(["run", "tiny.json", "-o", "tiny.h5", "-j", "1", "-q"])
    if k % 10 == 0:
        cmds.append(["report", "tiny.h5", "-o", "rep"])
    for cmd in cmds:
        if os.path.exists(tmp / "tiny.h5"):
            os.remove(tmp / "tiny.h5")
        shutil.copy(d / "tiny.h5", tmp / "tiny.h5")
        damage(str(tmp / "tiny.h5"))
        rc, out, err, _ = run(cmd, str(tmp), "results " + cmd[0])
        probs = crash_problems(rc, err, {0, 2})
        if rc == 2:
            lines = [ln for ln in err.splitlines() if ln.strip()]
            if not any(ln.startswith("error: ") and "tiny.h5" in ln for ln in lines):
                probs.append("no 'error: ... tiny.h5 ...' line")
            if len(lines) > 3:
                probs.append(f"{len(lines)} lines on stderr, expected one error line")
            if cmd[0] == "report" and os.path.exists(tmp / "rep"):
                probs.append("report refused, but left the report folder behind")
        if rc == 0 and cmd[0] == "run":
            # the resumed run rebuilds the results file from the parts: complete again
            with h5py.File(tmp / "tiny.h5", "r") as f:
                if len(f["cases"]) != len(ids):
                    probs.append(f"resumed run ended with {len(f['cases'])} of {len(ids)} cases")
        if rc == 0 and cmd[0] == "report" and not os.path.exists(tmp / "rep" / "index.html"):
            probs.append("report: exit 0 without index.html")
        if probs:
            problems.append(f"{' '.join(cmd)}: " + "; ".join(probs) + "\n    stderr: " + err[-500:])
        shutil.rmtree(tmp / "rep", ignore_errors=True)
    return problems


def test_damaged_results_files_are_refused_in_one_line_or_read(campaign, tmp_path):
    d, ids, objects, attrs = campaign
    damages = damaged_copies(d, ids, objects, attrs)
    copy_campaign(d, tmp_path)

    def one(i_damage):
        i, (name, fn) = i_damage
        t = tmp_path / f"d{i}"
        t.mkdir()
        copy_campaign(d, t)
        return name, check_damaged(campaign, i, fn, t)

    with ThreadPoolExecutor(WORKERS) as ex:
        results = list(ex.map(one, enumerate(damages)))
    failures = [(name, p) for name, p in results if p]
    assert not failures, report(failures)
    assert len(damages) > 40


def test_damaged_parts_are_rerun_on_resume(campaign, tmp_path):
    """A part file damaged like the results file above: the resumed run warns, reruns that case and ends
    with the same summary as the undamaged campaign."""
    d, ids, _, _ = campaign
    with h5py.File(d / "tiny.h5", "r") as f:
        want = {r["id"].decode(): r["G_energy"] for r in f["summary"][()]}
    rng = random.Random(f"{generate.SEED}:parts")
    for k, how in enumerate(["truncate", "flip", "delete-summary", "empty"]):
        t = tmp_path / f"p{k}"
        t.mkdir()
        copy_campaign(d, t)
        part = t / "tiny.h5.parts" / f"{ids[k % len(ids)]}.h5"
        size = os.path.getsize(part)
        if how == "truncate":
            os.truncate(part, rng.randrange(1, size))
        elif how == "flip":
            with open(part, "r+b") as fh:
                for o in rng.sample(range(size), 32):
                    fh.seek(o)
                    b = fh.read(1)
                    fh.seek(o)
                    fh.write(bytes([b[0] ^ 0xFF]))
        elif how == "delete-summary":
            with h5py.File(part, "r+") as fh:
                grp = fh[next(iter(fh.keys()))] if "cases" not in fh else fh["cases"][ids[k % len(ids)]]
                for name in list(grp.keys())[:1]:
                    del grp[name]
        else:
            os.truncate(part, 0)
        rc, _, err, _ = run(["run", "tiny.json", "-o", "tiny.h5", "-j", "1", "-q"], str(t), "results run")
        assert not crash_problems(rc, err, {0}), (how, rc, err)
        with h5py.File(t / "tiny.h5", "r") as f:
            got = {r["id"].decode(): r["G_energy"] for r in f["summary"][()]}
        assert got == want, (how, got, want)
