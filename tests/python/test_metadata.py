"""One version for the project: the report package's and the citation's are the CMake project's, and the
citation names the licence the repository carries."""

import os
import re

SRC = os.environ.get("TOUGHNESS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def read(*parts):
    return open(os.path.join(SRC, *parts), encoding="utf-8").read()


def test_every_version_is_the_cmake_projects():
    project = re.search(r"project\(toughness VERSION ([0-9.]+)", read("CMakeLists.txt")).group(1)
    assert re.search(r'^version = "([0-9.]+)"', read("reports", "pyproject.toml"), re.M).group(1) == project
    assert re.search(r"^version: ([0-9.]+)$", read("CITATION.cff"), re.M).group(1) == project


def test_the_citation_names_the_licence_in_the_repository():
    assert re.search(r"^license: GPL-3.0-or-later$", read("CITATION.cff"), re.M)
    assert "GNU GENERAL PUBLIC LICENSE" in read("LICENSE") and "Version 3, 29 June 2007" in read("LICENSE")
