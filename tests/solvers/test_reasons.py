"""Machine-readable reasons: every cause of an unassigned IoTD has its code, and
priorities decide what the UAV limit leaves out."""

from typing import get_args

import pytest

from uavwpt.schema.params import UavParams
from uavwpt.schema.plan import Unassigned
from uavwpt.schema.reasons import REASONS, ReasonCode
from uavwpt.schema.request import HoverPointSpec, Iotd, LayoutRequest
from uavwpt.solvers.generate import generate_layout, generate_uniform
from uavwpt.solvers.pipeline import plan_layout


def codes(plan) -> dict:
    return {u.id: u.code for u in plan.unassigned}


def test_the_openapi_enum_is_the_reason_table():
    schema = Unassigned.model_json_schema()
    assert set(schema["properties"]["code"]["enum"]) == set(get_args(ReasonCode)) == set(REASONS)


def test_data_over_the_storage_is_storage_exceeded_alone():
    req = generate_uniform(30, seed=1)
    iotds = [*req.iotds, Iotd(id="big", x=520.0, y=510.0, data_mb=80.0)]
    plan = plan_layout(req.model_copy(update={"iotds": iotds}), time_limit_s=0.2)
    assert codes(plan) == {"big": "storage_exceeded_alone"}


def test_far_sensors_are_unreachable_or_over_the_battery_with_hover():
    """At 5.5 km the flight alone fits a 60 Wh battery but its hover does not (a long
    charge far from the sensor); at 60 km the flight alone does not."""
    req = generate_uniform(40, seed=2, remote=[(5500.0, 500.0)])
    iotds = [*req.iotds, Iotd(id="far", x=60_000.0, y=500.0, data_mb=0.3)]
    plan = plan_layout(
        req.model_copy(update={"iotds": iotds, "uav": UavParams(battery_wh=12.0)}), time_limit_s=0.2
    )
    got = codes(plan)
    assert got["far"] == "unreachable"
    remote = [u for u in plan.unassigned if u.id not in ("far",)]
    assert all(u.code in ("battery_exceeded_alone", "unreachable") for u in remote)


def test_the_uav_limit_is_uav_limit_with_its_hover_point():
    req = generate_layout(300, 60, seed=1).model_copy(
        update={"max_uavs": 1, "hover_points": HoverPointSpec(count=60)}
    )
    plan = plan_layout(req, time_limit_s=0.3)
    assert plan.unassigned and set(codes(plan).values()) == {"uav_limit"}
    left = {u.hover_point_id for u in plan.unassigned}
    assert None not in left and not left & {h.id for h in plan.hover_points}


def with_priorities(req: LayoutRequest, high: set) -> LayoutRequest:
    return req.model_copy(
        update={
            "iotds": [
                d.model_copy(update={"priority": 5 if d.id in high else 0}) for d in req.iotds
            ]
        }
    )


def test_priorities_decide_what_the_uav_limit_leaves_out():
    """Two UAVs carry about 60% of the data: the IoTDs left out without priorities, given a
    higher priority, are all served, and what is left out instead is priority 0."""
    req = generate_layout(500, 100, seed=1).model_copy(
        update={"max_uavs": 2, "hover_points": HoverPointSpec(count=100)}
    )
    before = plan_layout(req, time_limit_s=0.3)
    left = {u.id for u in before.unassigned}
    assert left
    after = plan_layout(with_priorities(req, left), time_limit_s=0.3)
    left_after = {u.id for u in after.unassigned}
    assert not left & left_after  # every high-priority IoTD is now served
    assert all("priority 0" in u.reason for u in after.unassigned)
    assert all(r.battery_used <= 1 + 1e-9 for r in after.routes)


def test_equal_priorities_change_nothing():
    req = generate_layout(300, 60, seed=1).model_copy(
        update={"max_uavs": 1, "hover_points": HoverPointSpec(count=60)}
    )
    plain = plan_layout(req, time_limit_s=0.3)
    same = plan_layout(with_priorities(req, {d.id for d in req.iotds}), time_limit_s=0.3)
    assert [r.hover_point_ids for r in same.routes] == [r.hover_point_ids for r in plain.routes]
    assert [(u.id, u.code, u.reason) for u in same.unassigned] == [
        (u.id, u.code, u.reason) for u in plain.unassigned
    ]


@pytest.mark.parametrize("value", [True, 1.5, "3"])
def test_priority_is_a_strict_integer(value):
    from uavwpt.schema.errors import InvalidInput
    from uavwpt.schema.request import parse_layout

    body = generate_layout(20, 4, seed=1).model_dump(mode="json")
    body["iotds"][0]["priority"] = value
    with pytest.raises(InvalidInput, match="priority"):
        parse_layout(body)
