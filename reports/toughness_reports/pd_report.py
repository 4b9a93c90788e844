"""Report of a `toughness pd` results file: energies, reaction-displacement curves, crack growth, and maps
of damage and energy density. Reads HDF5 only."""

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


def is_pd_results(path: str) -> bool:
    with h5py.File(path, "r") as f:
        kind = f.attrs.get("kind", b"")
        return (kind.decode() if isinstance(kind, bytes) else str(kind)) == "peridynamics"


def _attr(f, name, default=""):
    v = f.attrs.get(name, default)
    return v.decode() if isinstance(v, bytes) else v


def _regions(hist) -> list[str]:
    return [k for k in hist.keys() if isinstance(hist[k], h5py.Group)]


def _time_axis(hist, summary):
    if summary.get("integrator") == "adr":
        return hist["load_factor"][:], "load factor"
    return hist["time"][:] * 1e6, "time [µs]"


def energies_figure(hist, summary):
    t, label = _time_axis(hist, summary)
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    for name, style in (("kinetic_energy", "-"), ("strain_energy", "--"), ("total_energy", ":")):
        ax.plot(t, hist[name][:], style, label=name.replace("_", " "))
    if "dissipated_energy" in hist:  # cohesive pairs: their work, and the sum the load's work balances
        D = hist["dissipated_energy"][:]
        ax.plot(t, D, "-.", label="dissipated energy")
        ax.plot(t, hist["total_energy"][:] + D, color="k", lw=0.8, label="total + dissipated")
    ax.set_xlabel(label)
    ax.set_ylabel("energy [J]")
    ax.legend()
    ax.set_title("Energies")
    return fig


def reaction_figure(hist, summary):
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    for reg in _regions(hist):
        g = hist[reg]
        for axis in ("x", "y", "z"):
            if f"reaction_{axis}" not in g:
                continue
            R = g[f"reaction_{axis}"][:]
            U = g[f"displacement_{axis}"][:]
            if np.max(np.abs(R)) == 0 and np.max(np.abs(U)) == 0:
                continue
            ax.plot(U * 1e6, R, marker=".", label=f"{reg}, {axis}")
    ax.set_xlabel("mean displacement of the region [µm]")
    ax.set_ylabel("reaction [N]")
    ax.legend(fontsize="small")
    ax.set_title("Reaction versus displacement of each observed region")
    return fig


def crack_figure(hist, summary):
    t, label = _time_axis(hist, summary)
    fig, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    ax.plot(t, hist["crack_tip"][:] * 1e3, "-", color="C3")
    ax.set_xlabel(label)
    ax.set_ylabel("crack tip [mm]", color="C3")
    ax2 = ax.twinx()
    ax2.plot(t, hist["broken_bonds"][:], "--", color="C0")
    ax2.set_ylabel("broken bonds", color="C0")
    ax.set_title("Crack growth")
    return fig


def field_map_figure(fields, name, label, cmap):
    x, y = fields["x"][:], fields["y"][:]
    c = fields[name][:]
    if "z" in fields:  # a slice through the middle of the 3D grid
        z = fields["z"][:]
        zs = np.unique(z)
        mid = zs[len(zs) // 2]
        keep = z == mid
        x, y, c = x[keep], y[keep], c[keep]
    fig, ax = plt.subplots(figsize=(6.4, 5.2), layout="constrained")
    order = np.argsort(c)  # damaged points on top
    sc = ax.scatter(x[order] * 1e3, y[order] * 1e3, c=c[order], s=max(1.0, 4e4 / max(len(x), 1)), cmap=cmap,
                    marker="s", linewidths=0)
    fig.colorbar(sc, ax=ax, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(label + (" (mid-plane slice)" if "z" in fields else ""))
    return fig


def write_pd_report(results_path: str, outdir: str) -> list[str]:
    os.makedirs(outdir, exist_ok=True)
    written, sections = [], []
    with h5py.File(results_path, "r") as f:
        summary = json.loads(_attr(f["summary"], "json", "{}"))
        hist = f["history"]
        figs = [("energies", "Energies", lambda: energies_figure(hist, summary))]
        if _regions(hist):
            figs.append(("reactions", "Reaction versus displacement", lambda: reaction_figure(hist, summary)))
        if np.any(np.isfinite(hist["crack_tip"][:])) or hist["broken_bonds"][-1] > 0:
            figs.append(("crack", "Crack growth", lambda: crack_figure(hist, summary)))
        if "fields" in f:
            fl = f["fields"]
            figs.append(("damage", "Damage at the end", lambda: field_map_figure(fl, "damage", "damage", "magma_r")))
            figs.append(("energy_density", "Strain energy density at the end",
                         lambda: field_map_figure(fl, "energy_density", "energy density [J/m^3]", "viridis")))
        for stem, title, make in figs:
            sections.append(save_section(make(), outdir, stem, title, written))
        rows = "".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(json.dumps(v))}</td></tr>"
                       for k, v in summary.items())
        inp = _attr(f, "input", "{}")
        page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>toughness pd: {html.escape(str(summary.get('name', '')))}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}}
table{{border-collapse:collapse;font-size:0.85em}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left}}</style>
</head><body>
<h1>Peridynamic simulation {html.escape(str(summary.get('name', '')))}</h1>
<p>toughness {html.escape(str(_attr(f, 'toolkit_version')))} ({html.escape(str(_attr(f, 'git_sha')))}), written
{html.escape(str(_attr(f, 'created')))}. Source: {html.escape(os.path.abspath(results_path))}</p>
{''.join(sections)}
<h2>Summary</h2><table>{rows}</table>
<h2>Input as run</h2><pre>{html.escape(inp)}</pre>
</body></html>
"""
    return write_index(outdir, page, written)
