# SPDX-License-Identifier: MIT
"""The parts depend on each other only as allowed. C++: every ``#include`` of each
cpp/<part> folder, and the libraries each part's CMakeLists.txt links. Python: the
experiment's import graph has no cycles, the protocol at the bottom, figures and report
reached only through the runner; bench/, studies/, the experiment and the controllers use
public names only."""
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
    "xcsrr_cluster": ("cluster", {"xcsrr_common"},
                      {"xcsrr_core", "xcsrr_sim", "xcsrr_render", "xcsrr_loop", "Eigen3::Eigen",
                       "PkgConfig::ODE", "PkgConfig::OSMESA", "nanobind", "Python"}),
    "xcsrr_core": ("xcsrr", {"xcsrr_common", "xcsrr_cluster"},
                   {"xcsrr_sim", "xcsrr_render", "xcsrr_loop", "PkgConfig::ODE",
                    "PkgConfig::OSMESA", "nanobind", "Python"}),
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


def test_every_part_defines_its_library_in_its_own_folder():
    # Each part's library is made by the part's CMakeLists.txt, so that the table above
    # reads its links; the root one defines no part's library.
    made = {}
    for path in sorted(CPP.glob("*/CMakeLists.txt")):
        for lib in re.findall(r"^\s*add_library\((\w+)", path.read_text(), re.M):
            made[lib] = path.parent.name
    assert made == {lib: folder for lib, (folder, _, _) in LINKS.items()} | {
        "xcsrr_common": "common"}
    root = (ROOT / "CMakeLists.txt").read_text()
    assert not re.findall(r"^\s*add_library\(", root, re.M)


#: Every C++ part has its doctest suite in cpp/<part>/tests/, built with -DXCSRR_TESTS=ON
#: as xcsrr_<library>_tests on the part's own library (and doctest) only.
SUITES = {"common": "xcsrr_common", "xcsrr": "xcsrr_core", "cluster": "xcsrr_cluster",
          "sim": "xcsrr_sim", "loop": "xcsrr_loop", "render": "xcsrr_render"}


def _suite_links(part):
    """The libraries the part's test executable links (from the part's CMake files)."""
    text = "".join(p.read_text() for p in sorted((CPP / part).rglob("CMakeLists.txt")))
    exe = SUITES[part] + "_tests"
    found = re.findall(r"target_link_libraries\(\s*" + exe + r"\b([^)]*)\)", text)
    added = re.findall(r"add_test\(NAME " + exe + r" COMMAND " + exe + r"\)", text)
    return found, added


def test_every_part_has_its_doctest_suite_on_its_own_library():
    have = {p.name for p in CPP.iterdir() if (p / "tests").is_dir()
            and list((p / "tests").glob("test_*.cpp"))}
    assert have == set(SUITES) == set(parts())
    for part in sorted(SUITES):
        found, added = _suite_links(part)
        assert len(found) == 1 and len(added) == 1, part
        linked = set(found[0].split()) - {"PUBLIC", "PRIVATE", "INTERFACE"}
        assert linked == {SUITES[part], "doctest::doctest"}, (part, linked)
    layout = (ROOT / "docs" / "layout.md").read_text()
    assert "Each C++ part has its doctest suite" in layout
    for part in sorted(SUITES):
        assert f"`cpp/{part}/tests/`" in layout, part


def test_common_is_header_only():
    text = (CPP / "common" / "CMakeLists.txt").read_text()
    assert "add_library(xcsrr_common INTERFACE)" in text
    assert not list((CPP / "common").glob("*.cpp"))


def test_wire_constants():
    from xcsrr import _core

    # A scene row: kind, pos[3], rot[9], size[3], rgba[4]; after the observation a step
    # record holds sensor force[3], sensor torque[3], disturbance[3].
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


APP = ROOT / "python" / "xcsrr"


def _private_uses(path):
    """The compiled modules (_core, _render) and controllers' private base a file uses."""
    text = path.read_text()
    return [w for w in ("_core", "_render", "controllers._base") if re.search(
        r"\b" + re.escape(w) + r"\b", text)]


def test_scripts_and_the_application_use_public_names_only():
    # bench/, studies/ and the application (the experiment and the controllers) sit on
    # the library's public names: no compiled module, no controllers' base from outside.
    files = (sorted((ROOT / "bench").glob("*.py")) + sorted((ROOT / "studies").glob("*.py"))
             + sorted((APP / "experiment").glob("*.py")))
    bad = {str(p.relative_to(ROOT)): _private_uses(p) for p in files if _private_uses(p)}
    for path in sorted((APP / "controllers").glob("*.py")):
        # The controllers' own base is theirs; the compiled modules are not.
        used = [w for w in _private_uses(path) if w != "controllers._base"]
        if used:
            bad[str(path.relative_to(ROOT))] = used
    assert not bad, bad


