"""The operator's view in headless Chromium: served by a real uvicorn (a job's plan after the
API key is entered once, a file opened, a layout pasted and planned, a GeoJSON dropped,
the exports) and as the file `uavwpt view` writes, opened from disk (routes and timeline
rows highlighted together, the battery curve ending at the plan's battery_left_j, the sort,
the offline exports, tiles from UAVWPT_TILE_URL). Every page ends with no console error or
warning, no uncaught error and no alert; ids with HTML in them are shown as text."""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import ClassVar

import httpx
import pytest
from headless import chromium, drawn_near, needs_browser, open_tab
from servers import api
from viewplans import HOSTILE, fleet_plan, hostile_plan, paper_layout, paper_plan

from uavwpt.outputs.geojson import plan_feature_collection
from uavwpt.schema.plan import Plan
from uavwpt.view.basemap import Basemap
from uavwpt.view.plan_file import view_html

pytestmark = needs_browser()
KEY = "view-browser-key-0123456789"
AUTH = {"Authorization": f"Bearer {KEY}"}
SET_KEY = f"sessionStorage.setItem('uavwpt.apiKey', {json.dumps(KEY)})"


@pytest.fixture(scope="module")
def browser():
    with chromium() as b:
        yield b


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    with api(tmp_path_factory.mktemp("view-browser"), api_keys=f"ops={KEY}") as url:
        yield url


def legend_count(page) -> int:
    return page.locator("#legend .legend-route").count()


def write(tmp_path: Path, name: str, doc: dict) -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def on_screen(page, x_m: float, y_m: float) -> tuple[float, float]:
    """Where the map (in metres) draws the point (x_m, y_m), in page pixels."""
    return page.evaluate(
        """([x, y]) => {
        const map = window.uavwptView.map, p = map.latLngToContainerPoint([y, x]),
              box = map.getContainer().getBoundingClientRect();
        return [box.left + p.x, box.top + p.y]; }""",
        [x_m, y_m],
    )


def finished_job(server: str, body: dict) -> tuple[str, dict]:
    r = httpx.post(f"{server}/v1/plan", json=body, headers=AUTH, timeout=30)
    assert r.status_code == 202, r.text
    job = r.json()["job_id"]
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        view = httpx.get(f"{server}/v1/jobs/{job}", headers=AUTH, timeout=10).json()
        if view["status"] == "succeeded":
            return job, view["plan"]
        assert view["status"] in ("queued", "running"), view
        time.sleep(0.2)
    raise AssertionError(f"job {job} did not finish")


def test_a_job_is_shown_once_the_key_is_entered_and_the_key_is_kept(browser, server):
    job, plan = finished_job(server, paper_layout() | {"mode": "quality", "method": "heuristic"})
    tab = open_tab(browser)
    page = tab.page
    page.goto(f"{server}/v1/view?job={job}")
    page.wait_for_selector("#key-dialog[open]")
    page.fill("#key-input", KEY)
    page.click("#key-use")
    tab.ready()
    assert legend_count(page) == len(plan["routes"]) > 1
    assert page.locator("#summary tbody tr").count() == len(plan["routes"])
    assert page.locator(".timeline-row").count() == len(plan["routes"])
    assert f"job {job}" in page.inner_text("#status")
    page.reload()  # the key is in the tab's session storage: no second prompt
    tab.ready()
    assert not page.locator("#key-dialog[open]").count()
    assert legend_count(page) == len(plan["routes"])
    assert tab.problems() == []


def test_ids_with_html_in_an_opened_file_are_text(browser, server, tmp_path):
    tab = open_tab(browser)
    page = tab.page
    page.goto(f"{server}/v1/view")
    page.set_input_files("#file-input", str(write(tmp_path, "hostile.json", hostile_plan())))
    tab.ready()
    assert legend_count(page) == len(hostile_plan()["routes"])
    cells = page.locator("#unassigned td").all_text_contents()
    assert HOSTILE in cells and "<b>far</b> " + HOSTILE in cells
    assert "<i>depot</i>" + HOSTILE in page.inner_text("#legend")
    assert page.locator("img[src=x], #unassigned script, #legend i, #unassigned b").count() == 0
    x, y = on_screen(page, 10, 10)  # the hostile unassigned IoTD
    assert drawn_near(page, x, y, "#b00020")  # its cross
    page.mouse.move(x, y)
    tip = page.wait_for_selector(".leaflet-tooltip")
    assert HOSTILE in tip.inner_text()
    assert tab.problems() == []


