"""The results browser in a real browser: `occloop report` over an open-loop, a closed-loop and a
regression run (and the diff of two open-loop runs), loaded from the file system by Debian's
headless Chromium. Every page is visited: every link and asset must resolve inside the site, no
page may request anything that is not a local file, no script may fail, every chart must be drawn,
and the pages must show the rows the results hold. Screenshots of the overview and an episode page
are written to OCCLOOP_SCREENSHOTS (default: the test's temporary folder)."""
import json
import os
import shutil
import subprocess
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

ROOT = Path(__file__).resolve().parents[2]
BINARY = os.environ.get("OCCLOOP_BINARY", str(ROOT / "build" / "bin" / "occloop"))
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
LOCAL_SCHEMES = {"file", "data", "blob", "about"}

BOXES_ROW = {"source": "gt_boxes", "rasterizer": "boxes", "classes": "vehicle_pedestrian"}


def occloop(*args):
    run = subprocess.run([BINARY, *map(str, args)], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert run.returncode in (0, 2), run.stdout + run.stderr  # regress: 2 when a case failed
    return run


def open_loop_run(synth_set, out, planner):
    config = {"version": "v1.0-synth", "split": "all", "max_samples": 4, "bootstrap": 20,
              "rows": [dict(BOXES_ROW, name="Bbox GT", planner=planner),
                       {"name": "Constant velocity", "source": "gt_boxes", "rasterizer": "boxes",
                        "planner": "configs/planners/constant_velocity.yaml"}]}
    out.mkdir(parents=True)
    (out.parent / (out.name + ".yaml")).write_text(json.dumps(config))
    occloop("openloop", "--config", out.parent / (out.name + ".yaml"), "--dataroot", synth_set, "--out", out)
    return out


@pytest.fixture(scope="module")
def site(synth_set, tmp_path_factory):
    work = tmp_path_factory.mktemp("report")
    a = open_loop_run(synth_set, work / "openloop_a", "configs/planners/stp3.yaml")
    b = open_loop_run(synth_set, work / "openloop_b", "configs/planners/stp3_lanekeeping.yaml")
    occloop("closedloop", "--config", "configs/experiments/regress_smoke.yaml", "--scenario",
            "scenarios/stopped_vehicle.yaml", "--out", work / "closedloop")
    occloop("regress", "scenarios", "--filter", "smoke", "--config", "configs/experiments/regress_smoke.yaml",
            "--jobs", "2", "--out", work / "regress")
    occloop("report", a, work / "closedloop", work / "regress", "--out", work / "site")
    occloop("report", a, b, "--diff", "--out", work / "diff_site")
    return work


@pytest.fixture(scope="module")
def browser():
    if not (Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists()):
        pytest.fail(f"{CHROMIUM} and {CHROMEDRIVER} are needed (Debian's chromium and chromium-driver)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1100",
                "--host-resolver-rules=MAP * ~NOTFOUND"):  # nothing can leave the machine even if asked
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL", "browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    yield driver
    driver.quit()


def requested_urls(driver):
    urls = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            urls.append(message["params"]["request"]["url"])
    return urls


REFERENCES = """return [...document.querySelectorAll('a[href]')].map(e => e.href)
  .concat([...document.querySelectorAll('img[src], video[src], script[src]')].map(e => e.src))
  .concat([...document.querySelectorAll('link[href]')].map(e => e.href));"""


def visit(driver, page):
    """Loads `page`; returns (its references, the URLs it requested, its script errors)."""
    driver.get_log("performance"), driver.get_log("browser")  # drop what earlier pages left
    driver.get(page.as_uri())
    refs = driver.execute_script(REFERENCES)
    charts = driver.execute_script(
        "return [...document.querySelectorAll('canvas[data-chart]')].map(c => !!Chart.getChart(c))")
    assert all(charts), f"{page}: a chart was not drawn"
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    return refs, requested_urls(driver), errors


def crawl(driver, root):
    """Every page reachable from index.html; fails on a missing target, a request off the file
    system or a script error."""
    seen, todo, pages = set(), [root / "index.html"], []
    while todo:
        page = todo.pop()
        if page in seen:
            continue
        seen.add(page)
        pages.append(page)
        refs, requests, errors = visit(driver, page)
        assert not errors, f"{page}: {errors}"
        off_machine = [u for u in requests if urlparse(u).scheme not in LOCAL_SCHEMES]
        assert not off_machine, f"{page} requested {off_machine}"
        for ref in refs:
            url = urlparse(ref)
            assert url.scheme == "file", f"{page} links to {ref}"
            target = Path(unquote(url.path))
            assert target.is_file(), f"{page} links to {target}, which is missing"
            assert root in target.parents, f"{page} links to {target}, outside the site"
            if target.suffix == ".html":
                todo.append(target)
    return pages


def test_every_page_resolves_requests_nothing_and_draws(site, browser):
    pages = crawl(browser, site / "site")
    episodes = [p for p in pages if "episodes" in p.parts or "cases" in p.parts]
    assert len(episodes) == 2 + 6, [str(p) for p in pages]  # the closed loop's 2 rows, the regression's 6 cases
    assert len(pages) >= 1 + 3 + len(episodes)


def test_the_overview_shows_the_rows_and_scenarios_the_results_hold(site, browser):
    browser.get((site / "site" / "index.html").as_uri())
    text = browser.find_element("tag name", "body").text
    for run in ("openloop_a", "closedloop", "regress"):
        summary = json.loads((site / run / "summary.json").read_text())
        rows = summary["rows"] if isinstance(summary, dict) else summary
        for row in rows:
            assert row["row"] in text, (run, row["row"])
    for line in (site / "regress" / "results.jsonl").read_text().splitlines():
        case = json.loads(line)
        assert case["scenario"] in text
    cells = browser.find_elements("css selector", "table.matrix td.cell.status-pass, table.matrix td.cell.status-xfail")
    assert len(cells) == 6  # the regression's 3 scenarios x 2 rows, each coloured by its status


def test_an_episode_page_has_its_video_pictures_and_cost_breakdown(site, browser):
    page = site / "site" / "runs" / "closedloop" / "episodes" / "stopped_vehicle" / "Bbox_GT.html"
    browser.get(page.as_uri())
    assert browser.find_elements("css selector", "video[src$='.mp4']")
    assert len(browser.find_elements("css selector", "img[src$='.png']")) == 2  # BEV key moments, plots
    text = browser.find_element("tag name", "body").text
    assert "Cost breakdown of each replan" in text and "score" in text
    drawn = int(browser.find_element("tag name", "body").get_attribute("data-charts-drawn"))
    assert drawn == 5  # four time series and the cost terms


def test_a_regression_case_page_links_the_other_rows_on_its_episode(site, browser):
    pages = sorted((site / "site" / "runs" / "regress" / "cases" / "stopped_vehicle").glob("seed*/Bbox_GT.html"))
    assert pages, "no case page for stopped_vehicle / Bbox GT"
    browser.get(pages[0].as_uri())
    others = [a.text for a in browser.find_elements("css selector", "p a") if a.text == "Occupancy GT (full)"]
    assert others, browser.find_element("tag name", "body").text[:500]


def test_the_diff_page_shows_rows_and_changed_cases(site, browser):
    crawl(browser, site / "diff_site")
    browser.get((site / "diff_site" / "diff.html").as_uri())
    text = browser.find_element("tag name", "body").text
    assert "The resolved configs differ" in text and "stp3_lanekeeping" in text
    assert "Bbox GT" in text and "Constant velocity" in text
    changed = browser.find_elements("css selector", "h2 + p")
    assert any("cases changed" in p.text and not p.text.startswith("0 of") for p in changed), text[:2000]


def test_the_browser_check_sees_a_request_off_the_machine(tmp_path, browser):
    page = tmp_path / "leak.html"
    page.write_text('<!DOCTYPE html><html><body><img src="http://example.invalid/x.png"></body></html>')
    _, requests, _ = visit(browser, page)
    assert "http://example.invalid/x.png" in requests


def test_screenshots_of_the_overview_and_an_episode(site, browser):
    out = Path(os.environ.get("OCCLOOP_SCREENSHOTS", site / "screenshots"))
    out.mkdir(parents=True, exist_ok=True)
    pages = {"overview.png": site / "site" / "index.html",
             "episode.png": site / "site" / "runs" / "closedloop" / "episodes" / "stopped_vehicle" / "Bbox_GT.html"}
    for name, page in pages.items():
        browser.get(page.as_uri())
        assert browser.save_screenshot(str(out / name))
        assert (out / name).stat().st_size > 20_000  # a page with tables and pictures, not a blank one
    shutil.copy(out / "overview.png", site / "overview.png")


def test_the_site_is_written_from_python_too_and_bad_input_is_a_config_error(site, tmp_path):
    import occloop
    index = occloop.report([site / "closedloop"], tmp_path / "py_site", title="From Python")
    assert Path(index) == tmp_path / "py_site" / "index.html"
    text = Path(index).read_text()
    assert "From Python" in text and "Occupancy GT (full)" in text
    (tmp_path / "empty").mkdir()
    with pytest.raises(occloop.ConfigError, match="empty: not a results folder"):
        occloop.report([tmp_path / "empty"], tmp_path / "other_site")
