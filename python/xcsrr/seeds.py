# SPDX-License-Identifier: MIT
"""Every disturbance seed of xcsrr in one place: the bases that keep training, test,
identification and validation sequences apart, and the experiment's fixed indices.

A plant reset with seed s draws its disturbance sequence from s alone. Training run i
uses ``train_seed(i) = i``, test sequence j uses ``eval_seed(j) = 2^62 + j``; the
controllers' own runs (system identification, validation of their options) use the
bases in between, so no two purposes ever share a sequence.
"""

from __future__ import annotations

#: Offset separating evaluation (test) disturbance seeds from training seeds.
TEST_SEED_BASE = 1 << 62
#: The controllers' identification runs (``IDENT_SEED_BASE + controller seed``): below
#: the test seeds and far above the training seeds.
IDENT_SEED_BASE = 1 << 61
#: The controllers' validation runs (``VALID_SEED_BASE + i``), between identification
#: and test seeds.
VALID_SEED_BASE = (1 << 61) + (1 << 60)
#: Training-seed offset of validation studies (``train_seed(STUDY_SEED_BASE + i)``), apart
#: from the experiment's training seeds 0, 1, ...
STUDY_SEED_BASE = 100

#: The experiment's held-out test sequences (indices for ``eval_seed``).
TEST_SEEDS = (0, 1, 2, 3, 4)
#: The experiment's validation sequences (indices for ``valid_seed``): disjoint from the
#: training and test sequences; the controllers' own choices (lqr's tuning, the command
#: path sweeps of docs/controllers.md) were made on sequences of this base.
VALID_SEEDS = tuple(range(10))


def train_seed(i: int) -> int:
    """Disturbance seed of training run i (never equal to a test seed)."""
    if not 0 <= int(i) < TEST_SEED_BASE:
        raise ValueError("seed index out of range")
    return int(i)


def eval_seed(i: int) -> int:
    """Disturbance seed of test sequence i (never equal to a training seed)."""
    if not 0 <= int(i) < TEST_SEED_BASE:
        raise ValueError("seed index out of range")
    return TEST_SEED_BASE + int(i)


def valid_seed(i: int) -> int:
    """Disturbance seed of validation sequence i (neither training nor test)."""
    if not 0 <= int(i) < (1 << 60):
        raise ValueError("seed index out of range")
    return VALID_SEED_BASE + int(i)


__all__ = ["TEST_SEED_BASE", "IDENT_SEED_BASE", "VALID_SEED_BASE", "STUDY_SEED_BASE",
           "TEST_SEEDS", "VALID_SEEDS", "train_seed", "eval_seed", "valid_seed"]
