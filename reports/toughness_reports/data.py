"""Reading a toughness results file (layout: docs/results.md)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import h5py
import numpy as np


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


@dataclass
class Results:
    path: str
    provenance: dict
    summary: np.ndarray  # structured array, one row per case
    units: dict
    swept_columns: list = field(default_factory=list)

    def column(self, name: str) -> np.ndarray:
        return self.summary[name]

    def has(self, name: str) -> bool:
        return name in (self.summary.dtype.names or ())

    def curves(self, case_id: str) -> dict:
        """The load path of one case: {column name: array} from /cases/<id>/curves."""
        with h5py.File(self.path, "r") as f:
            path = f"cases/{case_id}/curves"
            if path not in f:
                return {}
            return {k: f[path][k][...] for k in f[path]}

    def text_column(self, name: str) -> list[str]:
        return [_text(v) for v in self.summary[name]]

    def done(self) -> np.ndarray:
        """Boolean mask of the cases that finished."""
        return np.array([s == "done" for s in self.text_column("status")], dtype=bool)


def provenance(f: h5py.File) -> dict:
    """A results file's attributes: text as str, numbers as Python scalars."""
    return {k: (_text(v) if isinstance(v, (bytes, str)) else v.item() if hasattr(v, "item") else v)
            for k, v in f.attrs.items()}


def load(path: str) -> Results:
    with h5py.File(path, "r") as f:
        prov = provenance(f)
        summary = f["summary"][:]
        units = json.loads(_text(f["summary"].attrs.get("units", "{}")))
    swept = json.loads(prov.get("swept_columns", "[]") or "[]")
    return Results(path=path, provenance=prov, summary=summary, units=units, swept_columns=swept)
