"""The OpenAPI document's examples: a small request, and the plan the service gives for it
(`python -m uavwpt.service.examples` writes it again; a test checks it is current)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

EXAMPLE_PLAN_PATH = Path(__file__).with_name("example_plan.json")

EXAMPLE_REQUEST: dict[str, Any] = {
    "depot": {"x": 500.0, "y": 500.0},
    "iotds": [
        {"id": f"s{i}", "x": x, "y": y, "data_mb": d}
        for i, (x, y, d) in enumerate(
            [
                (420.0, 610.0, 0.4),
                (445.0, 640.0, 0.3),
                (700.0, 520.0, 0.5),
                (720.0, 480.0, 0.2),
                (560.0, 300.0, 0.4),
                (530.0, 280.0, 0.3),
            ]
        )
    ],
    "hover_points": {"count": 3},
    "mode": "fast",
    "time_limit_s": 1.0,
    "start_time": "2026-12-14T08:00:00Z",
}

FLEET_REQUEST: dict[str, Any] = {
    "depots": [
        {"id": "north", "lat": 48.1409, "lon": 11.5750},
        {"id": "south", "lat": 48.1330, "lon": 11.5710},
    ],
    "fleet": [
        {"id": "quad", "depot": "north", "count": 2, "uav": {}},
        {
            "id": "wing",
            "depot": "south",
            "count": 1,
            "uav": {
                "battery_wh": 50.0,
                "storage_mb": 60.0,
                "speed_mps": 16.0,
                "altitude_m": 30.0,
                "flight_power_w": 60.0,
                "hover_power_w": 120.0,
                "transmit_power_w": 10.0,
            },
        },
    ],
    "iotds": [
        {"id": f"s{i}", "lat": lat, "lon": lon, "data_mb": d}
        for i, (lat, lon, d) in enumerate(
            [
                (48.1380, 11.5741, 0.4),
                (48.1383, 11.5745, 0.3),
                (48.1360, 11.5790, 0.5),
                (48.1352, 11.5793, 0.2),
                (48.1345, 11.5722, 0.4),
                (48.1342, 11.5718, 0.3),
            ]
        )
    ],
    "hover_points": {"count": 3},
    "mode": "fast",
    "time_limit_s": 1.0,
}

REQUEST_EXAMPLES: dict[str, Any] = {
    "six_sensors": {
        "summary": "six sensors, three hover points, a fast plan",
        "value": EXAMPLE_REQUEST,
    },
    "quality_job": {
        "summary": "the same as a quality job (202, then GET the job)",
        "value": {**EXAMPLE_REQUEST, "mode": "quality", "time_limit_s": 5.0},
    },
    "fleet_latlon": {
        "summary": "a fleet in lat/lon: two depots, two UAV types (each route "
        "says its uav_type and depot; send Accept: "
        "application/geo+json for GeoJSON)",
        "value": FLEET_REQUEST,
    },
}


def example_plan() -> dict[str, Any]:
    """Plan EXAMPLE_REQUEST now, as the service's fast mode does."""
    from ..schema.request import parse_layout
    from ..solvers.pipeline import plan_layout

    plan = plan_layout(
        parse_layout(EXAMPLE_REQUEST),
        method="heuristic",
        time_limit_s=1.0,
        mode=("fast", "requested"),
    )
    return json.loads(plan.model_dump_json())


def _load() -> dict[str, Any]:
    return json.loads(EXAMPLE_PLAN_PATH.read_text()) if EXAMPLE_PLAN_PATH.exists() else {}


PLAN_EXAMPLE: dict[str, Any] = _load()

if __name__ == "__main__":
    EXAMPLE_PLAN_PATH.write_text(json.dumps(example_plan(), indent=1) + "\n")
    print(f"wrote {EXAMPLE_PLAN_PATH}")
