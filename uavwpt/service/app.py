"""The FastAPI app: thin routes over the planning core and the job back end."""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections.abc import AsyncIterator
from concurrent.futures import ThreadPoolExecutor
from typing import Annotated, Any

from fastapi import FastAPI, Header, Request, Response
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest
from pydantic import BaseModel

from .. import __version__
from ..registry import Registry, RegistryError, load_registry, load_runtime
from ..solvers.layout import InvalidLayout, LayoutArrays, LayoutRequest
from ..solvers.pipeline import check_reachable, plan_layout
from ..solvers.plan import Plan
from ..solvers.routing.warmup import warm_up
from .jobs import IdempotencyConflict, JobBackend, JobSpec, JobView, QueueUnavailable
from .metrics import Metrics
from .router import choose_mode
from .settings import Settings, get_settings

PROBLEM = "application/problem+json"
log = logging.getLogger("uavwpt.service")


class Problem(BaseModel):
    type: str = "about:blank"
    title: str
    status: int
    code: str
    detail: str | None = None
    errors: list[dict[str, Any]] = []


class JobAccepted(BaseModel):
    job_id: str
    status: str
    mode: str = "quality"
    mode_reason: str | None = None
    location: str


def problem(status: int, code: str, title: str, detail: str | None = None,
            errors: list[dict[str, Any]] | None = None,
            headers: dict[str, str] | None = None) -> JSONResponse:
    body = Problem(title=title, status=status, code=code, detail=detail, errors=errors or [])
    return JSONResponse(body.model_dump(exclude_none=True), status_code=status,
                        media_type=PROBLEM, headers=headers)


def make_backend(settings: Settings) -> JobBackend:
    if settings.redis_url:
        from .jobs_redis import RedisJobs

        return RedisJobs(settings)
    from .jobs_local import LocalJobs

    return LocalJobs(settings)


def validate_plan_request(req: LayoutRequest, settings: Settings) -> None:
    """Checks beyond the schema: the configured size limit and a reachable battery."""
    if len(req.iotds) > settings.max_iotds:
        raise InvalidLayout.one("iotds", f"{len(req.iotds)} IoTDs is over the limit of "
                                         f"{settings.max_iotds} (UAVWPT_MAX_IOTDS)")
    check_reachable(req, LayoutArrays(req))


