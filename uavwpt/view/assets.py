"""The page's files in the package: the vendored Leaflet and the view's own scripts and
styles, in the order the page loads them."""

from __future__ import annotations

import base64
import hashlib
from functools import cache
from pathlib import Path

STATIC = Path(__file__).with_name("static")
TEMPLATE = Path(__file__).with_name("page.html")
# classic scripts sharing one namespace (window.uavwpt), each needing the ones before it:
# no modules, so that the same files run inlined in a file opened from disk
SCRIPTS = (
    "vendor/leaflet/leaflet.js",
    "js/format.js",
    "js/model.js",
    "js/marks.js",
    "js/map.js",
    "js/timeline.js",
    "js/table.js",
    "js/sources.js",
    "js/app.js",
)
STYLES = ("vendor/leaflet/leaflet.css", "view.css")
ICON = "icon.svg"  # the served page's (a file opened from disk asks for none)


@cache
def text(name: str) -> str:
    """An asset's text (names as in SCRIPTS and STYLES), its line ends made \n as an HTML
    parser makes them (leaflet.css has \r\n): the text an inline element's CSP hash is of."""
    return (STATIC / name).read_text(encoding="utf-8")


@cache
def template() -> str:
    return TEMPLATE.read_text(encoding="utf-8")


@cache
def version() -> str:
    """A short digest of every asset: the page asks for `?v=<it>`, so a new release is
    never read from a stale cache."""
    digest = hashlib.sha256()
    for name in (*SCRIPTS, *STYLES):
        digest.update(text(name).encode())
    return digest.hexdigest()[:12]


def csp_hash(source: str) -> str:
    """The CSP hash source ('sha256-<base64>') of an inline script's or style's text."""
    return "'sha256-" + base64.b64encode(hashlib.sha256(source.encode()).digest()).decode() + "'"
