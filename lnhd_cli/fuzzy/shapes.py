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

from lnhd_cli import numerics
from lnhd_cli.errors import FuzzyNumberError
from lnhd_cli.fuzzy.numbers import FuzzyNumber, TermBank, finite, format_number
from lnhd_cli.fuzzy.operators import DEFUZZIFIERS

GAUSS_REACH = 8.0  # sigmas: a Gaussian's support for possibility (membership < 1.3e-14 beyond)
GBELL_FLOOR = 1e-6  # a generalized bell's support ends where its membership falls below this


def _rounded(value: float) -> float:
    """6 significant digits: the examples' files stay readable."""
    return float(f"{value:.6g}")


def _span(centre: float, spread: float) -> tuple[float, float]:
    """An example's (start, end): ``spread`` wide around ``centre``."""
    return _rounded(centre - spread / 2), _rounded(centre + spread / 2)


# --------------------------------------------------------------------------- triangles, trapezoids
class _Trapezoidal(FuzzyNumber):
    """A shape that is a trapezoid with corners (a, b, c, d), open where a == b or c == d:
    the engine evaluates it in its one broadcast formula (its fast paths)."""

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

    def to_fis(self, lo, hi):
        params = closed_corners(self.corners(), lo, hi)
        return ("trimf" if len(params) == 3 else "trapmf"), params


class _Polygon(_Trapezoidal):
    """Triangles and trapezoids: straight edges, open shoulders (see the module doc)."""

    locations = slice(None)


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


class Triangle(_Polygon):
    """``tri(a, b, c)``: 0 at a and c, 1 at b."""

    kind = "tri"
    signature = "a, b, c"
    arity = 3
    fll = "Triangle"
    fis = "trimf"

    @classmethod
    def example(cls, rng, centre, spread):
        a, b, c = _rounded(centre - spread), _rounded(centre), _rounded(centre + spread)
        return cls(cls.kind, [(a, b, c), (b, b, c), (a, b, b)][int(rng.integers(3))])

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
    signature = "a, b, c, d"
    arity = 4
    fll = "Trapezoid"
    fis = "trapmf"

    @classmethod
    def example(cls, rng, centre, spread):
        b, c = _rounded(centre), _rounded(centre + spread * rng.uniform(0, 0.5))
        a, d = _rounded(b - spread), _rounded(c + spread)
        return cls(cls.kind, [(a, b, c, d), (a, a, c, d), (a, b, d, d)][int(rng.integers(3))])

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
    signature = "mean, sigma"
    arity = 2
    fll = "Gaussian"  # mean, standard deviation
    fis = "gaussmf"  # [sigma mean]
    locations = (0,)
    widths = (1,)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, (_rounded(centre), _rounded(spread / 2)))

    def validate(self):
        if self.params[1] <= 0:
            raise FuzzyNumberError("gauss(mean, sigma) needs sigma > 0")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        mean, sigma = self.params
        return numerics.exp(-0.5 * ((x - mean) / sigma) ** 2)

    def peak(self):
        return self.params[0], self.params[0]

    def support(self):
        mean, sigma = self.params
        return mean - GAUSS_REACH * sigma, mean + GAUSS_REACH * sigma

    def breakpoints(self):
        return [self.params[0]]

    def negated(self):
        return Gaussian("gauss", (-self.params[0], self.params[1]))


    @classmethod
    def from_fis(cls, params, lo, hi, what):
        sigma, mean = params
        return cls(cls.kind, (mean, sigma))

    def to_fis(self, lo, hi):
        return self.fis, (self.params[1], self.params[0])


