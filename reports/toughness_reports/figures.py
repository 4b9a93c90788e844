"""Figures of a campaign's initiation toughness, and the helpers every figure module shares. Each figure
function returns a matplotlib Figure (or None where the results hold nothing for it) drawn in the
current style (style.py) and draws every finished case."""

from __future__ import annotations

import html
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import style  # noqa: E402
from .data import Results  # noqa: E402

CRACK_COLUMNS = ("specimen.a_over_w", "specimen.crack_length")

_LABELS = {
    "material.overlap": "overlap s",
    "specimen.height": "height H",
    "specimen.width": "width W",
    "specimen.orientation": "orientation",
    "material.mortar.youngs_modulus": "mortar E",
    "material.mortar.bed_thickness": "bed joint h",
    "material.mortar.law.strength": "mortar strength",
    "material.mortar.law.work_of_fracture": "work of fracture",
    "loading.opening": "opening",
}

_LENGTH_SUFFIXES = ("width", "height", "thickness", "crack_length", "opening", "length", "span", "spacing")
_PRESSURE_SUFFIXES = ("strength", "youngs_modulus", "shear_modulus", "yield_stress", "stress")


def write_index(outdir: str, page: str, written: list) -> list:
    """Writes the report's index.html into outdir, adds it to written, and returns written."""
    index = os.path.join(outdir, "index.html")
    with open(index, "w", encoding="utf-8") as fh:
        fh.write(page)
    written.append(index)
    return written


def save_section(fig, outdir: str, stem: str, title: str, written: list) -> str:
    """Writes fig as stem.png and stem.pdf into outdir, closes it, and returns its HTML section."""
    for ext in ("png", "pdf"):
        path = os.path.join(outdir, f"{stem}.{ext}")
        fig.savefig(path, dpi=150)
        written.append(path)
    plt.close(fig)
    return (f'<h2>{html.escape(title)}</h2>\n<p><a href="{stem}.pdf"><img src="{stem}.png" '
            f'alt="{html.escape(title)}" style="max-width:100%"></a></p>')


def color_parameter(res: Results) -> str | None:
    """The second swept parameter: the first swept column that is not the crack length. Where it belongs
    to one material's parameters only (material.sph.grid_spacing beside material.peridynamics.grid_spacing)
    and the results carry the quantity for every case (grid_spacing), that column instead."""
    for c in res.swept_columns:
        if c in CRACK_COLUMNS:
            continue
        leaf = c.rsplit(".", 1)[-1]
        done = res.done()
        if (np.isnan(res.column(c)[done]).any() and leaf != c and res.has(leaf)
                and not np.isnan(res.column(leaf)[done]).any()):
            return leaf
        return c
    return None


def label_of(column: str) -> str:
    return _LABELS.get(column, column.rsplit(".", 1)[-1].replace("_", " "))


def value_text(column: str, value: float) -> str:
    """A swept value as a reader writes it: lengths in µm, stresses in MPa, angles in degrees."""
    if column.endswith("orientation") or column.endswith("phase_angle"):
        return f"{np.degrees(value):.4g}°"
    if column.endswith(_LENGTH_SUFFIXES):
        return f"{value * 1e6:.4g} µm"
    if column.endswith(_PRESSURE_SUFFIXES):
        return f"{value * 1e-9:.4g} GPa" if abs(value) >= 1e10 else f"{value * 1e-6:.4g} MPa"
    if column.endswith("work_of_fracture"):
        return f"{value:.4g} J/m²"
    return f"{value:.4g}"


def levels_and_colors(values: np.ndarray, cmap: str = "viridis"):
    """The distinct values (rounded to 12 digits) in ascending order, and a colour for each."""
    levels = sorted(set(np.round(values, 12).tolist()))
    m = plt.get_cmap(cmap, max(len(levels) + (cmap == "plasma"), 2))
    return levels, {v: m(i) for i, v in enumerate(levels)}


def case_colors(res: Results, ok: np.ndarray):
    """A colour per finished case by the colour parameter (or one per case), the legend handles of the
    levels, and the legend's title."""
    from matplotlib.lines import Line2D

    param = color_parameter(res)
    n = int(ok.sum())
    if param is None:
        return [f"C{i % 10}" for i in range(n)], [], None
    values = np.round(res.column(param)[ok], 12)
    missing = np.isnan(values)  # cases the parameter does not apply to: grey
    levels, colors = levels_and_colors(values[~missing])
    handles = [Line2D([], [], color=colors[v], marker="o", ls="-", label=value_text(param, v)) for v in levels]
    if missing.any():
        handles.append(Line2D([], [], color="0.6", marker="o", ls="-", label="not set"))
    return ["0.6" if np.isnan(v) else colors[v] for v in values.tolist()], handles, label_of(param)


def specimen_types(res: Results, ok: np.ndarray) -> np.ndarray:
    n = int(ok.sum())
    return np.array(res.text_column("specimen_type"))[ok] if res.has("specimen_type") else np.array(["?"] * n)


def campaign_title(res: Results, text: str) -> str:
    name = res.provenance.get("campaign", "")
    return f"{name}: {text}" if name else text


