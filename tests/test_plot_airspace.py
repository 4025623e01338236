"""The plan map with no-fly zones: a patch per zone (holes left open), the routes drawn
through their via steps, the via steps marked."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest

from uavwpt.outputs.plot import plot_plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.pipeline import plan_layout

matplotlib.use("Agg")


def square(x0: float, y0: float, x1: float, y1: float) -> list[list[float]]:
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]


ZONES = [
    {
        "id": "holed",
        "polygon": {
            "type": "Polygon",
            "coordinates": [square(600, 300, 800, 700), square(650, 450, 750, 550)],
        },
    },
    {
        "id": "high",
        "floor_m": 50.0,
        "polygon": {"type": "Polygon", "coordinates": [square(100, 100, 300, 200)]},
    },
]


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """The plan, its PNG and the figure plot_plan drew (kept from plt.close)."""
    import matplotlib.pyplot as plt

    body = json.loads(generate_layout(80, 16, seed=6).model_dump_json())
    body.update(hover_points={"count": 16}, no_fly_zones=ZONES)
    req = parse_layout(body)
    plan = plan_layout(req, time_limit_s=0.5)
    path = tmp_path_factory.mktemp("plot") / "map.png"
    figures = []
    close = plt.close
    plt.close = lambda fig=None: figures.append(fig)
    try:
        plot_plan(req, plan, path)
    finally:
        plt.close = close
    yield plan, path, figures[0]
    close(figures[0])


def redness(fig, xy: tuple[float, float], half: int = 4) -> float:
    """Red less green, 0..255, averaged over the pixels round a point of the map."""
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba(), dtype=float)
    px, py = fig.axes[0].transData.transform(xy)
    row, col = round(rgba.shape[0] - float(py)), round(float(px))
    window = rgba[row - half : row + half + 1, col - half : col + half + 1]
    return float(np.mean(window[..., 0] - window[..., 1]))


def test_the_map_is_written(drawn):
    _, path, _ = drawn
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_each_zone_is_a_patch_with_its_hole_open(drawn):
    plan, _, fig = drawn
    ax = fig.axes[0]
    assert len(ax.patches) == len(plan.airspace.zones) == 2
    assert redness(fig, (620, 500)) > 30 and abs(redness(fig, (700, 500))) < 5
    labels = [p.get_label() for p in ax.patches]
    assert labels == ["no-fly zone (dashed: its 10 m margin)", "zone off the fleet's altitude"]


def test_routes_follow_their_via_steps_which_are_marked(drawn):
    plan, _, fig = drawn
    ax = fig.axes[0]
    vias = [(s.x, s.y) for r in plan.routes for s in r.steps if s.type == "via"]
    assert vias
    for r in plan.routes:
        steps = np.array([(s.x, s.y) for s in r.steps])
        assert any(np.array_equal(line.get_xydata(), steps) for line in ax.lines)
    marked = np.vstack([c.get_offsets() for c in ax.collections if len(c.get_offsets())])
    for v in vias:
        assert np.any(np.all(np.isclose(marked, v), axis=1))
