import json
import math

import pytest

from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.request import MAX_BODY_BYTES, parse_layout
from uavwpt.solvers.pipeline import plan_layout


def body(**over):
    b = {
        "iotds": [
            {"id": 1, "x": 10.0, "y": 20.0, "data_mb": 0.3},
            {"id": 2, "x": 12.0, "y": 21.0, "data_mb": 0.4},
        ],
        "depot": {"x": 0.0, "y": 0.0},
    }
    b.update(over)
    return b


def errors_of(b) -> dict[str, str]:
    with pytest.raises(InvalidInput) as exc:
        plan_layout(parse_layout(json.dumps(b, allow_nan=True)))
    assert isinstance(exc.value, ValueError)
    out: dict[str, str] = {}
    for e in exc.value.errors:
        out[e.loc] = f"{out[e.loc]}; {e.msg}" if e.loc in out else e.msg
    return out


def test_a_good_body_parses_with_defaults():
    req = parse_layout(json.dumps(body()))
    assert req.uav.battery_wh == pytest.approx(28.305)
    assert req.mode == "auto" and req.method is None and req.seed == 0


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_non_finite_coordinates(value):
    b = body()
    b["iotds"][1]["x"] = value
    assert "iotds.1.x" in errors_of(b)


@pytest.mark.parametrize("data", [0.0, -0.1])
def test_zero_or_negative_data(data):
    b = body()
    b["iotds"][0]["data_mb"] = data
    assert "greater than or equal to 0.000001" in errors_of(b)["iotds.0.data_mb"]  # 1 byte


def test_duplicate_ids():
    b = body()
    b["iotds"][1]["id"] = 1
    (msg,) = errors_of(b).values()
    assert "duplicate ids [1]" in msg


def test_no_iotds():
    assert "iotds" in errors_of(body(iotds=[]))


def test_more_hover_points_than_iotds():
    errs = errors_of(body(hover_points={"count": 3}))
    assert "3 hover points for 2 IoTDs" in errs["hover_points.count"]


def test_battery_too_small_to_reach_anything():
    errs = errors_of(body(uav={"battery_wh": 0.0001}))
    assert "cannot reach the nearest IoTD" in errs["uav.battery_wh"]


def test_every_bad_field_is_listed_at_once():
    b = body(max_uavs=0)
    b["iotds"][0]["data_mb"] = -1
    b["iotds"][1]["y"] = math.nan
    errs = errors_of(b)
    assert {"iotds.0.data_mb", "iotds.1.y", "max_uavs"} <= set(errs)


def test_body_over_the_size_limit():
    with pytest.raises(InvalidInput) as exc:
        parse_layout(b"{" + b" " * MAX_BODY_BYTES + b"}")
    assert exc.value.errors[0].loc == "body"
    assert "over the limit" in exc.value.errors[0].msg


def test_not_json_and_not_an_object():
    with pytest.raises(InvalidInput, match="not JSON"):
        parse_layout("{nope")
    with pytest.raises(InvalidInput, match="expected a JSON object"):
        parse_layout("[1, 2]")


def test_unknown_fields_are_rejected():
    assert "colour" in errors_of(body(colour="red"))


def test_explicit_points_must_assign_each_iotd_once():
    pts = [
        {"id": "a", "x": 10, "y": 20, "iotd_ids": [1, 1]},
        {"id": "b", "x": 12, "y": 21, "iotd_ids": [3]},
    ]
    (msg,) = errors_of(body(hover_points={"points": pts})).values()
    assert "unknown IoTDs [3]" in msg and "assigned twice [1]" in msg
    assert "not assigned [2]" in msg


def test_count_and_points_are_exclusive():
    errs = errors_of(body(hover_points={"count": 1, "points": [{"id": 1, "x": 0, "y": 0}]}))
    assert "exactly one" in errs["hover_points"]
