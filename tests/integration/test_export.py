"""Fields for ParaView: the XDMF documents of `toughness export` and `toughness pd`, read back with a real
XDMF reader (meshio, Debian's python3-meshio) and compared with the stored fields and with geometry."""

import json
import os

import h5py
import meshio
import numpy as np
import pytest

from conftest import SRC, run, small_manifest


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A K-field of bricks turned by 30 degrees and an SENT of straight bricks, their fields stored."""
    d = tmp_path_factory.mktemp("export")
    m = small_manifest(n_crack=1, heights=(10e-6,))
    m["materials"][0]["mortar"]["law"] = {"type": "linear", "strength": {"value": 50, "unit": "MPa"}}
    m["specimens"] = [{"name": "K", "type": "kfield", "width": {"value": 50, "unit": "um"},
                       "orientation": {"value": 30, "unit": "deg"}},
                      {"name": "SENT", "type": "sent", "width": {"value": 40, "unit": "um"},
                       "height": {"value": 10, "unit": "um"}, "a_over_w": 0.4}]
    (d / "m.json").write_text(json.dumps(m))
    out = d / "r.h5"
    run("run", str(d / "m.json"), "-o", str(out), "-q", check=0)
    return out


def stored(results, index):
    with h5py.File(results, "r") as f:
        for cid, c in f["cases"].items():
            if int(c.attrs["index"]) == index:
                return cid, {k: c["fields"][k][...] for k in c["fields"]}, json.loads(c.attrs["parameters"])
    raise KeyError(index)


def test_bricks_and_interfaces_read_back_as_the_stored_fields(campaign, tmp_path):
    p = run("export", str(campaign), "-o", str(tmp_path / "x"), "--case", "0", check=0)
    docs = p.stdout.split()
    cid, f, params = stored(campaign, 0)
    assert [os.path.basename(d) for d in docs] == [f"case-0-{cid}-bricks.xdmf", f"case-0-{cid}-interfaces.xdmf"]
    bricks, lines = meshio.read(docs[0]), meshio.read(docs[1])
    quads = bricks.points[bricks.cells_dict["quad"]]  # bricks x 4 corners x 3
    # each quadrilateral is centred on its brick, its sides the brick's length and thickness
    np.testing.assert_allclose(quads.mean(axis=1)[:, :2], np.stack([f["brick_x"], f["brick_y"]], 1), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(quads[:, 1] - quads[:, 0], axis=1), f["brick_length"], rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(quads[:, 3] - quads[:, 0], axis=1), f["brick_thickness"], rtol=1e-12)
    cell = {k: v[0] for k, v in bricks.cell_data.items()}
    np.testing.assert_array_equal(cell["rotation"], f["brick_theta"])
    np.testing.assert_array_equal(cell["displacement"][:, :2], np.stack([f["brick_u"], f["brick_v"]], 1))
    # the corners move rigidly with their brick: the moved quadrilateral keeps its side lengths
    moved = quads + bricks.point_data["corner_displacement"][bricks.cells_dict["quad"]]
    np.testing.assert_allclose(np.linalg.norm(moved[:, 1] - moved[:, 0], axis=1), f["brick_length"], rtol=1e-9)
    # the lines are the stored interfaces with their stored values
    ends = lines.points[lines.cells_dict["line"]]
    np.testing.assert_array_equal(ends[:, 0, :2], np.stack([f["interface_x0"], f["interface_y0"]], 1))
    np.testing.assert_array_equal(ends[:, 1, :2], np.stack([f["interface_x1"], f["interface_y1"]], 1))
    for name in ("energy_init", "intact", "kind"):
        np.testing.assert_array_equal(lines.cell_data[name][0], f[f"interface_{name}"])
    # the outlines are turned as the lattice: each bed joint runs along the long side of the bricks
    phi = params["specimen"]["orientation"]
    assert phi == pytest.approx(np.radians(30))
    bed = f["interface_kind"] == 0
    d = ends[bed, 1, :2] - ends[bed, 0, :2]
    along = np.abs(d @ np.array([np.cos(phi), np.sin(phi)])) / np.linalg.norm(d, axis=1)
    np.testing.assert_allclose(along, 1.0, atol=1e-9)
    long_side = quads[:, 1, :2] - quads[:, 0, :2]
    np.testing.assert_allclose(np.arctan2(long_side[:, 1], long_side[:, 0]), phi, atol=1e-12)


def test_every_case_is_exported_by_default_and_a_bad_case_is_refused(campaign, tmp_path):
    p = run("export", str(campaign), "-o", str(tmp_path / "all"), check=0)
    assert len(p.stdout.split()) == 4  # two cases, bricks and interfaces each
    for d in p.stdout.split():
        assert meshio.read(d).points.shape[0] > 0
    p = run("export", str(campaign), "--case", "7", "-o", str(tmp_path / "none"), check=2)
    assert "no case 7" in p.stderr
    p = run("export", str(tmp_path / "missing.h5"), check=2)
    assert "missing.h5" in p.stderr


def test_pd_snapshots_form_a_time_series_ending_in_the_stored_final_fields(tmp_path):
    with open(os.path.join(SRC, "examples", "pd", "plate-tension.json")) as fh:
        pd_input = json.load(fh)
    pd_input["run"]["steps"] = 600
    pd_input["output"] = {"snapshots_every": 150}
    (tmp_path / "p.json").write_text(json.dumps(pd_input))
    out = tmp_path / "p.h5"
    run("pd", str(tmp_path / "p.json"), "-o", str(out), check=0)
    doc = tmp_path / "p.xdmf"
    assert doc.exists()  # toughness pd writes the document beside its results
    with h5py.File(out, "r") as f:
        ux, uy, damage = (f["fields"][k][...] for k in ("ux", "uy", "damage"))
        x, y = f["fields"]["x"][...], f["fields"]["y"][...]
        dt = f["summary"].attrs["time_step"]
    with meshio.xdmf.TimeSeriesReader(str(doc)) as r:
        points, cells = r.read_points_cells()
        steps = [r.read_data(k) for k in range(r.num_steps)]
    np.testing.assert_array_equal(points[:, :2], np.stack([x, y], 1))
    assert cells[0].type == "vertex" and len(cells[0].data) == len(x)
    # snapshots at steps 150, 300, 450, and the final state at 600 (the snapshot there is the final state)
    times = [t for t, _, _ in steps]
    np.testing.assert_allclose(times, np.array([150, 300, 450, 600]) * dt, rtol=1e-12)
    t, final, _ = steps[-1]
    np.testing.assert_array_equal(final["displacement"][:, :2], np.stack([ux, uy], 1))
    np.testing.assert_array_equal(final["damage"], damage)
    # bonds never heal: every point's damage is non-decreasing through the series
    series = np.stack([s["damage"] for _, s, _ in steps])
    assert np.all(np.diff(series, axis=0) >= 0) and series[-1].max() > 0
    # export of a pd results file rewrites the same document
    run("export", str(out), "-o", str(tmp_path / "again"), check=0)
    assert (tmp_path / "again" / "p.xdmf").read_text().count("<Grid Name=\"step") == 3
    with meshio.xdmf.TimeSeriesReader(str(tmp_path / "again" / "p.xdmf")) as r:  # it finds ../p.h5
        r.read_points_cells()
        np.testing.assert_array_equal(r.read_data(r.num_steps - 1)[1]["damage"], damage)


def test_a_peridynamic_case_of_a_campaign_exports_its_grid_points(tmp_path):
    with open(os.path.join(SRC, "examples", "campaigns", "pd-reference.json")) as fh:
        m = json.load(fh)
    m["materials"][0]["peridynamics"]["grid_spacing"] = {"value": 2, "unit": "um"}
    m["specimens"] = [dict(m["specimens"][0], a_over_w=0.45)]
    (tmp_path / "m.json").write_text(json.dumps(m))
    out = tmp_path / "r.h5"
    run("run", str(tmp_path / "m.json"), "-o", str(out), "-q", check=0)
    p = run("export", str(out), "-o", str(tmp_path / "x"), check=0)
    cid, f, _ = stored(out, 0)
    assert [os.path.basename(d) for d in p.stdout.split()] == [f"case-0-{cid}-points.xdmf"]
    grid = meshio.read(p.stdout.split()[0])
    np.testing.assert_array_equal(grid.points[:, :2], np.stack([f["point_x"], f["point_y"]], 1))
    for name in ("energy_init", "u", "v"):
        np.testing.assert_array_equal(grid.point_data[name], f[f"point_{name}"])
