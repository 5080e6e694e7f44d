# SPDX-License-Identifier: MIT
"""The parameters of XCSRR: the library's defaults and the paper's configuration."""

from __future__ import annotations

import math
import numbers
from typing import Any, Dict

import numpy as np

from . import _check, _core

# name -> (kind, doc, choices); kinds: "int", "real", "bool", "choice"
SPECS: Dict[str, tuple] = {name: (kind, doc, tuple(choices))
                           for name, kind, doc, choices, _ in _core.param_specs()}
# name -> (kind, lo, hi), the values a parameter may take (the C++ table's, Params::validate
# checks them): "closed" [lo, hi], "open_closed" (lo, hi], "positive" > 0, "non_negative"
# >= 0 (both finite), "ints" an integer in [lo, hi], "levels" 0 or an integer in [lo, hi],
# "magnitude" finite with |v| <= hi, "any" (bools and choices).
RANGES: Dict[str, tuple] = {name: (kind, float(lo), float(hi))
                            for name, _, _, _, (kind, lo, hi) in _core.param_specs()}


def range_text(name: str) -> str:
    """A parameter's range as text: "[0, 1]", "(0, 1]", "> 0", ">= 0", "0 or [2, 1e+06]",
    "|v| <= 1e+100", and for a choice its names ("epsilon, roulette, greedy"); ValueError
    for an unknown name."""
    if name not in RANGES:
        raise ValueError(f"unknown parameter {name!r}")
    kind, lo, hi = RANGES[name]
    if SPECS[name][0] == "choice":
        return ", ".join(SPECS[name][2])
    texts = {"any": "0 or 1" if SPECS[name][0] == "bool" else "any",
             "closed": f"[{lo:g}, {hi:g}]", "ints": f"[{lo:g}, {hi:g}]",
             "open_closed": f"({lo:g}, {hi:g}]", "positive": "> 0", "non_negative": ">= 0",
             "levels": f"0 or [{lo:g}, {hi:g}]", "magnitude": f"|v| <= {hi:g}"}
    return texts[kind]


def _to_python(name: str, raw: float) -> Any:
    kind, _, choices = SPECS[name]
    if kind == "int":
        return int(raw)
    if kind == "bool":
        return bool(raw)
    if kind == "choice":
        return choices[int(raw)]
    return float(raw)


def _to_core(name: str, value: Any) -> float:
    if name not in SPECS:
        raise ValueError(f"unknown parameter {name!r}")
    kind, _, choices = SPECS[name]
    # NumPy scalars and 0-d arrays as the Python values they hold (np.True_ is a bool).
    value = _check.scalar(value)
    if isinstance(value, np.generic):
        value = value.item()
    if kind == "choice":
        if not isinstance(value, str):
            raise TypeError(f"parameter {name} must be a string, one of {', '.join(choices)}")
        if value not in choices:
            raise ValueError(f"parameter {name} has no choice {value!r} "
                             f"(expected one of {', '.join(choices)})")
        return float(choices.index(value))
    if kind == "bool":
        if not isinstance(value, (bool, numbers.Integral)) or value not in (0, 1):
            raise TypeError(f"parameter {name} must be a bool, got {value!r}")
        return float(bool(value))
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"parameter {name} must be a number, got {type(value).__name__}")
    if kind == "int":
        if not isinstance(value, numbers.Integral):
            if not (math.isfinite(value) and float(value).is_integer()):
                raise TypeError(f"parameter {name} must be an integer, got {value!r}")
        return float(int(value))
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"parameter {name} must be finite, got {value}")
    return value


#: The paper's configuration, every parameter (the table1 column of cpp/xcsrr/params.hpp).
TABLE1: Dict[str, Any] = {k: _to_python(k, v) for k, v in _core.param_table1().items()}


class Params:
    """XCSRR parameters. The defaults are Table 1's values (``epsilon_0`` as 0.02 of the
    payoff range, Table 1's 0.2 on a 0-10 payoff), and for the mechanisms the
    paper leaves open the settings that did best on the learning suite
    (``studies/learning_suite.py``; every departure is listed in docs/algorithm.md).
    ``Params.table1()`` is the paper's literal configuration.

    Table 1: ``N beta alpha nu epsilon_0 gamma theta_ga chi mu theta_del p_hash p_init
    epsilon_init f_init theta_mna``; further XCS, XCSR and XCSRR settings are listed in
    ``Params.names()`` with ``Params.doc(name)``. Assignments are validated at once: an
    unknown name, a wrong type or an out-of-range value raises and changes nothing.
    """

    __slots__ = ("_values",)

    def __init__(self, **overrides: Any) -> None:
        object.__setattr__(self, "_values", {k: _to_python(k, v)
                                             for k, v in _core.param_defaults().items()})
        self.update(**overrides)

    @classmethod
    def table1(cls, **overrides: Any) -> "Params":
        """The paper's literal configuration: Table 1's values and the paper's own
        readings of what it leaves to the text (GA once every theta_GA steps, roulette
        parents, its deletion rule; Table 2 with its typos resolved). Keyword overrides
        are applied on top."""
        return cls(**TABLE1).update(**overrides)  # TABLE1 holds every parameter

    @staticmethod
    def names() -> list:
        """All parameter names, in documentation order."""
        return list(SPECS)

    @staticmethod
    def doc(name: str) -> str:
        """One-line description of a parameter (with its Table 1 symbol where it has one)."""
        if name not in SPECS:
            raise ValueError(f"unknown parameter {name!r}")
        kind, doc, choices = SPECS[name]
        return doc + (f" (one of: {', '.join(choices)})" if choices else "")

    def update(self, **values: Any) -> "Params":
        """Set several parameters at once, atomically."""
        core = {k: _to_core(k, v) for k, v in self._values.items()}
        for k, v in values.items():
            core[k] = _to_core(k, v)
        checked = _core.validate_params(core)
        self._values.update({k: _to_python(k, checked[k]) for k in values})
        return self

    def to_dict(self) -> Dict[str, Any]:
        """The parameters as a plain dict."""
        return dict(self._values)

    def _core_dict(self) -> Dict[str, float]:
        return {k: _to_core(k, v) for k, v in self._values.items()}

    def copy(self) -> "Params":
        return Params(**self._values)

    def __getattr__(self, name: str) -> Any:
        try:
            return self._values[name]
        except KeyError:
            raise AttributeError(f"unknown parameter {name!r}") from None

    def __setattr__(self, name: str, value: Any) -> None:
        self.update(**{name: value})

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Params) and other._values == self._values

    def __repr__(self) -> str:
        changed = {k: v for k, v in self._values.items() if Params()._values[k] != v}
        inner = ", ".join(f"{k}={v!r}" for k, v in changed.items())
        return f"Params({inner})"

    def __getstate__(self):
        return self._values

    def __setstate__(self, state):
        if not isinstance(state, dict) or set(state) != set(SPECS):
            raise ValueError("a Params state is a dict of every parameter")
        checked = _core.validate_params({k: _to_core(k, v) for k, v in state.items()})
        object.__setattr__(self, "_values", {k: _to_python(k, checked[k]) for k in SPECS})

    def __dir__(self):
        return list(SPECS) + ["names", "doc", "update", "to_dict", "copy"]
