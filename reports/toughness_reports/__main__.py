"""python -m toughness_reports RESULTS.h5 -o DIR: figures (PNG + PDF) and index.html."""

from __future__ import annotations

import argparse
import errno
import html
import os
import shutil
import sys

import numpy as np

from .data import load
from .frames import load_summary, summary_csv
from .calibration_report import is_calibration_results, write_calibration_report
from .pd_report import is_pd_results, write_pd_report
from . import style
from .figures import save_section, toughness_geometry_figure, toughness_k_figure, toughness_spread_figure, write_index
from .maps import damage_map_figure, dissipation_map_figure, energy_map_figure
from .series import (compliance_figure, g_routes_figure, initiation_load_figure, load_displacement_figure,
                     refinement_figure, size_effect_figure,
                     r_curve_figure)


def _spread_section(results_path: str) -> str:
    """The spread of each toughness-like result over the finished cases and per group (the /summary
    dataset's "spread" attribute): is toughness a property of the material, or of the specimen?"""
    import json

    import h5py

    with h5py.File(results_path, "r") as f:
        raw = f["summary"].attrs.get("spread")
    if raw is None:
        return ""
    spread = json.loads(raw.decode() if isinstance(raw, bytes) else raw)
    if not spread:
        return ""
    rows = []
    for name, entry in spread.items():
        groups = [("all cases", entry["all"])]
        for key in ("by_specimen", "by_specimen_type", "by_material"):
            if len(entry.get(key, {})) > 1:
                groups += [(f"{key[3:].replace('_', ' ')} {label}", st) for label, st in entry[key].items()]
        for label, st in groups:
            if st.get("n", 0) == 0:
                continue
            rows.append(f"<tr><td>{html.escape(name)}</td><td>{html.escape(label)}</td><td>{st['n']}</td>"
                        f"<td>{st['mean']:.5g}</td><td>{st['std']:.3g}</td><td>{100 * st['cv']:.1f} %</td>"
                        f"<td>{st['min']:.5g}</td><td>{st['max']:.5g}</td></tr>")
    return ("<h2>Spread across cases</h2>\n<p>If toughness is a property, its spread across specimens and "
            "loadings is small; a large coefficient of variation says the number belongs to the specimen.</p>\n"
            "<div class=\"wide\"><table><tr><th>result</th><th>group</th><th>n</th><th>mean</th><th>std</th><th>CV</th>"
            "<th>min</th><th>max</th></tr>" + "".join(rows) + "</table></div>")


def _run_line(p: dict) -> str:
    """Where and how the file was made: the command line, the host and the libraries, where recorded."""
    import json

    if not p.get("command_line"):
        return ""
    libs = json.loads(p.get("libraries", "{}") or "{}")
    built = ", ".join(f"{k} {v}" for k, v in libs.items() if v)
    return (f"<p>Run as <code>{html.escape(str(p['command_line']))}</code> on {html.escape(str(p.get('host', '')))}"
            f"; built with {html.escape(built)}.</p>")


# Click a column header to sort the table by it (again to reverse); numbers sort as numbers.
_SORT_SCRIPT = """
document.querySelectorAll('#cases th').forEach(function (th, col) {
  th.style.cursor = 'pointer';
  th.addEventListener('click', function () {
    var body = document.querySelector('#cases tbody');
    var rows = Array.from(body.rows);
    var up = th.dataset.up !== '1';
    th.dataset.up = up ? '1' : '0';
    rows.sort(function (a, b) {
      var x = a.cells[col].textContent, y = b.cells[col].textContent;
      var p = parseFloat(x), q = parseFloat(y);
      var c = (isNaN(p) || isNaN(q)) ? x.localeCompare(y) : p - q;
      return up ? c : -c;
    });
    rows.forEach(function (r) { body.appendChild(r); });
  });
});
"""


