"""The pages people read, opened in a real browser (headless Chromium through Selenium): the
default study's report.html, copied alone into an empty folder, and the documentation site's
index, one guide and one notebook (build/docs/html, from scripts/docs). Each page must load with no console
error and no failed request and fetch nothing from the network, every figure must render with a
non-zero size, the page must fit a phone's width and a projector's (tables scroll inside their
frame), and clicking a table's header must sort its rows by that column.

Skipped, saying why, where Chromium, its driver or Selenium is missing (scripts/install-deps
installs them), and the site's pages where the site is not built (run scripts/docs)."""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHROMIUM = os.environ.get("WRISTLAB_CHROMIUM", "/usr/bin/chromium")
DRIVER = os.environ.get("WRISTLAB_CHROMEDRIVER", "/usr/bin/chromedriver")
DOCS = pathlib.Path(os.environ.get("WRISTLAB_DOCS_HTML", ROOT / "build" / "docs" / "html"))
CLI = os.environ.get("WRISTLAB_CLI", str(ROOT / "build" / "wristlab"))
PHONE, PROJECTOR = (390, 844), (1920, 1080)


@pytest.fixture(scope="module")
def browser():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        pytest.skip("python3-selenium is not installed (scripts/install-deps installs it): no browser test")
    for path in (CHROMIUM, DRIVER):
        if not os.access(path, os.X_OK):
            pytest.skip(f"{path} is missing (Debian's chromium and chromium-driver; scripts/install-deps): no browser test")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--no-first-run", "--disable-extensions", "--disable-background-networking"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    driver.set_page_load_timeout(30)
    yield driver
    driver.quit()


def open_page(driver, path, size=PROJECTOR):
    """Loads `path`; returns (console errors, failed or non-local requests)."""
    driver.get_log("browser")
    driver.get_log("performance")
    driver.set_window_size(*size)
    driver.get(path.as_uri())
    driver.execute_script("return document.readyState")
    errors = [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    bad = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        params = message.get("params", {})
        if message["method"] == "Network.loadingFailed":
            bad.append(f"failed: {params.get('errorText')} ({params.get('requestId')})")
        elif message["method"] == "Network.requestWillBeSent":
            url = params["request"]["url"]
            if not url.startswith(("file://", "data:", "about:")):
                bad.append(f"network request: {url}")
        elif message["method"] == "Network.responseReceived":
            status = params["response"].get("status", 0)
            if status >= 400:
                bad.append(f"HTTP {status}: {params['response']['url']}")
    return errors, bad


def check_loads_and_fits(driver, path):
    for size in (PROJECTOR, PHONE):
        errors, bad = open_page(driver, path, size)
        assert errors == [], f"{path.name} at {size}: console errors {errors}"
        assert bad == [], f"{path.name} at {size}: {bad}"
        # Nothing wider than the window: tables and code scroll inside their frames.
        overflow = driver.execute_script(
            "return document.documentElement.scrollWidth - document.documentElement.clientWidth")
        assert overflow <= 1, f"{path.name} is {overflow} px wider than a {size[0]} px window"


def figure_sizes(driver):
    return driver.execute_script("""
        return Array.from(document.querySelectorAll('figure svg, img')).map(function (e) {
          var r = e.getBoundingClientRect();
          var ok = e.tagName.toLowerCase() !== 'img' || (e.complete && e.naturalWidth > 0);
          return [r.width, r.height, ok];
        });""")


def column(driver, table, k):
    return driver.execute_script(
        "var k = arguments[1]; return Array.from(arguments[0].tBodies[0].rows).map(function (r) { return r.cells[k].textContent.trim(); });",
        table, k)


@pytest.fixture(scope="module")
def lone_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    r = subprocess.run([CLI, "run", str(ROOT / "configs" / "thesis-chapter3.toml"), "--no-plots", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    alone = tmp_path_factory.mktemp("alone")
    shutil.copy(out / "report.html", alone / "report.html")
    assert [p.name for p in alone.iterdir()] == ["report.html"]
    return alone / "report.html", json.loads((out / "summary.json").read_text())


def test_report_of_the_default_study_alone_in_its_folder(browser, lone_report):
    from selenium.webdriver.common.by import By

    path, summary = lone_report
    check_loads_and_fits(browser, path)
    open_page(browser, path, PHONE)
    sizes = figure_sizes(browser)
    # One Delta-PS figure per hypothesis of the study (seven), each drawn.
    assert len(sizes) == len(summary["sweep"][0]["hypotheses"]) == 7
    assert all(w > 100 and h > 50 and ok for w, h, ok in sizes), sizes
    # Sorting the fits table by A [deg]: ascending, then descending, the rows moved with it.
    table = browser.find_elements(By.CSS_SELECTOR, "table.sortable")[0]
    header = table.find_elements(By.CSS_SELECTOR, "thead th")
    names = [h.text for h in header]
    k = next(i for i, n in enumerate(names) if n.startswith("A [deg]"))
    before = column(browser, table, k)
    rows_before = column(browser, table, 0)
    header[k].click()
    after = column(browser, table, k)
    values = [float(v) for v in after if v != "-"]
    assert values == sorted(values) and after != before, (before, after)
    assert header[k].get_attribute("aria-sort") == "ascending"
    assert column(browser, table, 0) != rows_before  # whole rows moved, not only the cells
    header[k].click()
    values = [float(v) for v in column(browser, table, k) if v != "-"]
    assert values == sorted(values, reverse=True)
    # The hypothesis names stayed with their numbers (the A of each row is the summary's).
    fits = {h["name"]: h["fit"]["amplitude_deg"] for h in summary["sweep"][0]["hypotheses"]}
    for name, a in zip(column(browser, table, 0), column(browser, table, k)):
        assert abs(float(a) - fits[name]) <= 0.0005 + 1e-12, name  # report.md rounds A to 3 decimals


@pytest.mark.parametrize("page", ["index.html", "model.html", "notebooks/chapter3-study.html"])
def test_documentation_site_pages(browser, page):
    path = DOCS / page
    if not path.exists():
        pytest.skip(f"{path} is not built (run scripts/docs first)")
    check_loads_and_fits(browser, path)
    assert all(w > 0 and h > 0 and ok for w, h, ok in figure_sizes(browser))
    # The site's navigation lists the guides.
    links = browser.execute_script("return Array.from(document.querySelectorAll('a')).map(function (a) { return a.getAttribute('href'); })")
    assert any(l and l.split("/")[-1].startswith("study.html") for l in links), links[:20]
