"""The first plans on an empty kernel cache, from the command line as a new user runs them."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from uavwpt.solvers.generate import generate_layout

TIME_LIMIT_S = 5.0  # a cold compile (minutes) would overrun it many times


@dataclass
class ColdStart:
    stderr: list[str]  # of the first run, then the second
    plans: list[dict]
    seconds: list[float]


def plan_twice_from_cold(tmp: Path) -> ColdStart:
    """`uavwpt plan` on the paper's K=100 layout, twice, with the environment's (empty)
    NUMBA_CACHE_DIR."""
    layout = tmp / "layout.json"
    body = json.loads(generate_layout(500, 100, seed=1).model_dump_json())
    body["hover_points"] = {"count": 100}
    layout.write_text(json.dumps(body))
    out = ColdStart([], [], [])
    for i in range(2):
        t = time.perf_counter()
        run = subprocess.run(
            [
                sys.executable,
                "-m",
                "uavwpt.cli",
                "plan",
                str(layout),
                "--time-limit",
                str(TIME_LIMIT_S),
                "-o",
                str(tmp / f"{i}.json"),
            ],
            capture_output=True,
            text=True,
            env=dict(os.environ),
            timeout=1200,
        )
        out.seconds.append(time.perf_counter() - t)
        assert run.returncode == 0, run.stderr
        out.stderr.append(run.stderr)
        out.plans.append(json.loads((tmp / f"{i}.json").read_text()))
    return out
