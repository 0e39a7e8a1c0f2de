"""The one fuzzy inference engine: Mamdani over a batch, vectorized.

``Engine(rule_base)(inputs)`` takes an (N, n_inputs) array (columns in the rule
base's input order) and returns N outputs. Every command evaluates rule bases
through this class.

Semantics (also in docs/method.md, "Inference"):

- Inputs outside a variable's range are clipped to it; a NaN input gives NaN.
- A rule's firing strength is the AND (min, prod or Lukasiewicz) of its
  antecedent memberships; an input a rule leaves out counts as 1. With
  ``weights: multiply`` the strength is multiplied by the rule's DOB.
- Implication clips (min) or scales (prod) the consequent term; aggregation
  combines the rules' outputs by max, probabilistic sum or (unbounded) sum.
- Centroid, bisector, mom, som and lom work on ``resolution`` evenly spaced
  points of the output range (bisector: the first point where the cumulated
  area reaches half). ``wavg`` is sum(strength x term centre) / sum(strength)
  over the rules, the centre being the term's mean of maximum; a Takagi-Sugeno
  ``linear`` term's value is its function of the (clipped) inputs.
- When no rule fires (every strength 0) the output is NaN; :meth:`Engine.fired`
  tells which rows fired.

Each operator is an entry of its registry in :mod:`lnhd_cli.fuzzy.operators`: the engine calls
its implementation and reads its properties (which fast path applies), never its name.

Speed: for the common min implication with max (or sum) aggregation and a
centroid, the engine never builds the (N, points) aggregated membership. The
output membership is max over terms of min(level_t, term_t(y)); by
inclusion-exclusion over the terms that overlap on the grid this becomes a sum
of sum_y min(h, m_S(y)) over fixed functions m_S, each of which is a sorted
table read with one ``searchsorted``. Results equal the grid computation to
rounding; other combinations use the grid, in chunks.
"""

from __future__ import annotations

import itertools
import math
from bisect import bisect_left

import numpy as np

from lnhd_cli.errors import InputError
from lnhd_cli.numerics import matmul
from lnhd_cli.fuzzy.numbers import TermBank
from lnhd_cli.fuzzy.operators import AGGREGATIONS, AND_NORMS, DEFUZZIFIERS, IMPLICATIONS
from lnhd_cli.fuzzy.rulebase import RuleBase

_MAX_OVERLAP = 10  # beyond this many terms overlapping at one point, use the grid
_CHUNK_ELEMENTS = 4_000_000
_NEGLIGIBLE = 1e-12  # firing strengths below this count as zero
_EMPTY_AREA = 1e-300  # an output area at or below this is no output (NaN), not a division
MAX_ANSWERS = 4096  # the most answers evaluate_one keeps for a rule base of one input
_TABLE_BYTES = 1 << 28  # the most one table (or one input row's grid) may take: 256 MB


