"""Maps of stored fields near the crack tip: energy per interface at initiation and interface damage, for one
representative case per (specimen type, orientation), laid out on a grid that fits any number of cases."""

from __future__ import annotations

import h5py
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import LogNorm, Normalize

from . import style
from .data import Results
from .figures import CRACK_COLUMNS, campaign_title, value_text

# (field names in order of preference, what it is, colour bar label, log scale, colour map)
MAPS = {
    "energy": (("interface_energy_init", "point_energy_init"), "energy per interface (or grid point)",
               "energy [J]", True, "inferno"),
    "dissipation": (("interface_dissipated",), "energy dissipated per interface", "dissipated [J]", True,
                    "viridis"),
    "damage": (("interface_damage", "point_damage"), "interface damage", "damage [1]", False, "magma_r"),
}
DAMAGE_SHOWN = 1e-3  # interfaces less damaged than this are drawn as the undamaged lattice


def representative_cases(res: Results, fit: int) -> list:
    """Every finished case where at most fit are; else one per (orientation, specimen type): the smallest
    size, the middle crack length."""
    ok = res.done()
    n = len(ok)
    if ok.sum() <= fit:
        return [int(i) for i in np.where(ok)[0]]
    types = np.array(res.text_column("specimen_type")) if res.has("specimen_type") else np.array(["?"] * n)
    orient = np.round(res.column("orientation"), 6) if res.has("orientation") else np.zeros(n)
    aw = np.nan_to_num(res.column("a_over_w")) if res.has("a_over_w") else np.zeros(n)
    size = res.column("width") if res.has("width") else np.zeros(n)
    picks = []
    for o in sorted(set(orient[ok].tolist())):
        for t in sorted(set(types[ok].tolist())):
            sel = np.where(ok & (types == t) & (orient == o))[0]
            if sel.size:
                sel = sel[size[sel] == size[sel].min()]
                picks.append(int(sel[np.argmin(np.abs(aw[sel] - np.median(aw[sel])))]))
    return picks


def read_map(f: h5py.File, case_id: str, names) -> dict | None:
    """The first of names stored for the case, with its geometry: interface end points or grid points."""
    grp = f.get(f"cases/{case_id}/fields")
    name = next((k for k in names if grp is not None and k in grp), None)
    if name is None:
        return None
    keys = ("point_x", "point_y") if name.startswith("point_") else ("interface_x0", "interface_y0",
                                                                      "interface_x1", "interface_y1")
    if not all(k in grp for k in keys):
        return None
    data = {k: grp[k][...] for k in keys}
    data["value"], data["name"] = grp[name][...], name
    return data


def panel_title(res: Results, i: int, kind: str, orientation: float, aw: float) -> str:
    """The type and orientation of case i over its crack length and every other swept value."""
    parts = ([f"a/W {aw:.2f}"] if np.isfinite(aw) else [])
    parts += [value_text(c, res.column(c)[i]) for c in res.swept_columns
              if c not in CRACK_COLUMNS and not c.endswith("orientation") and res.has(c)]
    return f"{kind} {orientation:g}°" + ("\n" + ", ".join(parts) if parts else "")


def _aspect(m: dict) -> float:
    """Height over width of the map's extent."""
    xs = [m[k] for k in ("point_x", "interface_x0", "interface_x1") if k in m]
    ys = [m[k] for k in ("point_y", "interface_y0", "interface_y1") if k in m]
    w, h = np.ptp(np.concatenate(xs)), np.ptp(np.concatenate(ys))
    return h / w if w > 0 else 1.0


def _draw(ax, m: dict, norm, cmap: str, log: bool):
    v = m["value"]
    keep = v > 0 if log else np.isfinite(v)
    if "point_x" in m:
        return ax.scatter(m["point_x"][keep] * 1e6, m["point_y"][keep] * 1e6, c=v[keep], cmap=cmap, norm=norm, s=3,
                          marker="s", linewidths=0)
    ends = [np.stack([m[f"interface_x{k}"], m[f"interface_y{k}"]], axis=1) for k in "01"]
    seg = np.stack(ends, axis=1) * 1e6
    if not log:
        keep = v >= DAMAGE_SHOWN
    # the whole lattice: the interfaces not coloured light grey beneath the others
    ax.add_collection(LineCollection(seg[~keep], colors="0.85", linewidths=0.5))
    lc = LineCollection(seg[keep], array=v[keep], cmap=cmap, norm=norm, linewidths=1.0)
    ax.add_collection(lc)
    ax.update_datalim(seg.reshape(-1, 2))
    ax.autoscale_view()
    return lc


def field_map_figure(res: Results, kind: str = "energy"):
    """The map of one field (MAPS) for the representative cases; None where no case stores it."""
    names, what, label, log, cmap = MAPS[kind]
    ids = np.array(res.text_column("id"))
    types = np.array(res.text_column("specimen_type")) if res.has("specimen_type") else np.array(["?"] * len(ids))
    orient = np.round(res.column("orientation"), 6) if res.has("orientation") else np.zeros(len(ids))
    aw = res.column("a_over_w") if res.has("a_over_w") else np.full(len(ids), np.nan)
    maps = []
    with h5py.File(res.path, "r") as f:
        fit = style.max_panels(legend=False)
        for i in representative_cases(res, fit)[: 2 * fit]:  # a grid of many compresses
            m = read_map(f, ids[i], names)
            if m is not None and (np.any(m["value"] > 0)):
                maps.append((i, m))
    if not maps:
        return None
    vals = np.concatenate([m["value"][m["value"] > 0] for _, m in maps])
    norm = LogNorm(vmin=max(vals.max() * 1e-4, vals.min()), vmax=vals.max()) if log else Normalize(0.0, 1.0)
    fig, items, _ = style.grid(len(maps), legend=False, aspect=float(np.clip(np.median([_aspect(m) for _, m in maps]),
                                                                             0.35, 1.4)))
    for (ax,), (i, m) in zip(items, maps):
        mappable = _draw(ax, m, norm, cmap, log)
        ax.set_aspect("equal", adjustable="box")
        if res.has("crack_tip_x") and np.isfinite(res.column("crack_tip_x")[i]):
            ax.plot(res.column("crack_tip_x")[i] * 1e6, res.column("crack_tip_y")[i] * 1e6, "c+", ms=8, mew=1.5)
        ax.set_title(panel_title(res, i, types[i], orient[i], aw[i]),
                     fontsize=0.9 * style.current().rc["axes.titlesize"])
        ax.set_xlabel("x [µm]")
        ax.set_ylabel("y [µm]")
    fig.colorbar(mappable, ax=[axes[0] for axes in items], shrink=0.9, aspect=30, label=label)
    when = "at initiation" if maps[0][1]["name"].endswith("_init") else "at the end of the load history"
    fig.suptitle(campaign_title(res, f"{what} {when}, crack tip +"))
    return fig


def energy_map_figure(res: Results):
    return field_map_figure(res, "energy")


def dissipation_map_figure(res: Results):
    return field_map_figure(res, "dissipation")


def damage_map_figure(res: Results):
    return field_map_figure(res, "damage")
