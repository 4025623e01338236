"""The FastAPI app, assembled: lifespan (registry, kernels, threads, job back end), the
body-size and timing middleware, the error handlers and the routers."""

from __future__ import annotations

import asyncio
import contextlib
import gc
import logging
from collections.abc import AsyncIterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from fastapi import Depends, FastAPI, Request, Response
from fastapi.openapi.utils import get_openapi
from fastapi.routing import APIRoute

from .. import __version__
from ..registry import RegistryError, load_registry, load_runtime
from ..solvers.warmup import warm_up
from .admission import FastAdmission, ShedEarly
from .auth import load_keys
from .deps import reject_unknown_query
from .job_backends import JobBackend
from .metrics import Metrics
from .middleware import BodyLimit, BodyTooLarge, RequestContext
from .problems import PROBLEM, install_handlers, problem
from .ratelimit import make_limiter
from .routes import jobs, missions, ops, plan_geojson, planning, view
from .routes.planning import API_PREFIX
from .settings import Settings, get_settings

log = logging.getLogger("uavwpt.service")


def make_backend(settings: Settings) -> JobBackend:
    if settings.redis_url:
        from .jobs_redis import RedisJobs

        return RedisJobs(settings)
    from .jobs_local import LocalJobs

    return LocalJobs(settings)


def create_app(settings: Settings | None = None) -> FastAPI:
    settings = settings or get_settings()

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        app.state.metrics = Metrics()
        if app.state.keys is None:
            log.warning(
                "no API keys (UAVWPT_API_KEYS, UAVWPT_API_KEYS_FILE): the API is "
                "open to anyone who reaches it"
            )
        _load_models(app, settings)
        done = await asyncio.get_running_loop().run_in_executor(None, warm_up, log.warning)
        log.info(
            "planning kernels ready in %.1f s: %s",
            done.seconds,
            f"compiled {len(done.compiled)}" if done.cold else "loaded from the cache",
        )
        app.state.executor = ThreadPoolExecutor(settings.fast_threads, "fast-plan")
        app.state.admission = FastAdmission(settings.fast_threads, settings.fast_queue)
        app.state.jobs = make_backend(settings)
        backend = app.state.jobs
        app.state.metrics.watch_jobs(backend.depth, backend.outcomes, backend.name)
        sweeper = asyncio.create_task(_sweep(backend)) if backend.name == "redis" else None
        # what the start made (modules, the app, its schemas, the kernels) is kept out of
        # the collector's later scans: a full collection during a request walks the
        # objects made since, not the whole process
        gc.collect()
        gc.freeze()
        try:
            yield
        finally:
            if sweeper:
                sweeper.cancel()
            app.state.executor.shutdown(wait=False, cancel_futures=True)
            backend.close()

    app = FastAPI(
        title="uavwpt",
        version=__version__,
        lifespan=lifespan,
        description="Plans UAV-enabled wireless power transfer and data collection: "
        "hover points, one route per UAV, charge and collect times.",
    )
    app.state.settings = settings

    app.state.keys = load_keys(settings)
    app.state.limiter = make_limiter(settings)
    # outermost first: the request's context (id, metrics, a 500 for any escaped error),
    # the body limit, then shedding fast plans before their bodies are parsed
    app.add_middleware(
        ShedEarly,
        admission_of=lambda: getattr(app.state, "admission", None),
        retry_after_s=settings.retry_after_s,
        keys_of=lambda: app.state.keys,
    )
    app.add_middleware(
        BodyLimit,
        max_bytes=settings.max_body_bytes,
        drain_bytes=max(64 * 2**20, 8 * settings.max_body_bytes),
    )
    app.add_middleware(RequestContext, metrics_of=lambda: getattr(app.state, "metrics", None))

    @app.exception_handler(BodyTooLarge)
    async def on_too_large(request: Request, exc: BodyTooLarge) -> Response:
        return problem(
            413,
            "body_too_large",
            "Request body too large",
            exc.detail,
            headers={"Connection": "close"},
        )

    install_handlers(app, settings.retry_after_s)
    app.openapi = lambda: problem_content_types(app)  # type: ignore[method-assign]
    _include_routers(app)
    return app


