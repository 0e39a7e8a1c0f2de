"""The term shapes: one class per shape, each registered under its notation name.

A class says everything lnhd needs of its shape: its notation (``kind``, number of
parameters, their checks), its membership, where it peaks (``peak``: the centre
and mean of maximum follow), how far it reaches (``support``), where it bends
(``breakpoints``), how it mirrors and moves, whether the engine can take it as a
trapezoid (``trapezoid``: its fast paths), and its names and parameters in
fuzzylite's FLL and MATLAB's ``.fis``. docs/extending.md ("A new term shape")
shows the smallest addition.

Shoulders. lnhd's ``tri(a, a, c)`` and ``trap(a, a, c, d)`` are open to the left
(membership 1 for every x up to the core) and ``tri(a, c, c)``, ``trap(a, b, c, c)``
open to the right. fuzzylite says the same with an infinite foot (``Triangle -inf a
c``). MATLAB's trimf/trapmf have no open form, and Octave's toolkit wants strictly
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

import numpy as np

from lnhd_cli.errors import FuzzyNumberError
from lnhd_cli.fuzzy.numbers import FuzzyNumber, TermBank, finite, format_number

GAUSS_REACH = 8.0  # sigmas: a Gaussian's support for possibility (membership < 1.3e-14 beyond)
GBELL_FLOOR = 1e-6  # a generalized bell's support ends where its membership falls below this


# --------------------------------------------------------------------------- triangles, trapezoids
class _Polygon(FuzzyNumber):
    """Triangles and trapezoids: straight edges, open shoulders (see the module doc)."""

    piecewise = True

    def corners(self) -> tuple[float, float, float, float]:
        """(a, b, c, d), a triangle's b == c."""
        raise NotImplementedError

    def trapezoid(self):
        return None if self.is_point else self.corners()

    def membership(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self.is_point:
            return (x == self.params[0]).astype(float)  # exact: a tolerance would disagree with possibility()
        return TermBank([self])(x.ravel())[:, 0].reshape(x.shape)  # the engine's one formula

    def peak(self):
        if self.is_point:
            return self.params[0], self.params[0]
        a, b, c, d = self.corners()
        return (-math.inf if a == b else b), (math.inf if c == d else c)

    def support(self):
        if self.is_point:
            return self.params[0], self.params[0]
        a, b, c, d = self.corners()
        return (-math.inf if a == b else a), (math.inf if c == d else d)

    def negated(self):
        return type(self)(self.kind, tuple(-v for v in reversed(self.params)))

    def closed(self):
        """Each open side closed with the spread of the other (a shoulder's mean of maximum
        moves with the range's end, not with the shoulder)."""
        a, b, c, d = self.corners()
        if a == b:
            a = b - (d - c)
        if c == d:
            d = c + (b - a)
        return type(self)(self.kind, (a, b, d) if len(self.params) == 3 else (a, b, c, d))

    def shifted(self, delta):
        return type(self)(self.kind, tuple(v + delta for v in self.params))

    @classmethod
    def from_fll(cls, params, lo, hi, what):
        a, b, c, d = (params[0], params[1], params[1], params[2]) if len(params) == 3 else params
        if any(math.isinf(v) for v in (b, c)):
            raise FuzzyNumberError(f"{what}: only a foot may be infinite")
        return polygon_on_range(a, b, c, d, lo, hi, what)

    def to_fll(self, lo, hi):
        a, b, c, d = self.corners()
        a = -math.inf if a == b else a
        d = math.inf if c == d else d
        return ("Triangle", (a, b, d)) if b == c else ("Trapezoid", (a, b, c, d))

    @classmethod
    def from_fis(cls, params, lo, hi, what):
        a, b, c, d = (params[0], params[1], params[1], params[2]) if len(params) == 3 else params
        return polygon_on_range(a, b, c, d, lo, hi, what)

    def to_fis(self, lo, hi):
        params = closed_corners(self.corners(), lo, hi)
        return ("trimf" if len(params) == 3 else "trapmf"), params


class Triangle(_Polygon):
    """``tri(a, b, c)``: 0 at a and c, 1 at b."""

    kind = "tri"
    arity = 3
    fll = "Triangle"
    fis = "trimf"

    def validate(self):
        self._out_of_order("a <= b <= c")

    @property
    def is_point(self) -> bool:
        return self.params[0] == self.params[2]

    def corners(self):
        a, b, c = self.params
        return a, b, b, c


class Trapezoid(_Polygon):
    """``trap(a, b, c, d)``: 0 at a and d, 1 on [b, c]."""

    kind = "trap"
    arity = 4
    fll = "Trapezoid"
    fis = "trapmf"

    def validate(self):
        self._out_of_order("a <= b <= c <= d")

    def corners(self):
        return self.params


def closed_corners(corners: tuple[float, float, float, float], lo: float,
                   hi: float) -> tuple[float, ...]:
    """Strictly increasing feet (trimf: 3 numbers, trapmf: 4) equal to the trapezoid
    ``corners`` on [lo, hi]: a shoulder's core stretched to the range's end, its foot one
    range-width beyond."""
    a, b, c, d = corners
    left_open, right_open = a == b, c == d
    width = hi - lo
    if left_open:
        b = min(c, lo)
        a = b - width
    if right_open:
        c = max(b, hi)
        d = c + width
    return (a, b, d) if b == c else (a, b, c, d)


def polygon_on_range(a: float, b: float, c: float, d: float, lo: float, hi: float,
                     what: str) -> FuzzyNumber:
    """The lnhd term equal on [lo, hi] to the trapezoid (a, b, c, d); feet may be infinite.

    A vertical edge at the foot (a == b) counts as the usual MATLAB/fuzzylite value
    (0 left of it, 1 on it); inside the range lnhd has no such shape: refused.
    """
    if not a <= b <= c <= d:
        raise FuzzyNumberError(f"{what}: parameters out of order (need a <= b <= c <= d)")
    if a == d:
        return Singleton("singleton", (a,))
    left_open = a == -math.inf or b <= lo
    right_open = d == math.inf or c >= hi
    if not left_open and a == b:
        raise FuzzyNumberError(f"{what}: a vertical edge at {format_number(a)}, inside the range "
                               f"[{format_number(lo)}, {format_number(hi)}], has no lnhd equivalent")
    if not right_open and c == d:
        raise FuzzyNumberError(f"{what}: a vertical edge at {format_number(d)}, inside the range "
                               f"[{format_number(lo)}, {format_number(hi)}], has no lnhd equivalent")
    if left_open and right_open:
        return Trapezoid("trap", (lo, lo, hi, hi))
    if left_open:
        b = b if math.isfinite(b) else lo
        b = min(b, c)
        a = b
    if right_open:
        c = c if math.isfinite(c) else hi
        c = max(c, b)
        d = c
    if b == c:
        return Triangle("tri", (a, b, d))
    return Trapezoid("trap", (a, b, c, d))


# --------------------------------------------------------------------------- smooth shapes
class Gaussian(FuzzyNumber):
    """``gauss(mean, sigma)``: exp(-(x - mean)^2 / (2 sigma^2))."""

    kind = "gauss"
    arity = 2
    fll = "Gaussian"  # mean, standard deviation
    fis = "gaussmf"  # [sigma mean]

    def validate(self):
        if self.params[1] <= 0:
            raise FuzzyNumberError("gauss(mean, sigma) needs sigma > 0")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        mean, sigma = self.params
        return np.exp(-0.5 * ((x - mean) / sigma) ** 2)

    def peak(self):
        return self.params[0], self.params[0]

    def support(self):
        mean, sigma = self.params
        return mean - GAUSS_REACH * sigma, mean + GAUSS_REACH * sigma

    def breakpoints(self):
        return [self.params[0]]

    def negated(self):
        return Gaussian("gauss", (-self.params[0], self.params[1]))

    def shifted(self, delta):
        return Gaussian("gauss", (self.params[0] + delta, self.params[1]))

    @classmethod
    def from_fis(cls, params, lo, hi, what):
        sigma, mean = params
        return cls(cls.kind, (mean, sigma))

    def to_fis(self, lo, hi):
        return self.fis, (self.params[1], self.params[0])


class Bell(FuzzyNumber):
    """``gbell(a, b, c)``: 1 / (1 + |(x - c) / a|^(2b))."""

    kind = "gbell"
    arity = 3
    fll = "Bell"  # center, width, slope
    fis = "gbellmf"  # [a b c]

    def validate(self):
        if self.params[0] == 0 or self.params[1] <= 0:
            raise FuzzyNumberError("gbell(a, b, c) needs a != 0 and b > 0")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        a, b, c = self.params
        return 1.0 / (1.0 + np.abs((x - c) / a) ** (2.0 * b))

    def peak(self):
        return self.params[2], self.params[2]

    def support(self):
        a, b, c = self.params  # 1 / (1 + r^(2b)) < GBELL_FLOOR where r > (1 / GBELL_FLOOR)^(1 / 2b)
        reach = abs(a) * (1.0 / GBELL_FLOOR) ** (1.0 / (2.0 * b))
        return c - reach, c + reach

    def breakpoints(self):
        return [self.params[2]]

    def negated(self):
        a, b, c = self.params
        return Bell("gbell", (a, b, -c))

    def shifted(self, delta):
        a, b, c = self.params
        return Bell("gbell", (a, b, c + delta))

    @classmethod
    def from_fll(cls, params, lo, hi, what):
        finite(params, what)
        centre, width, slope = params
        return cls(cls.kind, (width, slope, centre))

    def to_fll(self, lo, hi):
        a, b, c = self.params
        return self.fll, (c, a, b)

    def to_fis(self, lo, hi):
        a, b, c = self.params
        return self.fis, (abs(a), b, c)

    def fis_caveat(self):
        if self.params[1] != int(self.params[1]):
            return "gbell with a fractional b: MATLAB reads it, Octave's gbellmf takes only whole numbers"
        return None


class Sigmoid(FuzzyNumber):
    """``sigmoid(slope, center)``: 1 / (1 + exp(-slope (x - center)))."""

    kind = "sigmoid"
    arity = 2
    fll = "Sigmoid"  # inflection, slope
    fis = "sigmf"  # [a c]

    def validate(self):
        if self.params[0] == 0:
            raise FuzzyNumberError("sigmoid(slope, center) needs slope != 0")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        slope, centre = self.params
        with np.errstate(over="ignore"):
            return 1.0 / (1.0 + np.exp(-slope * (x - centre)))

    def peak(self):  # rises towards one end
        return (math.inf, math.inf) if self.params[0] > 0 else (-math.inf, -math.inf)

    def breakpoints(self):
        return [self.params[1]]

    def negated(self):
        slope, centre = self.params
        return Sigmoid("sigmoid", (-slope, -centre))

    @classmethod
    def from_fll(cls, params, lo, hi, what):
        finite(params, what)
        inflection, slope = params
        return cls(cls.kind, (slope, inflection))

    def to_fll(self, lo, hi):
        slope, centre = self.params
        return self.fll, (centre, slope)


# --------------------------------------------------------------------------- points and data
class _Point(FuzzyNumber):
    """One point x: membership 1 there and 0 elsewhere."""

    arity = 1
    piecewise = True

    @property
    def is_point(self) -> bool:
        return True

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        return (x == self.params[0]).astype(float)

    def peak(self):
        return self.params[0], self.params[0]

    def support(self):
        return self.params[0], self.params[0]

    def negated(self):
        return type(self)(self.kind, (-self.params[0],))


class Singleton(_Point):
    """``singleton(x)``: 1 at x, 0 elsewhere; a Takagi-Sugeno constant output."""

    kind = "singleton"
    fll = "Constant"
    fis = "constant"
    takagi_sugeno = True

    def shifted(self, delta):
        return Singleton("singleton", (self.params[0] + delta,))

    @classmethod
    def from_fll(cls, params, lo, hi, what):
        finite(params, what)
        return cls._inside("Constant", params[0], lo, hi)

    def to_fll(self, lo, hi):
        return "Triangle", (self.params[0],) * 3

    @classmethod
    def from_fis(cls, params, lo, hi, what):
        return cls._inside("constant", params[0], lo, hi)

    def to_fis(self, lo, hi):
        raise FuzzyNumberError(f"{self}: a singleton term has no Mamdani .fis form (Octave needs "
                               "a < b < c); a wavg rule base writes its outputs as constants")

    @classmethod
    def _inside(cls, name: str, value: float, lo: float, hi: float) -> "Singleton":
        if not lo <= value <= hi:
            raise FuzzyNumberError(f"{name} {format_number(value)} is outside the output range "
                                   f"[{format_number(lo)}, {format_number(hi)}]")
        return cls(cls.kind, (value,))


class Interval(FuzzyNumber):
    """``[a, b]`` (data cells only): 1 on the closed interval, 0 elsewhere."""

    kind = "interval"
    arity = 2
    term = False
    piecewise = True

    def validate(self):
        self._out_of_order("a <= b")

    def __str__(self):
        return f"[{', '.join(format_number(p) for p in self.params)}]"

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        return ((x >= self.params[0]) & (x <= self.params[1])).astype(float)

    def peak(self):
        return self.params[0], self.params[1]

    def support(self):
        return self.params

    def negated(self):
        return Interval("interval", (-self.params[1], -self.params[0]))


class Crisp(_Point):
    """A plain number in a data cell: a singleton datum."""

    kind = "crisp"
    term = False

    def __str__(self):
        return format_number(self.params[0])
