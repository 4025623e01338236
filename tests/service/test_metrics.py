"""Metrics: stage and plan histograms, and the job collector that reads the back end at
scrape time (and says when the queue is down)."""

from prometheus_client import generate_latest

from uavwpt.schema.plan import EnergyParts, Solver, Summary
from uavwpt.service.metrics import Metrics


def summary(wh: float, uavs: int) -> Summary:
    parts = EnergyParts(flight=wh, hover=0.0, transfer=0.0, total=wh)
    return Summary(
        uav_count=uavs,
        hover_point_count=3,
        total_length_m=1.0,
        total_energy_wh=wh,
        energy_wh=parts,
        feasible=True,
        violations=[],
        solver=Solver(method="heuristic", version="t"),
        timings_ms={},
    )


def test_stage_and_plan_histograms():
    m = Metrics()
    m.observe_stages({"cluster": 12.0, "route": 300.0, "unknown": 5.0}, None)
    m.observe_plan(summary(4.5, 2), "fast")
    text = generate_latest(m.registry).decode()
    assert 'uavwpt_plan_stage_duration_seconds_count{stage="cluster"} 1.0' in text
    assert 'stage="unknown"' not in text  # labels stay bounded
    assert 'uavwpt_plan_uavs_sum{mode="fast"} 2.0' in text
    assert 'uavwpt_plan_energy_wh_sum{mode="fast"} 4.5' in text


def test_job_collector_reads_the_back_end_and_survives_it_being_down():
    m = Metrics()
    state = {"up": True}

    def depth():
        if not state["up"]:
            raise ConnectionError("redis down")
        return {"queued": 3, "running": 1}

    m.watch_jobs(depth, lambda: {"succeeded": 7}, "redis")
    text = generate_latest(m.registry).decode()
    assert 'uavwpt_queue_jobs{backend="redis",state="queued"} 3.0' in text
    assert 'uavwpt_jobs_total{backend="redis",outcome="succeeded"} 7.0' in text
    assert 'uavwpt_queue_up{backend="redis"} 1.0' in text
    state["up"] = False
    text = generate_latest(m.registry).decode()
    assert 'uavwpt_queue_up{backend="redis"} 0.0' in text
