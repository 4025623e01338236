"""The operator's view: its weight and the time headless Chromium takes to draw a plan.

    uavwpt generate --iotds 5000 --centers 1000 --side 4000 --hover-points 1000 -o k1000.json
    uavwpt plan k1000.json --time-limit 20 -q -o k1000-plan.json
    python docs/scripts/view_draw_time.py k1000-plan.json --runs 7

Prints the served page's weight (its HTML, scripts and styles, as GET /v1/view and its files
send them, and gzipped for reference), the size of the file `uavwpt view` writes for the
plan, then over `--runs` fresh tabs the page's own `performance.now()` figures: `draw` from
the start of drawing (the model made from the plan JSON, the map with every mark, the
timeline, the battery, the tables) to the animation frame that shows it (after Leaflet's
canvas draw), and `ready` from the tab's navigation to that frame (parsing the file, the
scripts and the plan's JSON included). Needs Debian's chromium and playwright (the dev
extra), as the browser tests do.
"""

from __future__ import annotations

import argparse
import gzip
import json
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "view"))

from headless import chromium, open_tab  # noqa: E402

from uavwpt.view import assets  # noqa: E402
from uavwpt.view.page import served_page  # noqa: E402
from uavwpt.view.plan_file import view_html  # noqa: E402


def weight() -> dict[str, int]:
    """Bytes of the served page and each file it loads (raw, and gzipped in all)."""
    parts = {"page (GET /v1/view)": served_page(None, keys=True).encode()}
    parts |= {
        name: (assets.STATIC / name).read_bytes()
        for name in (*assets.SCRIPTS, *assets.STYLES, assets.ICON)
    }
    out = {name: len(data) for name, data in parts.items()}
    out["all"] = sum(out.values())
    out["all, gzipped"] = sum(len(gzip.compress(data, 9)) for data in parts.values())
    return out


def draw_times(html: Path, runs: int) -> tuple[list[float], list[float]]:
    draws, readies = [], []
    with chromium() as browser:
        for _ in range(runs):
            tab = open_tab(browser)
            tab.page.goto(html.as_uri())
            tab.ready(timeout_ms=60_000)
            draws.append(tab.page.evaluate("window.uavwptView.drawMs"))
            readies.append(tab.page.evaluate("performance.now()"))
            assert tab.problems() == [], tab.problems()
            tab.page.context.close()
    return draws, readies


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("plan", help="a plan JSON (e.g. K=1000)")
    ap.add_argument("--runs", type=int, default=7)
    args = ap.parse_args()
    text = Path(args.plan).read_text()
    plan = json.loads(text)
    for name, size in weight().items():
        print(f"{name:>36}: {size / 1024:8.1f} kB")
    with tempfile.TemporaryDirectory() as tmp:
        html = Path(tmp) / "plan.html"
        html.write_text(view_html(text, Path(args.plan).name), encoding="utf-8")
        print(
            f"plan: {len(plan['hover_points'])} hover points, {len(plan['routes'])} routes, "
            f"{len(plan['allocations']) + len(plan['unassigned'])} IoTDs; "
            f"its JSON {len(text.encode()) / 1024:.0f} kB, "
            f"the uavwpt view file {html.stat().st_size / 1024:.0f} kB"
        )
        draws, readies = draw_times(html, args.runs)
    for what, values in (("draw", draws), ("ready", readies)):
        print(
            f"{what:>5}: median {statistics.median(values):7.1f} ms  (min "
            f"{min(values):.1f}, max {max(values):.1f}; {args.runs} runs: "
            + ", ".join(f"{v:.0f}" for v in values)
            + ")"
        )


if __name__ == "__main__":
    main()
