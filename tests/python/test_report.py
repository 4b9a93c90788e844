"""The report reads the results file and plots exactly the stored values."""

import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from conftest import BIN, campaign_with_one_failure, small_manifest  # noqa: E402

from toughness_reports import g_routes_figure, load, style  # noqa: E402
from toughness_reports.__main__ import write_report  # noqa: E402


def run_manifest(tmp_path, manifest):
    """Runs the manifest into tmp_path/r.h5; the results file and its loaded results."""
    path = tmp_path / "m.json"
    path.write_text(json.dumps(manifest))
    out = tmp_path / "r.h5"
    subprocess.run([BIN, "run", str(path), "-o", str(out), "-q"], check=True)
    return out, load(str(out))


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return campaign_with_one_failure(tmp_path_factory.mktemp("report"), n_crack=4)


def test_plotted_points_are_the_stored_values(results):
    res = load(str(results))
    fig = g_routes_figure(res)
    ax = fig.axes[0]  # the one specimen type's panel
    with h5py.File(results, "r") as f:
        s = f["summary"][:]
    ok = np.array([x.decode() == "done" for x in s["status"]])
    assert (~ok).sum() == 1  # the injected failure is not plotted
    energy, compliance = ax.collections[0].get_offsets(), ax.collections[1].get_offsets()
    np.testing.assert_array_equal(energy[:, 0], s["a_over_w"][ok])
    np.testing.assert_array_equal(energy[:, 1], s["G_energy"][ok])
    np.testing.assert_array_equal(compliance[:, 1], s["G_compliance"][ok])
    # thin lines join each height's crack-length sweep of one route, never two heights
    assert len(ax.lines) == 2 * len(ax.collections)
    height = s["height"][ok]
    g_all = np.concatenate([s[c][ok] for c in ("G_energy", "G_compliance", "G_compliance_fit")])
    for line in ax.lines:
        rows = [int(np.where(g_all == y)[0][0]) % int(ok.sum()) for y in line.get_ydata()]
        assert len(rows) in (3, 4) and len(set(height[rows])) == 1
    assert "specimen.height" in res.swept_columns


def test_report_writes_png_pdf_and_index(results, tmp_path):
    written = write_report(str(results), str(tmp_path / "rep"))
    names = {os.path.basename(p) for p in written}
    assert {"g_routes.png", "g_routes.pdf", "compliance.png", "index.html"} <= names
    html = (tmp_path / "rep" / "index.html").read_text()
    assert 'src="g_routes.png"' in html
    assert "failed" in html
    assert (tmp_path / "rep" / "g_routes.png").stat().st_size > 10000
    assert "Spread across cases" in html


@pytest.mark.parametrize("name", sorted(style.STYLES))
def test_every_figure_fits_its_page_and_prints_its_text_at_the_style_size(results, tmp_path, name):
    """Each figure of the report, in each style, fits the page (a 16:9 slide, or a 7 in paper page) and no
    text prints smaller than the style's smallest size times the tick-label shrink (0.85)."""
    from toughness_reports.__main__ import _figures

    res = load(str(results))
    s = style.STYLES[name]
    smallest = 0.85 * min(v for k, v in s.rc.items() if k.endswith("size"))
    with style.use(name):
        drawn = [(stem, make(res)) for stem, _, make in _figures(res)]
    drawn = [(stem, fig) for stem, fig in drawn if fig is not None]
    assert {"g_routes", "compliance"} <= {stem for stem, _ in drawn}
    for stem, fig in drawn:
        w, h = fig.get_size_inches()
        assert w <= s.max_width + 1e-9 and h <= s.max_height + 1e-9, (stem, w, h)
        sizes = [t.get_fontsize() for t in fig.findobj(lambda o: hasattr(o, "get_fontsize") and o.get_text())]
        assert min(sizes) >= smallest - 1e-9, (stem, min(sizes))
        fig.savefig(tmp_path / f"{stem}.png", dpi=100)
        assert (tmp_path / f"{stem}.png").stat().st_size > 5000


def test_spread_statistics_are_those_of_the_stored_values(results):
    with h5py.File(results, "r") as f:
        s = f["summary"][:]
        spread = json.loads(f["summary"].attrs["spread"])
    ok = np.array([x.decode() == "done" for x in s["status"]])
    g = s["G_energy"][ok]
    st = spread["G_energy"]["all"]
    assert st["n"] == ok.sum()
    assert st["mean"] == pytest.approx(g.mean(), rel=1e-12)
    assert st["std"] == pytest.approx(g.std(ddof=1), rel=1e-12)
    assert st["cv"] == pytest.approx(g.std(ddof=1) / g.mean(), rel=1e-12)
    assert set(spread["G_energy"]["by_specimen"]) == {x.decode() for x in s["specimen"]}


