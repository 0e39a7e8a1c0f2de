"""Fusion operators: how several degrees of belief in one rule become one.

Each operator takes an (n_sources, ...) array of DOBs in [0, 1] along axis 0
and returns the fused DOB. Its ``cls`` says what it guarantees for every input:

- ``conjunctive`` (t-norms): result <= min of the inputs (all must agree);
- ``disjunctive`` (t-conorms): result >= max (one is enough);
- ``compromise`` (means): min <= result <= max.

An operator with parameters declares them (:class:`Parameter`): a number within
bounds, or per-source weights (one non-negative number per source, a positive
sum). The declaration is the only place that knows them: :meth:`FusionOperator.resolve`
checks the values given against it (the one check of fusion parameters, for
``fuse()``, ``lnhd fuse`` and ``lnhd sweep`` alike), ``lnhd fuse`` makes an option of
each (``--NAME``, ``_`` written ``-``) with its meaning as help, and a sweep's
grid has a dimension for each number. Adding an operator with a parameter is
one entry in :data:`OPERATORS` (docs/extending.md, "A new fusion operator").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from lnhd_cli import fields
from lnhd_cli.errors import InputError, mention

CONJUNCTIVE, DISJUNCTIVE, COMPROMISE = "conjunctive", "disjunctive", "compromise"


@dataclass(frozen=True)
class Parameter:
    """A parameter of a fusion operator, as the operator declares it.

    ``name`` is the keyword of ``fuse()``, the field of its errors, the key of a sweep's
    grid and, as ``--NAME``, the option of ``lnhd fuse``; operators that share a name
    share its kind and bounds. ``per_source``: weights, one per source in order (>= 0,
    a positive sum), else one number in [``low``, ``high``]. ``default`` is used when it
    is not given (None: the operator does without, or needs it when ``required``).
    ``two_sources``: the parameter speaks of exactly two sources (expert, data), and
    ``instead_of`` names the per-source parameter that says the same for any number.
    """

    name: str
    meaning: str  # one line: what it does (the help of its option)
    low: float = 0.0
    high: float | None = 1.0  # None: no upper bound
    default: float | None = None
    per_source: bool = False
    required: bool = False
    two_sources: bool = False
    instead_of: str | None = None

    def check(self, value, n_sources: int) -> float | list[float]:
        """``value`` checked against the declaration: a float, or a list of floats."""
        try:
            values = [float(v) for v in value] if self.per_source else [float(value)]
        except (TypeError, ValueError):
            raise InputError(f"{value!r}: must be {'numbers' if self.per_source else 'a number'}",
                             field=self.name) from None
        if not self.per_source:
            return fields.finite(values[0], self.name, low=self.low, high=self.high)
        text = ",".join(fields.shown(v) for v in values)
        if len(values) != n_sources:
            raise InputError(f"{text}: needs {n_sources} numbers (one per rule base), got "
                             f"{len(values)}", field=self.name)
        fields.each(values, self.name, low=self.low, high=self.high)
        if sum(values) <= 0:
            raise InputError(f"{text}: the weights need a positive sum", field=self.name)
        return values


@dataclass(frozen=True)
class FusionOperator:
    """A named fusion operator, its class and parameters; calling it fuses along axis 0,
    clipped to [0, 1]."""

    name: str
    cls: str
    doc: str
    function: Callable[..., np.ndarray]
    parameters: tuple[Parameter, ...] = ()

    def parameter(self, name: str) -> Parameter | None:
        return next((p for p in self.parameters if p.name == name), None)

    def resolve(self, n_sources: int, given: Mapping[str, object]) -> dict[str, object]:
        """The parameters for fusing ``n_sources`` sources, from those ``given`` by name
        (None: not given): each checked against its declaration, the defaults filled in.
        An :class:`InputError` names the field."""
        given = {k: v for k, v in given.items() if v is not None}
        for name in given:
            if self.parameter(name) is None:
                users = [op.name for op in OPERATORS.values() if op.parameter(name)]
                raise InputError(f"is used only by {mention('op')} {fields.alternatives(users)}, "
                                 f"not {self.name}", field=name)
        for p in self.parameters:
            if p.name in given and p.instead_of in given:
                raise InputError(f"and {mention(p.instead_of)} both set {self.name}'s "
                                 f"{p.instead_of}: give one of them", field=p.name)
        values = {p.name: p.check(given[p.name], n_sources) for p in self.parameters
                  if p.name in given}
        for p in self.parameters:
            if p.two_sources and n_sources != 2 and p.instead_of is None:
                raise InputError(f"{self.name} with {mention(p.name)} fuses exactly two rule "
                                 f"bases, not {n_sources}", field="op")
            if p.two_sources and n_sources != 2 and p.instead_of not in values:
                raise InputError(f"{self.name} without {mention(p.instead_of)} fuses exactly two "
                                 f"rule bases ({mention(p.name)}); give {mention(p.instead_of)} "
                                 f"for {n_sources}", field="op")
            if p.required and p.name not in values:
                raise InputError(f"{self.name} needs {mention(p.name)} ({p.meaning})", field="op")
        return {p.name: values.get(p.name, None if p.instead_of in values else p.default)
                for p in self.parameters}

    def apply(self, values, params: Mapping[str, object]) -> np.ndarray:
        """Fuse with parameters as :meth:`resolve` returns them (nothing checked again)."""
        values = np.asarray(values, dtype=float)
        if values.ndim == 0 or values.shape[0] < 1:
            raise InputError("fusion needs at least one value")
        return np.clip(self.function(values, **params), 0.0, 1.0)

    def __call__(self, values, **given) -> np.ndarray:
        """Fuse ``values`` with the parameters ``given`` by name, checked."""
        values = np.asarray(values, dtype=float)
        return self.apply(values, self.resolve(values.shape[0] if values.ndim else 0, given))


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


def _median(v, median_a: float):
    return np.median(np.concatenate([v, np.full((1,) + v.shape[1:], median_a)], axis=0), axis=0)


def _normalized(weights, what: str) -> np.ndarray:
    """Weights summing to 1; those of the sources that give a rule may sum to 0."""
    w = np.asarray(weights, dtype=float)
    if w.sum() <= 0:
        raise InputError(f"{what} weights must be >= 0 with a positive sum")
    return w / w.sum()


def _wavg(v, alpha: float | None, weights):
    if weights is None:
        weights = [alpha, 1.0 - alpha]
    return np.tensordot(_normalized(weights, "wavg"), v, axes=1)


def _owa(v, weights):
    return np.tensordot(_normalized(weights, "owa"), -np.sort(-v, axis=0), axes=1)


def _weights(meaning: str, **declared) -> Parameter:
    """Per-source weights, as ``wavg`` and ``owa`` take them."""
    return Parameter("weights", meaning, low=0.0, high=None, per_source=True, **declared)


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
    FusionOperator("median", COMPROMISE, "median med(x, y, a) of the values and a", _median, (
        Parameter("median_a", "the a of med(x, y, a)", default=0.5),)),
    FusionOperator("wavg", COMPROMISE, "weighted mean alpha wE + (1 - alpha) wN", _wavg, (
        Parameter("alpha", "weight of the first rule base (1 trusts it only, 0 the second "
                  "only)", default=0.5, two_sources=True, instead_of="weights"),
        _weights("one per rule base, in order"))),
    FusionOperator("owa", COMPROMISE, "ordered weighted average", _owa, (
        _weights("one per rule base, the largest DOB's first", required=True),)),
]}
ALIASES = {"product": "prod", "bsum": "boundedsum", "bounded_sum": "boundedsum",
           "arithmetic": "mean", "weighted": "wavg", "med": "median", "probor": "probsum"}


def get_operator(name: str) -> FusionOperator:
    """The operator called ``name`` (case-insensitive; aliases such as ``product`` accepted)."""
    key = ALIASES.get(name.lower(), name.lower())
    if key not in OPERATORS:
        raise InputError(f"unknown fusion operator '{name}': use one of {', '.join(OPERATORS)}")
    return OPERATORS[key]


def declared_parameters() -> dict[str, list[tuple[FusionOperator, Parameter]]]:
    """Every parameter name the operators declare, in order of first use, with the
    operators that take it (their declarations must agree on its kind and bounds)."""
    names: dict[str, list[tuple[FusionOperator, Parameter]]] = {}
    for op in OPERATORS.values():
        for p in op.parameters:
            names.setdefault(p.name, []).append((op, p))
    for name, users in names.items():
        kinds = {(p.per_source, p.low, p.high) for _, p in users}
        if len(kinds) > 1:
            raise AssertionError(f"fusion parameter {name} is declared with different kinds "
                                 f"or bounds by {', '.join(op.name for op, _ in users)}")
    return names
