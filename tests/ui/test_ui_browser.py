"""The report's loop in a real browser: headless Debian chromium driven by Playwright (issue 14).

Choose the lattice crane, change the dolly spring rate on its input screen, enter a bad
value and see the field's message, run 2 s of average road, see the summary table and a
figure, store it, run the TM9120, compare both in the data manager, delete one.

Screenshots go to the test's folder; with ``CRANE_SIM_UI_SCREENSHOTS=docs/images/ui`` they
are also written there, reduced to 256 colours (the pictures in docs/ui.md)::

    CRANE_SIM_UI_SCREENSHOTS=docs/images/ui python -m pytest tests/ui/test_ui_browser.py

Playwright uses the system chromium (``executable_path``): no browser download. On CI
(``CI=true``) a missing chromium or Playwright fails the test instead of skipping it.
"""

from __future__ import annotations

import os
import shutil
import threading
from pathlib import Path

import pytest

from crane_model.vehicles.overrides import parameter_values

RUN_TIMEOUT_MS = 600_000


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _need(what: str) -> None:
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} (CI=true: the browser test must run)")
    pytest.skip(what)


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    from werkzeug.serving import make_server

    from crane_model.ui import create_app

    runs = tmp_path_factory.mktemp("browser") / "runs"
    app = create_app(runs)
    srv = make_server("127.0.0.1", 0, app, threaded=True)
    thread = threading.Thread(target=srv.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{srv.server_port}/", runs, app
    srv.shutdown()
    thread.join(timeout=30)


@pytest.fixture(scope="module")
def page():
    exe = _chromium()
    if exe is None:
        _need("chromium is not installed (apt-get install -y chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _need("playwright is not installed (pip install '.[test]')")
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=exe, headless=True, args=["--no-sandbox", "--disable-gpu"])
        context = browser.new_context(viewport={"width": 1100, "height": 760})  # one browser: tabs share it
        pg = context.new_page()
        pg.set_default_timeout(120_000)
        pg.on("dialog", lambda d: d.accept())  # the confirmations (delete)
        yield pg
        browser.close()


def _shot(page, element: str, name: str, out: Path) -> None:
    path = out / f"{name}.png"
    page.locator(element).screenshot(path=str(path))
    target = os.environ.get("CRANE_SIM_UI_SCREENSHOTS")
    if target:
        from PIL import Image

        Path(target).mkdir(parents=True, exist_ok=True)
        Image.open(path).convert("RGB").quantize(256).save(Path(target) / path.name, optimize=True)


def _run_from_road_screen(page, duration: str) -> None:
    page.click("button[data-screen=road]")
    page.select_option("#road-type", "random")
    page.select_option("#roughness", "average")
    page.fill("#duration", duration)
    page.press("#duration", "Tab")
    page.wait_for_function("document.getElementById('duration').value === '2 s' && !document.getElementById('run').disabled")
    page.click("#run")
    page.wait_for_selector("#progress-box:not([hidden])")


def _start_from(page, preset: str) -> None:
    page.click("button[data-screen=main]")
    page.select_option("#preset", preset)
    page.click("#load-preset")
    page.wait_for_function(f"document.getElementById('status').textContent.startsWith('{preset}: 7 axles')", timeout=RUN_TIMEOUT_MS)


def test_the_reports_loop_in_the_browser(server, page, tmp_path):
    base, runs, app = server
    page.goto(base)
    page.wait_for_selector("body[data-ready='1']", timeout=RUN_TIMEOUT_MS)

    # main screen: the lattice crane
    _start_from(page, "lattice-8470")
    assert page.input_value("#carrier") == "4-AC-WB" and page.input_value("#dolly") == "3-AD-LS-I" and page.input_value("#boom") == "lattice"
    assert page.locator("#schematic circle").count() == 7
    _shot(page, "#screen-main", "main", tmp_path)

    # the dolly's input screen: a bad value shows the CLI's message for the field, then the new spring rate
    page.click("button[data-screen=inputs]")
    page.click("button[data-tab=dolly]")
    field = "input[data-param='dolly_1.k_s']"
    page.fill(field, "abc")
    page.press(field, "Tab")
    msg = page.locator("[data-param-msg='dolly_1.k_s']")
    msg.filter(has_text="is invalid").wait_for()
    from crane_model.core.errors import InputError
    from crane_model.ui.screens import document_config, preset_document

    vehicle = app.extensions["crane_sim"]["cache"].base_vehicle(document_config(preset_document("lattice-8470")))
    with pytest.raises(InputError) as exc:
        parameter_values(vehicle.system, {"dolly_1.k_s": "abc"}, "parameters")
    assert msg.inner_text() == str(exc.value)
    assert "bad" in page.get_attribute(field, "class")
    _shot(page, "#screen-inputs", "input_screen", tmp_path)
    page.fill(field, "600 kN/m")
    page.press(field, "Tab")
    page.wait_for_function("document.getElementById('status').textContent === 'dolly_1.k_s = 600000 (SI)'")
    assert msg.inner_text() == ""

    # 2 s of average road; the summary window with its table and a figure
    _run_from_road_screen(page, "2 s")
    _shot(page, "#screen-road", "road_and_run", tmp_path)
    page.wait_for_selector("#summary-body:not([hidden])", timeout=RUN_TIMEOUT_MS)
    assert page.locator("#axle-table tr").count() == 8  # header + 7 axles
    assert "lattice-8470" in page.inner_text("#summary-title")
    page.click("#make-figures")
    page.wait_for_selector("#figures img[data-figure='load.png']")
    assert page.evaluate("[...document.querySelectorAll('#figures img')].every((i) => i.complete && i.naturalWidth > 100)")
    view = page.get_attribute("#history", "data-view")
    box = page.locator("#history").bounding_box()
    page.mouse.move(box["x"] + 300, box["y"] + 100)
    page.mouse.down()
    page.mouse.move(box["x"] + 600, box["y"] + 100)
    page.mouse.up()
    assert page.get_attribute("#history", "data-view") != view  # zoomed in on the time history
    _shot(page, "#screen-summary", "summary", tmp_path)
    second = page.context.new_page()  # a second tab sees the same runs
    second.goto(base)
    second.wait_for_selector("body[data-ready='1']", timeout=RUN_TIMEOUT_MS)
    second.click("button[data-screen=road]")
    second.locator("#job-list").filter(has_text="lattice-8470: done").wait_for()
    second.close()
    page.fill("#store-name", "lattice-k600")
    page.click("#store")
    page.locator("#store-msg").filter(has_text="stored run lattice-k600").wait_for()

    # the TM9120, same road
    _start_from(page, "telescoping-tm9120")
    _run_from_road_screen(page, "2 s")
    page.locator("#summary-title").filter(has_text="telescoping-tm9120").wait_for(timeout=RUN_TIMEOUT_MS)
    page.fill("#store-name", "tm9120")
    page.click("#store")
    page.locator("#store-msg").filter(has_text="stored run tm9120").wait_for()

    # data manager: compare both with own legends and title, then delete one
    page.click("button[data-screen=manager]")
    page.wait_for_selector("[data-select='tm9120']")
    page.check("[data-select='lattice-k600']")
    page.check("[data-select='tm9120']")
    page.fill("[data-label='lattice-k600']", "lattice, dolly k 600 kN/m")
    page.fill("[data-label='tm9120']", "TM9120")
    page.fill("#user-title", "2 s average road")
    for axle in (1, 5, 6, 7):
        page.check(f"[data-axle='{axle}']")
    assert page.input_value("#compare-axles") == "1,5,6,7"
    page.click("#compare")
    page.locator("#manager-msg").filter(has_text="compared 2 runs").wait_for()
    assert page.locator("#compare-figures img").count() == 4
    table = page.inner_text("#compare-table")
    assert "lattice, dolly k 600 kN/m" in table and "axle 7 (dolly)" in table and "axle 2 (carrier)" not in table
    _shot(page, "#screen-manager", "data_manager", tmp_path)
    page.uncheck("[data-select='lattice-k600']")
    page.click("#delete")
    page.locator("#manager-msg").filter(has_text="deleted tm9120").wait_for()
    assert page.locator("[data-select]").count() == 1
    assert not (runs / "tm9120").exists() and (runs / "lattice-k600" / "summary.json").is_file()
