# SPDX-License-Identifier: MIT
"""tools/mutate.py's hand-picked mutations still apply: each one's text occurs exactly once
in its file (a mutation whose text went stale would test nothing)."""
import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_every_mutation_finds_its_text_once():
    spec = importlib.util.spec_from_file_location("mutate", ROOT / "tools" / "mutate.py")
    mutate = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mutate)
    assert len(mutate.MUTATIONS) >= 60
    stale = [(name, path, (ROOT / path).read_text().count(old))
             for name, path, old, new in mutate.MUTATIONS
             if (ROOT / path).read_text().count(old) != 1 or old == new]
    assert not stale, stale
