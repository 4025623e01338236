"""Every function of the planning core, the service, the schema and the outputs is at most
60 lines (a longer one does several things; split it where its parts have
names)."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "uavwpt"
MAX_LINES = 60


def long_functions(folder: Path) -> list[str]:
    """'path:line name (n lines)' of each function over MAX_LINES below folder."""
    out = []
    for path in sorted(folder.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                lines = node.end_lineno - node.lineno + 1
                if lines > MAX_LINES:
                    out.append(
                        f"{path.relative_to(folder)}:{node.lineno} {node.name} ({lines} lines)"
                    )
    return out


@pytest.mark.parametrize("folder", ["solvers", "service", "schema", "outputs"])
def test_no_function_is_over_60_lines(folder):
    assert not long_functions(PACKAGE / folder)


def test_the_check_counts_a_long_function(tmp_path):
    (tmp_path / "long.py").write_text("def f():\n" + "    x = 1\n" * MAX_LINES)
    (tmp_path / "short.py").write_text("def g():\n" + "    x = 1\n" * (MAX_LINES - 1))
    assert long_functions(tmp_path) == [f"long.py:1 f ({MAX_LINES + 1} lines)"]