class _ClipTables:
    """sum_y min(h, m_S(y)) and sum_y y min(h, m_S(y)) for many fixed m_S, vectorized in h."""

    def __init__(self, functions: list[np.ndarray], grid: np.ndarray):
        keys, cum_m, cum_ym, tot_y, starts = [], [], [], [], []
        offset = 0
        for s, values in enumerate(functions):
            keep = values > 0
            m, y = values[keep], grid[keep]
            order = np.argsort(m, kind="stable")
            m, y = m[order], y[order]
            keys.append(m + 2.0 * s)  # disjoint bands: one searchsorted serves every table
            cum_m.append(np.concatenate([[0.0], np.cumsum(m)]))
            cum_ym.append(np.concatenate([[0.0], np.cumsum(y * m)]))
            tot_y.append(np.concatenate([[0.0], np.cumsum(y)]))
            starts.append(offset)
            offset += len(m)
        self.keys = np.concatenate(keys) if keys else np.zeros(0)
        self.starts = np.array(starts, dtype=np.int64)
        self.sizes = np.array([len(k) for k in keys], dtype=np.int64)
        self.band = 2.0 * np.arange(len(functions))
        # cumulated tables, one row per function, padded to the longest
        width = int(self.sizes.max()) + 1 if len(functions) else 1
        self.cum_m = np.zeros((len(functions), width))
        self.cum_ym = np.zeros((len(functions), width))
        self.cum_y = np.zeros((len(functions), width))
        for s in range(len(functions)):
            n = self.sizes[s] + 1
            self.cum_m[s, :n], self.cum_ym[s, :n], self.cum_y[s, :n] = cum_m[s], cum_ym[s], tot_y[s]
        self.rows = np.arange(len(functions))

    def __call__(self, levels: np.ndarray, rows: np.ndarray | None = None):
        """levels (N, K) in [0, 1] -> (area (N, K), moment (N, K)); column k reads table
        ``rows[k]`` (default: table k)."""
        rows = self.rows if rows is None else rows
        sizes = self.sizes[rows]
        j = np.searchsorted(self.keys, levels + self.band[rows], side="left") - self.starts[rows]
        j = np.clip(j, 0, sizes)
        area = self.cum_m[rows, j] + levels * (sizes - j)
        moment = self.cum_ym[rows, j] + levels * (self.cum_y[rows, sizes] - self.cum_y[rows, j])
        return area, moment

    def table(self, k: int) -> tuple[list, list, list, list]:
        """Table k as plain lists (sorted m, cumulated m, y m and y), for the one-sample path."""
        n = int(self.sizes[k])
        start = int(self.starts[k])
        m = (self.keys[start:start + n] - self.band[k]).tolist()
        return m, self.cum_m[k, :n + 1].tolist(), self.cum_ym[k, :n + 1].tolist(), \
            self.cum_y[k, :n + 1].tolist()


