"""Figure sizes and fonts for two targets, and the panel grids every multi-panel figure is laid out on.

"slide": a 16:9 slide at 100 % (13.33 x 7.5 in): panels 2.25 in wide, 10-12 pt text.
"paper": a two-column paper page (7 in wide, 3.4 in per column): panels 1.35 in wide, 7-8 pt text;
a single-panel figure is one column wide.
Figures are saved as PNG (150 dpi) and PDF at these sizes, so text prints at the stated point size."""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


@dataclass(frozen=True)
class Style:
    name: str
    panel: tuple  # width, height of one panel [in]
    single: tuple  # a one-panel figure [in]
    max_width: float  # [in]
    max_height: float  # [in]
    legend_width: float  # the legend column [in]
    rc: dict


_SLIDE_RC = {"font.size": 11, "axes.titlesize": 11, "axes.labelsize": 11, "xtick.labelsize": 10,
             "ytick.labelsize": 10, "legend.fontsize": 10, "legend.title_fontsize": 10, "figure.titlesize": 12}
_PAPER_RC = {"font.size": 7.5, "axes.titlesize": 7.5, "axes.labelsize": 7.5, "xtick.labelsize": 7,
             "ytick.labelsize": 7, "legend.fontsize": 7, "legend.title_fontsize": 7, "figure.titlesize": 8,
             "lines.linewidth": 1.0, "lines.markersize": 4, "axes.linewidth": 0.6}

STYLES = {
    "slide": Style("slide", (2.25, 2.3), (6.4, 4.4), 13.3, 7.5, 2.0, _SLIDE_RC),
    "paper": Style("paper", (1.35, 1.3), (3.4, 2.5), 7.0, 9.0, 1.0, _PAPER_RC),
}

_current = [STYLES["slide"]]


def current() -> Style:
    return _current[-1]


@contextlib.contextmanager
def use(name: str):
    """Draws the figures made inside the block in the named style."""
    if name not in STYLES:
        raise ValueError(f"unknown figure style {name!r}; one of {', '.join(STYLES)}")
    _current.append(STYLES[name])
    try:
        with plt.rc_context(STYLES[name].rc):
            yield STYLES[name]
    finally:
        _current.pop()


def max_panels(rows_per_item: int = 1, legend: bool = True) -> int:
    """How many panel columns x rows fit the page for items that take rows_per_item rows each."""
    s = current()
    cols = max(1, int((s.max_width - (s.legend_width if legend else 0)) // s.panel[0]))
    rows = max(1, int(s.max_height // (s.panel[1] * rows_per_item)))
    return cols * rows


def grid(n: int, rows_per_item: int = 1, legend: bool = True, sharey: bool = False, aspect: float = 1.0):
    """A figure of n items on a wrapped grid, each item rows_per_item panels tall, plus a legend column
    on the right where legend is true. Returns (fig, items, legend_axis): items[i] is the list of the
    item's axes, top to bottom; panels past n are hidden. aspect scales the panel height."""
    s = current()
    n = max(1, n)
    cols_fit = max(1, int((s.max_width - (s.legend_width if legend else 0)) // s.panel[0]))
    cols = min(n, cols_fit)
    rows = math.ceil(n / cols)
    ph = s.panel[1] * aspect
    width = max(cols * s.panel[0] + (s.legend_width if legend else 0), s.single[0])  # room for the title
    height = min(rows * rows_per_item * ph + 0.5, s.max_height)
    ratios = [s.panel[0]] * cols + ([s.legend_width] if legend else [])
    fig = plt.figure(figsize=(width, height), constrained_layout=True)
    gs = fig.add_gridspec(rows * rows_per_item, len(ratios), width_ratios=ratios)
    items = []
    for i in range(rows * cols):
        r, c = divmod(i, cols)
        axes = [fig.add_subplot(gs[r * rows_per_item + k, c]) for k in range(rows_per_item)]
        if i >= n:
            for ax in axes:
                ax.set_axis_off()
        else:
            items.append(axes)
    legend_ax = None
    if legend:
        legend_ax = fig.add_subplot(gs[:, -1])
        legend_ax.set_axis_off()
    if sharey:
        for axes in items[1:]:
            for ax, first in zip(axes, items[0]):
                ax.sharey(first)
    return fig, items, legend_ax


def single(legend: bool = False):
    """A one-panel figure: (fig, ax, legend_axis or None)."""
    s = current()
    if not legend:
        fig, ax = plt.subplots(figsize=s.single, constrained_layout=True)
        return fig, ax, None
    fig, items, legend_ax = grid(1, legend=True)
    fig.set_size_inches(s.single[0] + s.legend_width, s.single[1])
    return fig, items[0][0], legend_ax


def legend_in(legend_ax, handles, title: str | None = None) -> None:
    """The legend in its own column, outside every panel."""
    if legend_ax is not None and handles:
        legend_ax.legend(handles=handles, title=title, loc="upper left", frameon=False, borderaxespad=0)


def marker_area(scale: float = 1.0) -> float:
    """A scatter marker's area [pt^2] in proportion to the style's line marker size."""
    return scale * 0.6 * matplotlib.rcParams["lines.markersize"] ** 2
