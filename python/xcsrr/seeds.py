# SPDX-License-Identifier: MIT
"""Every disturbance seed of xcsrr in one place: the bases that keep training,
identification, selection, validation and test sequences apart, and the three disjoint
sets of the experiment.

A plant reset with seed s draws its disturbance sequence from s alone. Training run i
uses ``train_seed(i) = i``; the controllers' identification runs ``IDENT_SEED_BASE +
seed``; and three disjoint sets of held-out sequences, each with one purpose:

- ``SELECTION`` (``selection_seed(i)``): every choice (formulations, parameters,
  defaults, lags, the learning suite's torso row) is made on these, and only these;
- ``VALIDATION`` (``validation_seed(i)``): reported beside the test, never chosen on;
- ``TEST`` (``eval_seed(100 + j)``): the experiment's final test, reported, never
  chosen on.

The selection sequences are those of the former validation base (``VALID_SEED_BASE``):
every choice made before the split was made on them. The validation base is new, and
the test sequences are ``eval_seed(100..129)``: ``eval_seed(0..4)``, the test set
before, were read while the formulation was developed, so they stay out of every set.

Code that chooses (every script of ``studies/``) calls ``selecting()`` at its entry
point: from then on, in that process and its workers, ``validation_seed`` and
``eval_seed`` raise, and so does ``check_reachable`` (which ``experiment.run_task`` calls
on every sequence it runs) for any validation or test sequence;
``tests/test_seed_sets.py`` also scans ``studies/``.
"""

from __future__ import annotations

import os
from typing import Iterable

#: Offset separating evaluation (test) disturbance seeds from training seeds.
TEST_SEED_BASE = 1 << 62
#: The controllers' identification runs (``IDENT_SEED_BASE + controller seed``): below
#: the test seeds and far above the training seeds.
IDENT_SEED_BASE = 1 << 61
#: The selection sequences (``SELECTION_SEED_BASE + i``), between identification and
#: validation seeds.
SELECTION_SEED_BASE = (1 << 61) + (1 << 60)
#: The former name of the selection base (the controllers' own runs: lqr's tuning).
VALID_SEED_BASE = SELECTION_SEED_BASE
#: The validation sequences (``VALIDATION_SEED_BASE + i``), between selection and test.
VALIDATION_SEED_BASE = (1 << 61) + (1 << 60) + (1 << 59)
#: Training-seed offset of selection studies (``train_seed(STUDY_SEED_BASE + i)``), apart
#: from the experiment's training seeds 0, 1, ...
STUDY_SEED_BASE = 100
#: The first test index (``eval_seed(TEST_INDEX0 + j)``): 0..4 were the test set
#: before the split and were read during development.
TEST_INDEX0 = 100

_SELECTING = False
#: The environment variable that carries ``selecting()`` to child processes.
SELECTING_ENV = "XCSRR_SELECTING"


def selecting() -> None:
    """Declares this process a chooser (a study's entry point): from now on the
    validation and test sequences are out of its reach and of its child processes'
    (``validation_seed``, ``eval_seed`` and ``check_reachable`` raise RuntimeError; the
    environment variable ``XCSRR_SELECTING`` carries it to workers). No way back."""
    global _SELECTING
    _SELECTING = True
    os.environ[SELECTING_ENV] = "1"


def is_selecting() -> bool:
    """True once ``selecting()`` was called in this process or a parent of it."""
    return _SELECTING or os.environ.get(SELECTING_ENV) == "1"


def _index(i: int, top: int) -> int:
    if isinstance(i, bool) or not 0 <= int(i) < top:
        raise ValueError("seed index out of range")
    return int(i)


def _guard(what: str) -> None:
    if is_selecting():
        raise RuntimeError(f"{what} sequences are out of reach of code that chooses "
                           "(seeds.selecting() was called): choose on SELECTION")


def train_seed(i: int) -> int:
    """Disturbance seed of training run i (never equal to a held-out seed)."""
    return _index(i, IDENT_SEED_BASE)


def selection_seed(i: int) -> int:
    """Disturbance seed of selection sequence i (every choice is made on these)."""
    return SELECTION_SEED_BASE + _index(i, 1 << 59)


def validation_seed(i: int) -> int:
    """Disturbance seed of validation sequence i (reported, never chosen on)."""
    _guard("validation")
    return VALIDATION_SEED_BASE + _index(i, 1 << 59)


def eval_seed(i: int) -> int:
    """Disturbance seed ``TEST_SEED_BASE + i`` (the test sequences are i >=
    ``TEST_INDEX0``; tests of the package use the small ones)."""
    _guard("test")
    return TEST_SEED_BASE + _index(i, TEST_SEED_BASE)


#: The three disjoint sets of held-out disturbance seeds (absolute seeds).
SELECTION = tuple(SELECTION_SEED_BASE + i for i in range(20))
VALIDATION = tuple(VALIDATION_SEED_BASE + i for i in range(10))
TEST = tuple(TEST_SEED_BASE + TEST_INDEX0 + j for j in range(30))


def set_of(seed: int) -> str:
    """Which purpose a disturbance seed serves: "train", "ident", "selection",
    "validation" or "test" (everything from ``TEST_SEED_BASE`` on)."""
    s = int(seed)
    if s < 0:
        raise ValueError("disturbance seeds are non-negative")
    if s >= TEST_SEED_BASE:
        return "test"
    if s >= VALIDATION_SEED_BASE:
        return "validation"
    if s >= SELECTION_SEED_BASE:
        return "selection"
    if s >= IDENT_SEED_BASE:
        return "ident"
    return "train"


def check_reachable(seeds: Iterable[int]) -> None:
    """Raises RuntimeError if this process chooses (``selecting()``) and a seed is a
    validation or test sequence."""
    if not is_selecting():
        return
    bad = sorted({set_of(s) for s in seeds} & {"validation", "test"})
    if bad:
        _guard(" and ".join(bad))


__all__ = ["TEST_SEED_BASE", "IDENT_SEED_BASE", "SELECTION_SEED_BASE", "VALID_SEED_BASE",
           "VALIDATION_SEED_BASE", "STUDY_SEED_BASE", "TEST_INDEX0", "SELECTION",
           "VALIDATION", "TEST", "SELECTING_ENV", "train_seed", "selection_seed", "validation_seed",
           "eval_seed", "set_of", "check_reachable", "selecting",
           "is_selecting"]
