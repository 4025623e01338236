"""The layers point one way: the schema (the API's models) knows nothing of the planning
core or anything above it; the planning core nothing of the outputs (GeoJSON, missions),
the benchmarks, the view, the service or the CLI; the outputs nothing above them; the
view (the plan's page) nothing of the service, the CLI or the benchmarks; the service
nothing of the benchmarks. The request and plan models' old homes in the core are gone, and
so are the plots' (they are outputs)."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "uavwpt"
FORBIDDEN = {
    "schema": (
        "uavwpt.solvers",
        "uavwpt.bench",
        "uavwpt.service",
        "uavwpt.cli",
        "uavwpt.view",
        "uavwpt.outputs",
    ),
    "solvers": ("uavwpt.bench", "uavwpt.service", "uavwpt.cli", "uavwpt.view", "uavwpt.outputs"),
    "outputs": ("uavwpt.bench", "uavwpt.service", "uavwpt.cli", "uavwpt.view"),
    "view": ("uavwpt.bench", "uavwpt.service", "uavwpt.cli"),
    "service": ("uavwpt.bench",),
}


def imported_modules(source: str, package: str) -> list[str]:
    """Absolute names of every module a file of `package` imports (relative resolved)."""
    names = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")
            if node.level:
                base = base[: len(base) - node.level + 1]
                mod = ".".join([*base, node.module] if node.module else base)
            else:
                mod = node.module or ""
            names.append(mod)
            names += [f"{mod}.{a.name}" for a in node.names]
    return names


def wrong_way(layer: str) -> list[str]:
    bad = []
    for path in sorted((PACKAGE / layer).rglob("*.py")):
        package = ".".join(path.relative_to(PACKAGE.parent).parts[:-1])
        for name in imported_modules(path.read_text(), package):
            if name.startswith(FORBIDDEN[layer]):
                bad.append(f"{path.relative_to(PACKAGE.parent)} imports {name}")
    return bad


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_no_wrong_way_imports(layer):
    assert not wrong_way(layer)


def test_the_check_resolves_relative_imports():
    names = imported_modules(
        "from ...bench.routing import pyvrp_routes\nimport uavwpt.cli\n"
        "from ..routing import problem\n",
        "uavwpt.solvers.agentic",
    )
    assert "uavwpt.bench.routing" in names
    assert "uavwpt.cli" in names
    assert "uavwpt.solvers.routing.problem" in names


# the models moved to uavwpt.schema, the plots to uavwpt.outputs; solvers.layout keeps only
# the core's Layout
GONE = (
    "uavwpt.solvers.plan",
    "uavwpt.solvers.params",
    "uavwpt.solvers.reasons",
    *(
        f"uavwpt.solvers.geo.{m}"
        for m in ("geojson", "mission", "qgc_plan", "zones", "antimeridian", "lonlat")
    ),
    # no file name twice: these were plan.py, jobs.py, fleet.py and fast.py again
    "uavwpt.service.routes.plan",
    "uavwpt.service.jobs",
    "uavwpt.bench.fleet",
    "uavwpt.bench.fast",
    "uavwpt.service.errors",
    "uavwpt.solvers.airspace.zones",
    "uavwpt.service.routes.geojson",
    "uavwpt.solvers.plot",
    "uavwpt.solvers.schedule_plot",
)
LAYOUT_OWN = {"Layout", "FleetMember", "PlanOptions", "MAX_GEO_RADIUS_M", "FAR_ZONE_M"}


def test_the_old_paths_of_the_models_are_gone():
    import importlib.util

    assert all(importlib.util.find_spec(name) is None for name in GONE)
    bad = []
    for top in (PACKAGE, PACKAGE.parent / "tests", PACKAGE.parent / "docs"):
        for path in sorted(top.rglob("*.py")):
            package = ".".join(path.relative_to(PACKAGE.parent).parts[:-1])
            for name in imported_modules(path.read_text(), package):
                mod, _, attr = name.rpartition(".")
                if any(name == g or name.startswith(g + ".") for g in GONE) or (
                    mod == "uavwpt.solvers.layout" and attr not in LAYOUT_OWN
                ):
                    bad.append(f"{path.relative_to(PACKAGE.parent)} imports {name}")
    assert not bad


def _imports_of(path: Path) -> list[str]:
    package = ".".join(path.relative_to(PACKAGE.parent).parts[:-1])
    return imported_modules(path.read_text(), package)


def test_the_recount_imports_nothing_of_the_package():
    """uavwpt/recount.py checks plans independently: no code shared with what it checks."""
    assert not [n for n in _imports_of(PACKAGE / "recount.py") if n.startswith("uavwpt")]


def test_no_bench_imports_another_benchs_private_helpers():
    bad = []
    for path in sorted((PACKAGE / "bench").glob("*.py")):
        for name in _imports_of(path):
            mod, _, last = name.rpartition(".")
            if mod.startswith("uavwpt.bench.") and last.startswith("_"):
                bad.append(f"{path.name} imports {name}")
    assert not bad


def test_the_tests_import_no_bench():
    """What tests share with the benches lives outside bench/ (the recount, the layout
    generators, the stages before routing, /proc's processes)."""
    tests = Path(__file__).resolve().parent
    bad = [
        str(p.relative_to(tests))
        for p in sorted(tests.rglob("*.py"))
        if any(n.startswith("uavwpt.bench") for n in _imports_of(p))
    ]
    assert not bad


KERNELS = (
    "uavwpt.solvers.routing._kernels",
    "uavwpt.solvers.routing._moves",
    "uavwpt.solvers.routing._ils",
)


def test_the_routing_kernels_are_imported_only_inside_routing():
    """Other packages use solvers.routing's public face; the kernels' own tests (in
    tests/solvers/routing/) are the exception."""
    root = PACKAGE.parent
    routing = PACKAGE / "solvers" / "routing"
    bad = []
    for path in sorted([*PACKAGE.rglob("*.py"), *(root / "tests").rglob("*.py")]):
        if routing in path.parents or (root / "tests" / "solvers" / "routing") in path.parents:
            continue
        bad += [
            f"{path.relative_to(root)} imports {n}"
            for n in _imports_of(path)
            if n.startswith(KERNELS)
        ]
    assert not bad


def test_the_routing_package_names_its_public_face():
    import uavwpt.solvers.routing as routing
    from uavwpt.solvers.routing.problem import RoutingProblem

    assert routing.RoutingProblem is RoutingProblem
    assert "solve_heuristic" in routing.__all__
    assert not [n for n in routing.__all__ if n.startswith("_")]
    with pytest.raises(AttributeError):
        routing.no_such_name  # noqa: B018


def test_the_outputs_read_only_the_plan_and_the_frame():
    """GeoJSON and missions sit above the plan: of the planning core they read only the
    local frame (the plan's lat/lon and its zones' metres)."""
    bad = []
    for path in sorted((PACKAGE / "outputs").rglob("*.py")):
        package = ".".join(path.relative_to(PACKAGE.parent).parts[:-1])
        for name in imported_modules(path.read_text(), package):
            if name.startswith("uavwpt.solvers") and not name.startswith(
                "uavwpt.solvers.geo.frame"
            ):
                bad.append(f"{path.relative_to(PACKAGE.parent)} imports {name}")
    assert not bad


def test_no_module_name_twice():
    """A module's file name says one thing: no two modules of the package share one
    (`__init__.py` aside)."""
    seen: dict[str, list[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        if path.name != "__init__.py":
            seen.setdefault(path.name, []).append(str(path.relative_to(PACKAGE)))
    assert {name: where for name, where in seen.items() if len(where) > 1} == {}


CHECKS = ("uavwpt/schema/", "uavwpt/solvers/prepare.py", "uavwpt/solvers/checks.py")


def invalid_input_raised(source: str) -> list[int]:
    """The lines that raise InvalidInput (`raise InvalidInput(...)`, `.one(...)`, the bare
    class) or define a class derived from it."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Raise) and node.exc is not None:
            exc = node.exc.func if isinstance(node.exc, ast.Call) else node.exc
            if isinstance(exc, ast.Attribute):
                exc = exc.value
            if isinstance(exc, ast.Name) and exc.id == "InvalidInput":
                lines.append(node.lineno)
        elif isinstance(node, ast.ClassDef) and any(
            isinstance(b, ast.Name) and b.id == "InvalidInput" for b in node.bases
        ):
            lines.append(node.lineno)
    return sorted(lines)


def test_invalid_input_is_raised_only_where_the_request_is_checked():
    """The request is checked once: by its schema (on parsing) and by `prepare` with its
    checks; the core, the outputs and the service raise errors of their own."""
    root = PACKAGE.parent
    bad = [
        f"{path.relative_to(root)}:{line}"
        for path in sorted(PACKAGE.rglob("*.py"))
        if not str(path.relative_to(root)).startswith(CHECKS)
        for line in invalid_input_raised(path.read_text())
    ]
    assert not bad


def test_the_raise_check_finds_each_form():
    source = (
        "raise InvalidInput([], 'x')\nraise InvalidInput.one('a', 'b')\n"
        "raise InvalidInput\nclass Mine(InvalidInput): pass\nraise ValueError('c')\n"
    )
    assert invalid_input_raised(source) == [1, 2, 3, 4]


def test_the_layout_and_the_plan_being_flown_import_no_request_models():
    """The core's Layout and the re-plan's previous plan are values of their own, built
    from the request by prepare: they import none of the request's or the plan's models."""
    models = ("uavwpt.schema.request", "uavwpt.schema.plan", "uavwpt.schema.replan")
    bad = [
        f"{path} imports {name}"
        for path in ("solvers/layout.py", "solvers/replanning/previous.py")
        for name in _imports_of(PACKAGE / path)
        if name.startswith(models)
    ]
    assert not bad
    assert "uavwpt.schema.request.LayoutRequest" in _imports_of(PACKAGE / "solvers/prepare.py")