class Bell(FuzzyNumber):
    """``gbell(a, b, c)``: 1 / (1 + |(x - c) / a|^(2b))."""

    kind = "gbell"
    signature = "a, b, c"
    arity = 3
    fll = "Bell"  # center, width, slope
    fis = "gbellmf"  # [a b c]
    locations = (2,)
    widths = (0,)

    @classmethod
    def example(cls, rng, centre, spread):  # a whole b: Octave's gbellmf takes no other
        return cls(cls.kind, (_rounded(spread / 2), float(rng.integers(1, 4)), _rounded(centre)))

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
    signature = "slope, center"
    arity = 2
    fll = "Sigmoid"  # inflection, slope
    fis = "sigmf"  # [a c]
    locations = (1,)
    slopes = (0,)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, (_rounded(rng.choice([-4.0, 4.0]) / spread), _rounded(centre)))

    def validate(self):
        if self.params[0] == 0:
            raise FuzzyNumberError("sigmoid(slope, center) needs slope != 0")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        slope, centre = self.params
        with np.errstate(over="ignore"):
            return 1.0 / (1.0 + numerics.exp(-slope * (x - centre)))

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
    locations = (0,)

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
    signature = "x"
    fll = "Constant"
    fis = "constant"
    takagi_sugeno = True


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
    interval_datum = True
    piecewise = True
    locations = slice(None)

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
    interval_datum = True

    def __str__(self):
        return format_number(self.params[0])


# --------------------------------------------------------------------------- MATLAB's further shapes
class GaussianProduct(FuzzyNumber):
    """``gauss2(mean1, sigma1, mean2, sigma2)``: the left Gaussian below mean1, the right one
    above mean2, 1 between (their product where mean1 > mean2)."""

    kind = "gauss2"
    signature = "mean1, sigma1, mean2, sigma2"
    arity = 4
    fll = "GaussianProduct"  # mean_a, sd_a, mean_b, sd_b
    fis = "gauss2mf"  # [sig1 c1 sig2 c2]
    locations = (0, 2)
    widths = (1, 3)

    @classmethod
    def example(cls, rng, centre, spread):
        gap = spread * rng.uniform(-0.25, 0.5)
        return cls(cls.kind, (_rounded(centre - gap), _rounded(spread / 3), _rounded(centre + gap),
                              _rounded(spread / 4)))

    def validate(self):
        if self.params[1] <= 0 or self.params[3] <= 0:
            raise FuzzyNumberError("gauss2(mean1, sigma1, mean2, sigma2) needs sigmas > 0")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        m1, s1, m2, s2 = self.params
        left = np.where(x < m1, numerics.exp(-0.5 * ((x - m1) / s1) ** 2), 1.0)
        return left * np.where(x > m2, numerics.exp(-0.5 * ((x - m2) / s2) ** 2), 1.0)

    def peak(self):
        m1, s1, m2, s2 = self.params
        if m1 <= m2:
            return m1, m2
        x = (m1 / s1 ** 2 + m2 / s2 ** 2) / (1 / s1 ** 2 + 1 / s2 ** 2)  # both factors' log-sum
        return x, x

    def top(self):
        return float(self.membership(self.peak()[0]))

    def support(self):
        m1, s1, m2, s2 = self.params
        return min(m1, m2) - GAUSS_REACH * s1, max(m1, m2) + GAUSS_REACH * s2

    def breakpoints(self):
        return [self.params[0], self.params[2]]

    def negated(self):
        m1, s1, m2, s2 = self.params
        return GaussianProduct("gauss2", (-m2, s2, -m1, s1))


    @classmethod
    def from_fis(cls, params, lo, hi, what):
        s1, m1, s2, m2 = params
        return cls(cls.kind, (m1, s1, m2, s2))

    def to_fis(self, lo, hi):
        m1, s1, m2, s2 = self.params
        return self.fis, (s1, m1, s2, m2)