def test_cli_report_command(results, tmp_path):
    p = subprocess.run([BIN, "report", str(results), "-o", str(tmp_path / "cli")], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "cli" / "index.html").exists()


def test_ramp_campaign_report_plots_curves_and_initiation(tmp_path):
    """Load-ramp results (no G columns): load-displacement curves with the initiation point, P vs a/W."""
    from toughness_reports.series import load_displacement_figure

    m = small_manifest(n_crack=2, heights=(6e-6,))
    m["specimens"][0]["width"] = {"value": 30, "unit": "um"}
    m["materials"][0]["mortar"]["law"] = {"type": "bilinear", "strength": {"value": 100, "unit": "MPa"},
                                          "work_of_fracture": {"value": 0.2, "unit": "J/m^2"}}
    m["loading"]["opening"] = {"value": 40, "unit": "nm"}
    m["solver"] = {"type": "newton"}
    path = tmp_path / "ramp.json"
    path.write_text(json.dumps(m))
    out = tmp_path / "ramp.h5"
    subprocess.run([BIN, "run", str(path), "-o", str(out), "-q"], check=True)
    written = write_report(str(out), str(tmp_path / "report"))
    names = {os.path.basename(w) for w in written}
    assert {"load_displacement.png", "initiation_load.png", "index.html"} <= names
    assert "energy_release_rate.png" not in names
    res = load(str(out))
    fig = load_displacement_figure(res)
    ax = fig.axes[0]
    with h5py.File(out, "r") as f:
        ids = [x.decode() for x in f["summary"]["id"]]
        curve = f[f"cases/{ids[0]}/curves/reaction"][...]
    # the first line drawn is the first case's reaction history
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), curve)


def test_standard_specimen_campaign_plots_toughness_against_geometry(tmp_path):
    """A small "toughness is a property?" campaign: every finished case on the G_init figures (one marker
    per specimen type, one color per orientation), and the energy-per-interface maps at initiation."""
    um = lambda v: {"value": v, "unit": "um"}  # noqa: E731
    deg = lambda v: {"value": v, "unit": "deg"}  # noqa: E731
    m = small_manifest(n_crack=1)
    m["materials"][0]["mortar"]["law"] = {"type": "linear", "strength": {"value": 50, "unit": "MPa"}}
    orient = {"sweep": [deg(0), deg(90)]}
    m["specimens"] = [
        {"name": "SENB", "type": "senb", "width": um(40), "a_over_w": {"sweep": [0.3, 0.5]}, "orientation": orient},
        {"name": "CT", "type": "ct", "width": um(40), "a_over_w": 0.45, "orientation": orient},
        {"name": "K", "type": "kfield", "width": um(50), "orientation": orient},
    ]
    m["output"] = {"field_window": um(15)}
    out, res = run_manifest(tmp_path, m)
    assert res.done().all() and len(res.summary) == 8
    from toughness_reports.figures import toughness_geometry_figure
    from toughness_reports.maps import energy_map_figure

    from toughness_reports.figures import toughness_k_figure, toughness_spread_figure

    # every case once on each row of the facets (a/W above, size below), its stored value: G_init in J/m^2,
    # K_init in MPa m^0.5; one facet per specimen type, titled with its CV
    for figure, column, scale in ((toughness_geometry_figure, "G_init", 1.0), (toughness_k_figure, "K_init", 1e-6)):
        fig = figure(res)
        types = sorted(set(res.text_column("specimen_type")))
        top, bottom = fig.axes[0: 2 * len(types): 2], fig.axes[1: 2 * len(types): 2]  # each type's pair
        for row in (top, bottom):
            plotted = np.concatenate([c.get_offsets()[:, 1] for ax in row for c in ax.collections])
            np.testing.assert_allclose(np.sort(plotted), np.sort(res.column(column) * scale), rtol=1e-15)
        for ax, kind in zip(top, types):
            g = res.column(column)[np.array(res.text_column("specimen_type")) == kind]
            assert ax.get_title() == f"{kind}: n = {g.size}, CV {100 * np.std(g, ddof=1) / np.mean(g):.0f} %"
        assert [t.get_text() for t in bottom[0].get_xticklabels()] != []  # the sizes label their own ticks
    spread = toughness_spread_figure(res)
    boxed = np.concatenate([c.get_offsets()[:, 1] for c in spread.axes[0].collections])
    np.testing.assert_array_equal(np.sort(boxed), np.sort(res.column("G_init")))
    # the fields were cut to the window around the tip: every stored interface lies within it
    with h5py.File(out, "r") as f:
        s = f["summary"][:]
        g = f[f"cases/{s['id'][0].decode()}/fields"]
        xm = 0.5 * (g["interface_x0"][...] + g["interface_x1"][...])
        ym = 0.5 * (g["interface_y0"][...] + g["interface_y1"][...])
        assert np.hypot(xm - s["crack_tip_x"][0], ym - s["crack_tip_y"][0]).max() <= 15e-6 * (1 + 1e-12)
        assert len(xm) < s["n_interfaces"][0]
    maps = energy_map_figure(res)
    assert maps is not None and len([a for a in maps.axes if a.get_title()]) == 8  # every case: they fit
    from toughness_reports.maps import representative_cases

    assert len(representative_cases(res, fit=4)) == 6  # else one per type and orientation
    names = {os.path.basename(p) for p in write_report(str(out), str(tmp_path / "rep"))}
    assert {"toughness_geometry.png", "toughness_k.png", "toughness_spread.png", "energy_maps.png",
            "load_displacement.png", "summary.csv"} <= names
    page = (tmp_path / "rep" / "index.html").read_text()
    g = res.column("G_init")
    answer = page.index("Initiation toughness over 8 cases")
    assert answer < page.index("<img")  # the answer opens the report, before any figure
    assert f"coefficient of variation of {100 * np.std(g, ddof=1) / np.mean(g):.0f} %" in page
    assert page.index("toughness_geometry.png") < page.index("energy_maps.png")
    assert "<th>G_init</th><th>K_init</th>" in page and "#cases th" in page  # the sortable table


