"""The operator's view's screenshots in docs/img/, from the file `uavwpt view` writes,
opened in headless Chromium (1600 x 950):

- view-paper.png: the paper's layout (`uavwpt generate --iotds 500 --centers 100 --seed 1`),
  UAV 1 selected (its route, timeline row, battery curve and summary row highlighted);
- view-fleet.png: docs/examples/fleet-request.json, a fleet in lat/lon (two depots, a quad
  and a fixed-wing type, a no-fly zone, a 20% reserve), drawn in its metres on the grid;
- view-unassigned.png: the paper's layout on a 10.5 Wh battery with a 15% reserve and at
  most 4 UAVs, a camera with 75 MB of data and a mast in the far corner: IoTDs left out with
  their codes (uav_limit, storage_exceeded_alone).

    python docs/scripts/view_screenshots.py
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "view"))

from headless import chromium, open_tab  # noqa: E402

from uavwpt.schema.request import parse_layout  # noqa: E402
from uavwpt.solvers.generate import generate_layout  # noqa: E402
from uavwpt.solvers.pipeline import plan_layout  # noqa: E402
from uavwpt.solvers.warmup import warm_up  # noqa: E402
from uavwpt.view.plan_file import view_html  # noqa: E402

IMG = ROOT / "docs" / "img"


def paper() -> dict:
    return generate_layout(500, 100, seed=1).model_dump(mode="json", include={"depot", "iotds"})


def unassigned() -> dict:
    body = paper()
    body["iotds"] += [
        {"id": "camera-7", "x": 820.0, "y": 180.0, "data_mb": 75.0},
        {"id": "mast-2", "x": 990.0, "y": 990.0, "data_mb": 0.4},
    ]
    return body | {
        "uav": {"battery_wh": 10.5, "reserve_pct": 15},
        "max_uavs": 4,
        "start_time": "2026-12-14T08:00:00+01:00",
    }


SHOTS = {
    "view-paper.png": (paper, 1),
    "view-fleet.png": (
        lambda: json.loads((ROOT / "docs" / "examples" / "fleet-request.json").read_text()),
        None,
    ),
    "view-unassigned.png": (unassigned, None),
}


def main() -> None:
    warm_up()
    with tempfile.TemporaryDirectory() as tmp, chromium() as browser:
        for name, (layout, selected) in SHOTS.items():
            plan = plan_layout(parse_layout(json.dumps(layout())))
            html = Path(tmp) / (Path(name).stem + ".html")
            html.write_text(
                view_html(plan.model_dump_json(), Path(name).stem + ".json"), encoding="utf-8"
            )
            tab = open_tab(browser)
            tab.page.goto(html.as_uri())
            tab.ready()
            if selected is not None:
                tab.page.evaluate(f"window.uavwptView.select({selected})")
                tab.page.wait_for_timeout(200)
            tab.page.screenshot(path=str(IMG / name))
            assert tab.problems() == [], tab.problems()
            print(
                f"wrote docs/img/{name}: {len(plan.routes)} routes, "
                f"{len(plan.hover_points)} hover points, {len(plan.unassigned)} unassigned"
            )
            tab.page.context.close()


if __name__ == "__main__":
    main()
