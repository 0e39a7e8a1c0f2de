"""The inference operators, one registry per kind: AND norms, implications, aggregations and
defuzzifiers.

A rule base's ``inference:`` section names one of each (docs/formats.md, "Rule bases"). An
entry carries everything lnhd reads of its operator: the vectorized implementation the
engine (:mod:`lnhd_cli.fuzzy.engine`) calls, its names in fuzzylite's FLL and MATLAB's
``.fis`` (None: the tool has none, and ``lnhd convert`` refuses it at its line), the
properties the engine's fast paths and the converters branch on, and one line of doc. The
rule-base model accepts exactly the registered names, and ``lnhd schema`` lists them, so a
new operator is one entry (docs/extending.md, "A new inference operator").
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from typing import Callable, Iterable, Iterator, Mapping

import numpy as np

from lnhd_cli.numerics import matmul

FORMATS = ("fll", "fis")  # the other tools' files an operator may have a name in
_AT_TOP = 1.0 - 1e-9  # mom/som/lom: grid points within this share of the top are "at the maximum"
# bisector: a cumulated area within this share of half counts as half, so that a tie on a grid
# point is decided the same way whatever the rounding (a scaled output set has the same bisector)
_HALF = 0.5 * (1.0 - 1e-9)


@dataclass(frozen=True, kw_only=True)
class Operator:
    """What every inference operator declares: its name in rule files, a line of doc, and its
    names in the other tools' files."""

    name: str
    doc: str
    fll: str | None = None  # fuzzylite's name (FLL)
    fis: str | None = None  # MATLAB's name (.fis)

    def name_in(self, fmt: str) -> str | None:
        """Its name in ``fmt`` (``fll`` or ``fis``), None where that tool has none."""
        if fmt not in FORMATS:
            raise ValueError(f"unknown format {fmt}: operators have names in {', '.join(FORMATS)}")
        return getattr(self, fmt)


@dataclass(frozen=True, kw_only=True)
class AndNorm(Operator):
    """How a rule's antecedent memberships make its firing strength (an input the rule leaves
    out counts with membership 1)."""

    combine: Callable[[np.ndarray], np.ndarray]  # (N, R, n_inputs) memberships -> (N, R)
    minimum: bool = False  # the smallest membership: the engine's one-sample path computes only it


@dataclass(frozen=True, kw_only=True)
class Implication(Operator):
    """How a rule's strength shapes its consequent term."""

    apply: Callable[[np.ndarray, np.ndarray], np.ndarray]  # (strengths, term memberships) -> set
    clips: bool = False  # min(h, m(y)): the engine's fast centroid tables sum such clips
    scales: bool = False  # h m(y), linear in h: strengths may be added before it (additive)


@dataclass(frozen=True, kw_only=True)
class Aggregation(Operator):
    """How the rules' output sets combine into one."""

    combine: Callable[[np.ndarray], np.ndarray]  # (N, K, points) -> (N, points): along axis 1
    # the binary operation as a numpy ufunc (None: it is none), whose reduceat combines the
    # strengths of the rules that conclude one term into that term's level
    ufunc: np.ufunc | None = None
    # the maximum: one term's rules combine into their level under every implication (it is
    # non-decreasing); the fast centroid then works by inclusion-exclusion of the terms' overlaps
    union: bool = False
    # the sum: one term's rules combine into their level under a scaling implication only; the
    # fast centroid adds each rule's area and moment, and a Sugeno .fis system aggregated by it
    # averages over every rule as lnhd's centre-reading defuzzifiers do
    additive: bool = False


