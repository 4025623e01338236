"""POST /v1/plan's body parsed in one pass (`routes.planning.ParsedInOnePass`): a valid
body is never given to json.loads and plans as FastAPI's own parsing would; every body
that pass refuses is answered exactly as FastAPI's json.loads and validation answer it."""

import json
import types

import pytest
import starlette.requests
from fastapi.testclient import TestClient

from uavwpt.schema.request import LayoutRequest
from uavwpt.service.app import create_app
from uavwpt.service.settings import Settings
from uavwpt.solvers.generate import generate_layout


@pytest.fixture(scope="module")
def client():
    app = create_app(Settings(redis_url=None, api_keys=None, api_keys_file=None))
    with TestClient(app) as c:
        yield c


BODY = generate_layout(60, 12, seed=3).model_dump(mode="json", include={"depot", "iotds"}) | {
    "hover_points": {"count": 12},
    "mode": "fast",
}
TEXT = json.dumps(BODY)
JSON = {"content-type": "application/json"}


def fastapi_parses(monkeypatch) -> None:
    """From here on the one-pass parse refuses every body, so FastAPI parses it."""
    refuse = LayoutRequest.model_validate_json

    def refused(*args, **kwargs):
        return refuse(b"{")  # a ValidationError

    monkeypatch.setattr(LayoutRequest, "model_validate_json", refused)


def without_timings(plan: dict) -> dict:
    plan["summary"].pop("timings_ms")
    return plan


def test_a_valid_body_is_not_given_to_json_loads(client, monkeypatch):
    calls = []

    def loads(text):
        calls.append(len(text))
        return json.loads(text)

    monkeypatch.setattr(starlette.requests, "json", types.SimpleNamespace(loads=loads))
    r = client.post("/v1/plan", content=TEXT, headers=JSON)
    assert r.status_code == 200, r.text
    assert calls == []
    fastapi_parses(monkeypatch)
    again = client.post("/v1/plan", content=TEXT, headers=JSON)
    assert again.status_code == 200 and calls == [len(TEXT)]  # the check sees json.loads
    assert without_timings(r.json()) == without_timings(again.json())


def replace_first(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


X = f'"x": {json.dumps(BODY["iotds"][0]["x"])}'
CASES = {
    "not JSON": ("{", JSON),
    "trailing text": (TEXT + " x", JSON),
    "a list": ("[]", JSON),
    "empty": ("", JSON),
    "no iotds": (json.dumps({"depot": BODY["depot"]}), JSON),
    "x as text": (replace_first(TEXT, X, '"x": "12.5"'), JSON),
    "x NaN": (replace_first(TEXT, X, '"x": NaN'), JSON),
    "x 1e400": (replace_first(TEXT, X, '"x": 1e400'), JSON),
    "an unknown field": (TEXT[:-1] + ', "colour": "red"}', JSON),
    "count 2.5": (replace_first(TEXT, '"count": 12', '"count": 2.5'), JSON),
    "a lone surrogate": (replace_first(TEXT, '"mode": "fast"', '"mode": "\\ud800"'), JSON),
    "not JSON by its type": (TEXT, {"content-type": "text/plain"}),
    "no content type": (TEXT, {}),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_refused_body_is_answered_as_fastapi_answers_it(client, monkeypatch, case):
    text, headers = CASES[case]
    one_pass = client.post("/v1/plan", content=text, headers=headers)
    fastapi_parses(monkeypatch)
    fastapi = client.post("/v1/plan", content=text, headers=headers)
    assert one_pass.status_code == fastapi.status_code
    if one_pass.status_code == 200:
        assert without_timings(one_pass.json()) == without_timings(fastapi.json())
    else:
        assert one_pass.json() == fastapi.json()


def test_a_body_with_a_byte_order_mark_plans_as_before(client, monkeypatch):
    text = "\ufeff" + TEXT  # json.loads takes it, pydantic's parser does not
    one_pass = client.post("/v1/plan", content=text.encode(), headers=JSON)
    fastapi_parses(monkeypatch)
    fastapi = client.post("/v1/plan", content=text.encode(), headers=JSON)
    assert one_pass.status_code == fastapi.status_code == 200
    assert without_timings(one_pass.json()) == without_timings(fastapi.json())