def test_a_pasted_layout_is_planned_as_a_fast_plan(browser, server):
    tab = open_tab(browser)
    page = tab.page
    page.add_init_script(SET_KEY)
    page.goto(f"{server}/v1/view")
    page.click("#paste-open")
    page.fill("#paste-text", json.dumps(paper_layout() | {"mode": "quality"}))
    page.click("#paste-load")
    tab.ready()
    routes = page.evaluate("window.uavwptView.model.plan.routes.length")
    assert page.evaluate("window.uavwptView.model.plan.summary.solver.mode") == "fast"
    assert legend_count(page) == routes == page.locator("#summary tbody tr").count()
    assert "planned" in page.inner_text("#status")
    assert tab.problems() == []


def test_a_dropped_geojson_is_drawn_without_a_timeline(browser, server):
    features = plan_feature_collection(Plan.model_validate(fleet_plan())).model_dump(mode="json")
    tab = open_tab(browser)
    page = tab.page
    page.goto(f"{server}/v1/view")
    page.evaluate(
        """(text) => {
        const dt = new DataTransfer();
        dt.items.add(new File([text], "fleet.geojson", {type: "application/geo+json"}));
        document.dispatchEvent(new DragEvent("drop", {dataTransfer: dt, bubbles: true,
                                                      cancelable: true})); }""",
        json.dumps(features),
    )
    tab.ready()
    assert legend_count(page) == len(fleet_plan()["routes"])
    assert page.locator(".timeline-row").count() == 0
    assert "GeoJSON" in page.inner_text("#timeline-note")
    assert page.locator("#unassigned tbody tr").count() == len(fleet_plan()["unassigned"])
    assert tab.problems() == []


def test_the_served_page_exports_geojson_and_missions(browser, server, tmp_path):
    plan = fleet_plan()
    tab = open_tab(browser)
    page = tab.page
    page.add_init_script(SET_KEY)
    page.goto(f"{server}/v1/view")
    page.set_input_files("#file-input", str(write(tmp_path, "fleet.json", plan)))
    tab.ready()
    with page.expect_download() as got:
        page.click("#export-geojson")
    features = json.loads(Path(got.value.path()).read_text())
    want = plan_feature_collection(Plan.model_validate(plan)).model_dump(mode="json")
    assert features == want and got.value.suggested_filename == "fleet.geojson"
    uav = plan["routes"][-1]["uav"]
    page.select_option("#mission-uav", str(uav))
    for fmt, name, head in (
        ("wpl", f"uav{uav}.waypoints", "QGC WPL 110\n"),
        ("qgc", f"uav{uav}.plan", '{"fileType"'),
        ("fence", f"uav{uav}.fence.waypoints", "QGC WPL 110\n"),
    ):
        page.select_option("#mission-format", fmt)
        with page.expect_download() as got:
            page.click("#export-mission")
        assert got.value.suggested_filename == name
        assert Path(got.value.path()).read_text().replace(" ", "").startswith(head.replace(" ", ""))
    assert tab.problems() == []


def file_tab(browser, tmp_path: Path, plan: dict, basemap: Basemap | None = None):
    html = tmp_path / "plan.html"
    html.write_text(view_html(json.dumps(plan), "plan.json", basemap), encoding="utf-8")
    tab = open_tab(browser)
    tab.requests = []
    tab.page.on("request", lambda r: tab.requests.append(r.url))
    tab.page.goto(html.as_uri())
    tab.ready()
    return tab


