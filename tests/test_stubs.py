# SPDX-License-Identifier: MIT
"""The type stubs are generated from the compiled module and match it."""
import ast
import pathlib
import subprocess
import sys

from xcsrr import _core


def _names(tree):
    out = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out.add(node.name)
            if isinstance(node, ast.ClassDef):
                out |= {f"{node.name}.{n.name}" for n in node.body
                        if isinstance(n, ast.FunctionDef)}
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out.add(node.target.id)
    return out


def test_installed_stub_matches_a_fresh_generation(tmp_path):
    stub = pathlib.Path(_core.__file__).with_name("_core.pyi")
    assert stub.is_file(), "the build installs _core.pyi next to the module"
    assert pathlib.Path(_core.__file__).with_name("py.typed").is_file()
    installed = _names(ast.parse(stub.read_text()))
    out = tmp_path / "_core.pyi"
    subprocess.run([sys.executable, "-m", "nanobind.stubgen", "-m", "xcsrr._core", "-o",
                    str(out)], check=True, capture_output=True)
    fresh = _names(ast.parse(out.read_text()))
    assert installed == fresh


def test_stub_covers_every_public_binding():
    stub = pathlib.Path(_core.__file__).with_name("_core.pyi")
    names = _names(ast.parse(stub.read_text()))
    public = {n for n in dir(_core) if not n.startswith("_")}
    missing = {n for n in public if n not in names and not isinstance(getattr(_core, n),
                                                                      (bool, int, float, str))}
    assert not missing
    for cls in ("Agent",):
        for meth in ("act", "reward", "predict", "population", "serialize"):
            assert f"{cls}.{meth}" in names
