"""Figures. Each function returns a matplotlib Figure and draws every finished case."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .data import Results  # noqa: E402

CRACK_COLUMNS = ("specimen.a_over_w", "specimen.crack_length")

_LABELS = {
    "material.overlap": "overlap s",
    "specimen.height": "height H",
    "specimen.width": "width W",
    "material.mortar.youngs_modulus": "mortar E [Pa]",
    "material.mortar.bed_thickness": "bed joint h",
    "loading.opening": "opening",
}


def write_index(outdir: str, page: str, written: list) -> list:
    """Writes the report's index.html into outdir, adds it to written, and returns written."""
    import os
    index = os.path.join(outdir, "index.html")
    with open(index, "w", encoding="utf-8") as fh:
        fh.write(page)
    written.append(index)
    return written


def save_section(fig, outdir: str, stem: str, title: str, written: list) -> str:
    """Writes fig as stem.png and stem.pdf into outdir, closes it, and returns its HTML section."""
    import html
    import os

    for ext in ("png", "pdf"):
        path = os.path.join(outdir, f"{stem}.{ext}")
        fig.savefig(path, dpi=150)
        written.append(path)
    plt.close(fig)
    return (f'<h2>{html.escape(title)}</h2>\n<p><a href="{stem}.pdf"><img src="{stem}.png" '
            f'alt="{html.escape(title)}" style="max-width:100%"></a></p>')


def color_parameter(res: Results) -> str | None:
    """The second swept parameter: the first swept column that is not the crack length."""
    for c in res.swept_columns:
        if c not in CRACK_COLUMNS:
            return c
    return None


_LENGTH_SUFFIXES = ("width", "height", "thickness", "crack_length", "opening", "length")


def label_of(column: str) -> str:
    return _LABELS.get(column, column)


def value_text(column: str, value: float) -> str:
    """A swept value for a legend: lengths in micrometres, the rest in SI."""
    if column.endswith(_LENGTH_SUFFIXES):
        return f"{value * 1e6:.4g} µm"
    return f"{value:.4g}"


def _colors(values: np.ndarray):
    levels = sorted(set(np.round(values, 15)))
    cmap = plt.get_cmap("viridis", max(len(levels), 2))
    index = {v: i for i, v in enumerate(levels)}
    return levels, [cmap(index[v]) for v in np.round(values, 15)], cmap


def energy_release_rate_figure(res: Results):
    """G versus a/W, both routes, every finished case on one plot, colored by the second parameter."""
    ok = res.done()
    x = res.column("a_over_w")[ok]
    g_energy = res.column("G_energy")[ok]
    g_compliance = res.column("G_compliance")[ok]
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    param = color_parameter(res)
    if param is not None:
        values = res.column(param)[ok]
        levels, colors, cmap = _colors(values)
    else:
        levels, colors = [None], ["C0"] * len(x)
    ax.scatter(x, g_energy, c=colors, marker="o", s=36, label="crack-extension energy", zorder=3)
    ax.scatter(x, g_compliance, facecolors="none", edgecolors=colors, marker="s", s=70,
               label="compliance", zorder=2)
    if param is not None:
        for level in levels:
            sel = np.isclose(values, level, rtol=1e-12, atol=0)
            order = np.argsort(x[sel])
            ax.plot(x[sel][order], g_energy[sel][order], color=colors[int(np.argmax(sel))], lw=0.8,
                    alpha=0.6, label=f"{label_of(param)} = {value_text(param, level)}")
    ax.set_xlabel("crack length a/W")
    ax.set_ylabel("energy release rate G [J/m$^2$]")
    n_failed = int((~ok).sum())
    title = f"{res.provenance.get('campaign', '')}: {int(ok.sum())} cases"
    if n_failed:
        title += f" ({n_failed} failed, not shown)"
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_ylim(bottom=0)
    return fig


