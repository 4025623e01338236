"""The wind in the operator's view (the file `uavwpt view` writes, in headless Chromium): a
constant wind as an arrow in the map's corner with its speed and where it blows from, a
field as an arrow at each point (at most 200), each leg's airspeed at its middle and in the
route's tooltip (from a GeoJSON's airspeeds_mps too); a still-air plan without any of it.
Every page ends with no console error or warning, no uncaught error and no alert."""

from __future__ import annotations

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest
from headless import chromium, drawn_near, needs_browser, open_tab
from windplans import LEG_AIRSPEEDS, ORIGIN, airspeed_plan, still_plan

from uavwpt.outputs.geojson import plan_feature_collection
from uavwpt.schema.air import Wind, WindPoint
from uavwpt.solvers.geo.frame import LocalFrame
from uavwpt.view.basemap import Basemap
from uavwpt.view.plan_file import view_html

pytestmark = needs_browser()
WIND_COLOUR = "#0f766e"


@pytest.fixture(scope="module")
def browser():
    with chromium() as b:
        yield b


def file_tab(browser, tmp_path: Path, plan, basemap: Basemap | None = None):
    html = tmp_path / "plan.html"
    html.write_text(view_html(plan.model_dump_json(), "plan.json", basemap), encoding="utf-8")
    tab = open_tab(browser)
    tab.page.goto(html.as_uri())
    tab.ready()
    return tab


def on_screen(page, x_m: float, y_m: float) -> tuple[float, float]:
    """Where the map (in metres: no tiles) draws (x_m, y_m), in page pixels."""
    return at_latlng(page, y_m, x_m)


def at_latlng(page, lat: float, lng: float) -> tuple[float, float]:
    """Where the map draws its (lat, lng): on tiles a WGS84 point, in metres (y, x)."""
    return page.evaluate(
        """([lat, lng]) => {
        const map = window.uavwptView.map, p = map.latLngToContainerPoint([lat, lng]),
              box = map.getContainer().getBoundingClientRect();
        return [box.left + p.x, box.top + p.y]; }""",
        [lat, lng],
    )


def leg_tooltip(page, route, k: int) -> str:
    """The route's tooltip with the mouse a third of the way along leg k."""
    a, b = route.steps[k], route.steps[k + 1]
    x, y = on_screen(page, a.x + (b.x - a.x) / 3, a.y + (b.y - a.y) / 3)
    page.mouse.move(x - 3, y - 3)
    page.mouse.move(x, y, steps=3)
    return page.wait_for_selector(".leaflet-tooltip").inner_text()


def test_a_constant_wind_is_an_arrow_in_the_corner_and_legs_show_their_airspeed(browser, tmp_path):
    plan = airspeed_plan()  # 6 m/s from 270 degrees: a westerly, blowing towards the east
    tab = file_tab(browser, tmp_path, plan)
    page = tab.page
    box = page.locator("#wind")
    assert box.count() == 1 and box.get_attribute("data-kind") == "constant"
    assert box.inner_text() == "wind 6.0 m/s from 270° (W)"
    arrow = box.locator("svg.wind-arrow path")
    assert arrow.get_attribute("transform") == "rotate(90.0 17 17)"  # pointing east
    assert page.evaluate("window.uavwptView.windArrows") == 1
    svg = box.locator("svg").bounding_box()
    assert drawn_near(page, svg["x"] + 17, svg["y"] + 17, WIND_COLOUR, half=3)
    route = plan.routes[0]
    text = leg_tooltip(page, route, 2)  # the third leg: 15.456 m/s
    assert "leg 3 of 6: airspeed 15.5 m/s, ground 14.5 m/s, heading 20°" in text
    assert tab.problems() == []


def test_a_geojson_with_airspeeds_names_each_legs_airspeed(browser, tmp_path):
    plan = airspeed_plan()
    html = tmp_path / "plan.html"
    features = plan_feature_collection(plan).model_dump_json()
    html.write_text(view_html(features, "plan.geojson"), encoding="utf-8")
    tab = open_tab(browser)
    page = tab.page
    page.goto(html.as_uri())
    tab.ready()
    assert page.locator("#wind").count() == 0  # a GeoJSON has no summary
    legs = page.evaluate("window.uavwptView.model.routes[0].legs.map(l => l.airspeed)")
    assert legs == list(LEG_AIRSPEEDS)
    assert tab.problems() == []


