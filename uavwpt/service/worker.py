"""`uavwpt worker`: an RQ worker for quality jobs."""

from __future__ import annotations

from redis import Redis
from rq import Queue, Worker

from ..solvers.routing.heuristic import warm_up
from .settings import Settings


def run_worker(settings: Settings, burst: bool = False, name: str | None = None) -> None:
    if not settings.redis_url:
        raise SystemExit("uavwpt worker needs UAVWPT_REDIS_URL (e.g. redis://127.0.0.1:6379/0)")
    warm_up()  # load the numba kernels once; every job's fork inherits them
    connection = Redis.from_url(settings.redis_url)
    queue = Queue(settings.queue_name, connection=connection)
    worker = Worker([queue], connection=connection, name=name,
                    job_monitoring_interval=settings.worker_heartbeat_s,
                    default_result_ttl=settings.result_ttl_s)
    worker.work(burst=burst, with_scheduler=False)