def create_app(settings: Settings | None = None) -> FastAPI:
    settings = settings or get_settings()

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        app.state.metrics = Metrics()
        app.state.registry_error = None
        app.state.slm = None
        try:
            app.state.registry = load_registry(settings.models_dir)
            if app.state.registry.default is not None:
                app.state.slm = load_runtime(app.state.registry.default, settings.models_dir)
        except (RegistryError, OSError, ValueError) as exc:
            app.state.registry = None
            app.state.registry_error = str(exc)
            log.error("model registry did not load (fast mode falls back to the heuristic): "
                      "%s", exc)
        await asyncio.get_running_loop().run_in_executor(None, warm_up)
        app.state.executor = ThreadPoolExecutor(settings.fast_threads, "fast-plan")
        app.state.jobs = make_backend(settings)
        jobs = app.state.jobs
        app.state.metrics.watch_jobs(jobs.depth, jobs.outcomes, jobs.name)
        sweeper = asyncio.create_task(_sweep(jobs)) if jobs.name == "redis" else None
        try:
            yield
        finally:
            if sweeper:
                sweeper.cancel()
            app.state.executor.shutdown(wait=False, cancel_futures=True)
            jobs.close()

    app = FastAPI(title="uavwpt", version=__version__, lifespan=lifespan,
                  description="Plans UAV-enabled wireless power transfer and data collection: "
                              "hover points, one route per UAV, charge and collect times.")
    app.state.settings = settings

    @app.middleware("http")
    async def limit_and_measure(request: Request, call_next):
        start = time.perf_counter()
        length = request.headers.get("content-length")
        if length is not None and length.isdigit() and int(length) > settings.max_body_bytes:
            response = problem(413, "body_too_large", "Request body too large",
                               f"{length} bytes is over the limit of {settings.max_body_bytes}")
        else:
            response = await call_next(request)
        elapsed = time.perf_counter() - start
        response.headers["server-timing"] = f"app;dur={elapsed * 1e3:.2f}"
        route = request.scope.get("route")
        template = getattr(route, "path", "unmatched")
        mode = response.headers.get("x-uavwpt-mode", "")
        metrics: Metrics | None = getattr(request.app.state, "metrics", None)
        if metrics is not None:
            metrics.request_seconds.labels(template, request.method, mode,
                                           str(response.status_code)).observe(elapsed)
        return response

    @app.exception_handler(RequestValidationError)
    async def on_validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = []
        for e in exc.errors():
            loc = [str(p) for p in e.get("loc", ())]
            if loc and loc[0] == "body":
                loc = loc[1:]
            errors.append({"loc": ".".join(loc) or "body",
                           "msg": str(e.get("msg", "")).removeprefix("Value error, "),
                           "type": e.get("type")})
        return problem(422, "invalid_layout", "The layout is not valid",
                       f"{len(errors)} invalid field(s)", errors)

    @app.exception_handler(InvalidLayout)
    async def on_invalid(request: Request, exc: InvalidLayout) -> JSONResponse:
        code = "too_many_iotds" if "UAVWPT_MAX_IOTDS" in str(exc) else "invalid_layout"
        return problem(422, code, "The layout is not valid", str(exc),
                       [e.model_dump() for e in exc.errors])

    @app.exception_handler(Exception)
    async def on_unexpected(request: Request, exc: Exception) -> JSONResponse:
        log.exception("unexpected error on %s %s", request.method, request.url.path)
        return problem(500, "internal_error", "Internal error",
                       f"{type(exc).__name__} (logged on the server)")

    @app.exception_handler(QueueUnavailable)
    async def on_queue_down(request: Request, exc: QueueUnavailable) -> JSONResponse:
        return problem(503, "queue_unavailable", "The job queue is unavailable", str(exc),
                       headers={"Retry-After": str(settings.retry_after_s)})

    @app.post("/plan", response_model=Plan, status_code=200,
              responses={202: {"model": JobAccepted, "description": "quality job queued"},
                         413: {"model": Problem}, 422: {"model": Problem},
                         503: {"model": Problem}})
    async def post_plan(req: LayoutRequest, request: Request,
                        idempotency_key: Annotated[str | None, Header(max_length=200)] = None
                        ) -> Response:
        """Plan a layout. fast: the plan (200); quality: a job (202); auto picks."""
        validate_plan_request(req, settings)
        choice = choose_mode(req)
        state = request.app.state
        if choice.mode == "fast":
            limit = min(req.time_limit_s or settings.fast_time_limit_s, settings.fast_max_time_s)
            use_slm = settings.fast_planner == "slm" and state.slm is not None
            method = req.method or ("slm" if use_slm else "heuristic")
            if method == "slm" and state.slm is None:
                raise InvalidLayout.one("method", "no SLM model is loaded: "
                                        f"{state.registry_error or 'the registry has none'}")
            loop = asyncio.get_running_loop()
            plan = await loop.run_in_executor(state.executor, lambda: plan_layout(
                req, method=method, time_limit_s=limit, slm=state.slm))
            plan.summary.solver.mode = "fast"
            plan.summary.solver.mode_reason = choice.reason
            state.metrics.observe_stages(plan.summary.timings_ms, plan.summary.solver.model)
            state.metrics.observe_plan(plan.summary, "fast")
            return Response(plan.model_dump_json(), media_type="application/json",
                            headers={"x-uavwpt-mode": "fast"})
        limit = min(req.time_limit_s or settings.quality_time_limit_s, settings.max_job_time_s)
        spec = JobSpec(body=req.model_dump(mode="json"), time_limit_s=limit,
                       mode_reason=choice.reason, idempotency_key=idempotency_key)
        try:
            view, _ = state.jobs.submit(spec)
        except IdempotencyConflict as exc:
            return problem(422, "idempotency_conflict", "Idempotency-Key reused", str(exc))
        location = f"/jobs/{view.job_id}"
        accepted = JobAccepted(job_id=view.job_id, status=view.status, mode_reason=choice.reason,
                               location=location)
        return JSONResponse(accepted.model_dump(), status_code=202,
                            headers={"Location": location,
                                     "Retry-After": str(settings.retry_after_s),
                                     "x-uavwpt-mode": "quality"})

    @app.get("/jobs/{job_id}", response_model=JobView,
             responses={404: {"model": Problem}, 503: {"model": Problem}})
    async def get_job(job_id: str, request: Request) -> Response:
        """A job's status: queued, running (with progress), succeeded (with the plan),
        failed (with the reason) or cancelled."""
        view = await asyncio.get_running_loop().run_in_executor(
            None, request.app.state.jobs.get, job_id)
        if view is None:
            return problem(404, "job_not_found", "No such job", f"no job {job_id}")
        headers = {}
        if view.status in ("queued", "running"):
            headers["Retry-After"] = str(settings.retry_after_s)
        return JSONResponse(view.model_dump(mode="json"), headers=headers)

    @app.delete("/jobs/{job_id}", response_model=JobView,
                responses={404: {"model": Problem}, 503: {"model": Problem}})
    async def delete_job(job_id: str, request: Request) -> Response:
        """Cancel a queued or running job (a running one is stopped)."""
        view = await asyncio.get_running_loop().run_in_executor(
            None, request.app.state.jobs.cancel, job_id)
        if view is None:
            return problem(404, "job_not_found", "No such job", f"no job {job_id}")
        return JSONResponse(view.model_dump(mode="json"))

    @app.get("/healthz")
    async def healthz() -> dict[str, str]:
        """The process is up."""
        return {"status": "ok", "version": __version__}

    @app.get("/readyz", responses={503: {"model": Problem}})
    async def readyz(request: Request) -> Response:
        """Ready: the model registry loaded and the job queue reachable."""
        state = request.app.state
        checks = {"registry": state.registry_error or "ok"}
        queue = await asyncio.get_running_loop().run_in_executor(None, state.jobs.ping)
        checks["queue"] = queue or "ok"
        checks["queue_backend"] = state.jobs.name
        ok = state.registry_error is None and queue is None
        return JSONResponse({"status": "ready" if ok else "not ready", "checks": checks},
                            status_code=200 if ok else 503)

    @app.get("/models", response_model=Registry | None)
    async def models(request: Request) -> Response:
        """The model registry: names, versions, default, sizes and measured quality."""
        state = request.app.state
        if state.registry is None:
            return problem(503, "registry_unavailable", "The model registry did not load",
                           state.registry_error)
        body = state.registry.model_dump(mode="json")
        default = state.registry.default
        body["fast_planner"] = (f"slm {default.name} v{default.version}"
                                if state.slm and settings.fast_planner == "slm" else "heuristic")
        return JSONResponse(body)

    @app.get("/metrics", include_in_schema=False)
    async def metrics(request: Request) -> Response:
        registry = request.app.state.metrics.registry
        data = await asyncio.get_running_loop().run_in_executor(None, generate_latest, registry)
        return Response(data, media_type=CONTENT_TYPE_LATEST)

    return app


async def _sweep(jobs: Any, every_s: float = 2.0) -> None:
    """Find running jobs whose worker died, so they are retried or failed even unpolled."""
    loop = asyncio.get_running_loop()
    while True:
        await asyncio.sleep(every_s)
        with contextlib.suppress(Exception):
            await loop.run_in_executor(None, jobs.sweep_lost)
