# SPDX-License-Identifier: MIT
"""The parts depend on each other only as allowed. C++: every ``#include`` of each
cpp/<part> folder, and the libraries each part's CMakeLists.txt links. Python: the
experiment's import graph has no cycles, the protocol at the bottom, figures and report
reached only through the runner; bench/ and studies/ use public names only."""
import ast
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
CPP = ROOT / "cpp"

# Parts of ours each part may include (itself always). The learner and the clustering
# never see the plants, the renderer, the loop, the bindings or Python; the plants and
# the renderer see only the common headers; common sees nothing of ours.
ALLOWED = {
    "common": set(),
    "xcsrr": {"common", "cluster"},
    "cluster": {"common"},
    "sim": {"common"},
    "render": {"common"},
    "loop": {"common", "xcsrr", "cluster", "sim"},
}
# Outside libraries only some parts may include: Python and nanobind in the bindings
# only, ODE in the plants only, OSMesa / OpenGL in the renderer only.
EXTERNAL = {
    "nanobind/": set(),
    "Python.h": set(),
    "pybind11/": set(),
    "ode/": {"sim"},
    "GL/": {"render"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
SOURCES = ("*.hpp", "*.cpp", "*.h", "*.cc")


def includes(part):
    for pattern in SOURCES:
        for path in sorted((CPP / part).rglob(pattern)):
            for quote, name in INCLUDE.findall(path.read_text()):
                yield path, quote, name


def part_of(path, name):
    """Our part a quoted include names (resolved next to the file first), else None."""
    for base in (path.parent, CPP):
        target = (base / name).resolve()
        if target.is_file() and CPP.resolve() in target.parents:
            return target.relative_to(CPP.resolve()).parts[0]
    return None


def parts():
    return sorted(p.name for p in CPP.iterdir() if p.is_dir() and p.name in ALLOWED)


@pytest.mark.parametrize("part", parts())
def test_includes_follow_the_dependency_rules(part):
    bad = []
    for path, quote, name in includes(part):
        rel = path.relative_to(ROOT)
        for prefix, allowed in EXTERNAL.items():
            if name.startswith(prefix) and part not in allowed:
                bad.append(f"{rel}: {name}")
        if quote == '"':
            other = part_of(path, name)
            if other is None:
                bad.append(f"{rel}: {name} (not a file of cpp/)")
            elif other != part and other not in ALLOWED[part]:
                bad.append(f"{rel}: {name} ({part} -> {other})")
    assert not bad, "forbidden includes:\n" + "\n".join(bad)


def test_every_part_is_known():
    known = set(ALLOWED) | {"bindings"}
    assert {p.name for p in CPP.iterdir() if p.is_dir()} <= known


def test_the_checker_sees_a_forbidden_include():
    # part_of resolves quoted includes as the compiler does (cpp/ on the include path).
    plant = CPP / "sim" / "plant.cpp"
    assert part_of(plant, "xcsrr/agent.hpp") == "xcsrr"
    assert part_of(plant, "render/render.hpp") == "render"
    assert part_of(plant, "plant.hpp") == "sim"
    assert part_of(plant, "missing/none.hpp") is None


LINKS = {
    # library: (folder, links it must have, links it must not have)
    "xcsrr_sim": ("sim", {"xcsrr_common", "PkgConfig::ODE"},
                  {"xcsrr_core", "xcsrr_render", "xcsrr_loop", "PkgConfig::OSMESA"}),
    "xcsrr_render": ("render", {"xcsrr_common", "PkgConfig::OSMESA"},
                     {"xcsrr_core", "xcsrr_sim", "xcsrr_loop", "PkgConfig::ODE"}),
    "xcsrr_loop": ("loop", {"xcsrr_core", "xcsrr_sim"},
                   {"xcsrr_render", "PkgConfig::OSMESA", "nanobind", "Python"}),
}


@pytest.mark.parametrize("lib", sorted(LINKS))
def test_libraries_link_only_what_they_may(lib):
    folder, need, never = LINKS[lib]
    text = (CPP / folder / "CMakeLists.txt").read_text()
    linked = set()
    for args in re.findall(r"target_link_libraries\(\s*" + lib + r"\b([^)]*)\)", text):
        linked |= set(args.split()) - {"PUBLIC", "PRIVATE", "INTERFACE"}
    assert need <= linked
    assert not any(n in item for item in linked for n in never)


def test_common_is_header_only():
    text = (CPP / "common" / "CMakeLists.txt").read_text()
    assert "add_library(xcsrr_common INTERFACE)" in text
    assert not list((CPP / "common").glob("*.cpp"))


def test_wire_constants():
    from xcsrr import _core

    # A scene row: kind, pos[3], rot[9], size[3], rgba[4]; after the observation a step
    # record holds hip force[3], hip torque[3], disturbance[3].
    assert _core.SCENE_COLUMNS == 1 + 3 + 9 + 3 + 4
    if _core.with_sim:
        assert _core.STEP_INFO_SIZE == 3 + 3 + 3
        assert _core.Torso().scene_array().shape[1] == _core.SCENE_COLUMNS


# ---- Python ---------------------------------------------------------------------------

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


def test_scripts_use_public_names_only():
    for path in sorted((ROOT / "bench").glob("*.py")) + sorted((ROOT / "studies").glob("*.py")):
        text = path.read_text()
        assert "_core" not in text and "controllers._base" not in text, path.name
