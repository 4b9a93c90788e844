import json
import os
import subprocess

import pytest

BIN = os.environ.get("TOUGHNESS_BIN", "toughness")
SRC = os.environ.get("TOUGHNESS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def small_manifest(n_crack=6, heights=(8e-6, 10e-6)):
    """A manifest of n_crack x len(heights) quick cases (a few hundred bricks each)."""
    return {
        "campaign": {"name": "small", "description": "integration test"},
        "materials": [{"name": "m",
                       "brick": {"length": {"value": 5, "unit": "um"}, "thickness": {"value": 0.5, "unit": "um"}},
                       "mortar": {"youngs_modulus": {"value": 4, "unit": "GPa"}, "poisson_ratio": 0.35,
                                  "bed_thickness": {"value": 25, "unit": "nm"}}}],
        "specimens": [{"name": "SENT", "type": "sent", "width": {"value": 80, "unit": "um"},
                       "height": {"sweep": list(heights)},
                       "a_over_w": {"range": {"start": 0.2, "stop": 0.6, "num": n_crack}}}],
        "loading": {"opening": {"value": 10, "unit": "nm"}},
    }


def campaign_with_one_failure(directory, n_crack):
    """Runs small_manifest(n_crack) in `directory` with its case 1 failing on purpose (a row with a
    message and no results); returns the results file."""
    m = directory / "m.json"
    m.write_text(json.dumps(small_manifest(n_crack=n_crack)))
    out = directory / "r.h5"
    p = subprocess.run([BIN, "run", str(m), "-o", str(out), "-q"], env=dict(os.environ, TOUGHNESS_TEST_FAIL_CASES="1"))
    assert p.returncode == 1  # one case failed
    return out


def run(*args, env=None, check=None):
    e = dict(os.environ)
    e.update(env or {})
    p = subprocess.run([BIN, *args], capture_output=True, text=True, env=e, timeout=300)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


@pytest.fixture
def manifest(tmp_path):
    path = tmp_path / "small.json"
    path.write_text(json.dumps(small_manifest()))
    return path
