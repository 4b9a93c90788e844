"""Report of a `toughness calibrate` results file (layout: docs/calibration.md): the objective per
evaluation and start, model against data for every observation with its sigma and residual, parameter
traces, the correlation matrix, objective slices, and the campaign report of the best evaluation's cases.
Reads HDF5 only."""

from __future__ import annotations

import html
import json
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .figures import save_section, write_index  # noqa: E402

KIND_NAMES = {0: "optimizer", 1: "gradient", 2: "jacobian", 3: "slice"}


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def is_calibration_results(path: str) -> bool:
    with h5py.File(path, "r") as f:
        return "calibration" in f


def load_calibration(path: str) -> dict:
    """Everything under /calibration as numpy arrays and decoded JSON."""
    with h5py.File(path, "r") as f:
        c = f["calibration"]
        out = {k: _text(v) for k, v in c.attrs.items()}
        for k in ("parameters", "result"):
            out[k] = json.loads(out[k])
        ev = c["evaluations"]
        out["evaluations"] = {k: ev[k][...] for k in ev}
        out["evaluations"]["messages"] = json.loads(_text(ev.attrs["messages"]))
        ob = c["observations"]
        out["observations"] = {k: ob[k][...] for k in ob}
        for k in ("quantity", "unit", "select", "labels"):
            out["observations"][k] = json.loads(_text(ob.attrs[k]))
        un = c["uncertainty"]
        out["uncertainty"] = {k: un[k][...] for k in un}
        out["uncertainty"]["computed"] = bool(un.attrs["computed"])
        out["uncertainty"]["warnings"] = json.loads(_text(un.attrs["warnings"]))
        out["uncertainty"]["note"] = _text(un.attrs["note"])
        out["best"] = {k: c["best"][k][...] for k in c["best"]}
        out["slices"] = {}
        if "slices" in c:
            for name in c["slices"]:
                g = c["slices"][name]
                out["slices"][name] = {"values": g["values"][...], "objective": g["objective"][...]}
    return out


def objective_figure(cal: dict):
    ev = cal["evaluations"]
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    opt = ev["kind"] == 0
    index = np.arange(len(ev["kind"]))
    for s in sorted(set(ev["start"][opt].astype(int))):
        sel = opt & (ev["start"] == s)
        ok = sel & (ev["status"] == 1)
        ax.semilogy(index[ok], ev["objective"][ok], "o-", ms=3, label=f"start {s}")
        bad = sel & (ev["status"] == 0)
        if bad.any():
            ax.semilogy(index[bad], ev["objective_seen"][bad], "x", color="red", label=f"start {s}: failed (penalty)")
    other = ~opt & (ev["status"] == 1)
    if other.any():
        ax.semilogy(index[other], ev["objective"][other], ".", color="0.6", label="gradient / Jacobian / slices")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("objective")
    ax.set_title("Objective per evaluation")
    ax.legend(fontsize=8)
    return fig


def model_data_figure(cal: dict):
    ob = cal["observations"]
    m = len(ob["value"])
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.4, 5.6), layout="constrained", sharex=True,
                                  gridspec_kw={"height_ratios": [3, 2]})
    k = np.arange(m)
    value, model, sigma = ob["value"], ob["model_best"], ob["sigma"]
    scale = np.where(np.abs(value) > 0, np.abs(value), 1.0)
    ax.errorbar(k, value / scale, yerr=np.where(np.isfinite(sigma), sigma, 0) / scale, fmt="o", capsize=3, label="data +- sigma")
    ax.plot(k, model / scale, "s", mfc="none", label="model at the best parameters")
    ax.set_ylabel("value / |data|")
    ax.legend(fontsize=8)
    ax.set_title("Model against data")
    ax2.bar(k, ob["residual_best"])
    ax2.axhline(0, color="k", lw=0.8)
    ax2.set_ylabel("weighted residual")
    ax2.set_xticks(k)
    ax2.set_xticklabels([f"{q}\n{s}" for q, s in zip(ob["quantity"], ob["select"])], fontsize=6, rotation=30, ha="right")
    return fig


