"""The view's HTML: the page the service serves (its scripts and styles as files, the CSP a
header) and the same page as one file that works opened from disk (scripts, styles and data
inline, the CSP a meta tag that allows exactly the inlined scripts and styles by hash)."""

from __future__ import annotations

import html
import json
from typing import Any

from . import assets
from .basemap import Basemap

DATA_ID = "uavwpt-data"
# a JSON text inside <script type="application/json">: nothing in it may end the element or
# start a comment, so <, > and & go as \u escapes (valid in JSON strings, the only place
# they can occur); U+2028/2029 as well, for any reader that takes the block as JavaScript
_ESCAPES = {
    "<": "\\u003c",
    ">": "\\u003e",
    "&": "\\u0026",
    "\u2028": "\\u2028",
    "\u2029": "\\u2029",
}
_COMMON = ("default-src 'none'", "base-uri 'none'", "form-action 'none'", "object-src 'none'")


def script_json(data: Any) -> str:
    """`data` as JSON fit to stand inside a <script type="application/json"> element."""
    text = json.dumps(data, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    return "".join(_ESCAPES.get(c, c) for c in text)


def _data_block(data: dict[str, Any]) -> str:
    return f'<script type="application/json" id="{DATA_ID}">{script_json(data)}</script>'


def _tiles(basemap: Basemap | None) -> dict[str, str] | None:
    return None if basemap is None else {"url": basemap.url, "attribution": basemap.attribution}


def served_policy(basemap: Basemap | None) -> str:
    """The page's Content-Security-Policy header: scripts, styles and data from the
    service only (no inline script at all), images from the service and the tile host."""
    images = "'self'" + (f" {basemap.source}" if basemap else "")
    return "; ".join(
        (
            *_COMMON,
            "script-src 'self'",
            "style-src 'self'",
            f"img-src {images}",
            "connect-src 'self'",
            "frame-ancestors 'none'",
        )
    )


def served_page(basemap: Basemap | None, keys: bool) -> str:
    """GET /v1/view: the page, loading its files from view/static (relative, so it also
    works behind a proxy that mounts the API under a prefix) and a plan once it is given;
    `keys`: the data endpoints need an API key (the page asks for it before it calls)."""
    v = assets.version()
    styles = "\n".join(
        [
            f'<link rel="icon" href="view/static/{assets.ICON}?v={v}">',
            *(f'<link rel="stylesheet" href="view/static/{n}?v={v}">' for n in assets.STYLES),
        ]
    )
    scripts = "\n".join(f'<script src="view/static/{n}?v={v}"></script>' for n in assets.SCRIPTS)
    data = _data_block({"mode": "served", "tiles": _tiles(basemap), "keys": keys})
    return _fill(csp="", styles=styles, data=data, scripts=scripts)


def file_page(data: dict[str, Any], basemap: Basemap | None) -> str:
    """The page as one file: `data` (plan, geojson, missions, ...) in a JSON block, the
    scripts as one inline script and the styles inline, allowed by their hashes in the
    page's CSP (no 'unsafe-inline': the JSON block holds the plan and is never run)."""
    script = "\n;\n".join(assets.text(n) for n in assets.SCRIPTS)
    styles = [assets.text(n) for n in assets.STYLES]
    for source in (script, *styles):
        lowered = source.lower()
        if "</script" in lowered or "</style" in lowered or "<!--" in lowered:
            raise ValueError("an asset would end its inline element early")
    images = basemap.source if basemap else "'none'"
    policy = "; ".join(
        (
            *_COMMON,
            f"script-src {assets.csp_hash(script)}",
            "style-src " + " ".join(assets.csp_hash(s) for s in styles),
            f"img-src {images}",
            "connect-src 'none'",
        )
    )
    csp = f'<meta http-equiv="Content-Security-Policy" content="{html.escape(policy)}">'
    block = _data_block({"mode": "file", "tiles": _tiles(basemap), **data})
    return _fill(
        csp=csp,
        styles="\n".join(f"<style>{s}</style>" for s in styles),
        data=block,
        scripts=f"<script>{script}</script>",
    )


def _fill(**parts: str) -> str:
    page = assets.template()
    for name, part in parts.items():
        marker = f"<!--uavwpt:{name}-->"
        assert page.count(marker) == 1, marker
        head, tail = page.split(marker)
        page = head + part + tail  # not str.replace: the part may hold any text
    return page
