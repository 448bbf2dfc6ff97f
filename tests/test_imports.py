"""The package's import graph has no cycle, function-level imports included, and the math modules
import nothing of SUMO (the layering of ``../README.md``'s "The method")."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "sumo_pcbf"
SUMO_MODULES = ("libsumo", "traci", "sumolib")
# The math: arrays in, arrays out, no SUMO.
PURE = ("pcbf", "safety_filter", "estimator", "adaptive", "pairs", "audit", "stops", "synthetic")


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """module -> the package modules (and SUMO modules) it imports anywhere in its file."""
    modules = {_module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        targets: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                found = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - node.level + 1]
                    stem = ".".join([*base, node.module] if node.module else base)
                else:
                    stem = node.module or ""
                found = [stem] + [f"{stem}.{alias.name}" for alias in node.names]
            else:
                continue
            for target in found:
                if target in modules and target != name:
                    targets.add(target)
                elif target.split(".")[0] in SUMO_MODULES:
                    targets.add(target.split(".")[0])
        graph[name] = targets
    return graph


def test_no_import_cycles():
    graph = import_graph()
    # A package imports its own submodules through __init__: not a cycle of meaning.
    edges = {m: {t for t in ts if not m.startswith(t + ".") and t in graph} for m, ts in graph.items()}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for t in sorted(edges[m]):
            if state.get(t) == 1:
                raise AssertionError("import cycle: " + " -> ".join([*stack[stack.index(t) :], t]))
            if t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m)


def test_the_math_imports_no_sumo():
    graph = import_graph()
    for name in PURE:
        module = f"sumo_pcbf.{name}"
        reached, todo = set(), [module]
        while todo:
            m = todo.pop()
            for t in graph.get(m, ()):
                if t not in reached:
                    reached.add(t)
                    todo.append(t)
        sumo = sorted(t for t in reached if t in SUMO_MODULES or t.startswith("sumo_pcbf.sumo"))
        assert not sumo, f"{module} reaches {sumo}"
