"""Headless Chromium for the view's tests: Debian's /usr/bin/chromium driven by Playwright
(its own browser builds are never downloaded), with every console message and page error
kept so a test can say there were none."""

from __future__ import annotations

import contextlib
import shutil
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

CHROMIUM = Path("/usr/bin/chromium")
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 1600, "height": 950}


def skip_reason() -> str | None:
    """Why the browser tests cannot run here, or None."""
    if not (CHROMIUM.exists() or shutil.which("chromium")):
        return "no Chromium at /usr/bin/chromium (apt-get install chromium; .ci/run does)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed (the dev extra has it)"
    return None


@contextlib.contextmanager
def chromium() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS)
        try:
            yield browser
        finally:
            browser.close()


@dataclass
class Tab:
    """A page and what it said: console messages (type, text), page errors, dialogs."""

    page: Any
    console: list[tuple[str, str]] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    dialogs: list[str] = field(default_factory=list)

    def problems(self) -> list[str]:
        """Console errors and warnings (a CSP refusal is one), uncaught errors, alerts."""
        return (
            [f"console {t}: {m}" for t, m in self.console if t in ("error", "warning")]
            + [f"page error: {e}" for e in self.errors]
            + [f"dialog: {d}" for d in self.dialogs]
        )

    def ready(self, timeout_ms: float = 15_000) -> None:
        """Wait until the page has drawn a plan."""
        self.page.wait_for_selector("body[data-state=ready]", timeout=timeout_ms)


def open_tab(browser: Any, **context: Any) -> Tab:
    ctx = browser.new_context(viewport=VIEWPORT, accept_downloads=True, **context)
    tab = Tab(ctx.new_page())
    tab.page.on("console", lambda m: tab.console.append((m.type, m.text)))
    tab.page.on("pageerror", lambda e: tab.errors.append(str(e)))

    def dialog(d: Any) -> None:
        tab.dialogs.append(d.message)
        d.dismiss()

    tab.page.on("dialog", dialog)
    return tab


def needs_browser() -> pytest.MarkDecorator:
    reason = skip_reason()
    return pytest.mark.skipif(reason is not None, reason=reason or "")


def drawn_near(
    page: Any, x: float, y: float, colour: str, tolerance: int = 30, half: int = 4
) -> bool:
    """Whether a pixel of the page within `half` px of (x, y) is within `tolerance` (per
    channel) of `colour` (#rrggbb): a mark that the map says it drew is on screen."""
    from io import BytesIO

    from PIL import Image

    png = page.screenshot(
        clip={"x": x - half, "y": y - half, "width": 2 * half + 1, "height": 2 * half + 1}
    )
    want = tuple(int(colour[i : i + 2], 16) for i in (1, 3, 5))
    image = Image.open(BytesIO(png)).convert("RGB")
    pixels = [image.getpixel((i, j)) for i in range(image.width) for j in range(image.height)]
    return any(max(abs(a - b) for a, b in zip(p, want, strict=True)) <= tolerance for p in pixels)
