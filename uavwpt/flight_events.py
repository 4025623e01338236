"""Events of a mission in flight, for the re-plan's bench and tests: a plan flown to
mid-mission by its timeline (`outputs.fleet_state`), then a UAV lost, IoTDs added or removed,
or a battery lower than planned, as the re-plan request a fleet backend would send."""

from __future__ import annotations

import json

import numpy as np

from .outputs.fleet_state import fleet_state_at
from .schema.plan import Plan

EVENTS = ("lost", "added", "removed", "battery")


def mid_mission(plan: Plan) -> float:
    return max(r.steps[-1].arrival_s for r in plan.routes) / 2


def event_body(body: dict, plan: Plan, event: str, seed: int) -> dict:
    """The re-plan request of one event at mid-mission."""
    out = {k: v for k, v in body.items() if k != "hover_points"}
    out["previous_plan"] = json.loads(plan.model_dump_json())
    state = fleet_state_at(plan, mid_mission(plan))
    flying = [s for s in state if s["status"] == "flying"]
    left = {r.uav: len(r.hover_point_ids) for r in plan.routes}
    busiest = max(flying, key=lambda s: left[s["route"]] - len(s["done"]))
    rng = np.random.default_rng(seed)
    if event == "lost":
        busiest.update(status="lost", position=None, battery_left_wh=None)
    elif event == "battery":
        busiest["battery_left_wh"] *= 0.7
    elif event == "added":
        out["iotds"] = body["iotds"] + new_iotds(body["iotds"], 10, rng)
    elif event == "removed":
        done = {h for s in state for h in s["done"]}
        todo = [i for h in plan.hover_points if h.id not in done for i in h.iotd_ids]
        gone = set(rng.choice(todo, 10, replace=False).tolist())
        out["iotds"] = [d for d in body["iotds"] if d["id"] not in gone]
    out["fleet_state"] = state
    return out


def new_iotds(iotds: list[dict], n: int, rng: np.random.Generator) -> list[dict]:
    """n IoTDs uniform over the bounding box of these, in their kind (x/y, or lat/lon with
    longitudes taken the short way round the first one's, so a layout across the
    antimeridian stays together), with ids none of them has."""
    geographic = iotds[0].get("x") is None
    keys = ("lat", "lon") if geographic else ("x", "y")
    box = np.array([[d[k] for k in keys] for d in iotds], dtype=float)
    if geographic:
        box[:, 1] = box[0, 1] + (box[:, 1] - box[0, 1] + 180.0) % 360.0 - 180.0
    pts = rng.uniform(box.min(axis=0), box.max(axis=0), (n, 2))
    if geographic:
        pts[:, 1] = (pts[:, 1] + 180.0) % 360.0 - 180.0
    data = rng.uniform(0.2, 0.5, n)
    taken = {str(d["id"]) for d in iotds}
    ints = all(isinstance(d["id"], int) for d in iotds)
    top = max(d["id"] for d in iotds) + 1 if ints else 0
    ids: list = []
    k = 0
    while len(ids) < n:
        cand = top + k if ints else f"new-{k}"
        if str(cand) not in taken:
            ids.append(cand)
        k += 1
    return [
        {"id": i, keys[0]: float(a), keys[1]: float(b), "data_mb": float(d)}
        for i, (a, b), d in zip(ids, pts, data, strict=True)
    ]
