"""The view's HTML: the served page has no inline script and its Content-Security-Policy,
the file written by `uavwpt view` carries the plan as inert JSON and a CSP that allows
exactly its inlined scripts and styles by hash; tile URLs; the package ships every file."""

from __future__ import annotations

import fnmatch
import json
import re
import tomllib
from html.parser import HTMLParser
from pathlib import Path

import pytest
from pydantic import ValidationError
from viewplans import HOSTILE, fleet_plan, hostile_plan, paper_plan

from uavwpt.cli import main
from uavwpt.schema.plan import Plan
from uavwpt.service.settings import Settings
from uavwpt.view import assets
from uavwpt.view.basemap import Basemap, InvalidTileUrl, tile_source
from uavwpt.view.page import DATA_ID, file_page, script_json, served_page, served_policy
from uavwpt.view.plan_file import plan_data, view_html

ROOT = Path(__file__).resolve().parents[2]


class Elements(HTMLParser):
    """The page's script, style and meta elements: (attributes, text)."""

    def __init__(self, page: str) -> None:
        super().__init__(convert_charrefs=True)
        self.found: list[tuple[str, dict, str]] = []
        self._open: tuple[str, dict] | None = None
        self._text: list[str] = []
        self.feed(page)

    def handle_starttag(self, tag, attrs):
        if tag in ("script", "style"):
            self._open, self._text = (tag, dict(attrs)), []
        elif tag in ("meta", "link"):
            self.found.append((tag, dict(attrs), ""))

    def handle_data(self, data):
        if self._open:
            self._text.append(data)

    def handle_endtag(self, tag):
        if self._open and tag == self._open[0]:
            self.found.append((tag, self._open[1], "".join(self._text)))
            self._open = None

    def of(self, tag: str) -> list[tuple[dict, str]]:
        return [(a, t) for k, a, t in self.found if k == tag]


def data_of(page: str) -> dict:
    blocks = [t for a, t in Elements(page).of("script") if a.get("id") == DATA_ID]
    assert len(blocks) == 1
    return json.loads(blocks[0])


def test_script_json_cannot_end_its_element_and_reads_back():
    data = {"id": "</script><!--<script>alert(1)</script>", "amp": "a&b", "ls": "\u2028\u2029"}
    text = script_json(data)
    assert not set(text) & {"<", ">", "&", "\u2028", "\u2029"}
    assert json.loads(text) == data


def test_the_served_page_has_no_inline_script_and_names_only_its_files():
    page = served_page(None, keys=True)
    found = Elements(page)
    for attrs, text in found.of("script"):
        assert attrs.get("src") or attrs.get("type") == "application/json", attrs
        assert not text.strip() or attrs.get("type") == "application/json"
    srcs = [a["src"] for a, _ in found.of("script") if "src" in a]
    hrefs = [a["href"] for a, _ in found.of("link") if a["rel"] == "stylesheet"]
    names = [re.sub(r"^view/static/|\?v=\w+$", "", u) for u in srcs + hrefs]
    assert names == [*assets.SCRIPTS, *assets.STYLES]
    assert all(f"?v={assets.version()}" in u for u in srcs + hrefs)
    assert not found.of("style")
    assert data_of(page) == {"mode": "served", "tiles": None, "keys": True}
    assert "http-equiv" not in page  # the CSP is the response's header


def test_the_served_policy_allows_the_service_and_the_tile_host_only():
    plain = served_policy(None)
    assert "script-src 'self'" in plain and "style-src 'self'" in plain
    assert "'unsafe-inline'" not in plain and "'unsafe-eval'" not in plain
    assert "img-src 'self';" in plain and "connect-src 'self'" in plain
    assert "default-src 'none'" in plain and "frame-ancestors 'none'" in plain
    tiles = served_policy(Basemap("https://{s}.tile.example.org/{z}/{x}/{y}.png"))
    assert "img-src 'self' https://*.tile.example.org;" in tiles


def test_the_file_page_allows_exactly_its_inline_scripts_and_styles_by_hash():
    page = view_html(json.dumps(hostile_plan()), "hostile.json")
    found = Elements(page)
    meta = [
        a["content"]
        for a in (a for a, _ in found.of("meta"))
        if a.get("http-equiv") == "Content-Security-Policy"
    ]
    assert len(meta) == 1
    policy = dict(d.strip().split(" ", 1) for d in meta[0].split(";"))
    code = [t for a, t in found.of("script") if a.get("type") != "application/json"]
    styles = [t for _, t in found.of("style")]
    assert len(code) == 1 and len(styles) == len(assets.STYLES)
    assert policy["script-src"] == assets.csp_hash(code[0])
    assert policy["style-src"].split() == [assets.csp_hash(s) for s in styles]
    assert policy["default-src"] == "'none'" and policy["connect-src"] == "'none'"
    assert policy["img-src"] == "'none'" and "unsafe" not in meta[0]
    data = data_of(page)
    assert data["mode"] == "file" and data["plan"] == hostile_plan()
    assert HOSTILE not in page and "<script>alert" not in page


