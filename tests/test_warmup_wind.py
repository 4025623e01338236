"""After the warm-up a process plans in wind without compiling: a constant wind and a field,
the rotary-wing and the table power models, a fleet, sorties on airframes, a re-plan, and
still air. Run as a script, this file is that process (on the environment's cache)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

TABLE = {"kind": "table", "airspeed_mps": [0, 5, 10, 15, 20], "power_w": [120, 90, 80, 95, 140]}
FIELD = [
    {"x": 0.0, "y": 0.0, "u_mps": 6.0, "v_mps": 0.0},
    {"x": 1000.0, "y": 0.0, "u_mps": -2.0, "v_mps": 3.0},
    {"x": 0.0, "y": 1000.0, "u_mps": 0.0, "v_mps": -5.0},
    {"x": 1000.0, "y": 1000.0, "u_mps": 4.0, "v_mps": 4.0},
]
ZONE = {
    "type": "Polygon",
    "coordinates": [[[600, 600], [700, 600], [700, 700], [600, 700], [600, 600]]],
}


def layout(**extra: object) -> dict:
    """Thirty IoTDs round a depot at the centre (another layout than the warm-up's)."""
    rng = np.random.default_rng(11)
    iotds = [
        {"id": i, "x": float(x), "y": float(y), "data_mb": 0.4}
        for i, (x, y) in enumerate(rng.uniform(100, 900, (30, 2)))
    ]
    body = {"depot": {"x": 500.0, "y": 500.0}, "iotds": iotds, "hover_points": {"count": 12}}
    return body | {"time_limit_s": 10.0} | extra


def fleet(**extra: object) -> dict:
    body = layout(**extra)
    body.pop("depot")
    body["depots"] = [{"id": "a", "x": 500.0, "y": 500.0}, {"id": "b", "x": 100.0, "y": 900.0}]
    body["fleet"] = [
        {"id": "quad", "depot": "a", "count": 3, "uav": {"power_model": {"kind": "rotary_wing"}}},
        {"id": "light", "depot": "b", "count": 3, "uav": {"storage_mb": 3.0}},
    ]
    return body


ROTARY = {"power_model": {"kind": "rotary_wing"}}
PLANS = {
    "constant wind, rotary wing": layout(wind={"speed_mps": 6.0, "from_deg": 270.0}, uav=ROTARY),
    "constant wind, constant power": layout(wind={"u_mps": 3.0, "v_mps": -2.0}),
    "field, rotary wing, a no-fly zone": layout(
        wind={"points": FIELD}, uav=ROTARY, no_fly_zones=[{"id": "z", "polygon": ZONE}]
    ),
    "field, table": layout(wind={"points": FIELD}, uav={"power_model": TABLE}),
    "field, a fleet": fleet(wind={"points": FIELD}),
    "constant wind, 2 airframes, makespan": layout(
        wind={"speed_mps": 5.0, "from_deg": 45.0},
        uav=ROTARY | {"airframes": 2},
        objective="makespan",
    ),
    "still air": layout(),
}


def _dispatchers() -> dict[str, set]:
    """Every numba kernel of uavwpt loaded so far, with the signatures it holds."""
    from numba.core.registry import CPUDispatcher

    out: dict[str, set] = {}
    for name, module in list(sys.modules.items()):
        if name.startswith("uavwpt") and module is not None:
            for attr, value in list(vars(module).items()):
                if isinstance(value, CPUDispatcher):
                    out[f"{name}.{attr}"] = set(value.overloads)
    return out


def _plan_after_warm_up() -> dict[str, list[str]]:
    """warm_up(), then every plan of PLANS and a re-plan in wind: what compiled, and which
    kernels gained a signature the warm-up had not loaded."""
    from numba.core import event

    from uavwpt.schema.request import parse_layout
    from uavwpt.solvers.pipeline import plan_layout
    from uavwpt.solvers.warmup import WarmUp, _Compiles, warm_up

    warm_up()
    before = _dispatchers()
    seen = WarmUp()
    with event.install_listener("numba:compile", _Compiles(seen, None)):
        for body in PLANS.values():
            plan = plan_layout(parse_layout(json.dumps(body)))
            assert plan.routes
        windy = PLANS["field, rotary wing, a no-fly zone"]
        again = {k: v for k, v in windy.items() if k != "hover_points"}
        again["previous_plan"] = json.loads(plan_layout(parse_layout(windy)).model_dump_json())
        again["fleet_state"] = [
            {"route": again["previous_plan"]["routes"][0]["uav"], "status": "lost"}
        ]
        plan_layout(parse_layout(again))
    after = _dispatchers()
    gained = [k for k, sigs in after.items() if sigs - before.get(k, set())]
    return {"compiled": [name for name, _ in seen.compiled], "gained": sorted(gained)}


def test_a_process_after_the_warm_up_plans_in_wind_without_compiling() -> None:
    """The session's cache holds what the warm-up compiled (tests/conftest.py); a new process
    that warms up on it plans in wind with every kernel already loaded."""
    run = subprocess.run(
        [sys.executable, str(Path(__file__).resolve())],
        capture_output=True,
        text=True,
        env=dict(os.environ),
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stdout.strip().splitlines()[-1])
    assert found == {"compiled": [], "gained": []}, found


if __name__ == "__main__":
    print(json.dumps(_plan_after_warm_up()))