def test_r_curves_dissipate_the_work_of_fracture_once_the_crack_has_crossed_the_ligament(tmp_path):
    """Ramps run past the load drop: the R-curve's crack advance is the stored crack length less the initial
    one, and its average resistance D/(B Δa), once the crack has run through the ligament, is the mortar's
    work of fracture (energy conservation: every failed interface dissipated Gc per unit area) plus the
    damage left in the intact interfaces beside the crack path; the damage map draws the stored damage of
    every interface."""
    from toughness_reports.maps import damage_map_figure
    from toughness_reports.series import r_curve_figure, resistance

    m = small_manifest(n_crack=1, heights=(20e-6,))
    gc = 0.25
    m["specimens"][0].update({"width": {"value": 40, "unit": "um"}, "a_over_w": {"sweep": [0.3, 0.5]}})
    m["materials"][0]["mortar"]["law"] = {"type": "bilinear", "strength": {"value": 90, "unit": "MPa"},
                                          "work_of_fracture": {"value": gc, "unit": "J/m^2"}}
    m["loading"]["opening"] = {"value": 1, "unit": "um"}
    m["solver"] = {"type": "newton", "stop": "load_drop"}
    path = tmp_path / "ramp.json"
    path.write_text(json.dumps(m))
    out = tmp_path / "ramp.h5"
    subprocess.run([BIN, "run", str(path), "-o", str(out), "-q"], check=True)
    res = load(str(out))
    assert res.done().all()
    fig = r_curve_figure(res)
    top, bottom = fig.axes[0], fig.axes[1]
    for i, cid in enumerate(res.text_column("id")):
        c = res.curves(cid)
        advance, g = resistance(c, res.column("thickness")[i])
        np.testing.assert_array_equal(top.lines[2 * i].get_ydata(), (c["crack_length"] - c["crack_length"][0]) * 1e6)
        ligament = res.column("width")[i] * (1 - res.column("a_over_w")[i])
        assert advance[-1] > 0.8 * ligament  # the crack ran through most of the ligament
        # every failed interface dissipated Gc over an area of at least B Δa: G_R >= Gc; the excess is the
        # damage of the intact interfaces beside the path (2 % over a 70 µm path, 5 % over 20 µm)
        assert gc <= g[-1] <= 1.1 * gc
    damage = damage_map_figure(res)
    with h5py.File(out, "r") as f:
        stored = f[f"cases/{res.text_column('id')[0]}/fields/interface_damage"][...]
    coloured = damage.axes[0].collections[1].get_array()
    np.testing.assert_array_equal(np.sort(coloured), np.sort(stored[stored >= 1e-3]))
    names = {os.path.basename(p) for p in write_report(str(out), str(tmp_path / "rep"))}
    assert {"r_curves.png", "damage_maps.png", "dissipation_maps.png", "load_displacement.png"} <= names


