"""No import circle among the package's modules. The graph has an edge from a module to
every module of the package it imports anywhere in its source: at the top, inside
functions and under TYPE_CHECKING (an import that runs late still ties the two modules
together, and one for types only still makes each need the other to be read); relative
imports resolved, `from package import name` an edge to the submodule `name` where
there is one, else to the package. Importing a submodule loads its parent packages too:
those implicit edges are not in the graph (a package's __init__ may import its own
modules)."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import uavwpt

# import edges (importer, imported) of circles not yet taken apart, left out of the graph
# until they are gone: each must still be in the source (an edge no longer there fails
# the test below, so that it leaves this list). None today.
KNOWN: list[tuple[str, str]] = []


def module_names(root: Path, package: str) -> dict[str, Path]:
    """Every module under root (the directory of `package`) by its dotted name; a
    package by its own name (its __init__)."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = [package, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def imports_of(name: str, path: Path, modules: dict[str, Path]) -> Iterator[str]:
    """The package's modules that module `name` (at path) imports anywhere."""
    here = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name in modules:
                    yield alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = here.split(".")
                base = ".".join(parts[: len(parts) - (node.level - 1)])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                if sub in modules:
                    yield sub
                elif base in modules:
                    yield base


def import_graph(root: Path, package: str) -> dict[str, set[str]]:
    modules = module_names(root, package)
    return {
        name: {m for m in imports_of(name, path, modules) if m != name}
        for name, path in modules.items()
    }


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The graph's strongly connected components of more than one module (Tarjan's),
    each sorted: every module in one imports every other, through the others."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def package_graph() -> dict[str, set[str]]:
    return import_graph(Path(uavwpt.__file__).parent, "uavwpt")


def test_the_package_has_no_import_circle():
    graph = package_graph()
    for importer, imported in KNOWN:
        graph[importer].discard(imported)
    found = circles(graph)
    assert found == [], "import circles (each a set of modules importing each other):\n" + (
        "\n".join(" <-> ".join(c) for c in found)
    )


def test_every_known_circle_edge_is_still_there():
    graph = package_graph()
    gone = [(a, b) for a, b in KNOWN if b not in graph.get(a, set())]
    assert gone == [], f"no longer imported: take them off KNOWN: {gone}"


def write(root: Path, files: dict[str, str]) -> None:
    for rel, text in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)


def test_a_circle_in_a_package_is_found(tmp_path):
    """A circle through a relative import inside a function, one under TYPE_CHECKING
    and one through a package's __init__; a package's __init__ importing its own module
    and a module importing a sibling are no circle."""
    write(
        tmp_path / "pkg",
        {
            "__init__.py": "from .a import f\n",
            "a.py": "def f():\n    from .sub import g\n    return g\n",
            "sub/__init__.py": "from .b import g\n",
            "sub/b.py": "from ..c import h\n\ndef g():\n    return h\n",
            "c.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
            "    from pkg import a\nh = 1\n",
            "d.py": "import pkg.c\nfrom pkg.sub import b\n",
        },
    )
    graph = import_graph(tmp_path / "pkg", "pkg")
    assert graph["pkg"] == {"pkg.a"}
    assert graph["pkg.a"] == {"pkg.sub"}
    assert graph["pkg.sub"] == {"pkg.sub.b"}
    assert graph["pkg.sub.b"] == {"pkg.c"}
    assert graph["pkg.c"] == {"pkg.a"}
    assert graph["pkg.d"] == {"pkg.c", "pkg.sub.b"}
    assert circles(graph) == [["pkg.a", "pkg.c", "pkg.sub", "pkg.sub.b"]]
    graph["pkg.c"].discard("pkg.a")
    assert circles(graph) == []
