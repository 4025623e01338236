"""Prometheus metrics. Job counts and queue depth are read from the job back end at scrape
time (RQ forks a process per job: metrics written there would be lost or pile up)."""

from __future__ import annotations

from collections.abc import Callable, Iterable

from prometheus_client import CollectorRegistry, Histogram
from prometheus_client.core import CounterMetricFamily, GaugeMetricFamily, Metric
from prometheus_client.registry import Collector

from ..schema.plan import Summary

LATENCY_BUCKETS = (0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30)
STAGES = ("cluster", "allocate", "route", "evaluate")


class Metrics:
    def __init__(self) -> None:
        self.registry = CollectorRegistry()
        self.request_seconds = Histogram(
            "uavwpt_http_request_duration_seconds",
            "HTTP request latency",
            ["route", "method", "mode", "status"],
            buckets=LATENCY_BUCKETS,
            registry=self.registry,
        )
        self.stage_seconds = Histogram(
            "uavwpt_plan_stage_duration_seconds",
            "Planning stage duration (fast plans)",
            ["stage"],
            buckets=LATENCY_BUCKETS,
            registry=self.registry,
        )
        self.inference_seconds = Histogram(
            "uavwpt_model_inference_duration_seconds",
            "SLM decoding time (ONNX), fast plans",
            ["model"],
            buckets=LATENCY_BUCKETS,
            registry=self.registry,
        )
        self.plan_energy_wh = Histogram(
            "uavwpt_plan_energy_wh",
            "Total energy of returned plans, Wh",
            ["mode"],
            buckets=(1, 2, 5, 10, 20, 50, 100, 200, 500, 1000),
            registry=self.registry,
        )
        self.plan_uavs = Histogram(
            "uavwpt_plan_uavs",
            "UAVs in returned plans",
            ["mode"],
            buckets=(1, 2, 3, 4, 5, 6, 8, 10, 15, 20, 50),
            registry=self.registry,
        )

    def observe_plan(self, summary: Summary, mode: str) -> None:
        self.plan_energy_wh.labels(mode).observe(summary.total_energy_wh)
        self.plan_uavs.labels(mode).observe(summary.uav_count)

    def observe_stages(self, timings_ms: dict[str, float], model: str | None = None) -> None:
        for stage in STAGES:
            if stage in timings_ms:
                self.stage_seconds.labels(stage).observe(timings_ms[stage] / 1e3)
        if model and "inference" in timings_ms:
            self.inference_seconds.labels(model).observe(timings_ms["inference"] / 1e3)

    def watch_jobs(
        self,
        depth: Callable[[], dict[str, int]],
        outcomes: Callable[[], dict[str, int]],
        backend: str,
    ) -> None:
        self.registry.register(_JobCollector(depth, outcomes, backend))


class _JobCollector(Collector):
    def __init__(self, depth, outcomes, backend: str) -> None:
        self.depth, self.outcomes, self.backend = depth, outcomes, backend

    def collect(self) -> Iterable[Metric]:
        up = GaugeMetricFamily(
            "uavwpt_queue_up", "1 when the job queue answered this scrape", labels=["backend"]
        )
        depth = GaugeMetricFamily(
            "uavwpt_queue_jobs", "Jobs in the queue now, by state", labels=["backend", "state"]
        )
        done = CounterMetricFamily(
            "uavwpt_jobs", "Jobs ended, by outcome", labels=["backend", "outcome"]
        )
        try:
            d, o = self.depth(), self.outcomes()
        except Exception:  # the queue is down: say so, keep the rest of the scrape
            up.add_metric([self.backend], 0)
            yield up
            return
        up.add_metric([self.backend], 1)
        for state, n in d.items():
            depth.add_metric([self.backend, state], n)
        for outcome, n in o.items():
            done.add_metric([self.backend, outcome], n)
        yield from (up, depth, done)
