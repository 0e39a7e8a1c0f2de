"""Rule extraction from sensor logs: the numerical-data fuzzy rule base (NFRB).

Against a schema rule base (its variables and terms; its rules are ignored):

- ``direct`` (Wang and Mendel 1992): each usable row matches, for every
  variable, the term of highest possibility; that gives one candidate rule whose
  degree is the product of those possibilities times the log's reliability.
  Rows with the same antecedent cell and different consequents are resolved by
  keeping the consequent of highest degree. A rule's raw degree is the highest
  degree among the rows behind it (its support).
- ``heuristic``: a row counts toward every (cell, consequent) whose terms it
  matches with possibility >= ``threshold`` for every variable, with the same
  product degree; a candidate's degree aggregates its rows by ``sum`` (a
  weighted vote, the default), ``mean`` or ``max``; each cell keeps its
  candidate of highest aggregated degree.

In both, DOBs are the raw degrees divided by the largest one, so the best-
supported rule has DOB 1 and all lie in [0, 1]. Every rule's ``meta`` holds its
support (rows), raw degree and how many rows in its cell disagreed; the rule
base's ``meta`` lists the antecedent cells the data never reached.
"""

from __future__ import annotations

import itertools

import numpy as np

from lnhd_cli.errors import DataError, InputError, mention
from lnhd_cli.fuzzy.rulebase import Rule, RuleBase
from lnhd_cli.knowledge.logs import Log, pooled, read_log_in_frame, read_metadata

METHODS = ("direct", "heuristic")
AGGREGATES = ("sum", "mean", "max")
LOG_KINDS = ("DD", "ID")


class RuleExtractor:
    """Extract a rule base from logs, in the scikit-learn manner.

    Hyperparameters are stored by ``__init__`` and checked by :meth:`fit`;
    the result is in ``rule_base_`` and the bookkeeping in ``report_``.
    """

    def __init__(self, method: str = "direct", threshold: float = 0.5, aggregate: str = "sum"):
        self.method = method
        self.threshold = threshold
        self.aggregate = aggregate

    def fit(self, log: Log, schema: RuleBase) -> "RuleExtractor":
        """Extract the NFRB of ``log`` over the variables and terms of ``schema``.

        Sets ``rule_base_`` (a DR for a DD log, an IR for an ID log, ``source: data``)
        and ``report_`` (rows read, used, missing and unmatched; cells never reached).
        """
        if self.method not in METHODS:
            raise InputError(f"unknown method '{self.method}': use direct or heuristic")
        if self.aggregate not in AGGREGATES:
            raise InputError(f"unknown aggregate '{self.aggregate}': use sum, mean or max")
        if not 0.0 < self.threshold <= 1.0:
            raise InputError(f"threshold {self.threshold} is outside (0, 1]")
        names = schema.input_names
        out = schema.output
        rows = np.flatnonzero(log.usable)
        sizes = [len(schema.inputs[n].terms) for n in names]
        candidates, unmatched = self._candidates(log, schema, rows, sizes)
        cell_codes, consequents, raw, support, disagree = candidates
        _check_not_empty(log, len(rows), int(unmatched), len(cell_codes))
        raw = raw * log.reliability
        top = raw.max() if len(raw) else 0.0
        rules = []
        strides = _strides(sizes)
        for code, cons, degree, count, against in zip(cell_codes, consequents, raw, support, disagree):
            cell = _decode(int(code), strides, sizes)
            antecedent = {n: schema.inputs[n].term_names[k] for n, k in zip(names, cell)}
            rules.append(Rule(antecedent=antecedent, consequent=out.term_names[int(cons)],
                              dob=float(degree / top) if top > 0 else 0.0,
                              meta={"support": int(count), "raw": round(float(degree), 12),
                                    "disagreeing": int(against)}))
        reached = {int(c) for c in cell_codes}
        unreached = [dict(zip(names, cell)) for code, cell in enumerate(
            itertools.product(*(schema.inputs[n].term_names for n in names)))
            if code not in reached]
        kind = "DR" if (log.kind or log_kind_for(schema)) == "DD" else "IR"
        self.report_ = {
            "file": log.file, "method": self.method, "rows_read": log.rows_read,
            "rows_missing": log.rows_missing, "rows_unmatched": int(unmatched),
            "rows_used": int(len(rows) - unmatched), "reliability": log.reliability,
            "rules": len(rules), "cells": int(np.prod(sizes)), "unreached": unreached,
            "ignored_columns": log.ignored_columns,
        }
        if self.method == "heuristic":
            self.report_.update(threshold=self.threshold, aggregate=self.aggregate)
        meta = {"extracted_from": log.file, "method": self.method,
                "rows_used": self.report_["rows_used"], "rows_missing": log.rows_missing,
                "reliability": log.reliability, "unreached": unreached}
        if self.method == "heuristic":
            meta.update(threshold=self.threshold, aggregate=self.aggregate)
        self.rule_base_ = schema.replace(
            name=f"{schema.name}-nfrb", kind=kind, source="data",
            description=f"Rules extracted from {log.file} ({self.method} matching).",
            rules=rules, meta=meta)
        return self


    def _candidates(self, log: Log, schema: RuleBase, rows: np.ndarray, sizes: list[int]):
        """Each cell's best candidate rule from the usable ``rows``, and the rows matching
        no term."""
        names, out = schema.input_names, schema.output
        if self.method == "direct":
            best = [log.columns[n].best_match(schema.variables[n]) for n in [*names, out.name]]
            if len(rows) != log.rows_read:  # the row selection (a copy) only where rows are missing
                best = [(index[rows], degree[rows]) for index, degree in best]
            return _direct(best[:-1], best[-1], sizes, len(out.terms))
        matches = [log.columns[n].match(schema.inputs[n])[rows] for n in names]
        out_match = log.columns[out.name].match(out)[rows]
        return _heuristic(matches, out_match, sizes, self.threshold, self.aggregate)


