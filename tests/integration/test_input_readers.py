"""The input readers on what the mutation suite (tests/mutation) found: `validate` on every kind of input,
values of the wrong type where a string is read, NUL bytes, errors in an inline calibration base named by
their path in the calibration file, CSV rows of the wrong length, long sweep lists, and refused
calibrations that leave nothing behind."""

import json
import os
import shutil
import time

from conftest import SRC, run, small_manifest

EXAMPLES = os.path.join(SRC, "examples")


def test_validate_takes_pd_inputs_and_lone_materials(tmp_path):
    for rel, words in [("pd/strip-adr.json", 'PD input "strip-adr": lps plane_strain, adr'),
                       ("materials/nacre.json", 'Material "nacre-like')]:
        p = run("validate", os.path.join(EXAMPLES, rel), check=0)
        assert words in p.stdout, p.stdout
    doc = json.load(open(os.path.join(EXAMPLES, "pd", "strip-adr.json")))
    doc["grid"]["dx"] = -1
    bad = tmp_path / "pd.json"
    bad.write_text(json.dumps(doc))
    p = run("validate", str(bad), check=2)
    assert f"{bad}: /grid/dx:" in p.stderr, p.stderr
    mat = json.load(open(os.path.join(EXAMPLES, "materials", "nacre.json")))
    mat["mortar"]["poisson_ratio"] = 2
    bad = tmp_path / "mat.json"
    bad.write_text(json.dumps(mat))
    p = run("validate", str(bad), check=2)
    assert f"{bad}: /mortar/poisson_ratio:" in p.stderr, p.stderr


def test_a_pd_name_or_region_of_another_type_is_an_input_error(tmp_path):
    for where, value in [("name", 1), ("description", []), ("region", 3)]:
        doc = json.load(open(os.path.join(EXAMPLES, "pd", "strip-adr.json")))
        ptr = f"/{where}"
        if where == "region":
            doc["boundary_conditions"][0]["region"] = value
            ptr = "/boundary_conditions/0/region"
        else:
            doc[where] = value
        path = tmp_path / "pd.json"
        path.write_text(json.dumps(doc))
        for cmd in (["validate"], ["pd", "-o", str(tmp_path / "out.h5")]):
            p = run(cmd[0], str(path), *cmd[1:], check=2)
            assert f"{path}: {ptr}: expected a string" in p.stderr, p.stderr
            assert "json.exception" not in p.stderr
        assert not (tmp_path / "out.h5").exists()


def test_a_nul_byte_is_refused_with_its_line(tmp_path):
    path = tmp_path / "m.json"
    path.write_bytes(json.dumps(small_manifest()).encode() + b"\n\x00 garbage")
    p = run("validate", str(path), check=2)
    assert f"{path}: (document): expected valid JSON, found a NUL byte (line 2, column 1)" in p.stderr, p.stderr


def test_a_sweep_list_too_long_is_refused_in_seconds(tmp_path):
    m = small_manifest()
    m["specimens"][0]["height"] = {"sweep": [{"value": 8 + i * 1e-6, "unit": "um"} for i in range(200001)]}
    path = tmp_path / "m.json"
    path.write_text(json.dumps(m))
    t0 = time.monotonic()
    p = run("validate", str(path), check=2)
    # the JSON reader once took a minute here (quadratic in a list of objects)
    assert time.monotonic() - t0 < 10
    assert "expected at most 100000 cases" in p.stderr, p.stderr


def test_an_error_in_an_inline_calibration_base_is_named_by_its_path_in_the_file(tmp_path):
    doc = json.load(open(os.path.join(EXAMPLES, "calibration", "mortar-modulus.json")))
    doc["base"]["materials"][0]["brick"]["poisson_ratio"] = 0.5
    path = tmp_path / "cal.json"
    path.write_text(json.dumps(doc))
    p = run("validate", str(path), check=2)
    assert f"error: {path}: /base/materials/0/brick/poisson_ratio: expected a number in [0, 0.5)" in p.stderr, \
        p.stderr


def copy_calibration(tmp_path):
    for f in os.listdir(os.path.join(EXAMPLES, "calibration")):
        shutil.copy(os.path.join(EXAMPLES, "calibration", f), tmp_path)


def test_a_csv_row_of_another_length_than_the_header_is_an_error(tmp_path):
    copy_calibration(tmp_path)
    csv = tmp_path / "mortar-size-effect-data.csv"
    lines = csv.read_text().splitlines(keepends=True)
    first = next(i for i, ln in enumerate(lines) if ln.strip() and not ln.startswith("#")) + 1
    lines[first] = lines[first].rstrip("\n") + ",1\n"
    csv.write_text("".join(lines))
    p = run("validate", str(tmp_path / "mortar-size-effect.json"), check=2)
    assert f"{csv}: data row 1: expected 6 fields, as the header has, found 7 fields" in p.stderr, p.stderr


def test_a_refused_calibration_leaves_no_store_and_validate_no_scratch(tmp_path):
    copy_calibration(tmp_path)
    doc = json.load(open(tmp_path / "mortar-modulus.json"))
    doc["reference"][0]["material"] = "no such material"
    path = tmp_path / "cal.json"
    path.write_text(json.dumps(doc))
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    env = {"TMPDIR": str(scratch)}
    p = run("calibrate", str(path), "-o", str(tmp_path / "out.h5"), "-q", env=env, check=2)
    assert f"{path}: /reference/0" in p.stderr, p.stderr
    assert not [f for f in os.listdir(tmp_path) if f.startswith("out.h5")]
    run("validate", str(path), env=env, check=2)
    run("validate", str(tmp_path / "mortar-modulus.json"), env=env, check=0)
    assert os.listdir(scratch) == []


def test_a_calibration_base_naming_a_device_is_refused_not_read_without_end(tmp_path):
    doc = json.load(open(os.path.join(EXAMPLES, "calibration", "mortar-modulus.json")))
    doc["base"] = "/dev/zero"
    path = tmp_path / "cal.json"
    path.write_text(json.dumps(doc))
    t0 = time.monotonic()
    p = run("validate", str(path), check=2)
    assert time.monotonic() - t0 < 20
    assert f"{path}: /base: expected a readable campaign manifest, found /dev/zero: " in p.stderr, p.stderr
    assert "/dev/zero: more than 64 MiB" in p.stderr and "bad_alloc" not in p.stderr, p.stderr