def _s_curve(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """MATLAB's smf: 0 up to a, two parabolas meeting at the middle, 1 from b (a < b)."""
    width, middle = b - a, 0.5 * (a + b)
    return np.where(x <= a, 0.0, np.where(x <= middle, 2.0 * ((x - a) / width) ** 2, np.where(
        x < b, 1.0 - 2.0 * ((x - b) / width) ** 2, 1.0)))


def _sigmoid(x: np.ndarray, slope: float, centre: float) -> np.ndarray:
    with np.errstate(over="ignore"):
        return 1.0 / (1.0 + numerics.exp(-slope * (x - centre)))


_SIGMOID_REACH = 32.0  # slope x distance beyond which a sigmoid is within 1.3e-14 of 0 or 1


class _TwoSigmoids(FuzzyNumber):
    """(slope1, center1, slope2, center2): two sigmoids combined, MATLAB's parameter order."""

    arity = 4
    locations = (1, 3)
    slopes = (0, 2)

    def validate(self):
        if self.params[0] == 0 or self.params[2] == 0:
            raise FuzzyNumberError(f"{self.kind}({self.signature}) needs slopes != 0")

    def combine(self, first: np.ndarray, second: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        a1, c1, a2, c2 = self.params
        return self.combine(_sigmoid(x, a1, c1), _sigmoid(x, a2, c2))

    def _limits(self) -> tuple[float, float]:
        """Membership far to the left and far to the right."""
        a1, _, a2, _ = self.params
        first = np.array([0.0 if a1 > 0 else 1.0, 1.0 if a1 > 0 else 0.0])
        second = np.array([0.0 if a2 > 0 else 1.0, 1.0 if a2 > 0 else 0.0])
        left, right = self.combine(first, second)
        return float(left), float(right)

    def _window(self) -> tuple[float, float]:
        a1, c1, a2, c2 = self.params
        reach = _SIGMOID_REACH / min(abs(a1), abs(a2))
        return min(c1, c2) - reach, max(c1, c2) + reach

    def peak(self):
        left, right = self._limits()
        lo, hi = self._window()
        x = _argmax(self, lo, hi)
        best = float(self.membership(x))
        if right >= best and right >= left:
            return math.inf, math.inf
        if left >= best:
            return -math.inf, -math.inf
        return x, x

    def top(self):
        left, right = self.peak()
        return float(self.membership(left)) if math.isfinite(left) else max(self._limits())

    def support(self):
        left, right = self._limits()
        lo, hi = self._window()
        return (lo if left == 0 else -math.inf), (hi if right == 0 else math.inf)

    def breakpoints(self):
        return [self.params[1], self.params[3]]

    def negated(self):
        a1, c1, a2, c2 = self.params
        return type(self)(self.kind, (-a1, -c1, -a2, -c2))


    @classmethod
    def from_fll(cls, params, lo, hi, what):  # left, rising, falling, right
        finite(params, what)
        left, rising, falling, right = params
        return cls(cls.kind, (rising, left, falling, right))

    def to_fll(self, lo, hi):
        a1, c1, a2, c2 = self.params
        return self.fll, (c1, a1, a2, c2)


def _argmax(term: FuzzyNumber, lo: float, hi: float) -> float:
    """Where ``term`` is highest on [lo, hi]: a grid, then a finer one around its best point."""
    grid = np.linspace(lo, hi, 4001)
    best = int(np.argmax(term.membership(grid)))
    step = (hi - lo) / 4000
    fine = np.linspace(grid[best] - step, grid[best] + step, 2001)
    return float(fine[int(np.argmax(term.membership(fine)))])


class SigmoidDifference(_TwoSigmoids):
    """``dsigmoid(slope1, center1, slope2, center2)``: |sigmoid1 - sigmoid2| (fuzzylite's)."""

    kind = "dsigmoid"
    signature = "slope1, center1, slope2, center2"
    fll = "SigmoidDifference"  # left, rising, falling, right
    fis = "dsigmf"  # [a1 c1 a2 c2], max(0, difference) in Octave's toolkit
    quasi_concave = False  # |difference| can have a second hill where the sigmoids cross

    @classmethod
    def example(cls, rng, centre, spread):  # equal slopes: the first sigmoid stays above
        slope = _rounded(8.0 / spread)
        return cls(cls.kind, (slope, _rounded(centre - spread / 2), slope,
                              _rounded(centre + spread / 2)))

    def combine(self, first, second):
        return np.abs(first - second)

    def _crossing(self, lo: float, hi: float) -> bool:
        """Does sigmoid1 fall below sigmoid2 somewhere on [lo, hi]? (sigmoid1 >= sigmoid2
        where a1 (x - c1) >= a2 (x - c2), linear in x: the two ends decide.)"""
        a1, c1, a2, c2 = self.params
        return any(a1 * (x - c1) < a2 * (x - c2) for x in (lo, hi))

    @classmethod
    def from_fis(cls, params, lo, hi, what):
        term = cls(cls.kind, tuple(params))
        if term._crossing(lo, hi):
            raise FuzzyNumberError(f"{what}: its second sigmoid rises above the first inside the "
                                   "range, where Octave's dsigmf is 0 and lnhd's |difference| is not")
        return term

    def to_fis(self, lo, hi):
        if self._crossing(lo, hi):
            raise FuzzyNumberError(f"{self}: its second sigmoid rises above the first inside the "
                                   "range, where Octave's dsigmf is 0 and lnhd's |difference| is not")
        return self.fis, self.params


class SigmoidProduct(_TwoSigmoids):
    """``psigmoid(slope1, center1, slope2, center2)``: sigmoid1 x sigmoid2."""

    kind = "psigmoid"
    signature = "slope1, center1, slope2, center2"
    fll = "SigmoidProduct"  # left, rising, falling, right
    fis = "psigmf"  # [a1 c1 a2 c2]

    @classmethod
    def example(cls, rng, centre, spread):
        slope = _rounded(8.0 / spread)
        return cls(cls.kind, (slope, _rounded(centre - spread / 2), -slope,
                              _rounded(centre + spread / 2)))

    def combine(self, first, second):
        return first * second


class SShape(FuzzyNumber):
    """``sshape(a, b)``: 0 up to a, an S of two parabolas, 1 from b."""

    kind = "sshape"
    signature = "a, b"
    arity = 2
    fll = "SShape"
    fis = "smf"
    locations = slice(None)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, _span(centre, spread))

    def validate(self):
        if not self.params[0] < self.params[1]:
            raise FuzzyNumberError(f"{self.kind}({self.signature}) needs a < b")

    def membership(self, x):
        return _s_curve(np.asarray(x, dtype=float), *self.params)

    def peak(self):
        return self.params[1], math.inf

    def support(self):
        return self.params[0], math.inf

    def breakpoints(self):
        a, b = self.params
        return [a, 0.5 * (a + b), b]

    def negated(self):
        a, b = self.params
        return ZShape("zshape", (-b, -a))


class ZShape(SShape):
    """``zshape(a, b)``: 1 up to a, a Z of two parabolas, 0 from b."""

    kind = "zshape"
    signature = "a, b"
    fll = "ZShape"
    fis = "zmf"

    def membership(self, x):
        return 1.0 - _s_curve(np.asarray(x, dtype=float), *self.params)

    def peak(self):
        return -math.inf, self.params[0]

    def support(self):
        return -math.inf, self.params[1]

    def negated(self):
        a, b = self.params
        return SShape("sshape", (-b, -a))


class PiShape(FuzzyNumber):
    """``pishape(a, b, c, d)``: an S from a to b times a Z from c to d."""

    kind = "pishape"
    signature = "a, b, c, d"
    arity = 4
    fll = "PiShape"
    fis = "pimf"
    locations = slice(None)

    @classmethod
    def example(cls, rng, centre, spread):
        half = spread * rng.uniform(0, 0.4)
        return cls(cls.kind, (_rounded(centre - spread), _rounded(centre - half),
                              _rounded(centre + half), _rounded(centre + spread)))

    def validate(self):
        a, b, c, d = self.params
        if not a < b <= c < d:
            raise FuzzyNumberError("pishape(a, b, c, d) needs a < b <= c < d")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        a, b, c, d = self.params
        return _s_curve(x, a, b) * (1.0 - _s_curve(x, c, d))

    def peak(self):
        return self.params[1], self.params[2]

    def support(self):
        return self.params[0], self.params[3]

    def negated(self):
        return PiShape("pishape", tuple(-v for v in reversed(self.params)))


# --------------------------------------------------------------------------- fuzzylite's further shapes
class Ramp(_Trapezoidal):
    """``ramp(start, end)``: 0 at start, 1 at end and beyond (falling where end < start)."""

    kind = "ramp"
    signature = "start, end"
    arity = 2
    fll = "Ramp"
    locations = slice(None)

    @classmethod
    def example(cls, rng, centre, spread):
        ends = _span(centre, spread)
        return cls(cls.kind, ends if rng.random() < 0.5 else ends[::-1])

    def validate(self):
        if self.params[0] == self.params[1]:
            raise FuzzyNumberError("ramp(start, end) needs start != end")

    def corners(self):
        start, end = self.params
        return (start, end, end, end) if start < end else (end, end, end, start)

    def negated(self):
        return Ramp("ramp", tuple(-v for v in self.params))


class Rectangle(FuzzyNumber):
    """``rectangle(start, end)``: 1 on [start, end], 0 elsewhere."""

    kind = "rectangle"
    signature = "start, end"
    arity = 2
    piecewise = True
    fll = "Rectangle"
    locations = slice(None)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, _span(centre, spread))

    def validate(self):
        self._out_of_order("start <= end")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        return ((x >= self.params[0]) & (x <= self.params[1])).astype(float)

    def peak(self):
        return self.params

    def support(self):
        return self.params

    def negated(self):
        return Rectangle("rectangle", (-self.params[1], -self.params[0]))


    @classmethod
    def from_fll(cls, params, lo, hi, what):
        finite(params, what)
        return cls(cls.kind, (min(params), max(params)))  # fuzzylite takes either order

    def to_fis(self, lo, hi):
        start, end = self.params
        if start <= lo and end >= hi:  # 1 on the whole range: trapmf's shoulders
            return "trapmf", closed_corners((lo, lo, hi, hi), lo, hi)
        return super().to_fis(lo, hi)