def _check_not_empty(log: Log, usable: int, unmatched: int, rules: int) -> None:
    """An extraction that yields no rule is an error that says why, not an empty rule base."""
    if log.rows_read == 0:
        raise DataError("no data rows after the header: nothing to extract rules from",
                        file=log.file)
    if usable == 0:
        raise DataError(f"every one of the {log.rows_read} rows has a missing cell (empty or nan): "
                        "nothing to extract rules from", file=log.file)
    if rules == 0:
        raise DataError(f"none of the {usable} complete rows matches the schema's terms "
                        f"({unmatched} match no term): no rules", file=log.file)


def log_kind_for(schema: RuleBase) -> str:
    """The kind of log that goes with a rule base: DD with DR, ID with IR."""
    return "DD" if schema.kind == "DR" else "ID"


def check_log_kind(schema: RuleBase, declared: str | None, requested: str | None, *,
                   log_file: str, schema_file: str) -> list[str]:
    """Check the kind a log says (``# kind:``) and the kind asked for (``requested``) against
    the schema's kind; a mismatch is an :class:`InputError`. Returns warnings."""
    wanted = log_kind_for(schema)
    declared = declared.upper() if declared else None
    if requested is None:
        if declared is not None and declared != wanted:
            raise InputError(f"{log_file} has kind {declared}, but {schema_file} is a {schema.kind} "
                             f"rule base: {wanted} logs go with {schema.kind} rules (an ID log "
                             f"reads as DD against an inverted rule base with {mention('kind')} DD)")
        return []
    if requested.upper() not in LOG_KINDS:
        raise InputError(f"{requested}: use DD or ID", field="kind")
    requested = requested.upper()
    if requested != wanted:
        raise InputError(f"{requested} does not go with the {schema.kind} rule base "
                         f"{schema_file}: use {mention('kind')} {wanted}", field="kind")
    if declared is not None and declared != requested:
        return [f"{log_file} says kind {declared}; read as {requested} (columns by name)"]
    return []


def extract_log(text: str | list[tuple[str, str]], file: str | None, schema: RuleBase, *,
                schema_file: str, kind: str | None = None, method: str = "direct",
                threshold: float = 0.5, aggregate: str = "sum") -> tuple[RuleExtractor, list[str]]:
    """``lnhd extract`` as one call: read the log text against ``schema`` (in the
    left-foot frame where its output says ``mirror: foot``) and fit. ``text`` may be a
    list of (text, file) logs instead, pooled into one (:func:`~lnhd_cli.knowledge.logs.pooled`).

    Returns the fitted :class:`RuleExtractor` and the warnings for the user, who sees
    them only once the extraction succeeded (an error stays one line).
    """
    sources = [(text, file)] if isinstance(text, str) else list(text)
    warnings, logs = [], []
    for log_text, log_file in sources:
        declared = read_metadata(log_text, log_file).get("kind")
        warnings += check_log_kind(schema, declared, kind, log_file=log_file,
                                   schema_file=schema_file)
        log = read_log_in_frame(log_text, log_file, schema, kind=kind)
        if log.ignored_columns:
            warnings.append(f"{log_file}: columns not in the schema are ignored: "
                            f"{', '.join(log.ignored_columns)}")
        logs.append(log)
    extractor = RuleExtractor(method=method, threshold=threshold, aggregate=aggregate).fit(
        pooled(logs), schema)
    return extractor, warnings