def traces_figure(cal: dict):
    ev = cal["evaluations"]
    names = [p["name"] for p in cal["parameters"]]
    units = [p["unit"] for p in cal["parameters"]]
    n = len(names)
    fig, axes = plt.subplots(n, 1, figsize=(6.4, 2.0 + 1.6 * n), layout="constrained", sharex=True, squeeze=False)
    opt = ev["kind"] == 0
    index = np.arange(len(ev["kind"]))
    best = cal["best"].get("values")
    for i, ax in enumerate(axes[:, 0]):
        for s in sorted(set(ev["start"][opt].astype(int))):
            sel = opt & (ev["start"] == s)
            ax.plot(index[sel], ev["parameters"][sel, i], ".-", ms=3, label=f"start {s}")
        if best is not None and len(best):
            ax.axhline(best[i], color="k", ls=":", lw=0.8)
        ax.set_ylabel(f"{names[i]} [{units[i] or 'SI'}]")
    axes[-1, 0].set_xlabel("evaluation")
    axes[0, 0].set_title("Parameter traces (dotted: best)")
    return fig


def correlation_figure(cal: dict):
    un = cal["uncertainty"]
    if not un["computed"] or "correlation" not in un:
        return None
    names = [p["name"] for p in cal["parameters"]]
    c = un["correlation"]
    fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(names), 1.2 + 1.0 * len(names)), layout="constrained")
    im = ax.imshow(c, vmin=-1, vmax=1, cmap="RdBu_r")
    for i in range(c.shape[0]):
        for j in range(c.shape[1]):
            ax.text(j, i, f"{c[i, j]:.2f}", ha="center", va="center", fontsize=9)
    ax.set_xticks(range(len(names)), names, rotation=30, ha="right")
    ax.set_yticks(range(len(names)), names)
    fig.colorbar(im, ax=ax, shrink=0.8)
    ax.set_title("Parameter correlations")
    return fig


def slices_figure(cal: dict):
    if not cal["slices"]:
        return None
    names = list(cal["slices"])
    units = {p["name"]: p["unit"] for p in cal["parameters"]}
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names), 3.2), layout="constrained", squeeze=False)
    best = dict(zip([p["name"] for p in cal["parameters"]], cal["best"].get("values", [])))
    for ax, name in zip(axes[0], names):
        s = cal["slices"][name]
        ax.semilogy(s["values"], s["objective"], "o-", ms=3)
        if name in best:
            ax.axvline(best[name], color="k", ls=":", lw=0.8)
        ax.set_xlabel(f"{name} [{units.get(name) or 'SI'}]")
        ax.set_ylabel("objective")
    axes[0, 0].set_title("Objective through the optimum", fontsize=9)
    return fig


def geometry_figure(cal: dict, results_path: str):
    """Each observed quantity against the swept geometry of its cases: the model at the best parameters
    (the cases in /summary) as a line, the data with their sigma bars on top."""
    from .data import load

    ob = cal["observations"]
    with h5py.File(results_path, "r") as f:
        if "summary" not in f:
            return None
    res = load(results_path)
    if not res.has("index") or len(res.summary) == 0:
        return None
    row_of = {int(i): k for k, i in enumerate(res.column("index"))}
    rows = [row_of.get(int(c), -1) for c in ob["case_index"]]
    x_col = None
    for c in res.swept_columns:
        xs = {float(res.column(c)[r]) for r in rows if r >= 0}
        if len(xs) > 1:
            x_col = c
            break
    if x_col is None:
        return None
    quantities = sorted(set(ob["quantity"][k] for k in range(len(rows)) if rows[k] >= 0))
    fig, axes = plt.subplots(1, len(quantities), figsize=(4.2 * len(quantities), 3.6), layout="constrained", squeeze=False)
    for ax, q in zip(axes[0], quantities):
        ks = [k for k in range(len(rows)) if rows[k] >= 0 and ob["quantity"][k] == q]
        x = np.array([float(res.column(x_col)[rows[k]]) for k in ks])
        order = np.argsort(x)
        model = ob["model_best"][ks]
        ax.plot(x[order], model[order], "s-", mfc="none", label="model (best parameters)")
        sigma = np.where(np.isfinite(ob["sigma"][ks]), ob["sigma"][ks], 0)
        ax.errorbar(x, ob["value"][ks], yerr=sigma, fmt="o", capsize=3, label="data +- sigma")
        ax.set_xscale("log" if x.min() > 0 and x.max() / x.min() > 3 else "linear")
        ax.set_xlabel(x_col)
        ax.set_ylabel(f"{q} [{ob['unit'][ks[0]]}]")
        ax.legend(fontsize=8)
    axes[0, 0].set_title("Model and data against geometry", fontsize=10)
    return fig