def compliance_figure(res: Results):
    """Load-point compliance versus a/W, every finished case."""
    ok = res.done()
    x = res.column("a_over_w")[ok]
    c = res.column("compliance")[ok]
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    param = color_parameter(res)
    colors = _colors(res.column(param)[ok])[1] if param else ["C0"] * len(x)
    ax.scatter(x, c, c=colors, s=30)
    ax.set_xlabel("crack length a/W")
    ax.set_ylabel("compliance C = Δ/P [m/N]")
    ax.set_title("load-point compliance" + (f", colored by {label_of(param)}" if param else ""))
    ax.grid(True, alpha=0.3)
    return fig


def _case_colors(res: Results, ok: np.ndarray):
    param = color_parameter(res)
    if param is None:
        return None, None, [f"C{i % 10}" for i in range(int(ok.sum()))]
    values = res.column(param)[ok]
    levels, colors, _ = _colors(values)
    return param, levels, colors


def load_displacement_figure(res: Results):
    """Load versus load-point displacement of every finished ramp case, with its initiation point."""
    ok = res.done()
    ids = [i for i, k in zip(res.text_column("id"), ok) if k]
    param, levels, colors = _case_colors(res, ok)
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    p_init = res.column("P_init")[ok] if res.has("P_init") else np.full(len(ids), np.nan)
    d_init = res.column("displacement_init")[ok] if res.has("displacement_init") else np.full(len(ids), np.nan)
    a = res.column("a_over_w")[ok] if res.has("a_over_w") else np.full(len(ids), np.nan)
    for i, cid in enumerate(ids):
        c = res.curves(cid)
        if "reaction" not in c:
            continue
        d, P = c["load_point_displacement"], c["reaction"]
        if len(d) == 2 and np.isfinite(p_init[i]):
            # a linear solve: the elastic line up to the elastic-brittle onset
            d, P = np.array([0.0, d_init[i]]), np.array([0.0, p_init[i]])
        ax.plot(d * 1e9, P, color=colors[i], lw=1.0, label=f"a/W = {a[i]:.3g}" if param is None else None)
        if np.isfinite(p_init[i]):
            ax.plot(d_init[i] * 1e9, p_init[i], "o", color=colors[i], ms=5, mec="k", mew=0.6)
    if param is not None:
        for level in levels:
            ax.plot([], [], color=colors[int(np.argmax(np.isclose(res.column(param)[ok], level)))],
                    label=f"{label_of(param)} = {value_text(param, level)}")
    ax.plot([], [], "o", color="w", mec="k", label="initiation (first interface failure)")
    finite = p_init[np.isfinite(p_init) & (p_init > 0)]
    if finite.size > 1 and finite.max() > 100 * finite.min():
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel("load-point displacement [nm]")
    ax.set_ylabel("load P [N]")
    ax.set_title(f"{res.provenance.get('campaign', '')}: load-displacement, {len(ids)} cases")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return fig


def initiation_load_figure(res: Results):
    """Initiation and peak load versus a/W, every finished ramp case on one plot."""
    ok = res.done()
    x = res.column("a_over_w")[ok]
    param, levels, colors = _case_colors(res, ok)
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    if res.has("P_init"):
        ax.scatter(x, res.column("P_init")[ok], c=colors, marker="o", s=36, label="initiation load P_init", zorder=3)
    ax.scatter(x, res.column("peak_load")[ok], facecolors="none", edgecolors=colors, marker="^", s=60,
               label="peak load", zorder=2)
    ax.set_xlabel("crack length a/W")
    ax.set_ylabel("load [N]")
    ax.set_title("initiation and peak load" + (f", colored by {label_of(param)}" if param else ""))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_ylim(bottom=0)
    return fig


_ROUTES = (("G_energy", "o", "crack-extension energy"), ("G_compliance", "s", "compliance"),
           ("G_compliance_fit", "D", "compliance fit (4 crack lengths)"),
           ("G_beam", "^", "beam theory with root rotation (moduli of the architecture)"),
           ("G_anisotropic", "x", "anisotropic solid"))


