"""`uavwpt worker`: an RQ worker for quality jobs, with its own small /metrics."""

from __future__ import annotations

import logging
import time
from typing import Any

from prometheus_client import Counter, Gauge, Histogram, start_http_server
from redis import Redis
from rq import Queue, Worker
from rq.job import Job, JobStatus
from rq.registry import FailedJobRegistry
from rq.serializers import JSONSerializer

from ..solvers.warmup import warm_up
from .settings import Settings
from .tasks import superseded

log = logging.getLogger("uavwpt.worker")

# Written in the worker's main process only (not in the forked work horses).
JOBS_TAKEN = Counter("uavwpt_worker_jobs", "Jobs this worker took", ["worker"])
JOB_SECONDS = Histogram(
    "uavwpt_worker_job_duration_seconds",
    "Wall time of this worker's jobs",
    ["worker"],
    buckets=(0.5, 1, 2, 5, 10, 30, 60, 120, 300, 600),
)
BUSY = Gauge("uavwpt_worker_busy", "1 while this worker runs a job", ["worker"])


# What a worker runs: the service's own task and its callbacks, nothing else. Payloads are
# JSON (rq's JSONSerializer), so reading a foreign job executes nothing either.
ALLOWED_FUNCTIONS = frozenset(
    {
        "uavwpt.service.tasks.rq_plan_job",
        "uavwpt.service.tasks.on_success",
        "uavwpt.service.tasks.on_failure",
        "uavwpt.service.tasks.on_stopped",
    }
)


def refusal(job: Job) -> str | None:
    """Why a job must not run here, or None. Reading it may fail (not our serializer)."""
    try:
        names = [
            job.func_name,
            job._success_callback_name,
            job._failure_callback_name,
            job._stopped_callback_name,
        ]
    except Exception as exc:  # DeserializationError and the like: not one of ours
        return f"refused: its payload does not read as JSON ({type(exc).__name__})"
    foreign = [n for n in names if n is not None and n not in ALLOWED_FUNCTIONS]
    return f"refused: {foreign[0]!r} is not a uavwpt task" if foreign else None


class PlanWorker(Worker):
    # Run in the work horse when the job ends: an attempt that a later one superseded (its
    # worker was judged lost, e.g. cut off, yet it went on) stores nothing, so it cannot
    # overwrite the owning attempt's status or result.
    def handle_job_success(
        self, job: Job, queue: Queue, started_job_registry: Any, execution: Any
    ) -> None:
        if superseded(job):
            log.warning(
                "job %s: attempt %s was superseded; its result is dropped",
                job.id,
                job.meta.get("attempt"),
            )
            return self._forget(job, execution)
        return super().handle_job_success(job, queue, started_job_registry, execution)

    def _forget(self, job: Job, execution: Any) -> None:
        """End this attempt's execution record only (no status, no result)."""
        with self.connection.pipeline() as pipeline:
            self.cleanup_execution(job, pipeline=pipeline, execution=execution)
            pipeline.execute()

    def handle_job_failure(
        self,
        job: Job,
        queue: Queue,
        started_job_registry: Any = None,
        exc_string: str = "",
        execution: Any = None,
    ) -> None:
        if superseded(job):
            log.warning(
                "job %s: attempt %s was superseded; its failure is dropped",
                job.id,
                job.meta.get("attempt"),
            )
            return self._forget(job, execution)
        return super().handle_job_failure(job, queue, started_job_registry, exc_string, execution)

    def execute_job(self, job: Job, queue: Queue) -> None:
        why = refusal(job)
        if why is not None:
            log.warning("job %s %s", job.id, why)
            job.set_status(JobStatus.FAILED)
            FailedJobRegistry(queue=queue).add(job, ttl=job.failure_ttl, exc_string=why)
            return
        JOBS_TAKEN.labels(self.name).inc()
        BUSY.labels(self.name).set(1)
        start = time.perf_counter()
        try:
            return super().execute_job(job, queue)
        finally:
            JOB_SECONDS.labels(self.name).observe(time.perf_counter() - start)
            BUSY.labels(self.name).set(0)


def run_worker(
    settings: Settings,
    burst: bool = False,
    name: str | None = None,
    metrics_port: int | None = None,
) -> None:
    if not settings.redis_url:
        raise SystemExit("uavwpt worker needs UAVWPT_REDIS_URL (e.g. redis://127.0.0.1:6379/0)")
    warm_up()  # load the numba kernels once; every job's fork inherits them
    connection = Redis.from_url(settings.redis_url)
    queue = Queue(settings.queue_name, connection=connection, serializer=JSONSerializer)
    worker = PlanWorker(
        [queue],
        connection=connection,
        name=name,
        serializer=JSONSerializer,
        job_monitoring_interval=settings.worker_heartbeat_s,
        default_result_ttl=settings.result_ttl_s,
    )
    if metrics_port is not None:
        start_http_server(metrics_port)
        BUSY.labels(worker.name).set(0)
    worker.work(burst=burst, with_scheduler=False)