def test_a_plan_with_lat_lon_carries_its_geojson_missions_and_fence():
    plan = Plan.model_validate(fleet_plan())
    data = plan_data(plan, "fleet.json")
    assert data["geojson"]["type"] == "FeatureCollection" and data["not_geographic"] is None
    assert set(data["missions"]) == {str(r.uav) for r in plan.routes}
    assert all(m.startswith("QGC WPL 110\n") for m in data["missions"].values())
    assert data["fence"].startswith("QGC WPL 110\n")  # the zone applies


def test_a_plan_in_metres_says_why_it_has_no_geojson():
    data = plan_data(Plan.model_validate(paper_plan()), "paper.json")
    assert data["geojson"] is None and data["missions"] == {}
    assert "lat/lon" in data["not_geographic"]


def test_a_geojson_file_is_drawn_without_a_plan():
    features = plan_data(Plan.model_validate(fleet_plan()), "f")["geojson"]
    data = data_of(view_html(json.dumps(features), "fleet.geojson"))
    assert data["plan"] is None and data["geojson"] == features


@pytest.mark.parametrize("text", ["[1, 2]", '{"routes": 3}', "not json"])
def test_what_is_neither_a_plan_nor_its_geojson_is_refused(text):
    with pytest.raises((ValueError, ValidationError)):
        view_html(text, "x")


def test_tile_urls(monkeypatch):
    assert tile_source("https://tile.example.org/{z}/{x}/{y}.png") == "https://tile.example.org"
    assert tile_source("http://127.0.0.1:8080/t/{z}/{x}/{y}") == "http://127.0.0.1:8080"
    assert tile_source("https://{s}.tiles.example/{z}/{x}/{y}{r}.png") == "https://*.tiles.example"
    for bad in (
        "ftp://t.example/{z}/{x}/{y}",
        "https://t.example/{z}/{x}.png",
        "https://user:pw@t.example/{z}/{x}/{y}",
        "https://t.example;x/{z}/{x}/{y}",
        "https://a.{s}.example/{z}/{x}/{y}",
        "https://t.example:8o/{z}/{x}/{y}",
        "https://t.example/{z}/{x}/{y}' 'unsafe-inline",
    ):
        with pytest.raises(InvalidTileUrl):
            tile_source(bad)
    monkeypatch.setenv("UAVWPT_TILE_URL", "https://t.example/{z}/{x}.png")
    with pytest.raises(ValidationError, match="tile_url"):
        Settings()
    monkeypatch.setenv("UAVWPT_TILE_URL", "https://t.example/{z}/{x}/{y}.png")
    monkeypatch.setenv("UAVWPT_TILE_ATTRIBUTION", "© <b>Example</b>")
    assert Settings().basemap == Basemap("https://t.example/{z}/{x}/{y}.png", "© <b>Example</b>")
    monkeypatch.delenv("UAVWPT_TILE_URL")
    assert Settings().basemap is None


def test_uavwpt_view_writes_the_page(tmp_path, monkeypatch, capsys):
    monkeypatch.delenv("UAVWPT_TILE_URL", raising=False)
    src = tmp_path / "fleet.json"
    src.write_text(json.dumps(fleet_plan()))
    monkeypatch.chdir(tmp_path)
    assert main(["view", str(src)]) == 0
    assert data_of((tmp_path / "fleet.html").read_text())["plan"] == fleet_plan()
    assert "wrote fleet.html" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text('{"routes": []}')
    assert main(["view", str(bad), "-o", str(tmp_path / "x.html")]) == 2
    assert "is not a plan JSON" in capsys.readouterr().err
    assert main(["view", str(tmp_path / "missing.json")]) == 2
    assert "No such file" in capsys.readouterr().err


def test_uavwpt_plan_writes_the_view_beside_the_plan(tmp_path, monkeypatch):
    monkeypatch.delenv("UAVWPT_TILE_URL", raising=False)
    layout, out, html = tmp_path / "layout.json", tmp_path / "plan.json", tmp_path / "p.html"
    from viewplans import paper_layout

    layout.write_text(json.dumps(paper_layout()))
    assert main(["plan", str(layout), "-q", "-o", str(out), "--view", str(html)]) == 0
    assert data_of(html.read_text())["plan"] == json.loads(out.read_text())


def test_the_package_ships_every_file_of_the_view():
    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"
    ]["uavwpt.view"]
    here = ROOT / "uavwpt" / "view"
    files = [
        str(p.relative_to(here))
        for p in here.rglob("*")
        if p.is_file() and p.suffix not in (".py", ".pyc")
    ]
    unshipped = [f for f in files if not any(fnmatch.fnmatch(f, g) for g in globs)]
    assert files and not unshipped


def test_the_file_page_refuses_an_asset_that_would_end_its_element(monkeypatch):
    monkeypatch.setattr(assets, "text", lambda name: "var a = '</script>';")
    with pytest.raises(ValueError, match="early"):
        file_page({"plan": None}, None)
