"""The OpenAPI document's examples: a small request, and the plan the service gives for it
(`python -m uavwpt.service.examples` writes it again; a test checks it is current)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

EXAMPLE_PLAN_PATH = Path(__file__).with_name("example_plan.json")

EXAMPLE_REQUEST: dict[str, Any] = {
    "depot": {"x": 500.0, "y": 500.0},
    "iotds": [{"id": f"s{i}", "x": x, "y": y, "data_mb": d}
              for i, (x, y, d) in enumerate([(420.0, 610.0, 0.4), (445.0, 640.0, 0.3),
                                             (700.0, 520.0, 0.5), (720.0, 480.0, 0.2),
                                             (560.0, 300.0, 0.4), (530.0, 280.0, 0.3)])],
    "hover_points": {"count": 3},
    "mode": "fast",
    "time_limit_s": 1.0,
    "start_time": "2026-12-14T08:00:00Z",
}

REQUEST_EXAMPLES: dict[str, Any] = {
    "six_sensors": {"summary": "six sensors, three hover points, a fast plan",
                    "value": EXAMPLE_REQUEST},
    "quality_job": {"summary": "the same as a quality job (202, then GET the job)",
                    "value": {**EXAMPLE_REQUEST, "mode": "quality", "time_limit_s": 5.0}},
}


def example_plan() -> dict[str, Any]:
    """Plan EXAMPLE_REQUEST now, as the service's fast mode does."""
    from ..solvers.layout import parse_layout
    from ..solvers.pipeline import plan_layout
    from .mode import stamp_mode

    plan = plan_layout(parse_layout(EXAMPLE_REQUEST), method="heuristic", time_limit_s=1.0)
    return json.loads(stamp_mode(plan, "fast", "requested").model_dump_json())


def _load() -> dict[str, Any]:
    return json.loads(EXAMPLE_PLAN_PATH.read_text()) if EXAMPLE_PLAN_PATH.exists() else {}


PLAN_EXAMPLE: dict[str, Any] = _load()

if __name__ == "__main__":
    EXAMPLE_PLAN_PATH.write_text(json.dumps(example_plan(), indent=1) + "\n")
    print(f"wrote {EXAMPLE_PLAN_PATH}")