def test_the_public_names_check_sees_a_private_use(tmp_path):
    f = tmp_path / "x.py"
    f.write_text("from .. import _core\nprint(_core.STEP_INFO_SIZE)\n")
    assert _private_uses(f) == ["_core"]
    f.write_text("from xcsrr import sim\nsim.STEP_INFO_SIZE\n")
    assert _private_uses(f) == []


def _long_functions():
    import importlib.util
    spec = importlib.util.spec_from_file_location("long_functions",
                                                  ROOT / "tools" / "long_functions.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


FUNCTION_LIMIT = 80  # lines, definition to closing brace or last statement


def test_every_function_is_at_most_the_limit():
    long = [f"{path}:{line} {name} ({n} lines)"
            for path, name, line, n in _long_functions().functions(ROOT) if n > FUNCTION_LIMIT]
    assert not long, long


def test_the_length_check_sees_a_long_function(tmp_path):
    mod = _long_functions()
    body = "".join(f"  x += {i};\n" for i in range(FUNCTION_LIMIT - 2))
    (tmp_path / "cpp").mkdir()
    # A function of exactly the limit, then one a line over, with a lambda and a comment
    # holding a brace inside it; a macro table before a struct is neither.
    (tmp_path / "cpp" / "a.cpp").write_text(
        "#define T(X) \\\n  X(a, b(1)) \\\n  X(c, d)\nstruct S {\n  int v;\n};\n"
        "namespace n {\nint f(int x) {\n" + body + "}\n"
        "int g(int x) {\n  auto h = [&] { return x; };  // }\n" + body + "}\n}\n")
    (tmp_path / "python").mkdir()
    (tmp_path / "python" / "b.py").write_text(
        "class C:\n    def m(self):\n" + "".join(f"        y = {i}\n" for i in range(80)))
    got = {name: n for _, name, _, n in mod.functions(tmp_path)}
    assert got == {"f": FUNCTION_LIMIT, "g": FUNCTION_LIMIT + 1, "C.m": 81}


# The plants: each declared by its own header (XCSRR_PLANT(Class, Params), read by the
# build), bound by the generic binding that names none of them.
PLANT_MARK = re.compile(r"^XCSRR_PLANT\((\w+), *(\w+)\)$", re.M)


def _declared_plants(folder=CPP / "sim"):
    return {m.groups(): h for h in sorted(folder.glob("*.hpp"))
            for m in PLANT_MARK.finditer(h.read_text())}


def _binding_names_a_plant(text, plants):
    named = [c for pair in plants for c in pair if re.search(rf"\b{c}\b", text)]
    headers = [h.name for h in plants.values() if h.name in text]
    return named + headers


def test_a_new_plant_needs_no_binding_edit():
    plants = _declared_plants()
    assert {c for c, _ in plants} >= {"Torso", "BallScrew", "SpringDamper"}
    for path in sorted((CPP / "bindings").rglob("*.cpp")):
        assert _binding_names_a_plant(path.read_text(), plants) == [], path
    core = pytest.importorskip("xcsrr._core")
    if not getattr(core, "with_sim", False):
        pytest.skip("built without the plants")
    from xcsrr import sim

    assert set(core.PLANTS) == set(plants)
    for name, params in plants:
        assert sim.PLANT_CLASSES[name] == (getattr(sim, name), getattr(sim, params))


def test_the_plant_check_sees_a_binding_that_names_a_plant(tmp_path):
    (tmp_path / "pump.hpp").write_text("struct PumpParams {};\nXCSRR_PLANT(Pump, PumpParams)\n")
    plants = _declared_plants(tmp_path)
    assert list(plants) == [("Pump", "PumpParams")]
    assert _binding_names_a_plant('#include "sim/pump.hpp"\nnb::class_<sim::Pump>', plants) == [
        "Pump", "pump.hpp"]


def _struct_fields(text, struct):
    body = re.search(rf"struct {struct} {{\n(.*?)\n}};", text, re.S).group(1)
    body = re.sub(r"//[^\n]*", "", body)
    body = re.sub(r"\{[^{}]*\}", "", body)  # initialisers
    names = []
    for decl in re.findall(r"^\s*(?:double|int|bool|DisturbanceParams)\s+([^;()]*);", body, re.M):
        names += [d.split("=")[0].strip() for d in decl.split(",")]
    return names


def test_every_plant_parameter_is_in_its_table():
    core = pytest.importorskip("xcsrr._core")
    if not getattr(core, "with_sim", False):
        pytest.skip("built without the plants")
    for (_, params), header in _declared_plants().items():
        fields = _struct_fields(header.read_text(), params)
        assert len(fields) >= 10, (params, fields)
        p = getattr(core, params)()
        for f in fields:  # each readable and writable by name
            setattr(p, f, getattr(p, f))
        shown = {k for k in dir(p) if not k.startswith("_") and k != "check"}
        assert shown == set(fields), params
