"""Campaign results files as pandas objects (docs/results.md, "Reading results in Python").

    import toughness_reports as tr
    df = tr.load_summary("results/quickstart.h5")         # one row per case, strings decoded
    df.attrs["units"]["G_init"]                           # 'J/m^2'
    done = df[df.status == "done"]
    case = tr.load_case("results/quickstart.h5", 0)       # by row index or by case id
    case.curves.plot(x="load_point_displacement", y="reaction")
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import h5py
import numpy as np
import pandas as pd

from .data import _text, provenance


def _require_summary(f: h5py.File, path: str) -> None:
    if "summary" in f and "cases" in f:
        return
    if "history" in f:
        raise ValueError(f"{path}: a `toughness pd` results file (one simulation, /history and /summary: "
                         "docs/pd-input.md), not a campaign's")
    raise ValueError(f"{path}: not a campaign results file (no /summary and /cases; docs/results.md)")


def _attr_json(obj, name: str, default):
    raw = obj.attrs.get(name)
    return default if raw is None else json.loads(_text(raw) or json.dumps(default))


def load_summary(path: str) -> pd.DataFrame:
    """The /summary table of a campaign or calibration results file: one row per case in case order
    (index: the case index), text columns as str, numbers as float (NaN where a case has no value).

    df.attrs holds "units" ({column: unit}, "1" for dimensionless), "swept_columns" (the columns the
    manifest sweeps, in its order), "provenance" (the file's attributes: toolkit and model version,
    manifest, git revision, ...) and "path". Raises ValueError for a file of another kind."""
    with h5py.File(path, "r") as f:
        _require_summary(f, path)
        table = f["summary"][:]
        units = _attr_json(f["summary"], "units", {})
        prov = provenance(f)
    columns = {}
    for name in table.dtype.names or ():
        values = table[name]
        columns[name] = [_text(v) for v in values] if values.dtype.kind in "SOU" else values
    df = pd.DataFrame(columns)
    if "index" in df:
        df = df.set_index("index", drop=False)
        df.index.name = None
    df.attrs["units"] = {name: units.get(name, "") for name in df.columns}
    df.attrs["swept_columns"] = json.loads(prov.get("swept_columns", "[]") or "[]")
    df.attrs["provenance"] = prov
    df.attrs["path"] = path
    return df


@dataclass
class Case:
    """One case of a results file: what it was given, what it gave and what it stored."""

    id: str
    index: int
    status: str
    message: str
    parameters: dict  # the case as run (the manifest's material, specimen, loading, solver)
    summary: dict  # {result: value} as in /summary
    units: dict  # {result: unit}
    solver_stats: dict
    curves: pd.DataFrame  # the load path, one row per step (empty for a case without one)
    solves: pd.DataFrame  # the linear solves behind the G routes, one row per solve
    err: dict = field(default_factory=dict)  # {result: the values behind its error estimate}
    fields: dict = field(default_factory=dict)  # {name: numpy array} per particle, interface or point
    field_units: dict = field(default_factory=dict)


def _frame(group) -> tuple[pd.DataFrame, dict]:
    if group is None:
        return pd.DataFrame(), {}
    data = {k: group[k][...] for k in group}
    lengths = {len(v) for v in data.values()}
    frame = pd.DataFrame(data) if len(lengths) <= 1 else pd.DataFrame({k: pd.Series(v) for k, v in data.items()})
    return frame, {k: _text(group[k].attrs.get("unit", "")) for k in group}


def _case_id(f: h5py.File, path: str, case) -> str:
    ids = [_text(v) for v in f["summary"]["id"]]
    if isinstance(case, (int, np.integer)) and not isinstance(case, bool):
        rows = f["summary"]["index"]
        hits = np.flatnonzero(rows == case)
        if len(hits) == 0:
            raise KeyError(f"{path}: no case with index {case} (indices {int(rows.min())}..{int(rows.max())})")
        return ids[int(hits[0])]
    case = str(case)
    if case not in ids:
        raise KeyError(f"{path}: no case with id {case!r} ({len(ids)} cases; `toughness inspect {path}` lists them)")
    return case


def load_case(path: str, case) -> Case:
    """One case by its row index (int, as in load_summary's "index") or its 16-digit id (str).
    Raises KeyError for an unknown case, ValueError for a file of another kind."""
    with h5py.File(path, "r") as f:
        _require_summary(f, path)
        cid = _case_id(f, path, case)
        g = f["cases"].get(cid)
        if g is None:
            raise KeyError(f"{path}: case {cid} has a summary row but no stored data (it did not finish)")
        attrs = {k: _text(v) if isinstance(v, (bytes, str)) else v for k, v in g.attrs.items()}
        curves, curve_units = _frame(g.get("curves"))
        solves, solve_units = _frame(g.get("solves"))
        err = {k: g["err"][k][...] for k in g["err"]} if "err" in g else {}
        fields = {k: g["fields"][k][...] for k in g["fields"]} if "fields" in g else {}
        field_units = {k: _text(g["fields"][k].attrs.get("unit", "")) for k in g["fields"]} if "fields" in g else {}
    units = json.loads(attrs.get("units", "{}") or "{}")
    units.update({f"curves.{k}": u for k, u in curve_units.items()})
    units.update({f"solves.{k}": u for k, u in solve_units.items()})
    return Case(id=cid, index=int(attrs.get("index", -1)), status=str(attrs.get("status", "")),
                message=str(attrs.get("message", "")), parameters=json.loads(attrs.get("parameters", "{}") or "{}"),
                summary=json.loads(attrs.get("summary", "{}") or "{}"), units=units,
                solver_stats=json.loads(attrs.get("solver_stats", "{}") or "{}"), curves=curves, solves=solves,
                err=err, fields=fields, field_units=field_units)


def summary_csv(df: pd.DataFrame, path: str) -> None:
    """Writes the summary as CSV: one header row "name [unit]" (no unit for dimensionless and text
    columns), one row per case, full precision."""
    units = df.attrs.get("units", {})

    def header(name: str) -> str:
        u = units.get(name, "")
        return f"{name} [{u}]" if u and u != "1" else name

    df.rename(columns={c: header(c) for c in df.columns}).to_csv(path, index=False, float_format="%.17g")
