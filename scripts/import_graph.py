#!/usr/bin/env python
"""Check that the import graph of visor_mj is acyclic, and print it.

Reads every module of ``src/visor_mj`` with :mod:`ast` (nothing is imported) and collects the
package modules each one imports: at module level (``--top``) or anywhere, function-level imports
included (the default). A cycle is printed and makes the exit status 1.

    python scripts/import_graph.py            # all imports
    python scripts/import_graph.py --top      # module-level imports only
    python scripts/import_graph.py --print    # and the graph, one module a line
"""
from __future__ import annotations

import argparse
import ast
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = "visor_mj"


def modules(src: Path = SRC) -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package."""
    out = {}
    for p in sorted((src / PKG).rglob("*.py")):
        parts = list(p.relative_to(src).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = p
    return out


def _resolve(name: str, is_pkg: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = name.split(".") if is_pkg else name.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(name: str, path: Path, mods: dict[str, Path], top_only: bool) -> set[str]:
    """The package modules that module ``name`` imports."""
    tree = ast.parse(path.read_text(), str(path))
    nodes = tree.body if top_only else list(ast.walk(tree))
    found = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            mod = _resolve(name, path.name == "__init__.py", node)
            targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in mods else mod for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in mods:          # a name inside a module: the module
                t = t.rpartition(".")[0]
            if t and t != name and t.startswith(PKG):
                found.add(t)
    return found


def _parents(name: str) -> set[str]:
    """Importing a.b.c runs a/__init__ and a/b/__init__ first: a module depends on its packages."""
    parts = name.split(".")
    return {".".join(parts[:i]) for i in range(1, len(parts))}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """A cycle of the graph as a list of modules (first = last), or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state:
                c = visit(m)
                if c:
                    return c
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            c = visit(n)
            if c:
                return c
    return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--top", action="store_true", help="module-level imports only")
    ap.add_argument("--print", action="store_true", help="print the graph")
    args = ap.parse_args(argv)
    mods = modules()
    # a package's __init__ re-exporting its submodules is not a dependency of the submodules on it
    graph = {n: imports(n, p, mods, args.top) - {m for m in mods if m.startswith(n + ".")}
             for n, p in mods.items()}
    if args.print:
        for n in sorted(graph):
            print(f"{n}: {', '.join(sorted(graph[n]))}")
    cycle = find_cycle(graph)
    if cycle:
        print("import cycle: " + " -> ".join(cycle), file=sys.stderr)
        return 1
    print(f"{len(graph)} modules, {sum(map(len, graph.values()))} imports, no cycle "
          f"({'module-level' if args.top else 'all'} imports)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
