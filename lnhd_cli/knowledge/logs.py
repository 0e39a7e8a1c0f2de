"""Sensor logs: CSV with ``#`` metadata and cells in any form of docs/formats.md ("Fuzzy numbers").

A column is stored as closed intervals ``[low, high]`` for every crisp or
interval cell (a crisp number has low == high), NaN where the cell is missing,
and a side table of the few cells that are fuzzy numbers or words. Matching a
column with a term is then one vectorized call for the crisp and interval rows
plus a cached possibility per distinct fuzzy cell.

A purely numeric body (numbers and empty cells) is read by numpy in C; any
other body is read row by row, so that a bad cell is reported by line and column.
Crisp values and intervals are clipped to their variable's range, as in inference.
"""

from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass, field

import numpy as np

from lnhd_cli.errors import DataError, FuzzyNumberError
from lnhd_cli.fuzzy.numbers import (FuzzyNumber, TermBank, interval_possibility, looks_like_number,
                                    parse_fuzzy_number, possibility, read_number)
from lnhd_cli.fuzzy.rulebase import RuleBase, Variable

_NUMERIC_CHARS = {ord(c): None for c in "0123456789eE+-., \t\r\n"}
_EMPTY_FIELD = re.compile(r"(?:(?<=,)|^)[ \t]*(?=,|\r?$)", re.M)
_NAME = re.compile(r"^[A-Za-z_][\w.\-]*$")


@dataclass
class Column:
    """One variable's cells: intervals for crisp data, a side table for fuzzy cells."""

    name: str
    low: np.ndarray
    high: np.ndarray
    fuzzy: dict[int, FuzzyNumber] = field(default_factory=dict)  # row -> datum (words resolved)

    def present(self) -> np.ndarray:
        """Boolean per row: is the cell there (not missing)?"""
        mask = ~np.isnan(self.low)
        if self.fuzzy:
            mask[list(self.fuzzy)] = True
        return mask

    def match(self, var: Variable) -> np.ndarray:
        """(rows, terms) possibility of every cell with every term of ``var``."""
        lo, hi = var.range
        low, high = np.clip(self.low, lo, hi), np.clip(self.high, lo, hi)
        present = ~np.isnan(low)
        if self.low is self.high or np.array_equal(low, high, equal_nan=True):  # crisp: fast path
            result = TermBank(list(var.terms.values()))(np.where(present, low, lo))
            result[~present] = 0.0
        else:
            result = np.zeros((len(low), len(var.terms)))
            for k, term in enumerate(var.terms.values()):
                result[present, k] = interval_possibility(low[present], high[present], term)
        cache: dict[FuzzyNumber, np.ndarray] = {}
        for row, datum in self.fuzzy.items():
            if datum not in cache:
                cache[datum] = np.array([possibility(datum, t) for t in var.terms.values()])
            result[row] = cache[datum]
        return result

    def best_match(self, var: Variable, chunk: int = 1 << 15) -> tuple[np.ndarray, np.ndarray]:
        """Per row: the index of the best-matching term of ``var`` and that possibility.

        Equal to ``argmax`` / ``max`` of :meth:`match`; for crisp columns it works in
        chunks and never holds the whole (rows, terms) matrix.
        """
        if self.low is not self.high or self.fuzzy:
            m = self.match(var)
            index = m.argmax(axis=1)
            return index, np.take_along_axis(m, index[:, None], axis=1)[:, 0]
        lo, hi = var.range
        bank = TermBank(list(var.terms.values()))
        index = np.empty(len(self.low), dtype=np.int64)
        degree = np.empty(len(self.low))
        for start in range(0, len(self.low), chunk):
            x = self.low[start:start + chunk]
            present = ~np.isnan(x)
            best, value = bank.best(np.clip(np.where(present, x, lo), lo, hi))
            index[start:start + chunk] = best
            degree[start:start + chunk] = np.where(present, value, 0.0)
        return index, degree


