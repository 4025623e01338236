"""GET /v1/view: the operator's view, a page that draws a plan, and its files under
/v1/view/static. Public: the page carries no data; it asks the data endpoints for plans
with the API key the operator enters in it."""

from __future__ import annotations

from functools import lru_cache
from typing import Annotated

from fastapi import APIRouter, FastAPI, Query, Request, Response
from fastapi.responses import HTMLResponse
from starlette.staticfiles import StaticFiles
from starlette.types import Scope

from ...view.assets import STATIC
from ...view.basemap import Basemap
from ...view.page import served_page, served_policy
from ..deps import SettingsDep
from ..problems import PROBLEM

router = APIRouter(tags=["view"])
FILES_PATH = "/view/static"
SECURITY_HEADERS = {"X-Content-Type-Options": "nosniff", "Referrer-Policy": "no-referrer"}


@lru_cache(maxsize=4)
def _page(basemap: Basemap | None, keys: bool) -> tuple[str, str]:
    return served_page(basemap, keys), served_policy(basemap)


@router.get(
    "/view",
    response_class=HTMLResponse,
    responses={
        200: {
            "description": "the page (text/html) with its Content-Security-Policy",
            "content": {"text/html": {"schema": {"type": "string"}}},
        },
        422: {
            "description": "a query parameter it does not take, or a job id over 200 characters",
            "content": {PROBLEM: {"schema": {"$ref": "#/components/schemas/Problem"}}},
        },
    },
)
async def view(
    request: Request,
    settings: SettingsDep,
    job: Annotated[
        str | None,
        Query(
            max_length=200,
            description="a job id: the "
            "page shows its plan (asking for the API key once, kept in "
            "the tab's session storage)",
        ),
    ] = None,
) -> Response:
    """The operator's view: a map of the plan (depots, hover points in route order, routes
    per UAV, IoTDs, unassigned IoTDs with their code, no-fly zones), a timeline and battery
    curve per route, and the summary. The plan comes from a job (`?job=`), a plan or
    GeoJSON file dropped or pasted, or a layout planned from the page as a fast plan."""
    page, policy = _page(settings.basemap, request.app.state.keys is not None)
    return HTMLResponse(
        page,
        headers={
            "Content-Security-Policy": policy,
            "X-Frame-Options": "DENY",
            "Cache-Control": "no-cache",
            **SECURITY_HEADERS,
        },
    )


class ViewFiles(StaticFiles):
    """The page's scripts and styles: never sniffed, cached a day (the page names them
    with a version)."""

    async def get_response(self, path: str, scope: Scope) -> Response:
        response = await super().get_response(path, scope)
        response.headers.update(SECURITY_HEADERS)
        if response.status_code == 200:
            response.headers["Cache-Control"] = "public, max-age=86400"
        return response


def mount_files(app: FastAPI, prefix: str) -> None:
    app.mount(prefix + FILES_PATH, ViewFiles(directory=STATIC), name="view-files")