class Binary(FuzzyNumber):
    """``binary(start, side)``: 1 from start upwards (side 1) or downwards (side -1), else 0."""

    kind = "binary"
    signature = "start, side"
    arity = 2
    piecewise = True
    fll = "Binary"  # start, direction (+inf or -inf)
    locations = (0,)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, (_rounded(centre), float(rng.choice([-1.0, 1.0]))))

    def validate(self):
        if self.params[1] not in (1.0, -1.0):
            raise FuzzyNumberError("binary(start, side) needs side 1 (upwards) or -1 (downwards)")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        start, side = self.params
        return (x >= start if side > 0 else x <= start).astype(float)

    def peak(self):
        start, side = self.params
        return (start, math.inf) if side > 0 else (-math.inf, start)

    def support(self):
        return self.peak()

    def breakpoints(self):
        return [self.params[0]]

    def negated(self):
        start, side = self.params
        return Binary("binary", (-start, -side))


    @classmethod
    def from_fll(cls, params, lo, hi, what):
        start, direction = params
        finite([start], what)
        if direction == start or math.isnan(direction):
            raise FuzzyNumberError(f"{what}: a direction equal to the start is 0 everywhere")
        return cls(cls.kind, (start, 1.0 if direction > start else -1.0))

    def to_fll(self, lo, hi):
        start, side = self.params
        return self.fll, (start, math.inf if side > 0 else -math.inf)


