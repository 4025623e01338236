"""The wind kernels (uavwpt/solvers/wind/_wind_kernels.py) of a given file, loaded in place
of the package's: their compile, their leg matrices, their speed (docs/cold-start.md).

    NUMBA_CACHE_DIR=$(mktemp -d) python docs/scripts/wind_kernels_ab.py compile FILE
    python docs/scripts/wind_kernels_ab.py dump FILE OUT.npz   # then `compare A.npz B.npz`
    python docs/scripts/wind_kernels_ab.py time FILE N REPEATS

Give each file its own NUMBA_CACHE_DIR: numba's cache entries name the module they were
compiled in, and this script names it after the file.
"""

from __future__ import annotations

import importlib.util
import json
import statistics
import sys
import time
from pathlib import Path
from types import ModuleType

import numpy as np

from uavwpt.bench.wind import MATRIX_SD_MPS, field_points
from uavwpt.solvers.wind import (
    ConstantPower,
    ConstantWind,
    RotaryWingPower,
    TablePower,
    WindField,
    leg_matrix,
    wind_legs,
)

CONST = ConstantPower(200.0, 10.0, 180.0)
MODELS = {
    "rotary": RotaryWingPower(),
    "constant": CONST,
    "smooth table": TablePower((0, 5, 10, 15, 20, 25, 30), (168, 140, 120, 125, 150, 200, 280)),
    "dented table": TablePower((0, 5, 10, 15, 20, 25, 30), (168, 140, 120, 125, 126, 200, 280)),
}


def load(path: str) -> ModuleType:
    """The kernels of `path` as the ones `wind_legs` calls."""
    name = "uavwpt.solvers.wind._ab_" + Path(path).stem
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    wind_legs._wind_kernels = mod
    wind_legs.kernel_args.cache_clear()
    return mod


def field(seed: int = 2, n: int = 100) -> WindField:
    """bench wind's field of n points (seed 2: `matrix_rows(..., seed=1)`'s)."""
    spec = field_points(seed, n, -100.0, 1100.0, MATRIX_SD_MPS)
    xy = np.array([[p["x"], p["y"]] for p in spec])
    return WindField(xy, np.array([[p["u_mps"], p["v_mps"]] for p in spec]))


def compile_times(path: str) -> dict:
    load(path)
    pts = np.random.default_rng(1).uniform(0, 1000, (100, 2))
    fld = field()
    out = {}
    t = time.perf_counter()
    wind_legs.kernel_args(RotaryWingPower())  # power_curve, guess_table
    out["kernel_args_s"] = time.perf_counter() - t
    for name, wind, model in (
        ("constant wind, rotary", ConstantWind.blowing_from(6.0, 270.0), RotaryWingPower()),
        ("field, rotary", fld, RotaryWingPower()),
        ("field, constant", fld, CONST),
    ):
        for call in ("first", "second"):
            t = time.perf_counter()
            leg_matrix(pts, wind, model)
            out[f"{name}, {call} s"] = time.perf_counter() - t
    return out


def dump(path: str, out: str) -> None:
    """Leg matrices of 4 random layouts in still air, 2 constant winds and a field, each
    power model."""
    load(path)
    rng = np.random.default_rng(7)
    res = {}
    for lay in range(4):
        pts = rng.uniform(-200, 1200, (60 + 20 * lay, 2))
        winds = {
            "still": ConstantWind(0.0, 0.0),
            "constant": ConstantWind.blowing_from(3.0 + 3 * lay, 40.0 * lay),
            "strong": ConstantWind.blowing_from(12.0, 100.0),
            "field": field(10 + lay, 30 + 30 * lay),
        }
        for wn, w in winds.items():
            for mn, model in MODELS.items():
                m = leg_matrix(pts, w, model)
                res[f"{lay}/{wn}/{mn}"] = np.stack(
                    [m.length_m, m.joules, m.seconds, m.airspeed_mps, m.heading_deg]
                )
    np.savez(out, **res)


def compare(a_path: str, b_path: str) -> dict:
    a, b = np.load(a_path), np.load(b_path)
    worst, equal = 0.0, 0
    for k in a.files:
        x, y = a[k], b[k]
        if np.array_equal(x, y, equal_nan=True):
            equal += 1
            continue
        ok = np.isfinite(x) & np.isfinite(y)
        if not np.array_equal(np.isfinite(x), np.isfinite(y)):
            worst = np.inf
        rel = np.abs(x[ok] - y[ok]) / np.maximum(np.abs(x[ok]), 1e-300)
        worst = max(worst, float(rel.max()))
    return {"cases": len(a.files), "equal": equal, "max_rel_diff": worst}


def run_times(path: str, n: int, repeats: int) -> dict:
    """leg_matrix over n points (bench wind's), rotary wing: [best, median] wall and CPU s."""
    load(path)
    pts = np.random.default_rng(1).uniform(0, 1000, (n, 2))
    out = {}
    for name, wind in (("constant", ConstantWind.blowing_from(6.0, 270.0)), ("field", field())):
        leg_matrix(pts, wind, RotaryWingPower())
        wall, cpu = [], []
        for _ in range(repeats):
            t, c = time.perf_counter(), time.process_time()
            leg_matrix(pts, wind, RotaryWingPower())
            wall.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        out[name] = {
            "wall": [min(wall), statistics.median(wall)],
            "cpu": [min(cpu), statistics.median(cpu)],
        }
    return out


if __name__ == "__main__":
    mode, *args = sys.argv[1:]
    if mode == "compile":
        print(json.dumps(compile_times(args[0])))
    elif mode == "dump":
        dump(args[0], args[1])
    elif mode == "compare":
        print(json.dumps(compare(args[0], args[1])))
    else:
        print(json.dumps(run_times(args[0], int(args[1]), int(args[2]))))