def _answer(res) -> str:
    """The report's first paragraph: the spread of the initiation toughness over the geometries, and
    which swept parameter or specimen type moves it most (the largest spread of the group means)."""
    if not res.has("G_init"):
        return ""
    ok = res.done() & np.isfinite(res.column("G_init"))
    g = res.column("G_init")[ok]
    if g.size < 2:
        return ""
    cv = np.std(g, ddof=1) / np.mean(g)
    text = (f"<p><b>Initiation toughness over {g.size} cases: G<sub>init</sub> = {np.mean(g):.4g} J/m&sup2; "
            f"on average, from {g.min():.4g} to {g.max():.4g}, a coefficient of variation of {100 * cv:.0f} %.</b> ")
    keys = [("specimen type", "specimen_type")] + [(c, c) for c in res.swept_columns]
    best = None
    for label, col in keys:
        if not res.has(col):
            continue
        values = res.column(col)[ok] if res.summary[col].dtype.kind not in "SOU" else np.array(res.text_column(col))[ok]
        groups = [x for x in (g[values == v] for v in sorted(set(values.tolist()))) if x.size]  # NaN: no group
        if len(groups) < 2:
            continue
        means = np.array([x.mean() for x in groups])
        spread = (means.max() - means.min()) / np.mean(g)
        within = np.mean([np.std(x) / np.mean(x) for x in groups if x.size > 1] or [np.nan])
        if best is None or spread > best[1]:
            best = (label, spread, within)
    if best is not None:
        text += (f"It depends most on {html.escape(best[0])}: the group means differ by {100 * best[1]:.0f} % of the "
                 f"mean, and the CV within a group is {100 * best[2]:.0f} % on average. ")
    verdict = ("small: here toughness behaves as a material property" if cv < 0.1 else
               "large: the number belongs to the specimen and loading as much as to the material")
    return text + f"A spread this size is {verdict}.</p>"


def _figures(res) -> list:
    """The report's figures in order, the answer first: (file stem, title, function)."""
    has_g_init = res.has("G_init") and bool(np.isfinite(res.column("G_init")).any())
    figures = []
    if has_g_init:
        figures += [("toughness_geometry", "Initiation toughness G_init versus crack length and specimen size",
                     toughness_geometry_figure),
                    ("toughness_k", "Initiation toughness K_init versus crack length and specimen size",
                     toughness_k_figure),
                    ("toughness_spread", "Spread of the initiation toughness by specimen and orientation",
                     toughness_spread_figure),
                    ("size_effect", "Initiation by cohesive pairs: G_init over G0 versus specimen size over l_ch",
                     size_effect_figure)]
    if res.has("G_energy"):
        figures.append(("g_routes", "Energy release rate by every route versus crack length", g_routes_figure))
        figures.append(("refinement", "Energy route over the handbook versus grid spacing, by material",
                        refinement_figure))
    if res.has("compliance"):
        figures.append(("compliance", "Load-point compliance versus crack length", compliance_figure))
    if res.has("peak_load") or res.has("P_init"):
        figures.append(("load_displacement", "Load versus load-point displacement", load_displacement_figure))
        figures.append(("r_curves", "R-curves: crack advance and resistance versus displacement", r_curve_figure))
        if res.has("peak_load"):
            figures.append(("initiation_load", "Initiation and peak load versus crack length", initiation_load_figure))
    figures.append(("energy_maps", "Energy per interface near the crack tip", energy_map_figure))
    figures.append(("damage_maps", "Interface damage near the crack tip", damage_map_figure))
    figures.append(("dissipation_maps", "Energy dissipated per interface", dissipation_map_figure))
    return figures


