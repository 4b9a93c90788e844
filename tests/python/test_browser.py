"""The report's index.html in a real browser: headless Chromium (Debian's chromium and chromium-driver,
installed by scripts/setup.sh) loads the page; it must show every image, log no console error, and
have a table of cases that sorts when its header is clicked. The same check run on damaged copies of
the report (an image removed, a script error, an empty table) must report each damage."""

import os
import shutil
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "integration"))
from conftest import campaign_with_one_failure  # noqa: E402

from toughness_reports.__main__ import write_report  # noqa: E402

CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    assert os.path.exists(CHROMEDRIVER), "chromium-driver is missing: run scripts/setup.sh"
    opts = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--allow-file-access-from-files"):
        opts.add_argument(arg)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    yield driver
    driver.quit()


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("browser")
    results = campaign_with_one_failure(d, n_crack=3)
    write_report(str(results), str(d / "rep"))
    return d / "rep"


def page_problems(driver, index) -> list:
    """What a reader of index.html would find wrong: images that did not load, console errors, a table of
    cases without rows or whose first column does not sort on a click."""
    driver.get_log("browser")  # drop what earlier pages logged
    driver.get(index.as_uri())
    problems = []
    images = driver.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete && i.naturalWidth > 0]);")
    if not images:
        problems.append("no images")
    problems += [f"image {src} did not load" for src, ok in images if not ok]
    problems += [f"console: {e['message']}" for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    rows = driver.execute_script("return document.querySelectorAll('#cases tbody tr').length;")
    if rows == 0:
        problems.append("the table of cases has no rows")
        return problems
    first = "return Array.from(document.querySelectorAll('#cases tbody tr')).map(r => r.cells[0].textContent);"
    driver.execute_script("document.querySelector('#cases th').click();")
    up = driver.execute_script(first)
    driver.execute_script("document.querySelector('#cases th').click();")
    down = driver.execute_script(first)
    key = [float(v) for v in up]
    if key != sorted(key) or down != up[::-1]:
        problems.append(f"the table does not sort on its first column: {up} then {down}")
    return problems


def test_the_report_loads_in_chromium_with_every_image_and_a_sortable_table(browser, report):
    assert page_problems(browser, report / "index.html") == []


def damaged(report, tmp_path, name):
    copy = tmp_path / name
    shutil.copytree(report, copy)
    return copy


def test_the_browser_check_finds_a_missing_image_a_script_error_and_an_empty_table(browser, report, tmp_path):
    missing = damaged(report, tmp_path, "missing")
    png = sorted(missing.glob("*.png"))[0]
    png.unlink()
    found = page_problems(browser, missing / "index.html")
    assert found[0] == f"image {png.name} did not load" and all(png.name in p for p in found), found

    script = damaged(report, tmp_path, "script")
    page = (script / "index.html").read_text()
    (script / "index.html").write_text(page.replace("<script>", "<script>undefined_function();", 1))
    found = page_problems(browser, script / "index.html")
    assert any(p.startswith("console:") and "undefined_function" in p for p in found), found

    empty = damaged(report, tmp_path, "empty")
    page = (empty / "index.html").read_text()
    body = page[page.index("<tbody>") + len("<tbody>"): page.index("</tbody>")]
    (empty / "index.html").write_text(page.replace(body, ""))
    assert page_problems(browser, empty / "index.html") == ["the table of cases has no rows"]