def _load_models(app: FastAPI, settings: Settings) -> None:
    """The model registry and its default SLM on app.state."""
    app.state.registry, app.state.slm, app.state.registry_error = load_models(settings)


def load_models(settings: Settings) -> tuple[Any | None, Any | None, str | None]:
    """The model registry, its default SLM and why the registry did not load (None when
    it did); a registry that does not load is noted (fast mode falls back to the
    heuristic), not fatal."""
    registry, slm = None, None
    try:
        registry = load_registry(settings.models_dir)
        if registry.default is not None:
            slm = load_runtime(registry.default, settings.models_dir)
    except (RegistryError, OSError, ValueError) as exc:
        log.error("model registry did not load (fast mode falls back to the heuristic): %s", exc)
        return None, None, str(exc)
    return registry, slm, None


def _include_routers(app: FastAPI) -> None:
    """The /v1 routes, their unversioned aliases (deprecated), the view's files and ops."""
    versioned = (planning.router, jobs.router, missions.router, ops.models_router)
    strict = [Depends(reject_unknown_query)]
    for routes in versioned:
        app.include_router(
            routes, prefix=API_PREFIX, generate_unique_id_function=operation_id, dependencies=strict
        )
    for routes in versioned:  # the unversioned paths of before /v1, for now
        app.include_router(
            routes,
            deprecated=True,
            dependencies=strict,
            generate_unique_id_function=lambda r: operation_id(r) + "Legacy",
        )
    for routes in (plan_geojson.router, view.router):  # new since /v1: no unversioned alias
        app.include_router(
            routes, prefix=API_PREFIX, generate_unique_id_function=operation_id, dependencies=strict
        )
    view.mount_files(app, API_PREFIX)
    app.include_router(ops.router, generate_unique_id_function=operation_id)


def problem_content_types(app: FastAPI) -> dict[str, Any]:
    """The OpenAPI document, with every error response as application/problem+json (what
    the handlers send) and the bodies parsed by their handlers among the components, built
    once. Bearer auth is required only when the service has API keys: an open service
    declares none."""
    if app.openapi_schema is None:
        schema = get_openapi(
            title=app.title, version=app.version, description=app.description, routes=app.routes
        )
        open_service = app.state.keys is None
        if open_service:
            schema["components"].pop("securitySchemes", None)
        for path in schema["paths"].values():
            for op in path.values():
                if open_service:
                    op.pop("security", None)
                for status, response in op.get("responses", {}).items():
                    content = response.get("content", {})
                    if (
                        status[0] in "45"
                        and "application/json" in content
                        and "Problem" in str(content["application/json"])
                    ):
                        content[PROBLEM] = content.pop("application/json")
        schemas = (
            schema["components"]["schemas"] | missions.BODY_SCHEMAS | plan_geojson.BODY_SCHEMAS
        )
        schema["components"]["schemas"] = dict(sorted(schemas.items()))
        app.openapi_schema = schema
    return app.openapi_schema


OPERATION_IDS = {
    "post_plan": "createPlan",
    "list_jobs": "listJobs",
    "get_job": "getJob",
    "cancel_job": "cancelJob",
    "post_mission": "createMission",
    "post_geojson": "createGeojson",
    "view": "getView",
    "models": "getModels",
    "healthz": "getHealth",
    "readyz": "getReadiness",
    "metrics": "getMetrics",
}


def operation_id(route: APIRoute) -> str:
    """Operation ids a generated client can live with (createPlan, getJob, ...)."""
    return OPERATION_IDS[route.name]


async def _sweep(jobs: Any, every_s: float = 2.0) -> None:
    """Find running jobs whose worker died, so they are retried or failed even unpolled;
    send the callbacks of jobs that ended."""
    loop = asyncio.get_running_loop()
    while True:
        await asyncio.sleep(every_s)
        with contextlib.suppress(Exception):
            await loop.run_in_executor(None, jobs.sweep_lost)
        with contextlib.suppress(Exception):
            await loop.run_in_executor(None, jobs.deliver_ended)