def crack_ticks(ax, x: np.ndarray) -> None:
    """At most four plain crack-length ticks without an offset; one tick at the mean where the crack lengths
    differ by under 1 % (a K-field's crack length is fixed: its measured a/W varies in the fifth digit)."""
    from matplotlib.ticker import MaxNLocator

    x = x[np.isfinite(x)]
    if x.size and np.ptp(x) < 0.01 * abs(np.mean(x)):
        mean = float(np.mean(x))
        ax.set_xticks([mean], [f"{mean:.3g}"])
        ax.set_xlim(mean * 0.9, mean * 1.1)
        return
    ax.xaxis.set_major_locator(MaxNLocator(nbins=4))
    ax.ticklabel_format(axis="x", style="plain", useOffset=False)


_TYPE_MARKERS = {"sent": "o", "senb": "s", "sen4pb": "P", "ct": "^", "dct": "h", "centre_crack": "D", "kfield": "*",
                 "dcb": "v"}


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
    (upper panel) and specimen size W (lower panel), one pair of panels per specimen type, one colour per
    brick orientation (offset a little so coinciding cases stay visible), the coefficient of variation
    over each type in its title and over all cases in the figure's. A property would give one flat band."""
    from matplotlib.lines import Line2D

    if not res.has(column):
        return None
    ok = res.done() & np.isfinite(res.column(column))
    if not ok.any():
        return None
    scale, ylabel = (1e-6, "K$_{init}$ [MPa m$^{1/2}$]") if column == "K_init" else (1.0, "G$_{init}$ [J/m$^2$]")
    y = res.column(column)[ok] * scale
    n = int(ok.sum())
    types = specimen_types(res, ok)
    orient = np.round(res.column("orientation")[ok], 6) if res.has("orientation") else np.zeros(n)
    aw = res.column("a_over_w")[ok] if res.has("a_over_w") else np.full(n, np.nan)
    size = res.column("width")[ok] * 1e6 if res.has("width") else np.full(n, np.nan)
    levels, colors = _orientation_colors(orient)
    kinds = sorted(set(types))  # every type: a figure of many wraps onto more rows
    fig, items, legend_ax = style.grid(len(kinds), rows_per_item=2, sharey=True)
    for (top, bottom), kind in zip(items, kinds):
        mine = types == kind
        for k, o in enumerate(levels):
            sel = mine & (orient == o)
            shift = (k - 0.5 * (len(levels) - 1)) * 0.006
            mark = dict(marker=_TYPE_MARKERS.get(kind, "o"), s=style.marker_area(), color=colors[o], edgecolors="k",
                        linewidths=0.3)
            top.scatter(aw[sel] + shift, y[sel], **mark)
            bottom.scatter(size[sel] * (1 + 0.6 * shift), y[sel], **mark)
        top.set_title(f"{kind}: n = {int(mine.sum())}, CV {100 * _cv(y[mine]):.0f} %")
        top.set_xlabel("crack length a/W [1]")
        crack_ticks(top, aw[mine])
        bottom.set_xlabel("specimen size W [µm]")
        _size_ticks(bottom, size[mine])
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
            ax.set_ylabel(ylabel)
    handles = [Line2D([], [], marker="o", ls="", color=colors[o], markeredgecolor="k", label=f"{o:g}°")
               for o in levels]  # the summary's orientation is in degrees
    style.legend_in(legend_ax, handles, "orientation")
    name = "K_init" if column == "K_init" else "G_init"
    fig.suptitle(campaign_title(res, f"{name} of {n} cases, CV {100 * _cv(y):.0f} % over all"))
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
        groups.append(("specimen type", specimen_types(res, ok), str))
    if res.has("orientation"):
        groups.append(("brick orientation", np.round(res.column("orientation")[ok], 3), lambda v: f"{v:g}°"))
    if not groups:
        return None
    s = style.current()
    fig, axes = plt.subplots(1, len(groups), figsize=(min(s.max_width, s.single[0] * len(groups)), s.single[1]),
                             sharey=True, squeeze=False, constrained_layout=True)
    rng = np.random.default_rng(0)
    for ax, (title, key, text) in zip(axes[0], groups):
        labels = sorted(set(key.tolist()))
        data = [y[key == v] for v in labels]
        ax.boxplot(data, widths=0.5, showfliers=False)
        for i, d in enumerate(data, start=1):
            ax.scatter(i + 0.08 * rng.standard_normal(d.size), d, s=8, color="C0", alpha=0.6, zorder=3)
        ax.set_xticks(range(1, len(labels) + 1),
                      [f"{text(v)}\nCV {100 * _cv(d):.0f} %" for v, d in zip(labels, data)])
        ax.tick_params(axis="x", labelsize=0.85 * style.current().rc["xtick.labelsize"])
        ax.set_xlabel(title)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0][0].set_ylabel("G$_{init}$ [J/m$^2$]")
    fig.suptitle(campaign_title(res, f"spread of G_init over {n} cases, CV {100 * _cv(y):.0f} %"))
    return fig