@dataclass(frozen=True, kw_only=True)
class Defuzzifier(Operator):
    """How the inference's outcome becomes one number: from the output set sampled on the grid
    of ``resolution`` points (``on_grid``), or from the rules' consequent centres (``of_centres``:
    no grid is held, and a Takagi-Sugeno ``linear`` term may be a consequent)."""

    # (aggregated set (N, points), grid (points,), its area (N,)) -> (N,); rows of area 0 are NaN
    on_grid: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray] | None = None
    # (strengths (N, R), each rule's consequent centre (R,), or None, each rule's value at the
    # row's inputs (N, R), for Takagi-Sugeno consequents) -> (N,); NaN where no rule fires
    of_centres: Callable[[np.ndarray, np.ndarray, np.ndarray | None], np.ndarray] | None = None
    # moment / area of the set: with a clipping implication, and an aggregation that is the
    # union or additive, the engine computes it from tables without the set on the grid
    fast_centroid: bool = False
    # sum_r s_r v_r / sum_r s_r of the rules' values v_r: the engine's one-sample path computes
    # it, and its derivative in a rule's centre is the rule's share (the learner follows it)
    weighted_mean: bool = False

    def __post_init__(self):
        if (self.on_grid is None) == (self.of_centres is None):
            raise ValueError(f"defuzzifier {self.name}: give on_grid or of_centres, not both")

    @property
    def reads_centres(self) -> bool:
        """It reads each rule's consequent centre (or Takagi-Sugeno value), not the output set."""
        return self.of_centres is not None


class OperatorRegistry(Mapping):
    """The operators of one kind by name, in registration order (the order messages list them)."""

    def __init__(self, key: str, kind: type, operators: Iterable[Operator]):
        self.key = key  # the operator's key in a rule base's inference: section
        self.kind = kind
        self._operators: dict[str, Operator] = {}
        for op in operators:
            self.register(op)

    def __getitem__(self, name: str):
        return self._operators[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._operators)

    def __len__(self) -> int:
        return len(self._operators)

    def register(self, op: Operator) -> Operator:
        """Add an operator (a name may be registered once)."""
        if not isinstance(op, self.kind):
            raise TypeError(f"{self.key}: {op.name} is a {type(op).__name__}, not a "
                            f"{self.kind.__name__}")
        if op.name in self._operators:
            raise ValueError(f"{self.key}: {op.name} is registered already")
        self._operators[op.name] = op
        return op

    @contextmanager
    def extended(self, *operators: Operator):
        """The registry with ``operators`` added for the ``with`` block (tests, experiments)."""
        for op in operators:
            self.register(op)
        try:
            yield self
        finally:
            for op in operators:
                self._operators.pop(op.name, None)

    def names(self, where: Callable[[Operator], bool] | None = None) -> list[str]:
        """The names of the operators (those for which ``where`` holds), in order."""
        return [name for name, op in self._operators.items() if where is None or where(op)]

    def listed(self, where: Callable[[Operator], bool] | None = None, quoted: bool = False) -> str:
        """Those names as a message lists them: ``a, b or c`` (``'a', 'b' or 'c'`` if ``quoted``)."""
        names = [repr(n) if quoted else n for n in self.names(where)]
        return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} or {names[-1]}"

    def named_in(self, fmt: str, where: Callable[[Operator], bool] | None = None) -> Mapping[str, str]:
        """A live mapping: the name in ``fmt`` -> lnhd's name, of the operators (for which
        ``where`` holds) that have one, in order; it reads the registry on each use."""
        return _NamedIn(self, fmt, where)


class _NamedIn(Mapping):
    """See :meth:`OperatorRegistry.named_in`."""

    def __init__(self, registry: OperatorRegistry, fmt: str, where):
        self.registry, self.fmt, self.where = registry, fmt, where

    def _table(self) -> dict[str, str]:
        return {op.name_in(self.fmt): name for name, op in self.registry.items()
                if op.name_in(self.fmt) is not None and (self.where is None or self.where(op))}

    def __getitem__(self, foreign: str) -> str:
        return self._table()[foreign]

    def __iter__(self) -> Iterator[str]:
        return iter(self._table())

    def __len__(self) -> int:
        return len(self._table())


# --------------------------------------------------------------------------- implementations
# named functions, not lambdas: an entry pickles (to a worker process, say)
def _minimum(memberships):
    return memberships.min(axis=2)


def _product(memberships):
    return memberships.prod(axis=2)


def _lukasiewicz(memberships):
    return np.maximum(0.0, memberships.sum(axis=2) - (memberships.shape[2] - 1))


def _scaled(strengths, memberships):
    return strengths * memberships


def _maximum(sets):
    return sets.max(axis=1)