class _Edge(FuzzyNumber):
    """(start or inflection, end): a shape that reaches 1 at end and stays there."""

    arity = 2
    locations = slice(None)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, (_rounded(centre + rng.choice([-1.0, 1.0]) * spread / 2), _rounded(centre)))

    def validate(self):
        if self.params[0] == self.params[1]:
            first = self.signature.split(", ")[0]
            raise FuzzyNumberError(f"{self.kind}({self.signature}) needs {first} != end")

    @property
    def rising(self) -> bool:
        return self.params[0] < self.params[1]

    def peak(self):
        end = self.params[1]
        return (end, math.inf) if self.rising else (-math.inf, end)

    def negated(self):
        return type(self)(self.kind, tuple(-v for v in self.params))


class Concave(_Edge):
    """``concave(inflection, end)``: (e - i) / (2e - i - x) below end (0.5 at the inflection),
    1 from end on; mirrored where end < inflection."""

    kind = "concave"
    signature = "inflection, end"
    fll = "Concave"

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        i, e = self.params
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.rising:
                return np.where(x < e, (e - i) / (2.0 * e - i - x), 1.0)
            return np.where(x > e, (i - e) / (i - 2.0 * e + x), 1.0)


class Arc(_Edge):
    """``arc(start, end)``: a quarter circle from 0 at start to 1 at end, 1 beyond end."""

    kind = "arc"
    signature = "start, end"
    fll = "Arc"

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        start, end = self.params
        radius = end - start
        on_arc = np.sqrt(np.maximum(radius ** 2 - (x - end) ** 2, 0.0)) / abs(radius)
        if self.rising:
            return np.where(x < start, 0.0, np.where(x > end, 1.0, on_arc))
        return np.where(x > start, 0.0, np.where(x < end, 1.0, on_arc))

    def support(self):
        start = self.params[0]
        return (start, math.inf) if self.rising else (-math.inf, start)


