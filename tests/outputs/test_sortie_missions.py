"""A sortie's mission, named by its airframe and sortie (CLI and POST /v1/missions), and
a route's airframe and sortie in the GeoJSON."""

import json

import pytest
from geoplans import LAYOUT, ORIGIN

from uavwpt.cli import main
from uavwpt.outputs.geojson import plan_feature_collection
from uavwpt.outputs.mission import mission_wpl
from uavwpt.outputs.sortie_route import UnknownSortie, uav_of_sortie
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout


@pytest.fixture(scope="module")
def plan():
    """Two routes on a small battery, one airframe: its sorties 1 and 2."""
    uav = LAYOUT["uav"] | {"airframes": 1, "turnaround_s": 90.0}
    out = plan_layout(parse_layout(LAYOUT | {"origin": ORIGIN, "uav": uav}))
    assert sorted(r.sortie for r in out.routes) == [1, 2]
    return out


def test_the_cli_writes_the_mission_of_an_airframes_second_sortie(plan, tmp_path, capsys):
    path = tmp_path / "plan.json"
    path.write_text(plan.model_dump_json())
    second = next(r for r in plan.routes if r.sortie == 2)
    assert main(["mission", str(path), "--airframe", "default-1", "--sortie", "2"]) == 0
    assert capsys.readouterr().out == mission_wpl(plan, second.uav)
    assert main(["mission", str(path), "--airframe", "default-1", "--sortie", "3"]) == 2
    assert "flies no sortie 3" in capsys.readouterr().err


def test_an_unknown_sortie_names_the_airframe_field(plan):
    with pytest.raises(UnknownSortie) as exc:
        uav_of_sortie(plan, "default-2", 1)
    assert exc.value.code == "unknown_route" and exc.value.errors[0].loc == "airframe"


def test_post_missions_takes_airframe_and_sortie(plan):
    from fastapi.testclient import TestClient

    from uavwpt.service.app import create_app
    from uavwpt.service.settings import Settings

    app = create_app(Settings(redis_url=None, api_keys=None, api_keys_file=None))
    second = next(r for r in plan.routes if r.sortie == 2)
    body = {"plan": json.loads(plan.model_dump_json()), "airframe": "default-1", "sortie": 2}
    with TestClient(app) as client:
        r = client.post("/v1/missions", json=body)
        assert r.status_code == 200 and r.text == mission_wpl(plan, second.uav)
        assert f"uav{second.uav}.waypoints" in r.headers["content-disposition"]
        r = client.post("/v1/missions", json=body | {"sortie": 5})
        assert r.status_code == 422 and r.json()["code"] == "unknown_route"
        r = client.post("/v1/missions", json=body | {"uav": 0})
        assert r.status_code == 422 and "give uav, or airframe" in r.text


def test_geojson_routes_carry_airframe_sortie_and_take_off(plan):
    fc = plan_feature_collection(plan)
    props = [f.properties for f in fc.features if f.properties.kind == "route"]
    assert sorted((p.airframe, p.sortie) for p in props) == [("default-1", 1), ("default-1", 2)]
    second = next(p for p in props if p.sortie == 2)
    assert second.start_s >= next(p for p in props if p.sortie == 1).duration_s + 90.0


def test_plot_draws_the_schedule_beside_the_map(tmp_path, capsys):
    layout = tmp_path / "layout.json"
    layout.write_text(json.dumps(LAYOUT | {"uav": LAYOUT["uav"] | {"airframes": 1}}))
    png = tmp_path / "map.png"
    assert (
        main(["plan", str(layout), "-q", "-o", str(tmp_path / "plan.json"), "--plot", str(png)])
        == 0
    )
    gantt = tmp_path / "map-schedule.png"
    assert gantt.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.exists()
    err = capsys.readouterr().err
    assert "map-schedule.png" in err and "default-1: uav 0" in err
