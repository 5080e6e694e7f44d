# SPDX-License-Identifier: MIT
"""The type stubs are generated from the compiled module and match it."""
import ast
import importlib
import pathlib
import subprocess
import sys

import pytest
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


MODULES = ["_core"] + (["_render"] if _core.with_render else [])


@pytest.mark.parametrize("module", MODULES)
def test_installed_stub_matches_a_fresh_generation(tmp_path, module):
    mod = importlib.import_module(f"xcsrr.{module}")
    stub = pathlib.Path(mod.__file__).with_name(f"{module}.pyi")
    assert stub.is_file(), f"the build installs {module}.pyi next to the module"
    assert pathlib.Path(mod.__file__).with_name("py.typed").is_file()
    installed = _names(ast.parse(stub.read_text()))
    out = tmp_path / f"{module}.pyi"
    subprocess.run([sys.executable, "-m", "nanobind.stubgen", "-m", f"xcsrr.{module}", "-o",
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