class Engine:
    """Evaluate a :class:`RuleBase` on batches of inputs (see the module doc)."""

    def __init__(self, rule_base: RuleBase):
        self.rule_base = rule_base
        rb = rule_base
        inf = rb.inference
        self.input_names = rb.input_names
        self.n_inputs = len(self.input_names)
        self.lows = np.array([v.range[0] for v in rb.inputs.values()])
        self.highs = np.array([v.range[1] for v in rb.inputs.values()])
        # Flat membership columns: every input's terms in order, then one column of ones.
        self._columns = []
        self._term_offset = {}
        for name, var in rb.inputs.items():
            self._term_offset[name] = len(self._columns)
            self._columns += [(self.input_names.index(name), term) for term in var.terms.values()]
        self._ones_column = len(self._columns)
        self._banks = [(TermBank(list(var.terms.values())), self._term_offset[name])
                       for name, var in rb.inputs.items()]

        self.output_terms = rb.output.term_names
        self.n_rules = len(rb.rules)
        self._rule_tables(rb)
        # the operators' registry entries (lnhd_cli.fuzzy.operators): what they compute and the
        # properties the fast paths below need
        self.and_norm, self.implication = AND_NORMS[inf.and_], IMPLICATIONS[inf.implication]
        self.aggregation = AGGREGATIONS[inf.aggregation]
        self.defuzzifier = DEFUZZIFIERS[inf.defuzzifier]
        # one term's rules combine into their level before the implication: the aggregated set
        # is then computed over the terms, not over the rules
        self._by_term = self.aggregation.union or (self.aggregation.additive
                                                   and self.implication.scales)
        self._subsets = None  # the fast centroid's overlapping terms (inclusion-exclusion)
        self._output_tables(rb.output, inf.resolution)
        self.rule_centre = self.term_centres[self.rule_output] if self.n_rules else np.zeros(0)
        # rules sorted by consequent term, for per-term levels by reduceat
        self._order = np.argsort(self.rule_output, kind="stable")
        sorted_terms = self.rule_output[self._order]
        self._present = np.unique(sorted_terms)
        self._starts = np.searchsorted(sorted_terms, self._present)
        self._fast = self._build_fast_path()
        self._check_row_size()
        self._one = self._build_single_sample()
        self._last_one: tuple = (None, math.nan)  # evaluate_one's last (inputs, output)
        # evaluate_one's answers by their inputs, kept for a rule base of one input (the
        # phase rules: a walk's steps read the same phases again); None: keep none
        self._answers: dict | None = {} if self.n_inputs == 1 else None

    def _rule_tables(self, rb: RuleBase) -> None:
        """Each rule's membership column per input, its consequent term and its weight."""
        self.rule_inputs = np.full((self.n_rules, self.n_inputs), self._ones_column, dtype=np.int64)
        positions = {var: {t: k for k, t in enumerate(v.term_names)} for var, v in rb.inputs.items()}
        for r, rule in enumerate(rb.rules):
            for var, term in rule.antecedent.items():
                col = self._term_offset[var] + positions[var][term]
                self.rule_inputs[r, self.input_names.index(var)] = col
        output_position = {t: k for k, t in enumerate(self.output_terms)}
        self.rule_output = np.array([output_position[r.consequent] for r in rb.rules], dtype=np.int64)
        dobs = np.array([r.dob for r in rb.rules], dtype=float)
        self.rule_weight = dobs if rb.inference.weights == "multiply" else np.ones(self.n_rules)

    def _output_tables(self, out, resolution: int) -> None:
        """The output grid, the terms sampled on it, their centres and Takagi-Sugeno functions."""
        lo, hi = out.range
        self.grid = np.linspace(lo, hi, resolution)
        terms = list(out.terms.values())
        if self.defuzzifier.reads_centres:  # reads the centres (or functions) only: no grid to hold
            self.term_grid = np.zeros((len(terms), 0))
        else:
            _fits(self.rule_base, len(terms) * len(self.grid), f"the output's {len(terms)} terms on "
                  f"{len(self.grid)} grid points", ("inference", "resolution"))
            self.term_grid = np.stack([t.membership(self.grid) for t in terms])
        # a Takagi-Sugeno term (a function of the inputs, wavg only) has no membership and no
        # fixed centre: its centre is NaN, its value comes from _linear
        self.term_centres = np.array([math.nan if t.depends_on_inputs else t.centre(lo, hi)
                                      for t in terms])
        self._linear = None
        if any(t.depends_on_inputs for t in terms):
            coefficients = np.array([t.params[:-1] if t.depends_on_inputs else (0.0,) * self.n_inputs
                                     for t in terms], dtype=float).reshape(len(terms), self.n_inputs)
            constants = np.array([t.params[-1] if t.depends_on_inputs else c
                                  for t, c in zip(terms, self.term_centres)])
            self._linear = (coefficients.T, constants)

    def _check_row_size(self) -> None:
        """Refuse a rule base whose grid inference cannot hold even one input row."""
        _fits(self.rule_base, self.n_rules * self.n_inputs, f"{self.n_rules} rules' strengths",
              ("rules",))
        if self._fast is None and not self.defuzzifier.reads_centres:
            count = len(self.output_terms) if self._by_term else self.n_rules
            _fits(self.rule_base, 2 * count * len(self.grid), f"one input row's output grid ({count} "
                  f"{'terms' if self._by_term else 'rules'} x {len(self.grid)} points)",
                  ("inference", "resolution"))

    # ------------------------------------------------------------------ memberships
    def memberships(self, x: np.ndarray) -> np.ndarray:
        """(N, n_inputs) clipped inputs -> (N, n_columns + 1) term memberships (last: ones)."""
        mu = np.ones((x.shape[0], len(self._columns) + 1))
        for i, (bank, start) in enumerate(self._banks):
            mu[:, start:start + bank.n_terms] = bank(x[:, i])
        return mu

    def prepare(self, inputs) -> np.ndarray:
        """Inputs as an (N, n_inputs) float array, clipped to the ranges."""
        x = np.asarray(inputs, dtype=float)
        if x.ndim == 1:
            x = x.reshape(1, -1) if x.shape[0] == self.n_inputs else x.reshape(-1, 1)
        if x.ndim != 2 or x.shape[1] != self.n_inputs:
            raise InputError(f"{self.rule_base.name} takes {self.n_inputs} inputs "
                             f"({', '.join(self.input_names)}), got shape {x.shape}")
        return np.clip(x, self.lows, self.highs)

    def strengths(self, inputs) -> np.ndarray:
        """(N, n_rules) firing strengths, DOB weighting applied."""
        x = self.prepare(inputs)
        return self._strengths(self.memberships(x))

    def _strengths(self, mu: np.ndarray) -> np.ndarray:
        s = self.and_norm.combine(mu[:, self.rule_inputs])  # of (N, R, n_inputs) memberships
        s = s * self.rule_weight
        s[s < _NEGLIGIBLE] = 0.0  # rounding dust at a term's foot is not a firing
        return s

    def _levels(self, s: np.ndarray, reduce) -> np.ndarray:
        """Per-output-term level: ``reduce`` over the rules concluding that term."""
        levels = np.zeros((s.shape[0], len(self.output_terms)))
        if self.n_rules:
            levels[:, self._present] = reduce.reduceat(s[:, self._order], self._starts, axis=1)
        return levels

    # ------------------------------------------------------------------ inference
    def __call__(self, inputs) -> np.ndarray:
        """(N, n_inputs) inputs, columns in input order -> N outputs (NaN where no rule fires)."""
        x = self.prepare(inputs)
        out = np.empty(x.shape[0])
        per_row = max(1, len(self._columns) + self.n_rules * self.n_inputs
                      + (len(self.grid) * max(self.n_rules, 1) if self._fast is None else 0))
        chunk = max(1, _CHUNK_ELEMENTS // per_row)
        for start in range(0, x.shape[0], chunk):
            part = x[start:start + chunk]
            out[start:start + chunk] = self._infer(self._strengths(self.memberships(part)), part)
        out[np.isnan(x).any(axis=1)] = np.nan  # a missing input is no evidence for any rule
        return out

    def rule_shares(self, inputs) -> np.ndarray:
        """(N, n_rules): each rule's share of the firing, s_r / sum_r s_r (0 where none fires).

        With ``wavg`` (F = sum_r s_r c_r / sum_r s_r) this is dF/dc_r, how the output
        moves with rule r's consequent centre: the gradient the learner follows.
        """
        s = self.strengths(inputs)
        total = s.sum(axis=1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(total > 0, s / np.where(total > 0, total, 1.0), 0.0)

    def alone(self) -> np.ndarray:
        """(R,): what the rule base infers where rule r alone fires fully (its strength its
        weight), for each rule: its consequent's centroid under ``centroid``, its centre
        under ``wavg``. NaN for a Takagi-Sugeno consequent (a function of the inputs)."""
        if self.n_rules == 0:
            return np.zeros(0)
        s = np.diag(np.where(self.rule_weight > 0, self.rule_weight, 1.0))
        return self._infer(s, np.full((self.n_rules, self.n_inputs), np.nan))

    def fired(self, inputs) -> np.ndarray:
        """Boolean per row: did any rule fire?"""
        return (self.strengths(inputs) > 0).any(axis=1)

    def _infer(self, s: np.ndarray, x: np.ndarray) -> np.ndarray:
        """(N, R) strengths at the (N, n_inputs) clipped inputs ``x`` -> N outputs."""
        if self.n_rules == 0:
            return np.full(s.shape[0], np.nan)
        if self.defuzzifier.reads_centres:
            values = None
            if self._linear is not None:  # Takagi-Sugeno: a rule's value is its term's at the inputs
                coefficients, constants = self._linear
                values = (matmul(x, coefficients) + constants)[:, self.rule_output]
            return self.defuzzifier.of_centres(s, self.rule_centre, values)
        if self._fast is not None:
            return self._fast(s)
        return self._defuzzify_grid(self._aggregate_grid(s))

    def _aggregate_grid(self, s: np.ndarray) -> np.ndarray:
        """(N, R) strengths -> (N, points) aggregated output membership."""
        aggregation, implication = self.aggregation, self.implication
        if self._by_term:
            levels = self._levels(s, aggregation.ufunc)[:, :, None]
            return aggregation.combine(implication.apply(levels, self.term_grid[None, :, :]))
        shapes = self.term_grid[self.rule_output][None, :, :]
        return aggregation.combine(implication.apply(s[:, :, None], shapes))

    def _defuzzify_grid(self, agg: np.ndarray) -> np.ndarray:
        area = agg.sum(axis=1)
        result = self.defuzzifier.on_grid(agg, self.grid, area)
        return np.where(~(area > 0), np.nan, result)

    # ------------------------------------------------------------------ fast centroid
    def _build_fast_path(self):
        if not (self.defuzzifier.fast_centroid and self.implication.clips) or self.n_rules == 0:
            return None
        if self.aggregation.additive:
            if _table_bytes(len(self.output_terms), len(self.grid)) > _TABLE_BYTES:
                return None  # tables larger than the grid: the grid, in chunks
            tables = _ClipTables(list(self.term_grid), self.grid)
            rule_term = self.rule_output

            def summed(s):
                area, moment = tables(np.minimum(s, 1.0), rule_term)  # one table per rule's term
                return _ratio(moment.sum(axis=1), area.sum(axis=1))
            return summed
        if not self.aggregation.union:
            return None
        positive = self.term_grid > 0
        if positive.sum(axis=0).max() > _MAX_OVERLAP:
            return None
        # the distinct sets of terms that overlap at a grid point; their subsets make the tables
        overlaps = np.unique(np.packbits(positive, axis=0), axis=1)
        bound = int(sum((1 << int(n)) - 1 for n in np.unpackbits(overlaps, axis=0).sum(axis=0)))
        if _table_bytes(bound, len(self.grid)) > _TABLE_BYTES:
            return None  # tables larger than the grid: the grid, in chunks
        subsets = set()
        for column in np.unpackbits(overlaps, axis=0, count=positive.shape[0]).T:
            members = tuple(np.flatnonzero(column))
            for size in range(1, len(members) + 1):
                subsets.update(itertools.combinations(members, size))
        subsets = sorted(subsets, key=lambda c: (len(c), c))
        width = max(len(c) for c in subsets)
        padded = np.full((len(subsets), width), len(self.output_terms), dtype=np.int64)
        for k, c in enumerate(subsets):
            padded[k, :len(c)] = c
        signs = np.array([1.0 if len(c) % 2 else -1.0 for c in subsets])
        functions = [self.term_grid[list(c)].min(axis=0) for c in subsets]
        tables = _ClipTables(functions, self.grid)
        self._subsets, self._subset_tables = subsets, tables

        def clipped_max(s):
            levels = self._levels(s, np.maximum)
            levels = np.concatenate([levels, np.full((levels.shape[0], 1), np.inf)], axis=1)
            subset_levels = levels[:, padded].min(axis=2)
            area, moment = tables(np.minimum(subset_levels, 1.0))
            return _ratio(matmul(moment, signs), matmul(area, signs))
        return clipped_max

    # ------------------------------------------------------------------ one sample
    def _build_single_sample(self):
        """Pure-Python tables for one input vector: numpy's per-call cost dominates there."""
        centroid = self._subsets is not None  # the fast centroid of the union
        if not (centroid or self.defuzzifier.weighted_mean) or not self.and_norm.minimum:
            return None
        if self._linear is not None:  # Takagi-Sugeno consequents: the batch path's arithmetic
            return None
        if any(term.trapezoid() is None for _, term in self._columns):
            return None
        per_input = []
        for i, name in enumerate(self.input_names):
            bank, start = self._banks[i]
            cols = start + bank.linear
            entries = []
            leaves_out = self.rule_inputs[:, i] == self._ones_column
            for k, col in enumerate(cols):
                masks = _bits((self.rule_inputs[:, i] == col) | leaves_out)  # the rules it can fire
                entries.append((float(bank.rise[k]), float(bank.rise_offset[k]),
                                float(bank.fall_slope[k]), float(bank.fall_offset[k]), masks, int(col)))
            per_input.append((entries, _bits(leaves_out)))
        tables = None
        if centroid:  # per subset: its first term, the others, sign, sorted m and the sums
            tables = []
            for k, c in enumerate(self._subsets):
                m, cum_m, cum_ym, cum_y = self._subset_tables.table(k)
                tables.append((c[0], list(c[1:]), 1.0 if len(c) % 2 else -1.0, m, cum_m, cum_ym,
                               cum_y, len(m), cum_y[len(m)]))
        ones = self._ones_column
        rule_cols = [[col for col in row if col != ones] for row in self.rule_inputs.tolist()]
        return (per_input, tables, rule_cols, self.rule_weight.tolist(), self.rule_output.tolist(),
                self.lows.tolist(), self.highs.tolist())

    def evaluate_one(self, *values: float) -> float:
        """One input vector -> one output, the same value as ``self([values])[0]``. The same
        inputs as the last call's (a controller reading the phase while the robot stands)
        are answered from memory, and so are earlier inputs of a rule base of one input
        (up to ``MAX_ANSWERS`` of them)."""
        if values == self._last_one[0]:
            return self._last_one[1]
        answers = self._answers
        value = answers.get(values) if answers is not None else None
        if value is None:
            if self._one is None:
                value = float(self(np.array([values], dtype=float))[0])
            else:
                value = self._evaluate_single(values)
            if answers is not None and len(answers) < MAX_ANSWERS:
                answers[values] = value
        self._last_one = (values, value)
        return value

    def _evaluate_single(self, values) -> float:
        per_input, tables, rule_cols, weights, rule_term, lows, highs = self._one
        mu = [0.0] * self._ones_column  # membership per term column (0 where it was not hit)
        candidates = -1
        for i, (entries, free) in enumerate(per_input):
            x = min(max(float(values[i]), lows[i]), highs[i])
            if x != x:
                return math.nan
            hits = free
            for rise, rise_offset, fall_slope, fall_offset, mask, col in entries:
                up = x * rise + rise_offset  # TermBank.ramps, one x at a time
                down = x * fall_slope + fall_offset
                m = up if up < down else down
                if m > 0.0:
                    mu[col] = m if m < 1.0 else 1.0
                    hits |= mask
            candidates &= hits
        if tables is None:  # the weighted mean
            return self._one_weighted_mean(candidates, mu, rule_cols, weights)
        levels = [0.0] * len(self.output_terms)
        for r, strength in self._fired(candidates, mu, rule_cols, weights):
            t = rule_term[r]
            if strength > levels[t]:
                levels[t] = strength
        area = moment = 0.0
        for first, others, sign, m, cum_m, cum_ym, cum_y, n, cum_y_n in tables:
            h = levels[first]
            for t in others:
                if levels[t] < h:
                    h = levels[t]
            if h <= 0.0:
                continue
            if h > 1.0:
                h = 1.0
            j = bisect_left(m, h)
            area += sign * (cum_m[j] + h * (n - j))
            moment += sign * (cum_ym[j] + h * (cum_y_n - cum_y[j]))
        return moment / area if area > _EMPTY_AREA else math.nan


    @staticmethod
    def _fired(candidates: int, mu: list, rule_cols, weights):
        """(rule, strength) of the ``candidates`` (a bit per rule), lowest first: the AND (min)
        of the memberships ``mu`` of its terms ``rule_cols`` times the weight, dust below
        ``_NEGLIGIBLE`` made 0."""
        while candidates:
            low = candidates & -candidates
            candidates ^= low
            r = low.bit_length() - 1
            strength = 1.0
            for col in rule_cols[r]:
                m = mu[col]
                if m < strength:
                    strength = m
            strength *= weights[r]
            yield r, (strength if strength >= _NEGLIGIBLE else 0.0)

    def _one_weighted_mean(self, candidates: int, mu: list, rule_cols, weights) -> float:
        """The weighted mean (wavg) of one sample from its candidate rules: the strengths in
        plain floats, the mean by the same numpy calls as its batch form (the same bits)."""
        strengths = [0.0] * self.n_rules
        for r, strength in self._fired(candidates, mu, rule_cols, weights):
            strengths[r] = strength
        s = np.array([strengths])
        total = s.sum(axis=1)
        if not total[0] > 0:
            return math.nan
        return float((matmul(s, self.rule_centre) / total)[0])


def _bits(flags: np.ndarray) -> int:
    """The integer whose bit r is flags[r]."""
    return int.from_bytes(np.packbits(flags, bitorder="little").tobytes(), "little")


def _table_bytes(tables: int, points: int) -> int:
    """What _ClipTables holds for that many tables over the grid (three cumulated arrays)."""
    return 3 * 8 * tables * (points + 1)


def _fits(rule_base: RuleBase, elements: int, what: str, path: tuple) -> None:
    """A located RuleBaseError if an array of ``elements`` floats exceeds the engine's budget."""
    if 8 * elements > _TABLE_BYTES:
        raise rule_base.error(f"{what} would take {8 * elements / 2 ** 20:,.0f} MB: the engine "
                              f"holds at most {_TABLE_BYTES // 2 ** 20} MB in one table (fewer terms, "
                              "rules or grid points)", path)


def _ratio(numerator: np.ndarray, denominator: np.ndarray) -> np.ndarray:
    positive = denominator > _EMPTY_AREA
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(positive, numerator / np.where(positive, denominator, 1.0), np.nan)
