"""The basemap: a raster tile URL template (UAVWPT_TILE_URL) and its attribution, and the
origin the page's Content-Security-Policy must let images come from."""

from __future__ import annotations

import re
from dataclasses import dataclass
from urllib.parse import urlsplit

PLACEHOLDERS = ("{z}", "{x}", "{y}")
# a host with Leaflet's {s} (subdomain) as its first label: a CSP wildcard there
SUBDOMAIN_HOST = re.compile(r"^\{s\}\.(?P<rest>[A-Za-z0-9.-]+)$")
PLAIN_HOST = re.compile(r"^[A-Za-z0-9.-]+$")


class InvalidTileUrl(ValueError):
    """A tile URL the page cannot use."""


@dataclass(frozen=True)
class Basemap:
    """Tiles from `url` (Leaflet's template: {z}/{x}/{y}, optionally {s} and {r}) with
    `attribution` shown as text on the map."""

    url: str
    attribution: str = ""

    @property
    def source(self) -> str:
        """The CSP source expression for the tiles: scheme, host (a wildcard for {s}),
        port."""
        return tile_source(self.url)


def tile_source(url: str) -> str:
    """Check a tile URL template and return its CSP source; InvalidTileUrl says why not."""
    parts = urlsplit(url)
    if parts.scheme not in ("https", "http"):
        raise InvalidTileUrl("a tile URL is http(s)://host/...{z}/{x}/{y}...")
    missing = [p for p in PLACEHOLDERS if p not in url]
    if missing:
        raise InvalidTileUrl(f"a tile URL needs {', '.join(missing)}")
    netloc = parts.netloc
    if "@" in netloc or any(c in url for c in " '\";,"):
        raise InvalidTileUrl("a tile URL has no credentials, spaces, quotes, ';' or ','")
    host, _, port = netloc.rpartition(":") if netloc.count(":") == 1 else (netloc, "", "")
    if port and not port.isdigit():
        raise InvalidTileUrl(f"port {port!r} is not a number")
    sub = SUBDOMAIN_HOST.match(host)
    if sub:
        host = "*." + sub["rest"]
    elif not PLAIN_HOST.match(host):
        raise InvalidTileUrl(f"host {host!r}: letters, digits, '.', '-' (and {{s}}. first)")
    return f"{parts.scheme}://{host}" + (f":{port}" if port else "")
