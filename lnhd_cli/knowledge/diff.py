"""Two rule bases over the same inputs, rule by rule (``lnhd diff``; docs/cli.md).

Rules are paired by antecedent (the k-th rule with an antecedent in A with the
k-th with that antecedent in B); a rule without a partner is ``removed`` (only
in A) or ``added`` (only in B). Each pair says its consequent before and after,
as the term's name and its value (the term's centre, its mean of maximum inside
the output's range) in the output's unit, and its DOB before and after.
"""

from __future__ import annotations

import math

from lnhd_cli.errors import MismatchError, shown_name
from lnhd_cli.fuzzy.rulebase import RuleBase, condition_text
from lnhd_cli.knowledge.fuse import check_same_variables

STATUSES = ("same", "changed", "removed", "added")


def diff_rule_bases(before: RuleBase, after: RuleBase, labels: tuple[str, str] = ("A", "B")) -> dict:
    """The rule-by-rule comparison as plain data (what ``lnhd diff`` prints as JSON).

    Raises :class:`MismatchError` naming the difference when the two have other
    inputs (names, ranges or terms), another kind or another output variable or unit.
    """
    check_same_variables([before, after], list(labels), outputs=False)
    if before.output.unit != after.output.unit:
        raise MismatchError(f"unit of {before.output.name} differs: {labels[0]} has "
                            f"{before.output.unit or 'none'}; {labels[1]} has "
                            f"{after.output.unit or 'none'}")
    inputs = before.input_names
    partners: dict[tuple, list[int]] = {}
    for j, rule in enumerate(after.rules):
        partners.setdefault(rule.key(inputs), []).append(j)
    rows, paired = [], set()
    for i, rule in enumerate(before.rules):
        waiting = partners.get(rule.key(inputs), [])
        j = waiting.pop(0) if waiting else None
        paired.add(j)
        rows.append(_row(before, i, after, j))
    rows += [_row(before, None, after, j) for j in range(len(after.rules)) if j not in paired]
    counts = {status: sum(r["status"] == status for r in rows) for status in STATUSES}
    out = before.output
    return {"a": labels[0], "b": labels[1],
            "output": {"name": out.name, "unit": out.unit, "range_a": list(out.range),
                       "range_b": list(after.output.range),
                       "display_scale": display_scale(out.range, after.output.range)},
            "rules": rows, "counts": counts}


def _row(before: RuleBase, i: int | None, after: RuleBase, j: int | None) -> dict:
    sides = [_consequent(before, i), _consequent(after, j)]
    rule = before.rules[i] if i is not None else after.rules[j]
    if i is None or j is None:
        status = "added" if i is None else "removed"
    else:
        status = "same" if sides[0] == sides[1] else "changed"
    return {"status": status, "rule_a": None if i is None else i + 1,
            "rule_b": None if j is None else j + 1, "if": dict(rule.antecedent),
            "before": sides[0], "after": sides[1]}


def _consequent(base: RuleBase, index: int | None) -> dict | None:
    if index is None:
        return None
    rule = base.rules[index]
    at = base.output.term_names.index(rule.consequent)
    return {"term": rule.consequent, "value": base.output.centres()[at], "dob": rule.dob}


def display_scale(*ranges: tuple[float, float]) -> float:
    """The power of a thousand that shows the largest end of the ranges as 1 to 999."""
    largest = max(abs(v) for r in ranges for v in r)
    return 1000.0 ** math.floor(math.log10(largest) / 3) if largest > 0 else 1.0


def diff_summary(diff: dict) -> str:
    """One line: how many rules are the same, changed, removed and added."""
    c = diff["counts"]
    return (f"{len(diff['rules'])} rules: {c['changed']} changed, {c['same']} same, "
            f"{c['removed']} removed, {c['added']} added")


def diff_markdown(diff: dict) -> str:
    """The comparison as a Markdown table under a line naming the files and the scale."""
    out = diff["output"]
    show = _Values(out)
    ra, rb = show.span(out["range_a"]), show.span(out["range_b"])
    ranges = f"range {ra} in both" if ra == rb else f"range {ra} in A, {rb} in B"
    lines = [f"A: {diff['a']}; B: {diff['b']}. Values of {out['name']} in {show.unit}; {ranges}.",
             "", "| rule (A / B) | IF | THEN in A | THEN in B | change | DOB in A | DOB in B |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in diff["rules"]:
        a, b = r["before"], r["after"]
        number = " / ".join("-" if n is None else str(n) for n in (r["rule_a"], r["rule_b"]))
        lines.append(f"| {number} | {condition_text(r['if']) or '(always)'} | {show.then(a)} | "
                     f"{show.then(b)} | {show.change(r)} | {_dob(a)} | {_dob(b)} |")
    lines += ["", diff_summary(diff) + "."]
    return "\n".join(lines) + "\n"


class _Values:
    """Values of the output in the display scale, with as many decimals as the range needs
    for four significant digits at its largest end."""

    def __init__(self, output: dict):
        self.scale = output["display_scale"]
        largest = max(abs(v) for v in (*output["range_a"], *output["range_b"])) / self.scale
        self.digits = max(0, 3 - math.floor(math.log10(largest))) if largest > 0 else 3
        factor = "" if self.scale == 1.0 else f"1e{round(math.log10(self.scale)):d}"
        unit = output["unit"]
        if unit is None:
            self.unit = f"units of {factor} (no unit stated)" if factor else "the files' numbers"
        else:
            self.unit = f"{factor} {unit}".strip()

    def signed(self, value: float, *, visible: bool = False) -> str:
        """``visible``: with more decimals where the usual ones would show a change as 0."""
        shown = value / self.scale + 0.0  # no -0.00
        digits = self.digits
        if visible and shown != 0:
            digits = max(digits, -math.floor(math.log10(abs(shown))))
        return f"{shown:+.{digits}f}"

    def span(self, bounds: list[float]) -> str:
        return f"[{bounds[0] / self.scale:.{self.digits}f}, {bounds[1] / self.scale:.{self.digits}f}]"

    def then(self, side: dict | None) -> str:
        return "-" if side is None else f"{side['term']} ({self.signed(side['value'])})"

    def change(self, row: dict) -> str:
        a, b = row["before"], row["after"]
        if row["status"] != "changed":
            return row["status"]
        moved = b["value"] - a["value"]
        parts = [self.signed(moved, visible=True)] if moved != 0 else []
        if b["term"] != a["term"] and not parts:
            parts.append("renamed")
        if b["dob"] != a["dob"]:
            parts.append("DOB")
        return ", ".join(parts)


def _dob(side: dict | None) -> str:
    return "-" if side is None else f"{side['dob']:.3g}"


def learning_diff(parts: list[tuple[str, RuleBase, RuleBase]]) -> str:
    """A Markdown page: per learned rule base (title, start, learned), the diff's table."""
    lines = ["# Learned rule bases against their start", "",
             "Per rule: the consequent in the start (A) and after learning (B), its value "
             "(the term's centre) and DOB; `lnhd diff START LEARNED` prints the same.", ""]
    for title, start, learned in parts:
        shown = shown_name(title)  # a rule file's name
        lines += [f"## {shown}", "",
                  diff_markdown(diff_rule_bases(start, learned, ("start", shown)))]
    return "\n".join(lines)
