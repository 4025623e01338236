"""Every function of the package is at most 50 statement lines (a longer one does several
things; split it where its parts have names). A function's length is the number of lines
on which one of its statements starts: a call the formatter spreads over one argument a
line counts once."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "uavwpt"
MAX_LINES = 50
# every package of uavwpt and its modules at the top (cli.py, recount.py, registry.py, ...)
PACKAGES = sorted(p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists())
PARTS = [*PACKAGES, "."]


def statement_lines(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """How many distinct lines a statement of `fn` (its own line included) starts on."""
    return len({n.lineno for n in ast.walk(fn) if isinstance(n, ast.stmt)})


def long_functions(folder: Path, recurse: bool = True) -> list[str]:
    """'path:line name (n lines)' of each function over MAX_LINES in folder (and below)."""
    out = []
    for path in sorted(folder.rglob("*.py") if recurse else folder.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                lines = statement_lines(node)
                if lines > MAX_LINES:
                    out.append(
                        f"{path.relative_to(folder)}:{node.lineno} {node.name} ({lines} lines)"
                    )
    return out


def test_every_part_of_the_package_is_checked():
    expected = {"bench", "outputs", "schema", "service", "solvers", "view"}
    assert expected <= set(PARTS)
    assert (PACKAGE / "cli.py").exists() and (PACKAGE / "recount.py").exists()


@pytest.mark.parametrize("part", PARTS)
def test_no_function_is_over_50_statement_lines(part):
    if part == ".":
        assert not long_functions(PACKAGE, recurse=False)
    else:
        assert not long_functions(PACKAGE / part)


def test_the_check_counts_a_long_function(tmp_path):
    (tmp_path / "long.py").write_text("def f():\n" + "    x = 1\n" * MAX_LINES)
    (tmp_path / "short.py").write_text("def g():\n" + "    x = 1\n" * (MAX_LINES - 1))
    assert long_functions(tmp_path) == [f"long.py:1 f ({MAX_LINES + 1} lines)"]


def test_a_statement_over_several_lines_counts_once(tmp_path):
    call = "    x = f(\n" + "        1,\n" * 20 + "    )\n"
    (tmp_path / "spread.py").write_text("def g():\n" + call * (MAX_LINES - 1))
    assert long_functions(tmp_path) == []
    (tmp_path / "spread.py").write_text("def g():\n" + call * MAX_LINES)
    assert long_functions(tmp_path) == [f"spread.py:1 g ({MAX_LINES + 1} lines)"]


def test_top_level_modules_are_not_checked_twice(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "long.py").write_text("def f():\n" + "    x = 1\n" * MAX_LINES)
    assert long_functions(tmp_path, recurse=False) == []
    assert long_functions(tmp_path) == [f"sub/long.py:1 f ({MAX_LINES + 1} lines)"]