class SemiEllipse(FuzzyNumber):
    """``semiellipse(start, end)``: a half circle (scaled to height 1) on [start, end]."""

    kind = "semiellipse"
    signature = "start, end"
    arity = 2
    fll = "SemiEllipse"
    locations = slice(None)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, _span(centre, spread))

    def validate(self):
        if not self.params[0] < self.params[1]:
            raise FuzzyNumberError("semiellipse(start, end) needs start < end")

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        start, end = self.params
        radius, centre = 0.5 * (end - start), 0.5 * (start + end)
        inside = (x >= start) & (x <= end)
        return np.where(inside, np.sqrt(np.maximum(radius ** 2 - (x - centre) ** 2, 0.0)) / radius, 0.0)

    def peak(self):
        centre = 0.5 * (self.params[0] + self.params[1])
        return centre, centre

    def support(self):
        return self.params

    def breakpoints(self):
        start, end = self.params
        return [start, 0.5 * (start + end), end]

    def negated(self):
        return SemiEllipse("semiellipse", (-self.params[1], -self.params[0]))


    @classmethod
    def from_fll(cls, params, lo, hi, what):
        finite(params, what)
        return cls(cls.kind, (min(params), max(params)))  # fuzzylite takes either order


class _Centred(FuzzyNumber):
    """(center, width): a hill at center."""

    arity = 2
    locations = (0,)
    widths = (1,)

    @classmethod
    def example(cls, rng, centre, spread):
        return cls(cls.kind, (_rounded(centre), _rounded(spread)))

    def validate(self):
        if self.params[1] <= 0:
            raise FuzzyNumberError(f"{self.kind}({self.signature}) needs width > 0")

    def peak(self):
        return self.params[0], self.params[0]

    def negated(self):
        return type(self)(self.kind, (-self.params[0], self.params[1]))


class Spike(_Centred):
    """``spike(center, width)``: exp(-|10 (x - center) / width|)."""

    kind = "spike"
    signature = "center, width"
    fll = "Spike"

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        centre, width = self.params
        return numerics.exp(-np.abs(10.0 / width * (x - centre)))

    def support(self):
        centre, width = self.params
        reach = width * 14.0 * math.log(10.0) / 10.0  # membership below 1e-14 beyond
        return centre - reach, centre + reach

    def breakpoints(self):
        return [self.params[0]]


class Cosine(_Centred):
    """``cosine(center, width)``: (1 + cos(2 pi (x - center) / width)) / 2 on the width."""

    kind = "cosine"
    signature = "center, width"
    fll = "Cosine"

    def membership(self, x):
        x = np.asarray(x, dtype=float)
        centre, width = self.params
        inside = (x >= centre - 0.5 * width) & (x <= centre + 0.5 * width)
        return np.where(inside, 0.5 * (1.0 + numerics.cos(2.0 / width * np.pi * (x - centre))), 0.0)

    def support(self):
        centre, width = self.params
        return centre - 0.5 * width, centre + 0.5 * width

    def breakpoints(self):
        centre, width = self.params
        return [centre - 0.5 * width, centre, centre + 0.5 * width]