def _parameters_table(cal: dict) -> str:
    rows = []
    for p in cal["result"]["parameters"]:
        se = p.get("standard_error")
        rse = p.get("relative_standard_error")
        rows.append(f"<tr><td>{html.escape(p['name'])}</td><td>{p.get('value', float('nan')):.6g}</td>"
                    f"<td>{'' if se is None else f'{se:.3g}'}</td><td>{'' if rse is None else f'{100 * rse:.2f} %'}</td>"
                    f"<td>{html.escape(p['unit'])}</td></tr>")
    return ("<table><tr><th>parameter</th><th>best</th><th>standard error</th><th>relative</th><th>unit</th></tr>"
            + "".join(rows) + "</table>")


def write_calibration_report(results_path: str, outdir: str) -> list[str]:
    from .__main__ import write_report

    cal = load_calibration(results_path)
    os.makedirs(outdir, exist_ok=True)
    written: list[str] = []
    sections = []
    for stem, title, make in (("objective", "Objective per evaluation", objective_figure),
                              ("model_data", "Model against data", model_data_figure),
                              ("traces", "Parameter traces", traces_figure),
                              ("correlation", "Parameter correlations", correlation_figure),
                              ("slices", "Objective slices through the optimum", slices_figure)):
        fig = make(cal)
        if fig is not None:
            sections.append(save_section(fig, outdir, stem, title, written))
    fig = geometry_figure(cal, results_path)
    if fig is not None:
        sections.append(save_section(fig, outdir, "geometry", "Model and data against geometry", written))
    cases_link = ""
    with h5py.File(results_path, "r") as f:
        has_cases = "summary" in f
    if has_cases:
        written += write_report(results_path, os.path.join(outdir, "cases"))
        cases_link = '<p>The best evaluation\'s cases as a campaign: <a href="cases/index.html">cases/index.html</a>.</p>'
    res = cal["result"]
    warn = cal["uncertainty"]["warnings"]
    warn_html = ("<ul>" + "".join(f"<li>{html.escape(w)}</li>" for w in warn) + "</ul>") if warn else "<p>No warnings.</p>"
    note = cal["uncertainty"]["note"]
    starts = "".join(f"<li>start {i}: {html.escape(s['stop_reason'])} after {s['evaluations']} evaluations</li>"
                     for i, s in enumerate(res["starts"]))
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>toughness calibration: {html.escape(cal['name'])}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}}
table{{border-collapse:collapse;font-size:0.9em}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:right}}</style>
</head><body>
<h1>Calibration {html.escape(cal['name'])}</h1>
<p>{html.escape(cal.get('description', ''))}</p>
<p>{html.escape(cal['algorithm'])} (NLopt {html.escape(cal['nlopt_version'])}), {res['evaluations']} evaluations,
{res['cases_solved']} cases solved and {res['cases_reused']} read from the store, {res['elapsed_s']:.1f} s.
Objective {res['objective']}, chi&sup2; {res['chi2']}. toughness {html.escape(cal['toolkit_version'])}
({html.escape(cal['git_sha'])}), model {html.escape(cal['model_version'])}, written {html.escape(cal['created'])};
calibration file {html.escape(cal['calibration_file'])} (hash {html.escape(cal['calibration_hash'])}),
reference {html.escape(cal['reference_source'])} (hash {html.escape(cal['reference_hash'])}).</p>
<ul>{starts}</ul>
<h2>Best parameters</h2>
{_parameters_table(cal)}
<p>Covariance scale {res.get('covariance_scale', 'n/a')}. {html.escape(note)}</p>
<h2>Identifiability</h2>
{warn_html}
{''.join(sections)}
{cases_link}
</body></html>
"""
    return write_index(outdir, page, written)
