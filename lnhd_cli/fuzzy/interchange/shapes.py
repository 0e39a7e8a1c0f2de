"""Membership functions between lnhd, fuzzylite and MATLAB, equal inside the range.

lnhd's ``tri(a, a, c)`` and ``trap(a, a, c, d)`` are open to the left (membership
1 for every x up to the core) and ``tri(a, c, c)``, ``trap(a, b, c, c)`` open to
the right. fuzzylite says the same with an infinite foot (``Triangle -inf a c``).
MATLAB's trimf/trapmf have no open form, and Octave's toolkit wants strictly
increasing parameters (trimf a < b < c, trapmf a < b and c < d), so a shoulder is
written with its core stretched to the range's end and a foot one range-width
beyond it: the same membership everywhere inside the range, which is all that
inference sees (inputs are clipped to the range; outputs are sampled inside it).

Reading goes the other way: a rising edge that ends at or below the range's low
end (or a falling edge that starts at or above its high end) is a shoulder. A
vertical edge inside the range (trimf [a a c] with a above the low end) has no
lnhd equivalent and is refused.
"""

from __future__ import annotations

import math

from lnhd_cli.errors import FuzzyNumberError, RuleBaseError
from lnhd_cli.fuzzy.numbers import FuzzyNumber, format_number


def corners(term: FuzzyNumber) -> tuple[float, float, float, float] | None:
    """(a, b, c, d) of a triangle or trapezoid (triangle: b == c), None for other shapes."""
    if term.kind == "tri" and not term.is_point:
        a, b, c = term.params
        return a, b, b, c
    if term.kind == "trap":
        return term.params
    return None


def open_sides(term: FuzzyNumber) -> tuple[bool, bool]:
    """(open to the left, open to the right) of a triangle or trapezoid."""
    a, b, c, d = corners(term)
    return a == b, c == d


def closed_corners(term: FuzzyNumber, lo: float, hi: float) -> tuple[float, ...]:
    """Strictly increasing feet (trimf: 3 numbers, trapmf: 4) equal to ``term`` on [lo, hi]."""
    a, b, c, d = corners(term)
    left_open, right_open = open_sides(term)
    width = hi - lo
    if left_open:
        b = min(c, lo)
        a = b - width
    if right_open:
        c = max(b, hi)
        d = c + width
    return (a, b, d) if b == c else (a, b, c, d)


def piecewise_term(a: float, b: float, c: float, d: float, lo: float, hi: float,
                   what: str) -> FuzzyNumber:
    """The lnhd term equal on [lo, hi] to the trapezoid (a, b, c, d); feet may be infinite.

    A vertical edge at the foot (a == b) counts as the usual MATLAB/fuzzylite value
    (0 left of it, 1 on it); inside the range lnhd has no such shape: refused.
    """
    if not a <= b <= c <= d:
        raise FuzzyNumberError(f"{what}: parameters out of order (need a <= b <= c <= d)")
    if a == d:
        return FuzzyNumber("singleton", (a,))
    left_open = a == -math.inf or b <= lo
    right_open = d == math.inf or c >= hi
    if not left_open and a == b:
        raise FuzzyNumberError(f"{what}: a vertical edge at {format_number(a)}, inside the range "
                               f"[{format_number(lo)}, {format_number(hi)}], has no lnhd equivalent")
    if not right_open and c == d:
        raise FuzzyNumberError(f"{what}: a vertical edge at {format_number(d)}, inside the range "
                               f"[{format_number(lo)}, {format_number(hi)}], has no lnhd equivalent")
    if left_open and right_open:
        return FuzzyNumber("trap", (lo, lo, hi, hi))
    if left_open:
        b = b if math.isfinite(b) else lo
        b = min(b, c)
        a = b
    if right_open:
        c = c if math.isfinite(c) else hi
        c = max(c, b)
        d = c
    if b == c:
        return FuzzyNumber("tri", (a, b, d))
    return FuzzyNumber("trap", (a, b, c, d))


def locate(exc: FuzzyNumberError, file: str, line: int, column: int | None = None) -> RuleBaseError:
    """A fuzzy-number error of a foreign file as a rule-base error at its line and column."""
    return RuleBaseError(exc.message, file=file, line=line, column=column)
