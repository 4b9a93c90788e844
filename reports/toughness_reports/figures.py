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
    a = res.column("a_over_w")[ok]
    for i, cid in enumerate(ids):
        c = res.curves(cid)
        if "reaction" not in c:
            continue
        ax.plot(c["load_point_displacement"] * 1e9, c["reaction"], color=colors[i], lw=1.0,
                label=f"a/W = {a[i]:.3g}" if param is None else None)
        if np.isfinite(p_init[i]):
            ax.plot(d_init[i] * 1e9, p_init[i], "o", color=colors[i], ms=5, mec="k", mew=0.6)
    if param is not None:
        for level in levels:
            ax.plot([], [], color=colors[int(np.argmax(np.isclose(res.column(param)[ok], level)))],
                    label=f"{label_of(param)} = {value_text(param, level)}")
    ax.plot([], [], "o", color="w", mec="k", label="initiation (first interface failure)")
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
           ("G_beam", "^", "beam theory (E1 of the architecture)"), ("G_anisotropic", "x", "anisotropic solid"))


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
            filled = marker in ("o", "^", "x")
            ax.scatter(a[sel], g[sel], marker=marker, s=40 if filled else 70,
                       c=[cmap(k % 10)] if filled else "none", edgecolors=[cmap(k % 10)],
                       label=f"{name}: {label}")
    ax.set_xlabel("crack length a [µm]")
    ax.set_ylabel("energy release rate G [J/m$^2$]")
    ax.set_yscale("log")
    ax.set_title(f"{res.provenance.get('campaign', '')}: G by route, {int(ok.sum())} cases")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="best")
    return fig