@dataclass
class Log:
    """A sensor log read against a rule base's variables."""

    file: str
    meta: dict[str, str]
    columns: dict[str, Column]
    rows_read: int
    rows_missing: int
    ignored_columns: list[str]
    usable: np.ndarray  # bool per row: every needed cell present

    @property
    def kind(self) -> str | None:
        """``DD``, ``ID`` or None: the ``# kind:`` line (or the kind it was read as)."""
        return self.meta.get("kind")

    @property
    def reliability(self) -> float:
        """The ``# reliability:`` line, 1 when absent."""
        return float(self.meta.get("reliability", 1.0))


def pooled(logs: list[Log]) -> Log:
    """Several logs read against one rule base as one log: their rows one after another.

    The logs must agree on their kind and reliability (a reliability is a log's, not a
    row's: logs that differ are extracted apart and fused with their reliabilities).
    """
    if len(logs) == 1:
        return logs[0]
    first = logs[0]
    for log in logs[1:]:
        for what, mine, theirs in (("kind", first.kind, log.kind),
                                   ("reliability", first.reliability, log.reliability)):
            if mine != theirs:
                raise DataError(f"{what} {theirs} differs from {first.file}'s {mine}: logs are "
                                "pooled only when they agree (extract them apart and fuse the "
                                "rule bases, with a reliability each)", file=log.file)
    columns = {}
    for name in first.columns:
        fuzzy, offset = {}, 0
        for log in logs:
            fuzzy.update({row + offset: datum for row, datum in log.columns[name].fuzzy.items()})
            offset += log.rows_read
        low = np.concatenate([log.columns[name].low for log in logs])
        crisp = all(log.columns[name].low is log.columns[name].high for log in logs)
        high = low if crisp else np.concatenate([log.columns[name].high for log in logs])
        columns[name] = Column(name, low, high, fuzzy)  # crisp: one array, the fast path
    return Log(file=" + ".join(log.file for log in logs), meta=dict(first.meta), columns=columns,
               rows_read=sum(log.rows_read for log in logs),
               rows_missing=sum(log.rows_missing for log in logs),
               ignored_columns=list(dict.fromkeys(c for log in logs for c in log.ignored_columns)),
               usable=np.concatenate([log.usable for log in logs]))


class Metadata(dict):
    """``# key: value`` lines as a mapping; ``lines`` gives each key's line number."""

    def __init__(self):
        super().__init__()
        self.lines: dict[str, int] = {}


def split_header(text: str, file: str) -> tuple[dict[str, str], list[str], str, int]:
    """Metadata, column names, the body text and the line number the body starts on.

    Scans only up to the header, so a million-row body is never split into lines here.
    A key given twice is an error; a byte-order mark before the first line is dropped.
    """
    if text.startswith("\ufeff"):
        text = text[1:]
    text = _lf_line_breaks(text)
    meta = Metadata()
    offset, line_no = 0, 1
    while True:
        end = text.find("\n", offset)
        line = text[offset:] if end < 0 else text[offset:end]
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            break
        if stripped.startswith("#"):
            key, sep, value = stripped[1:].partition(":")
            if sep and key.strip():
                key = key.strip().lower()
                if key in meta:
                    raise DataError(f"metadata {key} is given twice (first on line "
                                    f"{meta.lines[key]})", file=file, line=line_no, column=1)
                meta[key] = value.strip()
                meta.lines[key] = line_no
        if end < 0:
            raise DataError("no header line with column names", file=file,
                            line=max(1, line_no - (0 if line else 1)))
        offset, line_no = end + 1, line_no + 1
    if line.count('"') % 2:
        raise DataError("the header has an unclosed quote", file=file, line=line_no)
    header = [h.strip() for h in next(csv.reader([line]))]
    if any(not h for h in header):
        raise DataError("the header has an empty column name", file=file, line=line_no)
    seen = set()
    for position, name in enumerate(header):
        if name in seen:
            raise DataError(f"column '{name}' appears twice", file=file, line=line_no,
                            column=position + 1)
        seen.add(name)
    body = "" if end < 0 else text[end + 1:]
    return meta, header, body, line_no + 1