def test_peridynamic_and_sph_materials_side_by_side(tmp_path):
    """A campaign with a PMB and an SPH material on the same specimens, each sweeping its own grid
    spacing: the report colours by the spacing every case carries (not the one material's parameter,
    which the other lacks), and the refinement figure draws one line per material and specimen through
    exactly the stored G_energy / G_anisotropic."""
    um = lambda v: {"value": v, "unit": "um"}  # noqa: E731
    sweep = {"sweep": [um(4), um(2)]}
    m = {
        "campaign": {"name": "two-methods"},
        "materials": [
            {"name": "pmb", "model": "peridynamics",
             "peridynamics": {"youngs_modulus": 70e9, "grid_spacing": sweep, "horizon_factor": 3}},
            {"name": "sph", "model": "sph", "sph": {"youngs_modulus": 70e9, "poisson_ratio": 0.25, "grid_spacing": sweep}},
        ],
        "specimens": [{"name": "SENB", "type": "senb", "width": um(80), "a_over_w": 0.45},
                      {"name": "K", "type": "kfield", "width": um(100)}],
        "loading": {"opening": {"value": 50, "unit": "nm"}},
    }
    out, res = run_manifest(tmp_path, m)
    assert res.done().all() and len(res.summary) == 8
    from toughness_reports.figures import color_parameter
    from toughness_reports.series import refinement_figure

    assert color_parameter(res) == "grid_spacing"
    fig = refinement_figure(res)
    ratio = res.column("G_energy") / res.column("G_anisotropic")
    dx = res.column("grid_spacing") * 1e6
    materials = np.array(res.text_column("material"))
    plotted = 0
    for ax in fig.axes[:2]:
        for line in [ln for ln in ax.lines if ln.get_linestyle() != "--"]:
            x, y = line.get_xdata(), line.get_ydata()
            assert len(x) == 2  # one material's two spacings, never two materials
            rows = [int(np.where((np.abs(dx - xi) < 1e-9) & (np.abs(ratio - yi) < 1e-12))[0][0]) for xi, yi in zip(x, y)]
            assert len(set(materials[rows])) == 1
            plotted += 2
    assert plotted == 8
    written = write_report(str(out), str(tmp_path / "report"))
    assert any(p.endswith("refinement.png") for p in written)


def test_size_effect_of_cohesive_sph_specimens(tmp_path):
    """SPH specimens with cohesive pairs at two sizes W at one resolution l_ch / dx: the size-effect figure
    draws G_init / G0 against W / l_ch, one line per specimen through exactly the stored values, and the
    larger SE(B) reads the larger fraction of G0 (the zone is smaller against it)."""
    um = lambda v: {"value": v, "unit": "um"}  # noqa: E731
    m = {
        "campaign": {"name": "size-effect"},
        "materials": [{"name": "glass", "model": "sph",
                       "sph": {"youngs_modulus": 70e9, "poisson_ratio": 0.25, "grid_spacing": um(2),
                               "critical_energy_release_rate": 10.0, "cohesive_strength": 200e6}}],
        "specimens": [{"name": "SENB", "type": "senb", "width": {"sweep": [um(60), um(120)]}, "a_over_w": 0.45}],
        "loading": {"opening": {"value": 50, "unit": "nm"}},
    }
    out, res = run_manifest(tmp_path, m)
    assert res.done().all() and len(res.summary) == 2
    from toughness_reports.series import size_effect_figure

    ratio = res.column("G_init_over_G0")
    size = res.column("width") / res.column("characteristic_length")
    order = np.argsort(size)
    assert ratio[order[0]] < ratio[order[1]] < 1.0
    fig = size_effect_figure(res)
    lines = [ln for ln in fig.axes[0].lines if ln.get_linestyle() != "--"]
    assert len(lines) == 1
    np.testing.assert_allclose(lines[0].get_xdata(), size[order], rtol=1e-12)
    np.testing.assert_allclose(lines[0].get_ydata(), ratio[order], rtol=1e-12)
    written = write_report(str(out), str(tmp_path / "report"))
    assert any(p.endswith("size_effect.png") for p in written)
