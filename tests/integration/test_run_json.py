"""`toughness run --json`: the final summary on stdout."""
import json

from conftest import run


def test_summary_counts_failures_and_resume(tmp_path, manifest):
    out = tmp_path / "r.h5"
    p = run("run", str(manifest), "-o", str(out), "--json", "-q", env={"TOUGHNESS_TEST_FAIL_CASES": "2,5"}, check=1)
    s = json.loads(p.stdout)
    assert (s["cases"], s["done"], s["failed"], s["missing"], s["ran_now"], s["skipped"]) == (12, 10, 2, 0, 12, 0)
    assert s["exit_code"] == 1 and s["output"] == str(out) and s["wall_time"] > 0
    assert [f["index"] for f in s["failures"]] == [2, 5]
    assert all("injected failure" in f["message"] and len(f["id"]) == 16 for f in s["failures"])
    # a rerun skips what is recorded; --retry-failed reruns the two failures, which now succeed
    s = json.loads(run("run", str(manifest), "-o", str(out), "--json", "-q", check=1).stdout)
    assert (s["ran_now"], s["skipped"], s["failed"]) == (0, 12, 2)
    s = json.loads(run("run", str(manifest), "-o", str(out), "--json", "-q", "--retry-failed", check=0).stdout)
    assert (s["ran_now"], s["failed"], s["done"], s["exit_code"], s["failures"]) == (2, 0, 12, 0, [])


def test_shard_summary_counts_the_missing_cases(tmp_path, manifest):
    out = tmp_path / "part.h5"
    s = json.loads(run("run", str(manifest), "-o", str(out), "--shard", "1/3", "--json", "-q", check=0).stdout)
    assert (s["shard"], s["shard_cases"], s["done"], s["missing"]) == ("1/3", 4, 4, 8)


def test_bad_manifest_reports_as_json(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"campaign": {"name": "x"}}')
    p = run("run", str(bad), "-o", str(tmp_path / "r.h5"), "--json", check=2)
    pointers = [e["pointer"] for e in json.loads(p.stdout)["errors"]]  # as `validate --json` gives them
    assert "/materials" in pointers and "/specimens" in pointers