def g_routes_figure(res: Results):
    """G versus crack length by every route the results hold, every finished case, one color per specimen."""
    ok = res.done()
    a = res.column("crack_length_G")[ok] * 1e6
    specimens = np.array(res.text_column("specimen"))[ok]
    names = sorted(set(specimens))
    cmap = plt.get_cmap("tab10")
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    for col, marker, label in _ROUTES:
        if not res.has(col):
            continue
        g = res.column(col)[ok]
        for k, name in enumerate(names):
            sel = (specimens == name) & np.isfinite(g)
            if not sel.any():
                continue
            filled = marker in ("o", "^", "x")  # "x" takes its color as the face color
            # an unfilled marker ("x") has no edge: give it only the face color
            edge = {} if marker == "x" else {"edgecolors": [cmap(k % 10)]}
            ax.scatter(a[sel], g[sel], marker=marker, s=40 if filled else 70,
                       c=[cmap(k % 10)] if filled else "none", label=f"{name}: {label}", **edge)
    ax.set_xlabel("crack length a [µm]")
    ax.set_ylabel("energy release rate G [J/m$^2$]")
    ax.set_yscale("log")
    ax.set_title(f"{res.provenance.get('campaign', '')}: G by route, {int(ok.sum())} cases")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="best")
    return fig


_TYPE_MARKERS = {"sent": "o", "senb": "s", "sen4pb": "P", "ct": "^", "dct": "h", "centre_crack": "D", "kfield": "*", "dcb": "v"}


def _orientation_colors(orientation: np.ndarray):
    levels = sorted(set(np.round(orientation, 6)))
    cmap = plt.get_cmap("plasma", max(len(levels) + 1, 3))
    return levels, {v: cmap(i) for i, v in enumerate(levels)}


def toughness_geometry_figure(res: Results):
    """Initiation toughness G_init versus a/W and versus specimen size, every finished case on both plots:
    one marker per specimen type, one color per brick orientation. A property would give one band."""
    ok = res.done() & np.isfinite(res.column("G_init"))
    g = res.column("G_init")[ok]
    types = np.array(res.text_column("specimen_type"))[ok] if res.has("specimen_type") else np.array(["?"] * int(ok.sum()))
    orient = res.column("orientation")[ok] if res.has("orientation") else np.zeros(int(ok.sum()))
    aw = res.column("a_over_w")[ok] if res.has("a_over_w") else np.full(int(ok.sum()), np.nan)
    size = res.column("width")[ok] * 1e6 if res.has("width") else np.full(int(ok.sum()), np.nan)
    levels, colors = _orientation_colors(orient)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True, sharey=True)
    rng = np.random.default_rng(0)  # a small horizontal jitter separates coinciding markers (sizes)
    for ax, x, xlabel, log in ((axes[0], aw, "crack length a/W", False),
                               (axes[1], size, "specimen size W [µm]", True)):
        jitter = (1 + 0.03 * rng.standard_normal(x.size)) if log else (x * 0 + 0.006 * rng.standard_normal(x.size))
        xx = x * jitter if log else x + jitter
        for t in sorted(set(types)):
            for o in levels:
                sel = (types == t) & np.isclose(np.round(orient, 6), o) & np.isfinite(x)
                if sel.any():
                    ax.scatter(xx[sel], g[sel], marker=_TYPE_MARKERS.get(t, "o"), s=34, color=colors[o],
                               edgecolors="k", linewidths=0.3, alpha=0.85)
        ax.set_xlabel(xlabel)
        if log:
            ax.set_xscale("log")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("initiation toughness G$_{init}$ [J/m$^2$]")
    for t in sorted(set(types)):
        axes[1].scatter([], [], marker=_TYPE_MARKERS.get(t, "o"), color="0.6", edgecolors="k", label=t)
    for o in levels:
        axes[1].scatter([], [], marker="o", color=colors[o], label=f"orientation {o:g}°")
    axes[1].legend(fontsize=8, loc="best", ncol=2)
    cv = np.std(g) / np.mean(g) if g.size else np.nan
    fig.suptitle(f"{res.provenance.get('campaign', '')}: G_init of {g.size} cases (CV {100 * cv:.0f} %)")
    return fig


