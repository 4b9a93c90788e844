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


def _size_ticks(ax, values: np.ndarray) -> None:
    """A log axis of specimen sizes ticked at the sizes themselves (a few decades of W carry one or no
    default log tick), labelled in plain numbers."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    ax.set_xscale("log")
    ticks = sorted(set(np.round(values[np.isfinite(values)], 6)))
    if ticks:
        ax.xaxis.set_major_locator(FixedLocator(ticks))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_xlim(ticks[0] / 1.25, ticks[-1] * 1.25)


def _cv(values: np.ndarray) -> float:
    return float(np.std(values, ddof=1) / np.mean(values)) if values.size > 1 else float("nan")


def toughness_facets_figure(res: Results, column: str = "G_init"):
    """Initiation toughness (G_init in J/m^2, or K_init in MPa m^0.5) of every finished case against a/W
    (top row) and specimen size W (bottom row), one column per specimen type, one colour per brick
    orientation (offset a little so coinciding cases stay visible), the coefficient of variation over
    each type in its title and over all cases in the figure's. A property would give one flat band."""
    from matplotlib.lines import Line2D

    if not res.has(column):
        return None
    ok = res.done() & np.isfinite(res.column(column))
    if not ok.any():
        return None
    scale, ylabel = (1e-6, "K$_{init}$ [MPa m$^{1/2}$]") if column == "K_init" else (1.0, "G$_{init}$ [J/m$^2$]")
    y = res.column(column)[ok] * scale
    n = int(ok.sum())
    types = np.array(res.text_column("specimen_type"))[ok] if res.has("specimen_type") else np.array(["?"] * n)
    orient = np.round(res.column("orientation")[ok], 6) if res.has("orientation") else np.zeros(n)
    aw = res.column("a_over_w")[ok] if res.has("a_over_w") else np.full(n, np.nan)
    size = res.column("width")[ok] * 1e6 if res.has("width") else np.full(n, np.nan)
    levels, colors = _orientation_colors(orient)
    kinds = sorted(set(types))
    fig, axes = plt.subplots(2, len(kinds) + 1, figsize=(2.7 * len(kinds) + 1.7, 5.8), sharey=True, squeeze=False,
                             gridspec_kw={"width_ratios": [1] * len(kinds) + [0.45]}, constrained_layout=True)
    for j, kind in enumerate(kinds):
        mine = types == kind
        for k, o in enumerate(levels):
            sel = mine & (orient == o)
            shift = (k - 0.5 * (len(levels) - 1)) * 0.006
            style = dict(marker=_TYPE_MARKERS.get(kind, "o"), s=30, color=colors[o], edgecolors="k", linewidths=0.3)
            axes[0][j].scatter(aw[sel] + shift, y[sel], **style)
            axes[1][j].scatter(size[sel] * (1 + 0.6 * shift), y[sel], **style)
        axes[0][j].set_title(f"{kind}: n = {int(mine.sum())}, CV {100 * _cv(y[mine]):.0f} %", fontsize=10)
        axes[0][j].set_xlabel("crack length a/W [1]")
        axes[1][j].set_xlabel("specimen size W [µm]")
        _size_ticks(axes[1][j], size[mine])
        for ax in (axes[0][j], axes[1][j]):
            ax.grid(True, alpha=0.3)
    for row in axes:
        row[0].set_ylabel(ylabel)
        row[-1].axis("off")
    handles = [Line2D([], [], marker="o", ls="", color=colors[o], markeredgecolor="k", label=f"{o:g}°")
               for o in levels]  # the summary's orientation is in degrees
    axes[0][-1].legend(handles=handles, title="orientation", loc="upper left", frameon=False, fontsize=9)
    name = "K_init" if column == "K_init" else "G_init"
    fig.suptitle(f"{res.provenance.get('campaign', '')}: {name} of {n} cases, CV {100 * _cv(y):.0f} % over all")
    return fig


def toughness_geometry_figure(res: Results):
    """The initiation toughness G_init against crack length and size, faceted by specimen type."""
    return toughness_facets_figure(res, "G_init")


def toughness_k_figure(res: Results):
    """The initiation toughness K_init (MPa m^0.5) against crack length and size, faceted by specimen type."""
    return toughness_facets_figure(res, "K_init")


def toughness_spread_figure(res: Results, column: str = "G_init"):
    """The spread of G_init: a box (quartiles, whiskers to 1.5 IQR) per specimen type and per brick
    orientation, every case on it as a point, the CV of each group under its label."""
    if not res.has(column):
        return None
    ok = res.done() & np.isfinite(res.column(column))
    if int(ok.sum()) < 2:
        return None
    y = res.column(column)[ok]
    n = int(ok.sum())
    groups = []
    if res.has("specimen_type"):
        groups.append(("specimen type", np.array(res.text_column("specimen_type"))[ok], str))
    if res.has("orientation"):
        groups.append(("brick orientation", np.round(res.column("orientation")[ok], 3), lambda v: f"{v:g}°"))
    if not groups:
        return None
    fig, axes = plt.subplots(1, len(groups), figsize=(5.2 * len(groups), 4.2), sharey=True, squeeze=False,
                             constrained_layout=True)
    rng = np.random.default_rng(0)
    for ax, (title, key, text) in zip(axes[0], groups):
        labels = sorted(set(key))
        data = [y[key == v] for v in labels]
        ax.boxplot(data, widths=0.5, showfliers=False)
        for i, d in enumerate(data, start=1):
            ax.scatter(i + 0.08 * rng.standard_normal(d.size), d, s=10, color="C0", alpha=0.6, zorder=3)
        ax.set_xticks(range(1, len(labels) + 1),
                      [f"{text(v)}\nCV {100 * _cv(d):.0f} %" for v, d in zip(labels, data)])
        ax.set_xlabel(title)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0][0].set_ylabel("G$_{init}$ [J/m$^2$]")
    fig.suptitle(f"Spread of G_init over {n} cases (CV {100 * _cv(y):.0f} %): by specimen and by orientation")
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
