import json
import subprocess
import sys
from pathlib import Path


def run(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "uavwpt.cli", *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_generate_then_plan_then_plot(tmp_path: Path):
    layout = tmp_path / "layout.json"
    r = run("generate", "--iotds", "120", "--centers", "25", "--seed", "2", "-o", str(layout))
    assert r.returncode == 0, r.stderr
    body = json.loads(layout.read_text())
    assert len(body["iotds"]) == 120 and body["depot"] == {"x": 500.0, "y": 500.0}
    data = [d["data_mb"] for d in body["iotds"]]
    assert min(data) >= 0.2 and max(data) <= 0.5
    out, png = tmp_path / "plan.json", tmp_path / "map.png"
    r = run(
        "plan",
        str(layout),
        "--method",
        "nn2opt",
        "--time-limit",
        "0.2",
        "-o",
        str(out),
        "--plot",
        str(png),
    )
    assert r.returncode == 0, r.stderr
    plan = json.loads(out.read_text())
    assert plan["summary"]["solver"]["method"] == "nn2opt"
    assert plan["summary"]["feasible"] is True
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "[cluster]" in r.stderr  # progress on stderr
    assert "battery" in r.stderr  # the summary table


def test_generate_is_seeded():
    a = run("generate", "--iotds", "30", "--centers", "5", "--seed", "9")
    b = run("generate", "--iotds", "30", "--centers", "5", "--seed", "9")
    c = run("generate", "--iotds", "30", "--centers", "5", "--seed", "10")
    assert a.stdout == b.stdout != c.stdout


def test_plan_reads_stdin_and_writes_json_to_a_pipe():
    body = {
        "iotds": [
            {"id": "a", "x": 490, "y": 500, "data_mb": 0.3},
            {"id": "b", "x": 520, "y": 505, "data_mb": 0.2},
        ],
        "method": "nn2opt",
    }
    r = run("plan", "-", "-q", stdin=json.dumps(body))
    assert r.returncode == 0, r.stderr
    plan = json.loads(r.stdout)
    assert sorted(a["iotd_id"] for a in plan["allocations"]) == ["a", "b"]


def test_bad_input_is_a_clear_error_not_a_traceback():
    body = {"iotds": [{"id": 1, "x": "nan", "y": 0, "data_mb": -2}]}
    r = run("plan", "-", stdin=json.dumps(body).replace('"nan"', "NaN"))
    assert r.returncode == 2
    assert "iotds.0.x" in r.stderr and "iotds.0.data_mb" in r.stderr
    assert "Traceback" not in r.stderr


def test_bench_routing_runs_end_to_end(tmp_path: Path):
    """A smoke run of the routing bench (tiny sizes, short reference), so a change to the
    plan building cannot break the benchmarks unnoticed."""
    import pytest

    pytest.importorskip("pyvrp")
    out = tmp_path / "bench.md"
    r = run(
        "bench",
        "routing",
        "--sizes",
        "10",
        "--instances",
        "1",
        "--time-limit",
        "0.2",
        "--reference-time",
        "0.3",
        "-o",
        str(out),
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert "| 10 | heuristic" in out.read_text()


def test_plan_as_geojson(tmp_path: Path):
    from geojson_pydantic import FeatureCollection
    from geoplans import LAYOUT, ORIGIN

    r = run("plan", "-", "-q", "--format", "geojson", stdin=json.dumps(LAYOUT | {"origin": ORIGIN}))
    assert r.returncode == 0, r.stderr
    features = FeatureCollection.model_validate(json.loads(r.stdout)).features
    assert [f.properties["kind"] for f in features].count("route") == 2
    out = tmp_path / "plan.geojson"
    r = run(
        "plan",
        "-",
        "-q",
        "--format",
        "geojson",
        "-o",
        str(out),
        stdin=json.dumps(LAYOUT | {"origin": ORIGIN}),
    )
    assert r.returncode == 0 and json.loads(out.read_text())["type"] == "FeatureCollection"


def test_plan_as_geojson_of_a_layout_in_metres_says_what_to_send():
    body = {"iotds": [{"id": "a", "x": 490, "y": 500, "data_mb": 0.3}], "method": "nn2opt"}
    r = run("plan", "-", "-q", "--format", "geojson", stdin=json.dumps(body))
    assert r.returncode == 2 and r.stdout == ""
    assert "lat/lon" in r.stderr and "origin" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr


def test_mission_of_a_plan_file_and_of_stdin(tmp_path: Path):
    from geoplans import geographic_plan
    from pymavlink.mavwp import MAVWPLoader

    plan = geographic_plan()
    plan_file = tmp_path / "plan.json"
    plan_file.write_text(plan.model_dump_json())
    out = tmp_path / "uav1.waypoints"
    r = run("mission", str(plan_file), "--uav", "1", "--format", "wpl", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert MAVWPLoader().load(str(out)) == 3 + len(plan.routes[1].hover_point_ids)
    r = run("mission", "-", "--uav", "0", "--format", "qgc", stdin=plan.model_dump_json())
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["fileType"] == "Plan"
    assert len(doc["mission"]["items"]) == 2 + len(plan.routes[0].hover_point_ids)
    assert run("mission", str(plan_file), "--uav", "0").stdout.startswith("QGC WPL 110\n")


def test_mission_errors_are_one_clear_line(tmp_path: Path):
    from geoplans import geographic_plan, metre_plan

    cases = {
        "unknown uav": (geographic_plan().model_dump_json(), "7", "no route is flown by uav 7"),
        "no lat/lon": (metre_plan().model_dump_json(), "0", "origin"),
        "not a plan": ('{"routes": []}', "0", "is not a plan JSON"),
        "not JSON": ("QGC WPL 110", "0", "is not a plan JSON"),
    }
    for stdin, uav, says in cases.values():
        r = run("mission", "-", "--uav", uav, stdin=stdin)
        assert r.returncode == 2 and says in r.stderr, r.stderr
        assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    r = run("mission", str(tmp_path / "none.json"), "--uav", "0")
    assert r.returncode == 2 and "cannot read" in r.stderr and "Traceback" not in r.stderr
