"""Results in pandas (toughness_reports.frames): load_summary and load_case give exactly the stored values
with their units, the report's summary.csv reads back to them, and the package installs offline."""

import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pandas as pd
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from conftest import SRC, campaign_with_one_failure  # noqa: E402

import toughness_reports as tr  # noqa: E402
from toughness_reports.__main__ import write_report  # noqa: E402


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return campaign_with_one_failure(tmp_path_factory.mktemp("frames"), n_crack=3)


def stored_summary(path):
    with h5py.File(path, "r") as f:
        return f["summary"][:], json.loads(f["summary"].attrs["units"]), json.loads(f.attrs["swept_columns"])


def test_summary_is_the_stored_table_with_decoded_text_and_units(results):
    table, units, swept = stored_summary(results)
    df = tr.load_summary(str(results))
    assert len(df) == len(table) and list(df.columns) == list(table.dtype.names)
    for name in table.dtype.names:
        if table[name].dtype.kind == "S":
            assert list(df[name]) == [v.decode() for v in table[name]]
            assert all(isinstance(v, str) for v in df[name])
        else:  # bitwise, NaN included
            assert df[name].to_numpy().tobytes() == table[name].tobytes(), name
    assert list(df.index) == list(table["index"])
    assert df.attrs["units"]["G_energy"] == units["G_energy"] == "J/m^2"
    assert df.attrs["swept_columns"] == swept and len(swept) >= 1
    assert df.attrs["provenance"]["model_version"].startswith("brick-mortar/")
    failed = df[df.status == "failed"]
    assert len(failed) == 1 and failed.message.iloc[0] != "" and np.isnan(failed.G_energy.iloc[0])


def test_a_case_by_index_or_id_is_its_stored_data(results):
    df = tr.load_summary(str(results))
    row = df[df.status == "done"].iloc[0]
    by_index, by_id = tr.load_case(str(results), int(row["index"])), tr.load_case(str(results), row["id"])
    assert by_index.id == by_id.id == row["id"] and by_index.index == int(row["index"])
    with h5py.File(results, "r") as f:
        g = f["cases"][row["id"]]
        for name in g["solves"]:
            assert by_id.solves[name].to_numpy().tobytes() == g["solves"][name][...].tobytes()
        for name in g["fields"]:
            assert by_id.fields[name].tobytes() == g["fields"][name][...].tobytes()
    assert by_id.summary["G_energy"] == row["G_energy"]
    assert by_id.units["G_energy"] == "J/m^2" and by_id.units["solves.reaction"] == "N"
    assert by_id.parameters["specimen"]["type"] == row["specimen_type"]


def test_unknown_cases_and_other_files_are_clear_errors(results, tmp_path):
    with pytest.raises(KeyError, match="no case with index 999"):
        tr.load_case(str(results), 999)
    with pytest.raises(KeyError, match="no case with id 'ffffffffffffffff'"):
        tr.load_case(str(results), "ffffffffffffffff")
    failed = tr.load_summary(str(results)).query("status == 'failed'")
    case = tr.load_case(str(results), failed["id"].iloc[0])  # a failed case: its reason, no results
    assert case.status == "failed" and case.message == failed["message"].iloc[0] != ""
    assert case.curves.empty and not case.fields
    pd_like = tmp_path / "pd.h5"
    with h5py.File(pd_like, "w") as f:
        f.create_group("history")
        f.create_group("summary")
    with pytest.raises(ValueError, match="toughness pd"):
        tr.load_summary(str(pd_like))


def test_the_report_writes_a_summary_csv_that_reads_back_to_the_stored_values(results, tmp_path):
    written = write_report(str(results), str(tmp_path / "rep"))
    csv = tmp_path / "rep" / "summary.csv"
    assert str(csv) in written
    assert 'href="summary.csv"' in (tmp_path / "rep" / "index.html").read_text()
    back = pd.read_csv(csv, float_precision="round_trip", keep_default_na=False, na_values=["nan", "NaN", ""])
    table, units, _ = stored_summary(results)
    assert "G_energy [J/m^2]" in back.columns and "status" in back.columns and "a_over_w" in back.columns
    for name in ("G_energy", "crack_length", "reaction"):
        header = f"{name} [{units[name]}]"
        got, want = back[header].to_numpy(), table[name]
        assert np.array_equal(got, want, equal_nan=True), name


def test_the_package_installs_offline_and_imports_from_the_installed_tree(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(os.path.join(SRC, "reports"), src, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-deps",
                    "--target", str(target), str(src)], check=True, cwd=tmp_path)
    code = "import toughness_reports, sys; print(toughness_reports.__file__); print(toughness_reports.load_summary)"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(target)
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True, cwd=tmp_path, env=env)
    assert out.stdout.startswith(str(target))