def _probsum(sets):
    return 1.0 - np.prod(1.0 - sets, axis=1)


def _sum(sets):
    return sets.sum(axis=1)


def _centroid(agg, y, area):
    return matmul(agg, y) / np.where(area > 0, area, 1.0)


def _bisector(agg, y, area):
    cumulated = np.cumsum(agg, axis=1)
    return y[np.argmax(cumulated >= _HALF * area[:, None], axis=1)]


def _at_top(agg):
    """The grid points at the set's maximum, per row."""
    return agg >= agg.max(axis=1, keepdims=True) * _AT_TOP


def _mean_of_maximum(agg, y, area):
    at_top = _at_top(agg)
    return matmul(at_top, y) / at_top.sum(axis=1)


def _smallest_of_maximum(agg, y, area):
    return y[np.argmax(_at_top(agg), axis=1)]


def _largest_of_maximum(agg, y, area):
    return y[len(y) - 1 - np.argmax(_at_top(agg)[:, ::-1], axis=1)]


def _weighted_average(s, centres, values):
    total = s.sum(axis=1)
    weighted = matmul(s, centres) if values is None else (s * values).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, weighted / np.where(total > 0, total, 1), np.nan)


# --------------------------------------------------------------------------- the registries
AND_NORMS = OperatorRegistry("and", AndNorm, [
    AndNorm(name="min", doc="minimum", combine=_minimum, minimum=True,
            fll="Minimum", fis="min"),
    AndNorm(name="prod", doc="product", combine=_product,
            fll="AlgebraicProduct", fis="prod"),
    AndNorm(name="lukasiewicz", doc="Lukasiewicz t-norm max(0, x + y - 1)", combine=_lukasiewicz,
            fll="BoundedDifference"),
])
IMPLICATIONS = OperatorRegistry("implication", Implication, [
    Implication(name="min", doc="clips the consequent at the strength", apply=np.minimum,
                clips=True, fll="Minimum", fis="min"),
    Implication(name="prod", doc="scales the consequent by the strength",
                apply=_scaled, scales=True, fll="AlgebraicProduct", fis="prod"),
])
AGGREGATIONS = OperatorRegistry("aggregation", Aggregation, [
    Aggregation(name="max", doc="maximum", combine=_maximum,
                ufunc=np.maximum, union=True, fll="Maximum", fis="max"),
    Aggregation(name="probsum", doc="probabilistic sum x + y - xy", combine=_probsum,
                fll="AlgebraicSum", fis="probor"),
    Aggregation(name="sum", doc="unbounded sum", combine=_sum,
                ufunc=np.add, additive=True, fll="UnboundedSum", fis="sum"),
])
DEFUZZIFIERS = OperatorRegistry("defuzzifier", Defuzzifier, [
    Defuzzifier(name="centroid", doc="centre of area", on_grid=_centroid, fast_centroid=True,
                fll="Centroid", fis="centroid"),
    Defuzzifier(name="bisector", doc="the first point where the cumulated area reaches half",
                on_grid=_bisector, fll="Bisector", fis="bisector"),
    Defuzzifier(name="mom", doc="mean of maximum", on_grid=_mean_of_maximum,
                fll="MeanOfMaximum", fis="mom"),
    Defuzzifier(name="som", doc="smallest of maximum", on_grid=_smallest_of_maximum,
                fll="SmallestOfMaximum", fis="som"),
    Defuzzifier(name="lom", doc="largest of maximum", on_grid=_largest_of_maximum,
                fll="LargestOfMaximum", fis="lom"),
    Defuzzifier(name="wavg", doc="the rules' consequent centres weighted by their strengths",
                of_centres=_weighted_average, weighted_mean=True, fll="WeightedAverage",
                fis="wtaver"),
])
# the registries by their key in a rule base's inference: section
INFERENCE_OPERATORS: dict[str, OperatorRegistry] = {
    registry.key: registry for registry in (AND_NORMS, IMPLICATIONS, AGGREGATIONS, DEFUZZIFIERS)}
WEIGHTED_AVERAGE = DEFUZZIFIERS["wavg"]  # the defuzzifier the learner differentiates
