"""Energy conversions go through uavwpt.units: the same floats as the arithmetic they
replace, and no `3600` left elsewhere in the package but the known time spans."""

import ast
import math
from pathlib import Path

import pytest

from uavwpt.schema.params import J_PER_WH as SCHEMA_J_PER_WH
from uavwpt.schema.params import UavParams
from uavwpt.units import J_PER_WH, j_to_wh, mah_to_j, mah_to_wh, wh_to_j

PACKAGE = Path(__file__).resolve().parents[1] / "uavwpt"
# where a 3600 may stand, and how many times: the units themselves, the recount's own
# constant (it shares no code with the planner) and spans of time in seconds
ALLOWED_3600 = {
    "units.py": 1,
    "recount.py": 1,
    "schema/request.py": 1,  # time_limit_s at most an hour
    "service/settings.py": 1,  # result_ttl_s: a day
    "service/jobs_redis.py": 1,  # the index keeps an hour past the results' ttl
    "service/tasks.py": 1,  # an attempt counter lives a week
    "solvers/warmup.py": 1,  # the warm-up plans' deadline: an hour
}


def threes_600(folder: Path) -> dict[str, int]:
    """'path': how many numeric literals equal to 3600 (3600, 3600.0, 3.6e3) each file has."""
    found: dict[str, int] = {}
    for path in sorted(folder.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.Constant)
                and type(node.value) in (int, float)
                and node.value == 3600
            ):
                name = path.relative_to(folder).as_posix()
                found[name] = found.get(name, 0) + 1
    return found


def test_no_energy_conversion_outside_the_units_module():
    assert threes_600(PACKAGE) == ALLOWED_3600


def test_the_check_finds_every_spelling(tmp_path: Path):
    (tmp_path / "a.py").write_text("def f(wh):\n    return wh * 3600, wh / 3600.0, 3.6e3\n")
    (tmp_path / "b.py").write_text("x = '3600'\ny = 360\nz = True\n")
    assert threes_600(tmp_path) == {"a.py": 3}


@pytest.mark.parametrize("x", [0.0, 1.0, 28.305, 2.550 * 11.1, 1e-9, 123456.789, 1 / 3])
def test_the_conversions_are_the_same_floats(x: float):
    assert wh_to_j(x) == x * 3600.0
    assert j_to_wh(x) == x / 3600.0  # a division, not a product with 1/3600


def test_a_pack_in_mah():
    assert mah_to_wh(2550, 11.1) == 2.550 * 11.1
    assert mah_to_wh(2550, 3.7) == 2.550 * 3.7
    assert mah_to_j(2550, 11.1) == 2.550 * 11.1 * 3600.0
    assert math.isclose(j_to_wh(mah_to_j(5000, 22.2)), 111.0)


def test_the_schema_reads_the_same_units():
    assert SCHEMA_J_PER_WH is J_PER_WH
    uav = UavParams()
    assert uav.battery_wh == 2.550 * 11.1
    assert uav.battery_j == uav.battery_wh * 3600.0