def write_report(results_path: str, outdir: str, figure_style: str | None = None) -> list[str]:
    res = load(results_path)
    os.makedirs(outdir, exist_ok=True)
    written = []
    figures = _figures(res)
    sections = []
    with style.use(figure_style or style.current().name):
        for stem, title, make in figures:
            fig = make(res)
            if fig is not None:
                sections.append(save_section(fig, outdir, stem, title, written))

    spread_html = _spread_section(results_path)
    csv_path = os.path.join(outdir, "summary.csv")
    summary_csv(load_summary(results_path), csv_path)
    written.append(csv_path)
    p = res.provenance
    cols = ["index", "id", "status", "material", "specimen", "a_over_w", "G_init", "K_init", "G_energy",
            "G_compliance", "compliance", "peak_load", "P_init", "displacement_init", "failed_interfaces", "wall_time",
            "message"]
    cols += [c for c in res.swept_columns if c not in cols]
    cols = [c for c in cols if res.has(c)]
    head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
    rows = []
    for r in res.summary:
        cells = []
        for c in cols:
            v = r[c]
            v = v.decode() if isinstance(v, bytes) else v
            cells.append(f"<td>{v:.5g}</td>" if isinstance(v, float) else f"<td>{html.escape(str(v))}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>toughness report: {html.escape(str(p.get('campaign', '')))}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}}
.wide{{overflow-x:auto;max-height:36em;overflow-y:auto}}
table{{border-collapse:collapse;font-size:0.85em}}th{{position:sticky;top:0;background:#eee}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}</style>
</head><body>
<h1>Campaign {html.escape(str(p.get('campaign', '')))}</h1>
<p>{html.escape(str(p.get('description', '')))}</p>
<p>{p.get('n_done', 0)} of {p.get('n_cases', 0)} cases done, {p.get('n_failed', 0)} failed.
toughness {html.escape(str(p.get('toolkit_version', '')))} ({html.escape(str(p.get('git_sha', '')))}),
model {html.escape(str(p.get('model_version', '')))}, results written {html.escape(str(p.get('created', '')))},
manifest hash {html.escape(str(p.get('manifest_hash', '')))}. Source: {html.escape(os.path.abspath(results_path))}</p>
{_run_line(p)}
{_answer(res)}
{''.join(sections)}
{spread_html}
<h2>All cases</h2>
<p>Units: G in J/m&sup2;, compliance in m/N, loads in N (per the specimen thickness B), wall time in s;
lengths in m. Every column of every case: <a href="summary.csv">summary.csv</a> (a header row
"name [unit]"), or in Python <code>toughness_reports.load_summary(path)</code> (docs/results.md).</p>
<div class="wide"><table id="cases"><thead><tr>{head}</tr></thead><tbody>
{''.join(rows)}
</tbody></table></div>
<script>{_SORT_SCRIPT}</script></body></html>
"""
    return write_index(outdir, page, written)


WRITE_ERRNOS = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EIO, errno.EROFS}


def _move_into(partial: str, target: str) -> None:
    """Moves each entry of the finished report `partial` into the folder `target`, replacing the entries
    of an earlier report and leaving everything else there alone."""
    os.makedirs(target, exist_ok=True)
    for name in os.listdir(partial):
        dst = os.path.join(target, name)
        if os.path.isdir(dst) and not os.path.islink(dst):
            shutil.rmtree(dst)
        os.replace(os.path.join(partial, name), dst)
    os.rmdir(partial)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="toughness report", description=__doc__)
    ap.add_argument("results", help="results file (HDF5) written by toughness run, solve, pd or calibrate")
    ap.add_argument("-o", "--output", required=True, help="report directory")
    ap.add_argument("--style", choices=sorted(style.STYLES), default="slide",
                    help="figure sizes and fonts: slide (a 16:9 slide at 100 %%, the default) or paper (a 7 in "
                         "page, 3.4 in columns, 7-8 pt text)")
    args = ap.parse_args(argv)
    out = os.path.abspath(args.output)
    if os.path.exists(out) and not os.path.isdir(out):
        print(f"error: {args.output}: exists and is not a folder (-o names the report folder)",
              file=sys.stderr)
        return 2
    # the report is written beside its destination and moved there complete: a failure (a damaged results
    # file, a full disk) leaves no partial report and keeps an earlier one
    partial = f"{out}.partial-{os.getpid()}"
    try:
        if is_pd_results(args.results):
            writer = write_pd_report
        elif is_calibration_results(args.results):
            writer = write_calibration_report
        else:
            writer = write_report
        with style.use(args.style):
            written = writer(args.results, partial)
        _move_into(partial, out)
    except Exception as e:  # one line, never a traceback: the file is damaged or the disk is full
        shutil.rmtree(partial, ignore_errors=True)
        write_failed = isinstance(e, OSError) and e.errno in WRITE_ERRNOS
        what = "cannot write the report" if write_failed else "cannot read it as a toughness results file"
        detail = " ".join(str(e).split()) or type(e).__name__
        print(f"error: {args.results}: {what} ({detail})", file=sys.stderr)
        return 3 if write_failed else 2
    print(f"report: {len(written)} files in {args.output}; open {os.path.join(args.output, 'index.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
