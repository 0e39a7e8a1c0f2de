"""Fusion operators: how several degrees of belief in one rule become one.

Each operator takes an (n_sources, ...) array of DOBs in [0, 1] along axis 0
and returns the fused DOB. Its ``cls`` says what it guarantees for every input:

- ``conjunctive`` (t-norms): result <= min of the inputs (all must agree);
- ``disjunctive`` (t-conorms): result >= max (one is enough);
- ``compromise`` (means): min <= result <= max.

Operators with a parameter take it by keyword: ``median`` the third value
``a`` of med(x, y, a); ``wavg`` the expert weight ``alpha`` (first source:
alpha, second: 1 - alpha) or explicit ``weights``; ``owa`` its ``weights``,
applied to the values sorted from largest to smallest.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from lnhd_cli.errors import InputError

CONJUNCTIVE, DISJUNCTIVE, COMPROMISE = "conjunctive", "disjunctive", "compromise"


@dataclass(frozen=True)
class FusionOperator:
    """A named fusion operator and its class; calling it fuses along axis 0, clipped to [0, 1]."""

    name: str
    cls: str
    doc: str
    function: Callable[..., np.ndarray]

    def __call__(self, values, **params) -> np.ndarray:
        values = np.asarray(values, dtype=float)
        if values.ndim == 0 or values.shape[0] < 1:
            raise InputError("fusion needs at least one value")
        return np.clip(self.function(values, **params), 0.0, 1.0)


def _lukasiewicz(v):
    return np.maximum(0.0, v.sum(axis=0) - (v.shape[0] - 1))


def _probsum(v):
    return 1.0 - np.prod(1.0 - v, axis=0)


def _geometric(v):
    return np.prod(v, axis=0) ** (1.0 / v.shape[0])


def _harmonic(v):
    with np.errstate(divide="ignore", over="ignore"):
        inverse = np.where(v > 0, 1.0 / np.where(v > 0, v, 1.0), np.inf).sum(axis=0)
    return np.where(np.isfinite(inverse), v.shape[0] / inverse, 0.0)


def _median(v, a: float = 0.5):
    if not 0.0 <= a <= 1.0:
        raise InputError(f"median parameter a = {a} is outside [0, 1]")
    return np.median(np.concatenate([v, np.full((1,) + v.shape[1:], a)], axis=0), axis=0)


def _weights(n: int, weights, what: str) -> np.ndarray:
    w = np.asarray(weights, dtype=float)
    if w.shape != (n,):
        raise InputError(f"{what} needs {n} weights (one per source), got {len(w)}")
    if np.any(w < 0) or w.sum() <= 0:
        raise InputError(f"{what} weights must be >= 0 with a positive sum")
    return w / w.sum()


def _wavg(v, alpha: float | None = None, weights=None):
    if weights is None:
        if v.shape[0] != 2:
            raise InputError("wavg with --alpha fuses exactly two sources (expert first, data "
                             "second); give --weights for more")
        alpha = 0.5 if alpha is None else alpha
        if not 0.0 <= alpha <= 1.0:
            raise InputError(f"alpha = {alpha} is outside [0, 1]")
        weights = [alpha, 1.0 - alpha]
    w = _weights(v.shape[0], weights, "wavg")
    return np.tensordot(w, v, axes=1)


def _owa(v, weights=None):
    if weights is None:
        raise InputError("owa needs --weights (one per source, for the largest value first)")
    w = _weights(v.shape[0], weights, "owa")
    return np.tensordot(w, -np.sort(-v, axis=0), axes=1)


OPERATORS: dict[str, FusionOperator] = {op.name: op for op in [
    FusionOperator("min", CONJUNCTIVE, "t-norm minimum", lambda v: v.min(axis=0)),
    FusionOperator("prod", CONJUNCTIVE, "t-norm product", lambda v: v.prod(axis=0)),
    FusionOperator("lukasiewicz", CONJUNCTIVE, "t-norm max(0, x + y - 1)", _lukasiewicz),
    FusionOperator("max", DISJUNCTIVE, "t-conorm maximum", lambda v: v.max(axis=0)),
    FusionOperator("probsum", DISJUNCTIVE, "t-conorm x + y - xy", _probsum),
    FusionOperator("boundedsum", DISJUNCTIVE, "t-conorm min(1, x + y)",
                   lambda v: np.minimum(1.0, v.sum(axis=0))),
    FusionOperator("mean", COMPROMISE, "arithmetic mean", lambda v: v.mean(axis=0)),
    FusionOperator("geometric", COMPROMISE, "geometric mean", _geometric),
    FusionOperator("harmonic", COMPROMISE, "harmonic mean (0 if any value is 0)", _harmonic),
    FusionOperator("quadratic", COMPROMISE, "quadratic mean sqrt(mean(x^2))",
                   lambda v: np.sqrt((v ** 2).mean(axis=0))),
    FusionOperator("median", COMPROMISE, "median med(x, y, a) of the values and a", _median),
    FusionOperator("wavg", COMPROMISE, "weighted mean alpha wE + (1 - alpha) wN", _wavg),
    FusionOperator("owa", COMPROMISE, "ordered weighted average", _owa),
]}
ALIASES = {"product": "prod", "bsum": "boundedsum", "bounded_sum": "boundedsum",
           "arithmetic": "mean", "weighted": "wavg", "med": "median", "probor": "probsum"}


def get_operator(name: str) -> FusionOperator:
    """The operator called ``name`` (case-insensitive; aliases such as ``product`` accepted)."""
    key = ALIASES.get(name.lower(), name.lower())
    if key not in OPERATORS:
        raise InputError(f"unknown fusion operator '{name}': use one of {', '.join(OPERATORS)}")
    return OPERATORS[key]
