"""Plans for the view's tests: a small paper layout in metres (no lat/lon, with a take-off
time and a reserve), the docs' lat/lon fleet (two depots, two UAV types, a no-fly zone, via
points, unassigned IoTDs), and a plan whose ids and reasons hold HTML."""

from __future__ import annotations

import copy
import functools
import json
from pathlib import Path
from typing import Any

from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.pipeline import plan_layout

FLEET_REQUEST = Path(__file__).resolve().parents[2] / "docs" / "examples" / "fleet-request.json"
HOSTILE = "<script>alert('id')</script><img src=x onerror=alert(1)>"


def paper_layout() -> dict[str, Any]:
    body = generate_layout(120, 25, seed=2).model_dump(mode="json", include={"depot", "iotds"})
    return body | {
        "hover_points": {"count": 25},
        "uav": {"reserve_pct": 10, "storage_mb": 15.0},
        "start_time": "2026-12-14T08:00:00+01:00",
        "time_limit_s": 1.0,
    }


@functools.cache
def _plan(name: str) -> str:
    body = json.dumps(paper_layout()) if name == "paper" else FLEET_REQUEST.read_text()
    return plan_layout(parse_layout(body)).model_dump_json()


def paper_plan() -> dict[str, Any]:
    """120 IoTDs in metres, K=25; steps with clock times; a 10% reserve."""
    return json.loads(_plan("paper"))


def fleet_plan() -> dict[str, Any]:
    """docs/examples/fleet-request.json planned: lat/lon, a fleet, a zone, unassigned."""
    return json.loads(_plan("fleet"))


def hostile_plan() -> dict[str, Any]:
    """The paper plan with HTML in an IoTD id (served and unassigned), a hover point id, a
    depot id and a reason."""
    plan = copy.deepcopy(paper_plan())
    old = plan["allocations"][0]["iotd_id"]
    plan["allocations"][0]["iotd_id"] = HOSTILE
    for h in plan["hover_points"]:
        h["iotd_ids"] = [HOSTILE if i == old else i for i in h["iotd_ids"]]
    plan["unassigned"].append(
        {
            "id": HOSTILE,
            "x": 10.0,
            "y": 10.0,
            "lat": None,
            "lon": None,
            "code": "unreachable",
            "reason": "<b>far</b> " + HOSTILE,
            "hover_point_id": None,
        }
    )
    plan["depots"][0]["id"] = "<i>depot</i>" + HOSTILE
    for r in plan["routes"]:
        r["depot"] = plan["depots"][0]["id"]
    return plan
