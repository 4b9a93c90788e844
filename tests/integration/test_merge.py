"""`toughness merge`: shards of one manifest combined into the file a single run writes."""
import json
import shutil

import h5py
import numpy as np
import pytest

from conftest import run, small_manifest


def summary_columns(path):
    with h5py.File(path, "r") as f:
        s = f["summary"][()]
        return {n: s[n] for n in s.dtype.names}, dict(f.attrs)


def case_datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f["cases"].visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


@pytest.fixture
def shards(tmp_path, manifest):
    """A single run of the small manifest and its three shards."""
    run("run", str(manifest), "-o", str(tmp_path / "single.h5"), "-j", "2", check=0)
    parts = []
    for i in range(3):
        p = tmp_path / f"part-{i}.h5"
        run("run", str(manifest), "-o", str(p), "--shard", f"{i}/3", "-j", "2", check=0)
        parts.append(p)
    return tmp_path / "single.h5", parts


def assert_same_as_single(merged, single):
    a, pa = summary_columns(single)
    b, pb = summary_columns(merged)
    assert a.keys() == b.keys()
    for name in a:
        if name not in ("wall_time", "peak_memory"):  # the shards' own timings and memory
            assert np.array_equal(a[name], b[name]), name
    for k in ("manifest_hash", "model_version", "campaign", "manifest", "n_cases", "n_done", "n_failed"):
        assert pa[k] == pb[k], k
    da, db = case_datasets(single), case_datasets(merged)
    assert da.keys() == db.keys()
    for k in da:
        assert np.array_equal(da[k], db[k]), k


def test_merged_shards_equal_a_single_run(tmp_path, shards):
    single, parts = shards
    out = tmp_path / "all.h5"
    p = run("merge", *map(str, parts), "-o", str(out), "--json", check=0)
    s = json.loads(p.stdout)
    assert (s["inputs"], s["cases"], s["added"], s["identical"], s["done"], s["missing"]) == (3, 12, 12, 0, 12, 0)
    assert_same_as_single(out, single)


def test_a_case_found_twice_is_kept_once(tmp_path, shards):
    single, parts = shards
    out = tmp_path / "all.h5"
    # part-0 twice, and the single run (every case again, from another run: other wall times)
    p = run("merge", str(parts[0]), *map(str, parts), str(single), "-o", str(out), "--json", check=0)
    s = json.loads(p.stdout)
    assert s["added"] == 12 and s["identical"] == 4 + 12 and s["done"] == 12
    assert_same_as_single(out, single)


def test_missing_cases_are_reported_and_run_resumes_them(tmp_path, manifest, shards):
    single, parts = shards
    out = tmp_path / "all.h5"
    p = run("merge", str(parts[0]), str(parts[2]), "-o", str(out), "--json", check=0)
    s = json.loads(p.stdout)
    assert s["done"] == 8 and s["missing"] == 4
    p = run("run", str(manifest), "-o", str(out), "-j", "2", check=0)
    assert "4 run now" in p.stderr + p.stdout
    assert_same_as_single(out, single)


def test_other_manifest_is_refused(tmp_path, shards):
    single, parts = shards
    other = tmp_path / "other.json"
    other.write_text(json.dumps(small_manifest(n_crack=3)))
    run("run", str(other), "-o", str(tmp_path / "other.h5"), check=0)
    out = tmp_path / "all.h5"
    p = run("merge", str(parts[0]), str(tmp_path / "other.h5"), "-o", str(out), check=2)
    assert "another manifest" in p.stderr and "nothing was merged" in p.stderr
    assert not out.exists()


def test_other_model_version_is_refused(tmp_path, shards):
    single, parts = shards
    old = tmp_path / "old.h5"
    shutil.copy(parts[1], old)
    with h5py.File(old, "a") as f:
        f.attrs["model_version"] = "brick-mortar/0"
    p = run("merge", str(parts[0]), str(old), "-o", str(tmp_path / "all.h5"), check=2)
    assert "brick-mortar/0" in p.stderr and "model" in p.stderr


def test_a_case_with_other_results_is_refused(tmp_path, shards):
    single, parts = shards
    changed = tmp_path / "changed.h5"
    shutil.copy(single, changed)
    with h5py.File(changed, "a") as f:
        g = f["cases"][sorted(f["cases"].keys())[0]]
        summary = json.loads(g.attrs["summary"])
        summary["G_energy"] *= 1.0 + 1e-12  # one ulp-scale change is a different result
        g.attrs["summary"] = json.dumps(summary)
    out = tmp_path / "all.h5"
    p = run("merge", *map(str, parts), str(changed), "-o", str(out), check=2)
    assert "1 case hold different results" in p.stderr
    assert not out.exists()


def test_an_output_of_another_campaign_is_not_replaced(tmp_path, shards):
    single, parts = shards
    other = tmp_path / "other.json"
    other.write_text(json.dumps(small_manifest(n_crack=3)))
    run("run", str(other), "-o", str(tmp_path / "other.h5"), check=0)
    before = (tmp_path / "other.h5").read_bytes()
    p = run("merge", *map(str, parts), "-o", str(tmp_path / "other.h5"), check=2)
    assert "the output exists" in p.stderr
    assert (tmp_path / "other.h5").read_bytes() == before
    p = run("merge", *map(str, parts), "-o", str(tmp_path), check=2)
    assert "is a folder" in p.stderr


def test_not_a_results_file_is_refused(tmp_path, shards):
    single, parts = shards
    junk = tmp_path / "junk.h5"
    with h5py.File(junk, "w") as f:
        f["x"] = [1.0]
    p = run("merge", str(parts[0]), str(junk), "-o", str(tmp_path / "all.h5"), check=2)
    assert "not a toughness results file" in p.stderr
    p = run("merge", str(parts[0]), "-o", str(parts[0]), check=2)
    assert "one of the inputs" in p.stderr