@pytest.mark.parametrize("name", ["paper", "fleet"])
def test_the_file_page_highlights_a_clicked_route_and_ends_its_battery_right(
    browser, tmp_path, name
):
    plan = paper_plan() if name == "paper" else fleet_plan()
    tab = file_tab(browser, tmp_path, plan)
    page = tab.page
    assert legend_count(page) == len(plan["routes"])
    for depot in plan["depots"]:
        assert drawn_near(page, *on_screen(page, depot["x"], depot["y"]), "#111827")
    for i, route in enumerate(plan["routes"]):
        curve = page.evaluate(f"window.uavwptView.batteryCurve({i})")
        assert curve[-1][1] == route["steps"][-1]["battery_left_j"]
        assert curve[0][1] == route["steps"][0]["battery_left_j"]
    last = len(plan["routes"]) - 1
    x, y = page.evaluate(f"window.uavwptView.routeAnchor({last})").values()
    page.mouse.click(x, y)
    assert page.evaluate("window.uavwptView.selected") == last
    row = page.locator(f".timeline-row[data-index='{last}']")
    assert "selected" in row.get_attribute("class") and row.get_attribute("aria-selected") == "true"
    assert page.locator(".timeline-row.selected").count() == 1
    assert page.locator(f"#summary tr[data-index='{last}']").get_attribute("class") == "selected"
    assert "selected" in page.locator(f".legend-route[data-index='{last}']").get_attribute("class")
    page.locator(".timeline-row[data-index='0']").click()
    assert page.evaluate("window.uavwptView.selected") == 0
    page.click("#summary th[data-key=energy]")
    energies = [
        r["energy_j"]["total"] for r in sorted(plan["routes"], key=lambda r: r["energy_j"]["total"])
    ]
    shown = page.locator("#summary tbody tr").evaluate_all(
        "rows => rows.map(r => Number(r.dataset.index))"
    )
    assert [plan["routes"][i]["energy_j"]["total"] for i in shown] == energies
    assert all(u.startswith(("file:", "data:", "blob:")) for u in tab.requests), tab.requests
    assert tab.problems() == []


def test_the_file_page_exports_offline(browser, tmp_path):
    plan = fleet_plan()
    tab = file_tab(browser, tmp_path, plan)
    page = tab.page
    with page.expect_download() as got:
        page.click("#export-geojson")
    assert json.loads(Path(got.value.path()).read_text())["type"] == "FeatureCollection"
    with page.expect_download() as got:
        page.click("#export-mission")
    assert Path(got.value.path()).read_text().startswith("QGC WPL 110\n")
    assert page.locator("#mission-format option[value=qgc]").is_disabled()
    assert tab.problems() == []


class Tiles(BaseHTTPRequestHandler):
    """Any tile: a 1x1 PNG (grey), counted."""

    PNG = bytes.fromhex(
        "89504e470d0a1a0a0000000d49484452000000010000000108000000003a7e9b"
        "550000000a49444154789c63b80700008100806f1a1fa00000000049454e44ae"
        "426082"
    )
    served: ClassVar[list[str]] = []

    def do_GET(self):
        Tiles.served.append(self.path)
        self.send_response(200)
        self.send_header("Content-Type", "image/png")
        self.send_header("Content-Length", str(len(self.PNG)))
        self.end_headers()
        self.wfile.write(self.PNG)

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def tile_server():
    srv = ThreadingHTTPServer(("127.0.0.1", 0), Tiles)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{srv.server_port}"
    srv.shutdown()


def test_tiles_come_from_the_tile_url_with_its_attribution_as_text(browser, tmp_path, tile_server):
    basemap = Basemap(tile_server + "/{z}/{x}/{y}.png", "© Tiles <b>bold</b>")
    tab = file_tab(browser, tmp_path, fleet_plan(), basemap)
    page = tab.page
    page.wait_for_function("document.querySelectorAll('img.leaflet-tile-loaded').length > 0")
    assert Tiles.served and all(p.endswith(".png") for p in Tiles.served)
    assert "© Tiles <b>bold</b>" in page.inner_text(".leaflet-control-attribution")
    assert page.locator(".leaflet-control-attribution b").count() == 0
    assert page.locator(".uavwpt-grid").count() == 0  # the basemap instead of the grid
    assert legend_count(page) == len(fleet_plan()["routes"])
    assert tab.problems() == []
