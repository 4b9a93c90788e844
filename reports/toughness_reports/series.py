"""Figures of results against crack length and of load histories: one panel per specimen type (lines join
only the cases of one series within a panel, never across types), load-displacement small multiples and
R-curves. Each function returns a Figure in the current style, or None where the results hold nothing
for it."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import LogLocator, NullFormatter, ScalarFormatter

from . import style
from .data import Results
from .figures import CRACK_COLUMNS, campaign_title, case_colors, crack_ticks, label_of, specimen_types, value_text

ROUTES = (("G_energy", "o", "crack-extension energy"), ("G_compliance", "s", "compliance"),
          ("G_compliance_fit", "D", "compliance fit (4 crack lengths)"),
          ("G_beam", "^", "beam theory with root rotation"), ("G_anisotropic", "x", "anisotropic solid"))


def series_keys(res: Results, ok: np.ndarray, exclude=()) -> list:
    """For each finished case, the values of every swept column but the crack length (and exclude), and
    its specimen: cases with one key differ only in crack length and form one series."""
    cols = [c for c in res.swept_columns if c not in CRACK_COLUMNS and c not in exclude and res.has(c)]
    spec = np.array(res.text_column("specimen"))[ok] if res.has("specimen") else np.array([""] * int(ok.sum()))
    values = [np.round(res.column(c)[ok], 12) for c in cols]
    return [(spec[i],) + tuple(v[i] for v in values) for i in range(int(ok.sum()))]


def crack_axis(res: Results, ok: np.ndarray):
    """a/W where every finished case has it, else the crack length in µm; (values, axis label, symbol)."""
    if res.has("a_over_w") and np.isfinite(res.column("a_over_w")[ok]).all():
        return res.column("a_over_w")[ok], "crack length a/W [1]", "a/W"
    for col in ("crack_length_G", "crack_length"):
        if res.has(col):
            return res.column(col)[ok] * 1e6, "crack length a [µm]", "a [µm]"
    return None, None, None


def _log_if_wide(ax, values: np.ndarray, ratio: float = 30.0) -> None:
    v = values[np.isfinite(values) & (values > 0)]
    if v.size > 1 and v.max() > ratio * v.min():
        ax.set_yscale("log")


def _join_series(ax, x, y, keys, sel, color="0.6") -> None:
    """Thin lines through the cases of each series in sel, in order of x."""
    for key in sorted(set(keys[i] for i in np.where(sel)[0])):
        mine = sel & np.array([k == key for k in keys])
        order = np.argsort(x[mine])
        if mine.sum() > 1:
            ax.plot(x[mine][order], y[mine][order], color=color, lw=0.7, alpha=0.7, zorder=1)


def _type_panels(res: Results, ok: np.ndarray, legend=True):
    types = specimen_types(res, ok)
    kinds = sorted(set(types.tolist()))
    fig, items, legend_ax = style.grid(len(kinds), legend=legend)
    return fig, [(kind, axes[0], types == kind) for axes, kind in zip(items, kinds)], legend_ax


def g_routes_figure(res: Results):
    """G against crack length by every route the results hold, one panel per specimen type, one colour and
    marker per route; thin lines join the crack-length sweep of one series and one route."""
    if not res.has("G_energy"):
        return None
    ok = res.done()
    x, xlabel, _ = crack_axis(res, ok)
    if x is None or not ok.any():
        return None
    keys = series_keys(res, ok)
    routes = [(c, m, lab) for c, m, lab in ROUTES if res.has(c) and np.isfinite(res.column(c)[ok]).any()]
    fig, panels, legend_ax = _type_panels(res, ok)
    for kind, ax, mine in panels:
        everything = []
        for k, (col, marker, _) in enumerate(routes):
            g = res.column(col)[ok]
            sel = mine & np.isfinite(g)
            color = f"C{k}"
            _join_series(ax, x, g, keys, sel, color=color)
            # a filled marker takes the route's colour; an open one its edge; "x" (no edge) its face
            colors = ({"c": color} if marker == "x" else
                      {"facecolors": color if marker in ("o", "^") else "none", "edgecolors": color})
            ax.scatter(x[sel], g[sel], marker=marker, s=style.marker_area(), zorder=3, **colors)
            everything.append(g[sel])
        _log_if_wide(ax, np.concatenate(everything) if everything else np.array([]))
        ax.set_title(f"{kind}: {int(mine.sum())} cases")
        ax.set_xlabel(xlabel)
        crack_ticks(ax, x[mine])
        ax.set_ylabel("G [J/m$^2$]")
        ax.grid(True, alpha=0.3, which="both")
    handles = [Line2D([], [], marker=m, ls="-", color=f"C{k}", markerfacecolor=f"C{k}" if m in "o^x" else "none",
                      label=lab) for k, (_, m, lab) in enumerate(routes)]
    style.legend_in(legend_ax, handles, "route")
    fig.suptitle(campaign_title(res, f"energy release rate by route, {int(ok.sum())} cases"))
    return fig


def _colored_by_case(res: Results, columns, ylabel: str, title: str, scale: float = 1.0):
    """One panel per specimen type of the columns (filled, then open markers) against crack length, each
    case coloured by the colour parameter; thin lines of its colour join a series."""
    ok = res.done()
    cols = [(c, m) for c, m in columns if res.has(c)]
    x, xlabel, _ = crack_axis(res, ok)
    if x is None or not cols or not ok.any():
        return None
    colors, handles, legend_title = case_colors(res, ok)
    colors = np.array(colors, dtype=object)
    keys = series_keys(res, ok)
    fig, panels, legend_ax = _type_panels(res, ok)
    for kind, ax, mine in panels:
        shown = []
        for k, (col, marker) in enumerate(cols):
            y = res.column(col)[ok] * scale
            sel = mine & np.isfinite(y)
            for key in sorted(set(keys[i] for i in np.where(sel)[0])):
                one = sel & np.array([kk == key for kk in keys])
                c = colors[np.argmax(one)]
                _join_series(ax, x, y, keys, one, color=c)
                ax.scatter(x[one], y[one], marker=marker, s=style.marker_area(), facecolors=c if k == 0 else "none",
                           edgecolors=c, zorder=3)
            shown.append(y[sel])
        _log_if_wide(ax, np.concatenate(shown))
        ax.set_title(f"{kind}: {int(mine.sum())} cases")
        ax.set_xlabel(xlabel)
        crack_ticks(ax, x[mine])
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3, which="both")
    if len(cols) > 1:
        handles = handles + [Line2D([], [], marker=m, ls="", color="k", markerfacecolor="k" if k == 0 else "none",
                                    label=label) for k, ((_, m), label) in enumerate(zip(cols, title[1]))]
    style.legend_in(legend_ax, handles, legend_title)
    fig.suptitle(campaign_title(res, f"{title[0]}, {int(ok.sum())} cases"))
    return fig


def compliance_figure(res: Results):
    """Load-point compliance against crack length, one panel per specimen type, coloured by the colour
    parameter (its values in the legend)."""
    return _colored_by_case(res, [("compliance", "o")], "compliance C = Δ/P [pm/N]",
                            ("load-point compliance", ["compliance"]), scale=1e12)


def initiation_load_figure(res: Results):
    """Initiation load (filled) and peak load (open) against crack length, one panel per specimen type."""
    return _colored_by_case(res, [("P_init", "o"), ("peak_load", "^")], "load [N]",
                            ("initiation and peak load", ["initiation load P_init", "peak load"]))


def _panels_of_curves(res: Results, ok: np.ndarray):
    """The small multiples of load histories: one panel per specimen and value of every swept column but the
    crack length, or, where that gives more panels than fit, one per specimen, then one per specimen type.
    Returns (panel keys, the key of each finished case, panel title of a key)."""
    cols = [c for c in res.swept_columns if c not in CRACK_COLUMNS and res.has(c)]
    full = series_keys(res, ok)
    if len(set(full)) <= style.max_panels():
        return sorted(set(full)), full, lambda k: ", ".join([k[0]] + [value_text(c, v) for c, v in zip(cols, k[1:])])
    for column in ("specimen", "specimen_type"):
        keys = [(t,) for t in np.array(res.text_column(column))[ok]] if res.has(column) else [("",)] * int(ok.sum())
        if len(set(keys)) <= style.max_panels() or column == "specimen_type":
            return sorted(set(keys)), keys, lambda k: k[0]
    raise AssertionError("unreachable")


def load_displacement_figure(res: Results):
    """Load P against load-point displacement δ as small multiples, every finished case with a load history,
    its initiation point (first interface failure) marked; lines coloured by crack length."""
    ok = res.done()
    ids = np.array(res.text_column("id"))[ok]
    if ids.size == 0:
        return None
    keys_all, keys, title_of = _panels_of_curves(res, ok)
    shown = keys_all[: style.max_panels()]
    nan = np.full(ids.size, np.nan)
    p_init = res.column("P_init")[ok] if res.has("P_init") else nan
    d_init = res.column("displacement_init")[ok] if res.has("displacement_init") else nan
    x, _, symbol = crack_axis(res, ok)
    x = x if x is not None else nan
    finite_x = x[np.isfinite(x)]
    span = (finite_x.min(), finite_x.max()) if finite_x.size else (0.0, 1.0)
    cmap = plt.get_cmap("viridis")
    fig, items, legend_ax = style.grid(len(shown))
    drawn = 0
    for axes, key in zip(items, shown):
        ax = axes[0]
        for i in np.where(np.array([k == key for k in keys]))[0]:
            c = res.curves(ids[i])
            if "reaction" not in c:
                continue
            d, P = c["load_point_displacement"], c["reaction"]
            if len(d) == 2 and np.isfinite(p_init[i]):
                # a linear solve: the elastic line up to the elastic-brittle onset
                d, P = np.array([0.0, d_init[i]]), np.array([0.0, p_init[i]])
            t = 0.5 if span[1] == span[0] or not np.isfinite(x[i]) else (x[i] - span[0]) / (span[1] - span[0])
            ax.plot(d * 1e9, P, color=cmap(0.9 * t), lw=1.0)
            if np.isfinite(p_init[i]):
                ax.plot(d_init[i] * 1e9, p_init[i], "o", color=cmap(0.9 * t), ms=4, mec="k", mew=0.5)
            drawn += 1
        ax.set_title(title_of(key), fontsize=0.9 * style.current().rc["axes.titlesize"])
        ax.set_xlabel("displacement δ [nm]")
        ax.set_ylabel("load P [N]")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
    if drawn == 0:
        plt.close(fig)
        return None
    handles = [Line2D([], [], color=cmap(0.9 * t), label=f"{symbol} = {v:.3g}")
               for t, v in ((0.0, span[0]), (1.0, span[1]))] if span[1] > span[0] else []
    handles.append(Line2D([], [], marker="o", ls="", color="w", mec="k", label="initiation"))
    style.legend_in(legend_ax, handles, "crack length")
    more = f" (first {len(shown)} of {len(keys_all)} panels)" if len(shown) < len(keys_all) else ""
    fig.suptitle(campaign_title(res, f"load-displacement, {drawn} cases{more}"))
    return fig


def resistance(curves: dict, thickness: float):
    """The R-curve of one load history: the crack advance Δa (m) from the first step, and the average
    resistance G_R = D / (B Δa) (J/m^2) where the crack has advanced (D the dissipated energy, B the
    thickness); NaN before the crack moves. D includes the process zone's dissipation ahead of the tip,
    so G_R starts above the work of fracture and tends to it as the crack runs."""
    a = curves["crack_length"]
    advance = a - a[0]
    dissipated = curves.get("dissipated_energy", np.full(a.size, np.nan))
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(advance > 0, dissipated / (thickness * advance), np.nan)
    return advance, g


def r_curve_figure(res: Results):
    """R-curves of the ramp cases whose crack advanced: crack advance against load-point displacement (upper
    panel, each case's initiation marked) and the average resistance G_R against crack advance (lower
    panel), one pair of panels per specimen type, one colour per case by the colour parameter."""
    ok = res.done()
    ids = np.array(res.text_column("id"))[ok]
    thickness = res.column("thickness")[ok] if res.has("thickness") else np.ones(ids.size)
    d_init = res.column("displacement_init")[ok] if res.has("displacement_init") else np.full(ids.size, np.nan)
    histories = {}
    for i, cid in enumerate(ids):
        c = res.curves(cid)
        if "crack_length" in c and c["crack_length"].size > 2 and np.ptp(c["crack_length"]) > 0:
            histories[i] = (c["load_point_displacement"], *resistance(c, thickness[i]))
    if not histories:
        return None
    colors, handles, legend_title = case_colors(res, ok)
    types = specimen_types(res, ok)
    kinds = sorted(set(types[list(histories)].tolist()))
    fig, items, legend_ax = style.grid(len(kinds), rows_per_item=2)
    for (top, bottom), kind in zip(items, kinds):
        mine = [i for i in histories if types[i] == kind]
        for i in mine:
            d, advance, g = histories[i]
            top.plot(d * 1e9, advance * 1e6, color=colors[i], lw=1.0)
            bottom.plot(advance * 1e6, g, "-o", color=colors[i], lw=1.0, ms=2.5)
            if np.isfinite(d_init[i]):
                top.plot(d_init[i] * 1e9, np.interp(d_init[i], d, advance) * 1e6, "o", color=colors[i], ms=4,
                         mec="k", mew=0.5)
        top.set_title(f"{kind}: {len(mine)} cases")
        top.set_xlabel("displacement δ [nm]")
        top.set_ylabel("crack advance Δa [µm]")
        bottom.set_xlabel("crack advance Δa [µm]")
        bottom.set_ylabel("G$_R$ = D/(B Δa) [J/m$^2$]")
        bottom.set_ylim(bottom=0)
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
    handles = handles + [Line2D([], [], marker="o", ls="", color="w", mec="k", label="initiation")]
    style.legend_in(legend_ax, handles, legend_title)
    fig.suptitle(campaign_title(res, f"R-curves of {len(histories)} load ramps"))
    return fig


def refinement_figure(res: Results):
    """The energy route over the handbook (G_energy / G_anisotropic: the isotropic or anisotropic solid
    with the specimen's K) against grid spacing, one panel per specimen type, one colour per material, a
    line per specimen and crack length: how each discretisation approaches the continuum. None unless the
    campaign has cases at more than one grid spacing."""
    ok = res.done()
    if not (res.has("grid_spacing") and res.has("G_energy") and res.has("G_anisotropic")) or not ok.any():
        return None
    dx = res.column("grid_spacing")[ok] * 1e6
    ratio = res.column("G_energy")[ok] / res.column("G_anisotropic")[ok]
    if len(set(np.round(dx[np.isfinite(dx)], 9).tolist())) < 2:
        return None
    materials = np.array(res.text_column("material"))[ok]
    names = sorted(set(materials[np.isfinite(ratio) & np.isfinite(dx)].tolist()))  # those with a point to draw
    colors = {m: f"C{i % 10}" for i, m in enumerate(names)}
    spec = np.array(res.text_column("specimen"))[ok]
    a = res.column("a_over_w")[ok] if res.has("a_over_w") else np.zeros(int(ok.sum()))
    keys = [(materials[i], spec[i], round(float(a[i]), 9)) for i in range(int(ok.sum()))]
    fig, panels, legend_ax = _type_panels(res, ok)
    for kind, ax, mine in panels:
        sel = mine & np.isfinite(ratio) & np.isfinite(dx)
        for key in sorted(set(keys[i] for i in np.where(sel)[0])):
            one = sel & np.array([k == key for k in keys])
            order = np.argsort(dx[one])
            ax.plot(dx[one][order], ratio[one][order], color=colors[key[0]], marker="o", lw=1.0)
            # which crack length a line is: its label at its finest spacing
            if res.has("a_over_w") and np.isfinite(key[2]) and key[2] > 0:
                ax.annotate(f"a/W {key[2]:.2g}", (dx[one][order][0], ratio[one][order][0]), fontsize="x-small",
                            textcoords="offset points", xytext=(3, 3), color=colors[key[0]])
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_title(f"{kind}: {int(mine.sum())} cases")
        ax.set_xlabel("grid spacing dx [µm]")
        ax.set_ylabel("G_energy / G_handbook [1]")
        ax.grid(True, alpha=0.3)
    handles = [Line2D([], [], color=colors[m], marker="o", label=m) for m in names]
    style.legend_in(legend_ax, handles, "material")
    fig.suptitle(campaign_title(res, f"energy route over the handbook against grid spacing, {int(ok.sum())} cases"))
    return fig


def size_effect_figure(res: Results):
    """Initiation by cohesive pairs (SPH materials with a cohesive strength): G_init / G0 against the
    specimen size over the characteristic length, W / l_ch with l_ch = E' G0 / sigma_c^2 (log axis), one
    panel per specimen type, one colour per material, a line per specimen, requested crack length and
    resolution l_ch / dx: how the toughness read from the load by LEFM approaches the work of separation as the
    cohesive zone shrinks against the specimen (the size effect of quasi-brittle fracture). None unless the
    campaign has such cases at more than one W / l_ch."""
    ok = res.done()
    need = ("characteristic_length", "G_init_over_G0", "width", "grid_spacing")
    if not all(res.has(c) for c in need) or not ok.any():
        return None
    lch = res.column("characteristic_length")[ok]
    size = res.column("width")[ok] / lch
    ratio = res.column("G_init_over_G0")[ok]
    resolution = lch / res.column("grid_spacing")[ok]
    good = np.isfinite(size) & np.isfinite(ratio)
    if len(set(np.round(size[good], 6).tolist())) < 2:
        return None
    materials = np.array(res.text_column("material"))[ok]
    names = sorted(set(materials[good].tolist()))
    colors = {m: f"C{i % 10}" for i, m in enumerate(names)}
    spec = np.array(res.text_column("specimen"))[ok]
    # a line per requested crack length: the swept one where the campaign sweeps it (a/W as built differs
    # from the request by up to dx / 2W, the tip being put on the cell boundary before the first pair)
    swept = next((c for c in ("specimen.a_over_w", "specimen.crack_length") if res.has(c)), None)
    a = res.column(swept)[ok] if swept else np.zeros(int(ok.sum()))
    keys = [(materials[i], spec[i], float(a[i]), round(float(resolution[i]), 1)) for i in range(int(ok.sum()))]
    fig, panels, legend_ax = _type_panels(res, ok)
    for kind, ax, mine in panels:
        sel = mine & good
        for key in sorted(set(keys[i] for i in np.where(sel)[0])):
            one = sel & np.array([k == key for k in keys])
            order = np.argsort(size[one])
            ax.plot(size[one][order], ratio[one][order], color=colors[key[0]], marker="o", lw=1.0)
            ax.annotate(f"l_ch/dx {key[3]:.3g}", (size[one][order][-1], ratio[one][order][-1]), fontsize="x-small",
                        textcoords="offset points", xytext=(3, 3), color=colors[key[0]])
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        span = size[sel]
        if span.size and span.max() > 3.0 * span.min():  # a log axis where the sizes span a factor of 3
            ax.set_xscale("log")
            ax.xaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
            ax.xaxis.set_major_formatter(ScalarFormatter())
            ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_title(f"{kind}: {int(sel.sum())} cases")
        ax.set_xlabel("W / l_ch [1]")
        ax.set_ylabel("G_init / G0 [1]")
        ax.grid(True, alpha=0.3, which="both")
    handles = [Line2D([], [], color=colors[m], marker="o", label=m) for m in names]
    style.legend_in(legend_ax, handles, "material")
    fig.suptitle(campaign_title(res, f"initiation by cohesive pairs against size, {int(good.sum())} cases"))
    return fig