def test_leg_airspeeds_are_drawn_at_the_legs_middles(browser, tmp_path):
    """The same plan without and with airspeeds: the map differs at each leg's middle
    (its label), and not by a wind arrow (none without a wind)."""
    route = still_plan().routes[0]
    k = 2
    a, b = route.steps[k], route.steps[k + 1]
    shots = []
    for airspeeds in ([None] * 6, [12.0, 12.0, 15.456, 15.0, 14.0, 9.5]):
        tab = file_tab(browser, tmp_path, airspeed_plan(airspeeds, wind=None))
        page = tab.page
        assert page.locator("#wind").count() == 0
        x, y = on_screen(page, (a.x + b.x) / 2, (a.y + b.y) / 2)
        shots.append(page.screenshot(clip={"x": x - 30, "y": y - 10, "width": 60, "height": 20}))
        assert tab.problems() == []
    assert shots[0] != shots[1]


def field_plan(points: list[WindPoint]):
    return airspeed_plan(wind=Wind(points=points))


def test_a_field_is_an_arrow_at_each_of_its_points(browser, tmp_path):
    """A field given in lat/lon on a map in metres: each arrow where its point is."""
    frame = LocalFrame(ORIGIN["lat"], ORIGIN["lon"])
    places = [(150.0, 150.0), (-150.0, 150.0), (0.0, 180.0), (150.0, 60.0)]
    lat, lon = frame.to_latlon([p[0] for p in places], [p[1] for p in places])
    points = [
        WindPoint(lat=float(la), lon=float(lo), u_mps=0.0, v_mps=5.0 + i)  # towards the north
        for i, (la, lo) in enumerate(zip(lat, lon, strict=True))
    ]
    tab = file_tab(browser, tmp_path, field_plan(points))
    page = tab.page
    assert page.evaluate("window.uavwptView.windArrows") == len(points)
    assert page.locator("#wind").inner_text() == "wind field: 4 points, 5.0–8.0 m/s"
    for x_m, y_m in places:
        x, y = on_screen(page, x_m, y_m)
        assert drawn_near(page, x, y, WIND_COLOUR, half=3)
    x, y = on_screen(page, *places[0])
    page.mouse.move(x, y)
    tip = page.wait_for_selector(".leaflet-tooltip").inner_text()
    assert "wind 5.0 m/s from 180° (S)" in tip
    assert tab.problems() == []


class Tiles(BaseHTTPRequestHandler):
    """Any tile: a 1x1 grey PNG."""

    PNG = bytes.fromhex(
        "89504e470d0a1a0a0000000d49484452000000010000000108000000003a7e9b"
        "550000000a49444154789c63b80700008100806f1a1fa00000000049454e44ae"
        "426082"
    )

    def do_GET(self):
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


def test_on_tiles_a_field_in_metres_is_drawn_at_its_lat_lon(browser, tmp_path, tile_server):
    places = [(150.0, 150.0), (-150.0, 150.0), (0.0, 180.0)]
    points = [WindPoint(x=x, y=y, u_mps=4.0, v_mps=0.0) for x, y in places]  # towards the east
    basemap = Basemap(tile_server + "/{z}/{x}/{y}.png", "tiles")
    tab = file_tab(browser, tmp_path, field_plan(points), basemap)
    page = tab.page
    assert page.locator(".uavwpt-grid").count() == 0  # on tiles
    assert page.evaluate("window.uavwptView.windArrows") == len(places)
    lat, lon = LocalFrame(ORIGIN["lat"], ORIGIN["lon"]).to_latlon(*zip(*places, strict=True))
    for la, lo in zip(lat, lon, strict=True):
        assert drawn_near(page, *at_latlng(page, float(la), float(lo)), WIND_COLOUR, half=3)
    assert tab.problems() == []


def test_a_field_of_many_points_draws_200(browser, tmp_path):
    points = [
        WindPoint(x=-400.0 + 40 * i, y=-100.0 + 40 * j, u_mps=3.0, v_mps=-1.0)
        for i in range(20)
        for j in range(15)
    ]
    tab = file_tab(browser, tmp_path, field_plan(points))
    page = tab.page
    assert page.evaluate("window.uavwptView.windArrows") == 200
    assert page.locator("#wind").inner_text() == "wind field: 300 points (200 drawn), 3.2–3.2 m/s"
    assert tab.problems() == []


def test_a_still_air_plan_has_no_wind_and_no_airspeeds(browser, tmp_path):
    plan = still_plan()
    tab = file_tab(browser, tmp_path, plan)
    page = tab.page
    assert page.locator("#wind").count() == 0
    assert page.evaluate("window.uavwptView.windArrows") == 0
    assert page.evaluate("window.uavwptView.model.routes[0].legs") is None
    text = leg_tooltip(page, plan.routes[0], 2)
    assert "5 hover points" in text and "airspeed" not in text and len(text.splitlines()) == 2
    assert json.loads(page.evaluate("JSON.stringify(window.uavwptView.model.wind)")) is None
    assert tab.problems() == []