class Discrete(FuzzyNumber):
    """``discrete(x1, y1, ..., xn, yn)``: straight between the points (x sorted, y in [0, 1]),
    the first and last y beyond them."""

    kind = "discrete"
    signature = "x1, y1, ..., xn, yn"
    piecewise = True
    quasi_concave = False
    fll = "Discrete"  # x1 y1 ... xn yn [height]
    locations = slice(0, None, 2)

    @classmethod
    def example(cls, rng, centre, spread):
        xs = [centre - spread, centre - spread / 3, centre, centre + spread]
        ys = [0.0, _rounded(rng.uniform(0.2, 0.9)), 1.0, 0.0]
        return cls(cls.kind, tuple(_rounded(v) for pair in zip(xs, ys) for v in pair))

    def validate(self):
        p = self.params
        if len(p) < 2 or len(p) % 2:
            raise FuzzyNumberError(f"discrete takes pairs x, y, got {len(p)} numbers")
        if any(a > b for a, b in zip(p[0::2], p[2::2])):
            raise FuzzyNumberError(f"{self}: the x are out of order")
        if not all(0.0 <= y <= 1.0 for y in p[1::2]) or not any(p[1::2]):
            raise FuzzyNumberError(f"{self}: the y must lie in [0, 1], not all 0")

    @property
    def xs(self) -> np.ndarray:
        return np.array(self.params[0::2])

    @property
    def ys(self) -> np.ndarray:
        return np.array(self.params[1::2])

    def membership(self, x):
        return np.interp(np.asarray(x, dtype=float), self.xs, self.ys)

    def peak(self):
        xs, ys = self.xs, self.ys
        at_top = np.flatnonzero(ys == ys.max())
        left = -math.inf if at_top[0] == 0 else float(xs[at_top[0]])
        right = math.inf if at_top[-1] == len(xs) - 1 else float(xs[at_top[-1]])
        return left, right

    def top(self):
        return float(self.ys.max())

    def sup_between(self, low, high):
        """Exact: the ends, and every point of the polyline inside the interval."""
        low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
        ends = np.maximum(self.membership(low), self.membership(high))
        xs, ys = self.xs, self.ys
        inside = (xs[None, :] >= low[..., None]) & (xs[None, :] <= high[..., None])
        return np.maximum(ends, np.where(inside, ys, 0.0).max(axis=-1))

    def support(self):
        xs, ys = self.xs, self.ys
        positive = np.flatnonzero(ys > 0)
        left = -math.inf if positive[0] == 0 else float(xs[positive[0] - 1])
        right = math.inf if positive[-1] == len(xs) - 1 else float(xs[positive[-1] + 1])
        return left, right

    def breakpoints(self):
        return list(self.params[0::2])

    def negated(self):
        pairs = [(-x, y) for x, y in zip(self.params[0::2], self.params[1::2])][::-1]
        return Discrete("discrete", tuple(v for pair in pairs for v in pair))


    @classmethod
    def fll_count(cls, given):
        return given - given % 2


# --------------------------------------------------------------------------- Takagi-Sugeno
class Linear(FuzzyNumber):
    """``linear(c1, ..., cn, k)``: the Takagi-Sugeno output c1 x1 + ... + cn xn + k of the
    rule base's n inputs (in their order); a wavg output term only."""

    kind = "linear"
    signature = "c1, ..., cn, k"
    fll = "Linear"  # c1 ... cn k
    fis = "linear"  # [c1 ... cn k]
    takagi_sugeno = True
    depends_on_inputs = True

    def validate(self):
        if not self.params:
            raise FuzzyNumberError("linear takes a coefficient per input and a constant, got none")

    def check_place(self, output, inputs, defuzzifier):
        if not output:
            raise FuzzyNumberError(f"{self}: a linear term is a Takagi-Sugeno output, not an input term")
        if not DEFUZZIFIERS[defuzzifier].reads_centres:
            needed = DEFUZZIFIERS.listed(lambda d: d.reads_centres)
            raise FuzzyNumberError(f"{self}: a linear term needs defuzzifier {needed} "
                                   "(Takagi-Sugeno)")
        if len(self.params) != inputs + 1:
            raise FuzzyNumberError(f"{self}: linear takes {inputs + 1} numbers here (one per input "
                                   f"and a constant), got {len(self.params)}")

    def value(self, x: np.ndarray) -> np.ndarray:
        """The output at inputs ``x`` (N, n_inputs)."""
        return numerics.matmul(np.asarray(x, dtype=float), np.array(self.params[:-1])) + self.params[-1]

    def _no_set(self, what: str):
        return FuzzyNumberError(f"{self} is a Takagi-Sugeno output: its value depends on the "
                                f"inputs, so it has no {what}")

    def membership(self, x):
        raise self._no_set("membership to match data with")

    def peak(self):
        raise self._no_set("centre")

    @classmethod
    def fll_count(cls, given):
        return given
