"""A quality job with method slm takes its model from UAVWPT_MODELS_DIR, also when uavwpt is
installed as a plain (non-editable) package and run from another directory."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

JOB = """
import json, sys, uavwpt
from uavwpt.service.tasks import plan_job
assert uavwpt.__file__.startswith(sys.argv[1]), uavwpt.__file__
body = json.loads(sys.argv[2])
print(plan_job(body, 1.0, "quality", "test"))
"""


def _has_setuptools_68() -> bool:
    """Build in this venv when its setuptools can (fast, offline); else pip isolates."""
    try:
        import setuptools
    except ImportError:
        return False
    return int(setuptools.__version__.split(".")[0]) >= 68


def test_quality_slm_job_reads_models_dir(tmp_path):
    site = tmp_path / "site"
    offline = ["--no-build-isolation"] if _has_setuptools_68() else []
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            *offline,
            "--target",
            str(site),
            str(REPO),
        ],
        check=True,
        cwd=tmp_path,
    )
    models = tmp_path / "elsewhere" / "models"
    shutil.copytree(REPO / "models", models)
    body = {
        "iotds": [
            {"id": i, "x": 100.0 + 40 * i, "y": 300.0 + (i % 3) * 50, "data_mb": 0.3}
            for i in range(12)
        ],
        "hover_points": {"count": 6},
        "method": "slm",
        "seed": 0,
    }
    # the installed copy's kernels are new files to numba's cache (keyed by their path): run
    # them as Python on this tiny layout instead of compiling them all again (~45 s)
    env = {
        **os.environ,
        "PYTHONPATH": str(site),
        "UAVWPT_MODELS_DIR": str(models),
        "NUMBA_DISABLE_JIT": "1",
    }
    run = subprocess.run(
        [sys.executable, "-c", JOB, str(site), json.dumps(body)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    plan = json.loads(run.stdout.strip().splitlines()[-1])
    assert plan["summary"]["solver"]["method"] == "slm"
    assert plan["summary"]["solver"]["model"]
    assert plan["summary"]["feasible"]