def summary(report: dict) -> str:
    """One sentence on an extraction: rows used of read, rules, cells never reached."""
    return (f"{report['file']}: {report['rows_used']} rows used of {report['rows_read']} "
            f"({report['rows_missing']} with missing cells, {report['rows_unmatched']} matching "
            f"no term); {report['rules']} rules; {len(report['unreached'])} of {report['cells']} "
            "cells never reached")


def _strides(sizes: list[int]) -> np.ndarray:
    strides = np.ones(len(sizes), dtype=np.int64)
    for i in range(len(sizes) - 2, -1, -1):
        strides[i] = strides[i + 1] * sizes[i + 1]
    return strides


def _decode(code: int, strides, sizes) -> list[int]:
    return [(code // int(s)) % n for s, n in zip(strides, sizes)]


def _resolve(cells, consequents, degrees, n_out, aggregate="max"):
    """Group rows by (cell, consequent), aggregate their degrees, keep each cell's best."""
    if len(cells) == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, np.zeros(0), empty, empty
    pair = cells * n_out + consequents
    top = int(pair.max()) + 1
    if top <= 4 * len(pair) + 1024:  # small code space: bincount instead of sorting
        present = np.bincount(pair, minlength=top) > 0
        keys = np.flatnonzero(present)
        inverse = (np.cumsum(present) - 1)[pair]
    else:
        keys, inverse = np.unique(pair, return_inverse=True)
    count = np.bincount(inverse, minlength=len(keys))
    if aggregate == "max":
        value = np.zeros(len(keys))
        np.maximum.at(value, inverse, degrees)
    else:
        value = np.bincount(inverse, weights=degrees, minlength=len(keys))
        if aggregate == "mean":
            value = value / count
    key_cells, key_cons = keys // n_out, keys % n_out
    # per cell: the candidate of highest value (ties: the lower consequent index)
    order = np.lexsort((key_cons, -value, key_cells))
    first = np.ones(len(order), dtype=bool)
    first[1:] = key_cells[order][1:] != key_cells[order][:-1]
    chosen = order[first]
    cell_total = np.bincount(key_cells, weights=count, minlength=int(key_cells.max()) + 1)
    disagree = cell_total[key_cells[chosen]] - count[chosen]
    return key_cells[chosen], key_cons[chosen], value[chosen], count[chosen], disagree.astype(np.int64)


def _direct(best_inputs, best_output, sizes, n_out):
    """Wang-Mendel: one candidate per row from its best-matching terms."""
    out_best, degree = best_output
    degree = degree.copy()
    strides = _strides(sizes)
    cells = np.zeros(len(degree), dtype=np.int64)
    for (index, value), stride in zip(best_inputs, strides):
        degree *= value
        cells += index * stride
    matched = degree > 0
    if matched.all():
        result = _resolve(cells, out_best, degree, n_out, "max")
    else:
        result = _resolve(cells[matched], out_best[matched], degree[matched], n_out, "max")
    return result, int((~matched).sum())


def _heuristic(matches, out_match, sizes, threshold, aggregate):
    strides = _strides(sizes)
    n_out = out_match.shape[1]
    cells, consequents, degrees = [], [], []
    counted = np.zeros(out_match.shape[0], dtype=bool)
    # a loop over cells and output terms, each vectorized over all rows
    for combo in itertools.product(*(range(n) for n in sizes)):
        degree = np.ones(out_match.shape[0])
        for m, k in zip(matches, combo):
            degree = degree * np.where(m[:, k] >= threshold, m[:, k], 0.0)
        if not degree.any():
            continue
        code = int(sum(k * int(s) for k, s in zip(combo, strides)))
        for t in range(n_out):
            d = degree * np.where(out_match[:, t] >= threshold, out_match[:, t], 0.0)
            hit = np.flatnonzero(d > 0)
            if len(hit):
                counted[hit] = True
                cells.append(np.full(len(hit), code, dtype=np.int64))
                consequents.append(np.full(len(hit), t, dtype=np.int64))
                degrees.append(d[hit])
    if not cells:
        return _resolve(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), n_out), \
            int((~counted).sum())
    result = _resolve(np.concatenate(cells), np.concatenate(consequents), np.concatenate(degrees),
                      n_out, aggregate)
    return result, int((~counted).sum())
