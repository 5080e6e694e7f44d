# SPDX-License-Identifier: MIT
"""The experiment's import graph: no cycles, the protocol at the bottom, figures and
report reached only through the runner; bench/ and studies/ use public names only."""
import ast
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]
PKG = ROOT / "python" / "xcsrr" / "experiment"


def _imports(path):
    # Sibling modules of the experiment package a module imports (anywhere in it).
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                out.add(node.module.split(".")[0])
            else:
                out.update(a.name for a in node.names)
    return out


def _graph():
    return {p.stem: _imports(p) for p in PKG.glob("*.py") if p.stem != "__init__"}


def test_experiment_imports_have_no_cycles():
    graph = _graph()
    done, active = set(), []

    def visit(n):
        assert n not in active, f"import cycle: {' -> '.join(active + [n])}"
        if n in done:
            return
        active.append(n)
        for m in graph.get(n, ()):
            visit(m)
        active.pop()
        done.add(n)

    for n in graph:
        visit(n)


def test_protocol_is_the_bottom_and_only_the_runner_draws():
    graph = _graph()
    assert graph["protocol"] == set()
    for name in ("figures", "report"):
        assert {n for n, deps in graph.items() if name in deps} == {"runner"}
    assert graph["figures"] <= {"protocol"} and graph["report"] <= {"protocol"}


# Still reaching into _core: bench_cluster.py times a core-only repeat loop,
# bench_render.py builds its plants from _core.
NOT_CONVERTED = ("bench_cluster.py", "bench_render.py")


def test_scripts_use_public_names_only():
    for path in sorted((ROOT / "bench").glob("*.py")) + sorted((ROOT / "studies").glob("*.py")):
        if path.name in NOT_CONVERTED:
            continue
        text = path.read_text()
        assert "_core" not in text and "controllers._base" not in text, path.name
