"""`uavwpt bench wind --quick` (K=20, one wind, PyVRP 1 s) through the CLI: every table has
its columns and a cell for each, the gaps are the energies' ratio, both plans fit and serve
every routable hover point, and PyVRP's time limit defaults to 60 s for this suite alone."""

from __future__ import annotations

import json

import pytest

from uavwpt.cli import build_parser, main, with_reference_time

HEADERS = [
    "| case | median ms | added ms | first ms | routing ms | stop | routes | Wh | feasible |",
    "| wind | points | threads | wall s (best) | wall s (median) | CPU s (best) | field built s |",
    "| layout | model | wind m/s from deg | routable / K | ours Wh | PyVRP Wh | gap | "
    "flight gap | ours s | stop | routes (PyVRP) | fit |",
    "| layout | model | cases | gap mean | gap max | flight gap mean | flight gap max "
    "| ours s (mean) |",
    "| layout | model | wind m/s from deg | still: over / routes | worst | Wh | "
    "in wind: over / routes | worst | Wh | left out |",
]


def tables(text: str) -> dict[str, list[list[str]]]:
    """Each markdown table of text: its header line -> its rows' cells."""
    out: dict[str, list[list[str]]] = {}
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("|") and i + 1 < len(lines) and lines[i + 1].startswith("|---"):
            rows = []
            for row in lines[i + 2 :]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip("|").split("|")])
            out[line] = rows
    return out


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> tuple[list[dict], str]:
    out = tmp_path_factory.mktemp("bench") / "bench-wind.md"
    argv = ["bench", "wind", "--quick", "--heuristic-time", "1", "--reference-time", "1"]
    assert main([*argv, "--repeats", "1", "-o", str(out)]) == 0
    return json.loads(out.with_suffix(".json").read_text()), out.read_text()


def test_every_table_has_its_columns_and_a_cell_for_each(tiny: tuple[list[dict], str]) -> None:
    assert "Command: `uavwpt bench wind --quick --heuristic-time 1 --reference-time 1" in tiny[1]
    found = tables(tiny[1])
    assert sorted(found) == sorted(HEADERS)
    for header, rows in found.items():
        width = header.count("|") - 1
        assert rows, header
        assert all(len(r) == width for r in rows), header
    assert len(found[HEADERS[0]]) == 6  # two models, three winds
    assert [r[0] for r in found[HEADERS[1]]] == ["constant wind", "field of 100 points"]
    assert [r[2] for r in found[HEADERS[2]]] == ["still", "6 from 90"]
    assert [r[2] for r in found[HEADERS[4]]] == ["6 from 90"]  # still air is not flown again


def test_the_gaps_are_the_energies_and_both_plans_fit(tiny: tuple[list[dict], str]) -> None:
    quality = [r for r in tiny[0] if r["part"] == "quality"]
    assert [r["directed"] for r in quality] == [False, True]
    for r in quality:
        assert r["fit"]
        assert 0 < r["routable"] <= r["hover_points"]
        assert r["gap"] == pytest.approx(r["heuristic_wh"] / r["pyvrp_wh"] - 1, abs=1e-12)
        assert abs(r["flight_gap"]) >= abs(r["gap"]) - 1e-12  # the hover energies dilute it
    speed = {r["case"]: r for r in tiny[0] if r["part"] == "speed"}
    assert speed["constant, still air"]["added_ms"] == 0.0
    field = speed["rotary_wing, field of 100 points"]
    still = speed["rotary_wing, still air"]
    assert field["added_ms"] == pytest.approx(field["median_ms"] - still["median_ms"])


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["bench", "wind"], 60.0),
        (["bench", "wind", "--reference-time", "10"], 10.0),
        (["bench", "routing"], 30.0),
        (["bench", "airspace", "--reference-time", "5"], 5.0),
    ],
)
def test_pyvrp_gets_60_s_in_the_wind_bench_unless_told(argv: list[str], expected: float) -> None:
    assert with_reference_time(build_parser().parse_args(argv)).reference_time == expected


def test_pyvrp_routes_are_kept_by_case_and_solved_again_when_the_problem_changed(
    tmp_path,
) -> None:
    cache = tmp_path / "pyvrp.json"
    out = tmp_path / "bench-wind.md"
    argv = ["bench", "wind", "--quick", "--heuristic-time", "1", "--reference-time", "1"]
    argv += ["--repeats", "1", "--reference-cache", str(cache), "-o", str(out)]

    def quality() -> list[dict]:
        assert main(argv) == 0
        return [r for r in json.loads(out.with_suffix(".json").read_text()) if "gap" in r]

    first = quality()  # solved by this run, then kept by case
    assert [r["reference"] for r in first] == ["run", "run"]
    kept = json.loads(cache.read_text())
    assert sorted(kept) == [
        "paper K=20 | rotary_wing | 0 from 0 | 1 s",
        "paper K=20 | rotary_wing | 6 from 90 | 1 s",
    ]
    again = quality()  # every case from the file: the same routes, so the same energy
    assert [r["reference"] for r in again] == ["cache", "cache"]
    assert [r["pyvrp_wh"] for r in again] == [r["pyvrp_wh"] for r in first]
    assert json.loads(cache.read_text()) == kept
    assert "from `" in out.read_text() and str(cache) in out.read_text()
    key = "paper K=20 | rotary_wing | 6 from 90 | 1 s"
    cache.write_text(json.dumps(kept | {key: {**kept[key], "digest": "another problem"}}))
    changed = quality()  # a case whose problem is not the one kept is solved again
    assert [r["reference"] for r in changed] == ["cache", "run"]
    assert all(r["fit"] for r in changed)