def _lf_line_breaks(text: str) -> str:
    """Lines may end in LF, CRLF or a CR alone (old Mac software): a lone CR becomes LF, as
    numpy's and the csv module's readers take it, so that line numbers count it too."""
    if "\r" not in text or text.count("\r") == text.count("\r\n"):
        return text
    return re.sub(r"\r(?!\n)", "\n", text)


def read_metadata(text: str, file: str) -> dict[str, str]:
    """The checked ``# key: value`` lines of a log (kind upper-cased), without reading its body."""
    meta = split_header(text, file)[0]
    _check_meta(meta, file)
    return meta


def _check_meta(meta: dict[str, str], file: str) -> None:
    lines = getattr(meta, "lines", {})
    if "kind" in meta:
        meta["kind"] = meta["kind"].upper()
        if meta["kind"] not in ("DD", "ID"):
            shown = f"'{meta['kind']}' is not DD or ID" if meta["kind"] else "empty: use DD or ID"
            raise DataError(f"metadata kind: {shown}", file=file, line=lines.get("kind"), column=1)
    if "reliability" in meta:
        try:
            value = read_number(meta["reliability"])  # the one number rule: no '0.2_5', no '０.５'
        except FuzzyNumberError:
            value = None
        if value is None or not 0.0 <= value <= 1.0:
            raise DataError(f"metadata reliability: '{meta['reliability']}' is not a number "
                            "in [0, 1]", file=file, line=lines.get("reliability"), column=1)


# separators other tools write a "CSV" with (a spreadsheet's export, a locale's): named when
# a header holds one, as lnhd reads the comma only
_OTHER_SEPARATORS = {"\t": "tabs", ";": "semicolons"}


def check_columns(header: list[str], needed, file: str, line: int, what: str = "column") -> None:
    """A located DataError naming every one of ``needed`` the header lacks (``what``: the
    word for them) and, when a missing name is inside a header name between tabs or
    semicolons, that the file is separated by them where a CSV's separator is a comma."""
    missing = [name for name in needed if name not in header]
    if not missing:
        return
    names = f"missing {what}{'s' if len(missing) > 1 else ''} {', '.join(missing)}"
    for separator, called in _OTHER_SEPARATORS.items():
        joined = next((name for name in header if separator in name
                       and set(missing) & {part.strip() for part in name.split(separator)}), None)
        if joined is not None:
            shown = joined.replace("\t", "\\t")
            raise DataError(f"{names}: the header's '{shown}' is separated by {called}, but a "
                            "CSV's separator is a comma", file=file, line=line)
    raise DataError(f"{names} (columns are {', '.join(header)})", file=file, line=line)


def read_numeric_table(text: str, file: str, columns: list[str] | None = None
                       ) -> tuple[dict[str, str], list[str], np.ndarray, int]:
    """A CSV of numbers (empty or nan cells -> NaN): metadata, header, (rows, columns) array.

    With ``columns`` those columns must be there (a :func:`check_columns` error, before any
    row is read) and only they must hold numbers; the others are NaN in the array.
    """
    meta, header, body, first_line = split_header(text, file)
    _check_meta(meta, file)
    if columns is not None:
        check_columns(header, columns, file, first_line - 1, what="input column")
    if _blank(body):
        return meta, header, np.zeros((0, len(header))), first_line
    if _is_numeric_body(body):
        array = _fast_numeric(body, len(header))
        if array is not None:
            return meta, header, array, first_line
    array = np.full((0, len(header)), np.nan)
    rows = []
    wanted = [col for col, name in enumerate(header) if columns is None or name in columns]
    for line_no, row in _rows(body, first_line, len(header), file):
        values = [np.nan] * len(header)
        for col in wanted:
            try:
                value = read_number(row[col])
            except FuzzyNumberError as exc:
                raise DataError(f"column {header[col]}: {exc.message}", file=file,
                                line=line_no, column=col + 1) from None
            values[col] = np.nan if value is None else value
        rows.append(values)
    if rows:
        array = np.array(rows, dtype=float)
    return meta, header, array, first_line