def _segments(fields: dict, value: str):
    x0, y0, x1, y1 = (fields[k] for k in ("interface_x0", "interface_y0", "interface_x1", "interface_y1"))
    seg = np.stack([np.stack([x0, y0], axis=1), np.stack([x1, y1], axis=1)], axis=1) * 1e6
    return seg, fields[value]


def energy_map_figure(res: Results, field: str | None = None, per_row: int = 5):
    """The energy per interface at initiation near the crack tip (the seed's energy distribution), for one
    case per (specimen type, orientation) at the middle crack length and the smallest size."""
    import h5py
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LogNorm

    ok = res.done()
    ids = np.array(res.text_column("id"))
    types = np.array(res.text_column("specimen_type")) if res.has("specimen_type") else np.array(["?"] * len(ids))
    orient = np.round(res.column("orientation"), 6) if res.has("orientation") else np.zeros(len(ids))
    aw = res.column("a_over_w") if res.has("a_over_w") else np.zeros(len(ids))
    size = res.column("width") if res.has("width") else np.zeros(len(ids))
    picks = []
    for o in sorted(set(orient[ok])):
        for t in sorted(set(types[ok])):
            sel = np.where(ok & (types == t) & (orient == o))[0]
            if sel.size == 0:
                continue
            sel = sel[size[sel] == size[sel].min()]
            mid = np.nanmedian(aw[sel]) if np.isfinite(aw[sel]).any() else 0.0
            picks.append(sel[np.argmin(np.abs(np.nan_to_num(aw[sel]) - mid))])
    picks = picks[: 4 * per_row]
    with h5py.File(res.path, "r") as f:
        maps = []
        for i in picks:
            grp = f.get(f"cases/{ids[i]}/fields")
            if grp is None:
                continue
            # the linear route's energy at the elastic-brittle onset, a ramp's stored energy when it stopped,
            # or a peridynamic grid's energy per point at the onset
            name = field or next((k for k in ("interface_energy_init", "interface_energy", "point_energy_init")
                                  if k in grp), None)
            if name is None or name not in grp:
                continue
            keys = ("point_x", "point_y") if name.startswith("point_") else ("interface_x0", "interface_y0",
                                                                              "interface_x1", "interface_y1")
            data = {k: grp[k][...] for k in keys}
            data["value"] = grp[name][...]
            maps.append((i, data))
    if not maps:
        return None
    rows = (len(maps) + per_row - 1) // per_row
    fig, axes = plt.subplots(rows, per_row, figsize=(3.2 * per_row, 3.0 * rows), constrained_layout=True, squeeze=False)
    vals = np.concatenate([m["value"][m["value"] > 0] for _, m in maps])
    norm = LogNorm(vmin=max(vals.max() * 1e-4, vals.min()), vmax=vals.max()) if vals.size else None
    for ax in axes.flat:
        ax.set_axis_off()
    for ax, (i, m) in zip(axes.flat, maps):
        v = m["value"]
        keep = v > 0
        if "point_x" in m:
            lc = ax.scatter(m["point_x"][keep] * 1e6, m["point_y"][keep] * 1e6, c=v[keep], cmap="inferno", norm=norm,
                            s=4, marker="s", linewidths=0)
        else:
            seg, _ = _segments(m, "value")
            lc = LineCollection(seg[keep], array=v[keep], cmap="inferno", norm=norm, linewidths=1.2)
            ax.add_collection(lc)
            ax.autoscale()
        ax.set_aspect("equal")
        ax.set_axis_on()
        ax.tick_params(labelsize=6)
        if res.has("crack_tip_x"):
            ax.plot(res.column("crack_tip_x")[i] * 1e6, res.column("crack_tip_y")[i] * 1e6, "c+", ms=8)
        ax.set_title(f"{types[i]} {orient[i]:g}°, a/W {aw[i]:.2f}", fontsize=8)
    fig.colorbar(lc, ax=axes, shrink=0.8, label="energy per interface (or grid point) at initiation [J]")
    fig.suptitle("energy per mortar interface (or peridynamic point) at initiation near the crack tip (+), x, y in µm")
    return fig
