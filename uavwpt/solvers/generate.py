"""The paper's scenario: IoTDs scattered around latent centres in a square."""

from __future__ import annotations

import json

import numpy as np

from ..schema.request import Iotd, LayoutRequest, Point, parse_layout


def generate_layout(
    n_iotds: int = 500,
    n_centers: int = 100,
    seed: int = 1,
    side_m: float = 1000.0,
    spread_m: float = 4.0,
    data_mb: tuple[float, float] = (0.2, 0.5),
    depot: tuple[float, float] | None = None,
) -> LayoutRequest:
    """Centres uniform in the square, IoTDs Gaussian (sigma spread_m) around a random
    centre each (every centre gets at least one while n_iotds >= n_centers), clipped to
    the square; data uniform in data_mb; depot at the centre unless given."""
    if n_iotds < 1 or n_centers < 1:
        raise ValueError("n_iotds and n_centers must be >= 1")
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0.0, side_m, size=(n_centers, 2))
    first = np.arange(min(n_centers, n_iotds))
    rest = rng.integers(0, n_centers, size=n_iotds - first.size)
    owner = rng.permutation(np.concatenate([first, rest]))
    xy = np.clip(centres[owner] + rng.normal(0.0, spread_m, size=(n_iotds, 2)), 0.0, side_m)
    data = rng.uniform(*data_mb, size=n_iotds)
    dx, dy = depot if depot is not None else (side_m / 2, side_m / 2)
    iotds = [
        Iotd(id=i, x=round(float(x), 3), y=round(float(y), 3), data_mb=round(float(d), 6))
        for i, ((x, y), d) in enumerate(zip(xy, data, strict=True))
    ]
    return LayoutRequest(depot=Point(x=dx, y=dy), iotds=iotds)


def generate_uniform(
    n_iotds: int = 200,
    seed: int = 0,
    side_m: float = 1000.0,
    data_mb: tuple[float, float] = (0.2, 0.5),
    depot: tuple[float, float] | None = None,
    remote: list[tuple[float, float]] | None = None,
) -> LayoutRequest:
    """IoTDs uniform over the square (no clusters: the battery binds before storage), plus
    `remote` sensors at the given points; depot at the centre unless given."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(0.0, side_m, size=(n_iotds, 2))
    data = rng.uniform(*data_mb, size=n_iotds)
    iotds = [
        Iotd(id=i, x=round(float(x), 3), y=round(float(y), 3), data_mb=round(float(d), 6))
        for i, ((x, y), d) in enumerate(zip(xy, data, strict=True))
    ]
    for j, (x, y) in enumerate(remote or []):
        iotds.append(Iotd(id=n_iotds + j, x=x, y=y, data_mb=round(float(np.mean(data_mb)), 6)))
    dx, dy = depot if depot is not None else (side_m / 2, side_m / 2)
    return LayoutRequest(depot=Point(x=dx, y=dy), iotds=iotds)


# the fixed wing of the fleet layouts (their `wing` type)
WING = {
    "battery_wh": 50.0,
    "storage_mb": 60.0,
    "speed_mps": 16.0,
    "altitude_m": 30.0,
    "flight_power_w": 60.0,
    "hover_power_w": 120.0,
    "transmit_power_w": 10.0,
}


def generate_fleet_layout(seed: int, k: int = 100) -> LayoutRequest:
    """The paper's layout (5 k IoTDs, k hover points) flown by a fleet: two quadcopters
    from a depot in the north, three fixed wings (WING) from one in the south-west."""
    body = json.loads(generate_layout(5 * k, k, seed=seed).model_dump_json())
    for key in ("uav", "max_uavs", "depot"):
        body.pop(key, None)
    body.update(
        depots=[{"id": "north", "x": 500.0, "y": 950.0}, {"id": "southwest", "x": 50.0, "y": 50.0}],
        fleet=[
            {"id": "quad", "depot": "north", "count": 2, "uav": {}},
            {"id": "wing", "depot": "southwest", "count": 3, "uav": WING},
        ],
        hover_points={"count": k},
    )
    return parse_layout(body)


def generate_battery_fleet_layout(
    seed: int, k: int = 200, battery_wh: float = 9.4
) -> LayoutRequest:
    """The paper's layout (5 k IoTDs, k hover points) from three depots (south-west,
    south-east, north), each with 12 quadcopters (the default UAV, more than a plan
    needs) on battery_wh packs: the battery binds, not the storage."""
    body = json.loads(generate_layout(5 * k, k, seed=seed).model_dump_json())
    for key in ("uav", "max_uavs", "depot"):
        body.pop(key, None)
    places = {"southwest": (50.0, 50.0), "southeast": (950.0, 50.0), "north": (500.0, 950.0)}
    body.update(
        depots=[{"id": name, "x": x, "y": y} for name, (x, y) in places.items()],
        fleet=[
            {"id": f"quad-{name}", "depot": name, "count": 12, "uav": {"battery_wh": battery_wh}}
            for name in places
        ],
        hover_points={"count": k},
    )
    return parse_layout(body)


def generate_three_type_layout(seed: int, k: int = 300) -> LayoutRequest:
    """The paper's layout (5 k IoTDs, k hover points) flown by three types from three
    depots: quadcopters (the default UAV) from the north, small quadcopters (the default
    on 12 Wh packs) from the south-west, fixed wings (WING) from the south-east; 12 of
    each (more than a plan needs)."""
    body = json.loads(generate_layout(5 * k, k, seed=seed).model_dump_json())
    for key in ("uav", "max_uavs", "depot"):
        body.pop(key, None)
    body.update(
        depots=[
            {"id": "north", "x": 500.0, "y": 950.0},
            {"id": "southwest", "x": 50.0, "y": 50.0},
            {"id": "southeast", "x": 950.0, "y": 50.0},
        ],
        fleet=[
            {"id": "quad", "depot": "north", "count": 12, "uav": {}},
            {"id": "small", "depot": "southwest", "count": 12, "uav": {"battery_wh": 12.0}},
            {"id": "wing", "depot": "southeast", "count": 12, "uav": WING},
        ],
        hover_points={"count": k},
    )
    return parse_layout(body)