def _blank(body: str) -> bool:
    return not body or body.isspace()


def _is_numeric_body(body: str) -> bool:
    """Only digits, signs, dots, exponents, commas and whitespace (str.translate is fast C)."""
    return not body.translate(_NUMERIC_CHARS)


def _fast_numeric(body: str, width: int) -> np.ndarray | None:
    """numpy's C reader; empty cells become NaN. None when it can't: the slow path says why."""
    try:
        array = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2, dtype=float)
    except ValueError:
        try:  # empty cells: fill them in and try once more
            array = np.loadtxt(io.StringIO(_EMPTY_FIELD.sub("nan", body)), delimiter=",",
                               ndmin=2, dtype=float)
        except ValueError:
            return None
    if array.shape[1] != width or np.isinf(array).any():
        return None  # the row-by-row reader names the cell
    return array


def table_rows(text: str, file: str) -> list[list[str]]:
    """The body's rows as cell texts, CSV quoting honoured (a quoted cell may span lines)."""
    _, header, body, first_line = split_header(text, file)
    return [row for _, row in _rows(body, first_line, len(header), file)]


def csv_line(cells: list[str]) -> str:
    """One CSV row, cells quoted where CSV needs it (a comma, a quote, a line break)."""
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerow(cells)  # the terminator's \n gets quoted too
    return out.getvalue()[:-1]


def _rows(body: str, first_line: int, width: int, file: str):
    reader = csv.reader(io.StringIO(body, newline=""), strict=True)
    done = 0  # lines read so far: a quoted cell may span several
    while True:
        line_no = first_line + done
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            message = str(exc).replace("unexpected end of data", "a quoted cell is not closed")
            raise DataError(f"bad CSV: {message}", file=file, line=line_no) from None
        done = reader.line_num
        if not row or (len(row) == 1 and not row[0].strip()):
            continue
        if len(row) != width:
            raise DataError(f"row has {len(row)} cells, the header has {width}", file=file,
                            line=line_no)
        yield line_no, row


def read_log(text: str, file: str, rule_base: RuleBase, *, kind: str | None = None) -> Log:
    """Read a sensor log whose columns name the rule base's inputs and output."""
    meta, header, body, first_line = split_header(text, file)
    _check_meta(meta, file)
    if kind is not None:
        meta["kind"] = kind.upper()
    variables = rule_base.variables
    check_columns(header, variables, file, first_line - 1)
    ignored = [name for name in header if name not in variables]
    wanted = {name: header.index(name) for name in variables}
    if not _blank(body) and _is_numeric_body(body):
        array = _fast_numeric(body, len(header))
        if array is not None:
            columns = {}
            for name, i in wanted.items():
                values = np.ascontiguousarray(array[:, i])
                columns[name] = Column(name, values, values)  # crisp: low is high
            return _finish(file, meta, columns, len(array), ignored)
    cells = {name: [] for name in variables}
    fuzzy: dict[str, dict[int, FuzzyNumber]] = {name: {} for name in variables}
    cache: dict[tuple[str, str], tuple[float, float] | FuzzyNumber] = {}
    count = 0
    for line_no, row in _rows(body, first_line, len(header), file):
        for name, position in wanted.items():
            text_cell = row[position].strip()
            if not text_cell or text_cell.lower() == "nan":  # missing
                cells[name].append((np.nan, np.nan))
                continue
            key = (name, text_cell)
            if key not in cache:
                cache[key] = _parse_cell(text_cell, variables[name], file, line_no, position)
            value = cache[key]
            if isinstance(value, FuzzyNumber):
                fuzzy[name][count] = value
                cells[name].append((np.nan, np.nan))
            else:
                cells[name].append(value)
        count += 1
    columns = {}
    for name in variables:
        pairs = np.array(cells[name], dtype=float).reshape(-1, 2)
        columns[name] = Column(name, pairs[:, 0].copy(), pairs[:, 1].copy(), fuzzy[name])
    return _finish(file, meta, columns, count, ignored)


def _parse_cell(text: str, var: Variable, file: str, line: int, position: int):
    # a cell that starts like a number (a digit of any script, a sign, a dot) can only be one:
    # the one number rule says whether it is (no '1_0', no '１')
    if text[0] in "+-." or text[0].isdecimal() or looks_like_number(text):
        try:
            value = read_number(text)
        except FuzzyNumberError as exc:
            raise DataError(f"column {var.name}: {exc.message}", file=file, line=line,
                            column=position + 1) from None
        return (np.nan, np.nan) if value is None else (value, value)
    try:
        datum = parse_fuzzy_number(text, data=True)
    except FuzzyNumberError as exc:
        if _NAME.match(text):
            if text in var.terms:
                return var.terms[text]
            raise DataError(f"column {var.name}: unknown term '{text}': terms are "
                            f"{', '.join(var.terms)}", file=file, line=line,
                            column=position + 1) from None
        raise DataError(f"column {var.name}: {exc.message}", file=file, line=line,
                        column=position + 1) from None
    if datum.interval_datum:  # a number or [a, b]: held as its bounds
        return (datum.params[0], datum.params[-1])
    return datum


def _finish(file, meta, columns, rows, ignored) -> Log:
    usable = np.ones(rows, dtype=bool)
    for column in columns.values():
        usable &= column.present()
    return Log(file=file, meta=meta, columns=columns, rows_read=rows,
               rows_missing=int(rows - usable.sum()), ignored_columns=ignored, usable=usable)


FOOT_COLUMN = "foot"  # the support-foot column a mirrored rule base's log must carry


def read_log_in_frame(text: str, file: str, rule_base: RuleBase, *, kind: str | None = None) -> Log:
    """:func:`read_log`, then, for a rule base whose output says ``mirror: foot``, rows of
    steps on the right foot (``foot`` < 0) reflected into the left-foot frame the rules
    are written in: the channels a mirror reflects (Y, DY) and the output change sign."""
    from lnhd_cli.robot.channels import CHANNELS

    out = rule_base.output
    if out.mirror is None:
        return read_log(text, file, rule_base, kind=kind)
    foot = Variable(name=FOOT_COLUMN, range=(-1.0, 1.0),
                    terms={"R": FuzzyNumber("tri", (-1, -1, 0)), "L": FuzzyNumber("tri", (0, 1, 1))})
    if FOOT_COLUMN in rule_base.inputs:
        raise DataError(f"a mirrored rule base reads the support foot itself; it cannot also "
                        f"take {FOOT_COLUMN} as an input", file=file)
    with_foot = rule_base.replace(inputs={**rule_base.inputs, FOOT_COLUMN: foot}, rules=[])
    log = read_log(text, file, with_foot, kind=kind)
    side = log.columns.pop(FOOT_COLUMN)
    if side.fuzzy:
        row = min(side.fuzzy)
        raise DataError(f"column {FOOT_COLUMN}: the support foot must be a number (1 left, "
                        f"-1 right), not {side.fuzzy[row]}", file=file)
    right = side.low < 0
    for name in [n for n in CHANNELS.mirrored if n in rule_base.inputs] + [out.name]:
        column = log.columns[name]
        low, high = column.low.copy(), column.high.copy()
        low[right], high[right] = -column.high[right], -column.low[right]
        fuzzy = {r: (d.negated() if right[r] else d) for r, d in column.fuzzy.items()}
        log.columns[name] = Column(name, low, high, fuzzy)
    return log
