"""Fuzzy numbers in the one text notation of docs/formats.md ("Fuzzy numbers").

Every membership function and every fuzzy datum is a :class:`FuzzyNumber`:
parsed here, evaluated on numpy arrays, compared here by possibility. Rule files
and CSV cells both go through :func:`parse_fuzzy_number`. Each shape is one
class in :mod:`lnhd_cli.fuzzy.shapes`, registered in :data:`SHAPES` when that module is
imported, which the package :mod:`lnhd_cli.fuzzy` does as it is imported: importing any of
its modules registers every shape (and this module imports none of them).
"""

from __future__ import annotations

import math
import re
import sys
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from lnhd_cli.errors import FuzzyNumberError

SMOOTH_GRID = 4000  # intervals of the grid on which possibility searches smooth shapes

# ASCII digits only: Python's float() and re's \d also take other scripts' digits ('١', '１')
# and float() takes separators ('1_0'), which docs/formats.md does not allow
_NUMBER = r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?"
_CALL = re.compile(r"^\s*([A-Za-z_]\w*)\s*\((.*)\)\s*$", re.S)
_INTERVAL = re.compile(r"^\s*\[(.*)\]\s*$", re.S)
_CRISP = re.compile(rf"^\s*{_NUMBER}\s*$")


_MISSING = {"", "nan", "+nan", "-nan"}


def read_number(text: str) -> float | None:
    """The one rule for a number written as text (CSV cells, option values).

    A finite decimal number (``-0.5``, ``1e-3``) gives its float; an empty text or
    ``nan`` (any case) is missing and gives None, for the caller to accept or refuse;
    anything else, ``inf`` and numbers too large for a float included, raises
    :class:`FuzzyNumberError`.
    """
    stripped = text.strip()
    if stripped.lower() in _MISSING:
        return None
    if _CRISP.match(stripped):
        value = float(stripped)
        if math.isfinite(value):
            return value
    elif stripped.lower().lstrip("+-") not in ("inf", "infinity"):
        raise FuzzyNumberError(f"'{stripped}' is not a number")
    raise FuzzyNumberError(f"'{stripped}' is not a finite number")


def looks_like_number(text: str) -> bool:
    """Whether ``text`` is meant as a number: decimal notation (finite or not) or an
    ``inf`` spelling, as opposed to a word, an interval or a fuzzy number."""
    stripped = text.strip()
    return bool(_CRISP.match(stripped)) or stripped.lower().lstrip("+-") in ("inf", "infinity")


def format_number(value: float) -> str:
    """Shortest text that reads back as the same float (canonical output)."""
    value = float(value)
    if value == 0.0:
        return "0"  # also folds -0.0
    text = repr(value)
    if text.endswith(".0"):
        text = text[:-2]
    return text


# what a message says of a difference (a width) that no float holds
OVERFLOWS = f"overflows (is beyond the largest float, {sys.float_info.max:.2g})".replace("e+", "e")

SHAPES: dict[str, type["FuzzyNumber"]] = {}  # notation name -> class, in registration order


@dataclass(frozen=True)
class FuzzyNumber:
    """A fuzzy set on the real line: a shape name and its parameters.

    Every shape is a subclass (``lnhd_cli/fuzzy/shapes.py``) that registers itself
    under its ``kind`` in :data:`SHAPES`; ``FuzzyNumber("tri", (0, 1, 2))`` builds the
    registered class. The parser, the engine, the YAML schema and both interchange
    formats read what a class declares here, so a new shape is one class (see
    docs/extending.md, "A new term shape").
    """

    kind: str
    params: tuple[float, ...]

    # ----- what a shape class declares --------------------------------------
    arity: ClassVar[int | None] = None  # parameters in the notation (None: the class checks)
    signature: ClassVar[str] = ""  # the parameters' names, as in tri(a, b, c)
    term: ClassVar[bool] = True  # may be a term of a rule file (False: a datum in a CSV cell only)
    # a datum that is the closed interval [params[0], params[-1]] (a number: one point), which a
    # log holds as its two bounds rather than as a fuzzy set
    interval_datum: ClassVar[bool] = False
    piecewise: ClassVar[bool] = False  # straight between its breakpoints
    fll: ClassVar[str | None] = None  # fuzzylite's name of the shape (FLL term type)
    fis: ClassVar[str | None] = None  # MATLAB's name of the shape (.fis membership function)
    takagi_sugeno: ClassVar[bool] = False  # its FLL/.fis type is a Takagi-Sugeno output
    depends_on_inputs: ClassVar[bool] = False  # a Takagi-Sugeno function of the inputs (linear)
    quasi_concave: ClassVar[bool] = True  # no dip between two higher points (one hill or a slope)
    locations: ClassVar[tuple[int, ...] | slice | None] = None  # the parameters that are places
    widths: ClassVar[tuple[int, ...]] = ()  # parameters that are lengths along the line
    slopes: ClassVar[tuple[int, ...]] = ()  # parameters per unit of the line

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "kind" in cls.__dict__:
            SHAPES[cls.kind] = cls

    def __new__(cls, kind: str | None = None, params=()):
        if cls is FuzzyNumber:  # FuzzyNumber("tri", ...) is a Triangle
            if kind not in SHAPES:
                raise FuzzyNumberError(f"unknown fuzzy number '{kind}': expected one of "
                                       f"{', '.join(term_kinds())}")
            cls = SHAPES[kind]
        return super().__new__(cls)

    def __post_init__(self):
        object.__setattr__(self, "params", tuple(self.params))
        if self.kind != type(self).kind:
            raise FuzzyNumberError(f"a {type(self).kind} number is not a {self.kind}")
        if self.arity is not None and len(self.params) != self.arity:
            raise FuzzyNumberError(f"{self.kind} takes {self.arity} numbers, got {len(self.params)}")
        if not all(math.isfinite(v) for v in self.params):
            raise FuzzyNumberError(f"{self.kind}: parameters must be finite numbers")
        self._check_width()
        self.validate()

    def _check_width(self) -> None:
        """A FuzzyNumberError if the distance between two of its places overflows a float
        (``tri(-1e308, 0, 1e308)``): memberships and centres are computed from such
        differences, which would be infinite, and a membership silently 0 or NaN."""
        places = list(self._places()) if self.locations is not None else []
        if len(places) < 2:
            return
        low = min(places, key=lambda k: self.params[k])
        high = max(places, key=lambda k: self.params[k])
        if math.isfinite(self.params[high] - self.params[low]):
            return
        names = [name.strip() for name in self.signature.split(",")]
        what = (f"{names[high]} - {names[low]}" if len(names) == len(self.params)
                and "..." not in names else "from its lowest to its highest place")
        raise FuzzyNumberError(f"{self}: its width {what} {OVERFLOWS}")

    def validate(self) -> None:
        """Raise :class:`FuzzyNumberError` if the parameters do not make this shape."""

    def _out_of_order(self, need: str) -> None:
        if any(a > b for a, b in zip(self.params, self.params[1:])):
            shown = ", ".join(format_number(v) for v in self.params)
            raise FuzzyNumberError(f"{self.kind}({shown}) is out of order: need {need}")

    # ----- text -------------------------------------------------------------
    def __str__(self) -> str:
        return f"{self.kind}({', '.join(format_number(p) for p in self.params)})"

    # ----- shape ------------------------------------------------------------
    @property
    def is_point(self) -> bool:
        """A single point: a singleton, a crisp datum, or a triangle with a = c."""
        return False

    @property
    def is_piecewise_linear(self) -> bool:
        """Straight between its breakpoints (possibility is then computed exactly)."""
        return self.piecewise

    def membership(self, x) -> np.ndarray:
        """Membership degrees of ``x`` (any array shape), as float64 in [0, 1]."""
        raise NotImplementedError

    def trapezoid(self) -> tuple[float, float, float, float] | None:
        """(a, b, c, d) if the shape is a trapezoid (a == b: open to the left, c == d: open
        to the right): the engine then evaluates it in its one broadcast formula."""
        return None

    def peak(self) -> tuple[float, float]:
        """Where membership is highest, without the range: (left, right), maybe infinite."""
        raise NotImplementedError

    def top(self) -> float:
        """The highest membership (at :meth:`peak`)."""
        return 1.0

    def sup_between(self, low: np.ndarray, high: np.ndarray) -> np.ndarray:
        """The highest membership on each closed interval [low, high], vectorized.

        A quasi-concave shape reaches its top where the interval meets its peak, else
        its larger value at the two ends; any other shape is searched on each interval.
        """
        ends = np.maximum(self.membership(low), self.membership(high))
        if not self.quasi_concave:
            inside = self.membership(np.linspace(low, high, SMOOTH_GRID // 20 + 1)).max(axis=0)
            return np.maximum(ends, inside)
        core_lo, core_hi = self.core()
        meets_core = (low <= core_hi) & (high >= core_lo)
        return np.where(meets_core, self.top(), ends)

    def core(self, lo: float = -math.inf, hi: float = math.inf) -> tuple[float, float]:
        """The set where membership is highest, intersected with [lo, hi]."""
        left, right = self.peak()
        left, right = min(max(left, lo), hi), max(min(right, hi), lo)
        return left, right

    def centre(self, lo: float = -math.inf, hi: float = math.inf) -> float:
        """Mean of maximum inside [lo, hi]: the value ``wavg`` uses for a term."""
        left, right = self.core(lo, hi)
        return 0.5 * (left + right)

    def negated(self) -> "FuzzyNumber":
        """The mirror image x -> -x (a reflected datum or term)."""
        raise FuzzyNumberError(f"a {self.kind} number cannot be mirrored")

    def _places(self) -> range | tuple[int, ...]:
        """The indexes of :attr:`locations`."""
        if isinstance(self.locations, slice):
            return range(len(self.params))[self.locations]
        return self.locations

    def shifted(self, delta: float) -> "FuzzyNumber":
        """The same shape moved by ``delta`` along the line: its :attr:`locations` move."""
        if self.locations is None:
            raise FuzzyNumberError(f"a {self.kind} term cannot be moved to a new centre")
        places = self._places()
        return type(self)(self.kind, tuple(v + delta if k in places else v
                                           for k, v in enumerate(self.params)))

    def scaled(self, factor: float) -> "FuzzyNumber":
        """The shape stretched by ``factor`` > 0 about 0 (x -> factor x): a term in other units.
        Places and :attr:`widths` scale, :attr:`slopes` (per unit of x) scale inversely."""
        if self.locations is None:
            raise FuzzyNumberError(f"a {self.kind} term cannot be scaled")
        places = self._places()
        return type(self)(self.kind, tuple(
            v * factor if k in places or k in self.widths else v / factor if k in self.slopes
            else v for k, v in enumerate(self.params)))

    def closed(self) -> "FuzzyNumber":
        """The shape with a bounded peak, for :meth:`moved_to` (a shoulder closes its open
        side); itself where there is nothing to close."""
        return self

    def moved_to(self, centre: float, lo: float = -math.inf, hi: float = math.inf) -> "FuzzyNumber":
        """The same shape moved so that its :meth:`centre` inside [lo, hi] is ``centre``.

        A peak open towards one side (a shoulder) has a mean of maximum that moves
        with the range's end, not with the shape: :meth:`closed` closes it first, and a
        shape that stays open cannot be moved. The move accounts for a peak that the
        range cuts (a wide core near an end).
        """
        shape = self.closed()
        left, right = shape.peak()
        if not (math.isfinite(left) and math.isfinite(right)):
            raise FuzzyNumberError(f"{self}: its highest membership reaches to infinity, so it has "
                                   "no centre to move")
        return shape.shifted(_shift_to(centre, left, right, lo, hi))

    def support(self) -> tuple[float, float]:
        """Where membership is not (practically) zero; infinite for open shapes."""
        return -math.inf, math.inf

    def breakpoints(self) -> list[float]:
        """Where the shape bends or peaks: the points :func:`possibility` examines."""
        return list(self.params)

    def check_place(self, output: bool, inputs: int, defuzzifier: str) -> None:
        """Raise :class:`FuzzyNumberError` if the term cannot stand where it is: in the
        output (else an input) of a rule base of ``inputs`` inputs and that defuzzifier."""

    # ----- other tools: fuzzylite (FLL) and MATLAB (.fis) ------------------------
    @classmethod
    def fll_count(cls, given: int) -> int:
        """How many of ``given`` FLL parameters are the shape's (one more is a height)."""
        return cls.arity

    @classmethod
    def from_fll(cls, params: list[float], lo: float, hi: float, what: str) -> "FuzzyNumber":
        """The term an FLL ``term:`` line of this class's type means on the range [lo, hi]
        (``params`` without fuzzylite's height)."""
        finite(params, what)
        return cls(cls.kind, tuple(params))

    def to_fll(self, lo: float, hi: float) -> tuple[str, tuple[float, ...]]:
        """(FLL term type, parameters) equal to this term on [lo, hi]."""
        if self.fll is None:
            raise FuzzyNumberError(f"{self}: fuzzylite has no {self.kind} term")
        return self.fll, self.params

    @classmethod
    def from_fis(cls, params: list[float], lo: float, hi: float, what: str) -> "FuzzyNumber":
        """The term a ``.fis`` MF line of this class's type means on the range [lo, hi]."""
        return cls(cls.kind, tuple(params))

    def to_fis(self, lo: float, hi: float) -> tuple[str, tuple[float, ...]]:
        """(MATLAB membership function, parameters) equal to this term on [lo, hi]."""
        if self.fis is None:
            raise FuzzyNumberError(f"{self}: MATLAB has no {self.kind} membership function")
        return self.fis, self.params

    def fis_caveat(self) -> str | None:
        """What MATLAB reads but Octave's toolkit does not, for a warning."""
        return None

    @classmethod
    def example(cls, rng: np.random.Generator, centre: float, spread: float) -> "FuzzyNumber | None":
        """A typical term near ``centre`` about ``spread`` wide, for the cross-checks with
        fuzzylite and Octave (:mod:`lnhd_cli.fuzzy.interchange.crosscheck`); None: not drawn."""
        return None


def _shift_to(centre: float, left: float, right: float, lo: float, hi: float) -> float:
    """delta such that the core [left, right] moved by delta and cut to [lo, hi] has its
    middle at ``centre``: f(delta) = (clip(left + delta) + clip(right + delta)) / 2 is
    piecewise linear and non-decreasing, solved on its pieces."""
    delta = centre - 0.5 * (left + right)
    if lo <= left + delta and right + delta <= hi or not lo <= centre <= hi:
        return delta

    def middle(d):
        return 0.5 * (min(max(left + d, lo), hi) + min(max(right + d, lo), hi))

    knots = sorted({lo - left, lo - right, hi - left, hi - right})
    if centre <= middle(knots[0]):
        return knots[0]
    for d1, d2 in zip(knots, knots[1:]):
        f1, f2 = middle(d1), middle(d2)
        if f1 <= centre <= f2:
            return d1 if f2 == f1 else d1 + (centre - f1) * (d2 - d1) / (f2 - f1)
    return knots[-1]


def finite(params, what: str) -> None:
    """A FuzzyNumberError unless every parameter of a foreign file's term is finite."""
    if not all(math.isfinite(v) for v in params):
        raise FuzzyNumberError(f"{what}: parameters must be finite")


def term_kinds() -> list[str]:
    """The shapes a term of a rule file may have, in registration order."""
    return [kind for kind, cls in SHAPES.items() if cls.term]


def term_notation_pattern() -> str:
    """A regular expression (ECMA-262, for the JSON schema) of a term's text: one of the
    shapes' names in any case, then its parenthesized numbers."""
    names = "|".join("".join(f"[{c.lower()}{c.upper()}]" if c.isalpha() else re.escape(c)
                             for c in kind) for kind in term_kinds())
    return rf"^\s*(?:{names})\s*\(.*\)\s*$"


def _numbers(body: str, what: str) -> tuple[float, ...]:
    parts = [s.strip() for s in body.split(",")]
    values = []
    for part in parts:
        if not re.fullmatch(_NUMBER, part):
            raise FuzzyNumberError(f"{what}: '{part}' is not a number")
        values.append(float(part))
    return tuple(values)


def parse_fuzzy_number(text, *, data: bool = False) -> FuzzyNumber:
    """Parse ``tri(a, b, c)`` and friends; with ``data=True`` also ``[a, b]`` and numbers.

    Term names (linguistic data cells) need a variable to resolve and are
    handled by the caller; anything else that does not parse raises
    :class:`FuzzyNumberError`.
    """
    if isinstance(text, FuzzyNumber):
        return text
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise FuzzyNumberError(f"expected a fuzzy number such as tri(a, b, c), got {text!r}")
    if isinstance(text, (int, float)):
        if not data:
            raise FuzzyNumberError(
                f"a bare number ({text}) is only a datum; a term needs singleton({text})")
        return FuzzyNumber("crisp", (float(text),))
    if data and _CRISP.match(text):
        return FuzzyNumber("crisp", (float(text),))
    match = _INTERVAL.match(text)
    if match:
        if not data:
            raise FuzzyNumberError(f"an interval ({text.strip()}) is only a datum, not a term")
        return FuzzyNumber("interval", _numbers(match.group(1), "interval"))
    match = _CALL.match(text)
    if not match:
        raise FuzzyNumberError(f"'{text.strip()}' is not a fuzzy number (e.g. tri(a, b, c))")
    kind = match.group(1).lower()
    if kind not in term_kinds():
        raise FuzzyNumberError(
            f"unknown fuzzy number '{match.group(1)}': expected one of {', '.join(term_kinds())}")
    return FuzzyNumber(kind, _numbers(match.group(2), kind))


def possibility(a: FuzzyNumber, b: FuzzyNumber) -> float:
    """``sup_u min(a(u), b(u))``: how possible it is that a and b name the same value.

    Exact for piecewise-linear shapes (breakpoints and crossings are examined);
    smooth shapes are searched on a dense grid and refined around its best point.
    """
    if a.is_point:
        return float(b.membership(a.params[0]))
    if b.is_point:
        return float(a.membership(b.params[0]))
    lo_a, hi_a = a.support()
    lo_b, hi_b = b.support()
    lo, hi = max(lo_a, lo_b), min(hi_a, hi_b)
    if lo > hi:
        return 0.0
    points = [v for v in a.breakpoints() + b.breakpoints()]
    finite = [v for v in points + [lo, hi] if math.isfinite(v)]
    if not math.isfinite(lo):
        lo = min(finite) - 1.0
    if not math.isfinite(hi):
        hi = max(finite) + 1.0
    candidates = sorted({min(max(v, lo), hi) for v in points} | {lo, hi})
    if a.is_piecewise_linear and b.is_piecewise_linear:
        xs = np.array(candidates)
        # Between consecutive breakpoints both are linear: add where a - b changes sign.
        mid_l = xs[:-1] + 1e-9 * (xs[1:] - xs[:-1])
        mid_r = xs[1:] - 1e-9 * (xs[1:] - xs[:-1])
        da = a.membership(mid_l) - b.membership(mid_l)
        db = a.membership(mid_r) - b.membership(mid_r)
        cross = (da * db) < 0
        t = da[cross] / (da[cross] - db[cross])
        roots = mid_l[cross] + t * (mid_r[cross] - mid_l[cross])
        probe = np.concatenate([xs, roots, mid_l, mid_r])
        return float(np.max(np.minimum(a.membership(probe), b.membership(probe))))
    grid = np.unique(np.concatenate([np.linspace(lo, hi, SMOOTH_GRID + 1), np.array(candidates)]))
    values = np.minimum(a.membership(grid), b.membership(grid))
    best = int(np.argmax(values))
    step = (hi - lo) / SMOOTH_GRID
    fine = np.linspace(grid[best] - step, grid[best] + step, 201)
    return float(max(values[best], np.max(np.minimum(a.membership(fine), b.membership(fine)))))


class TermBank:
    """Memberships of many terms at once: x (N,) -> (N, n_terms).

    Shapes that are trapezoids (:meth:`FuzzyNumber.trapezoid`: triangles, trapezoids)
    are evaluated together in one broadcast (the common case, and the hot path of both
    inference and extraction); other shapes one by one.
    """

    def __init__(self, terms: list[FuzzyNumber]):
        self.n_terms = len(terms)
        linear, params, self.others = [], [], []
        for k, term in enumerate(terms):
            corners = term.trapezoid()
            if corners is not None:
                params.append(corners)
                linear.append(k)
            else:
                self.others.append((k, term))
        self.linear = np.array(linear, dtype=np.int64)
        p = np.array(params, dtype=float).reshape(-1, 4)
        self.params = p
        # membership = clip(min(x * rise + rise_offset, x * fall + fall_offset), 0, 1); an open
        # shoulder has slope 0 and a large offset, so the other side decides
        rising, falling = p[:, 1] > p[:, 0], p[:, 3] > p[:, 2]
        # slopes capped: a subnormal spread would give an infinite slope and inf - inf = NaN
        with np.errstate(divide="ignore", over="ignore"):
            self.rise = np.where(rising, np.minimum(1e300, 1.0 / np.where(rising, p[:, 1] - p[:, 0], 1.0)), 0.0)
            self.fall = np.where(falling, np.minimum(1e300, 1.0 / np.where(falling, p[:, 3] - p[:, 2], 1.0)), 0.0)
        self.rise_offset = np.where(rising, -p[:, 0] * self.rise, 2.0)
        self.fall_slope = -self.fall
        self.fall_offset = np.where(falling, p[:, 3] * self.fall, 2.0)

    _CHUNK = 1 << 15  # rows per pass: keeps the temporaries in cache

    def ramps(self, x: np.ndarray, terms_first: bool = False) -> np.ndarray:
        """The piecewise-linear terms' memberships at ``x`` (N,): (N, K), or (K, N) with
        ``terms_first`` (reductions over rows then run along the fast axis).

        The one formula: clip(min(rise x + rise_offset, fall_slope x + fall_offset), 0, 1).
        """
        shape = (-1, 1) if terms_first else (1, -1)
        xs = x[None, :] if terms_first else x[:, None]
        up = xs * self.rise.reshape(shape)
        up += self.rise_offset.reshape(shape)
        down = xs * self.fall_slope.reshape(shape)
        down += self.fall_offset.reshape(shape)
        np.minimum(up, down, out=up)
        np.clip(up, 0.0, 1.0, out=up)
        return up

    def __call__(self, x: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Memberships of every term at every x: (N,) -> (N, n_terms)."""
        x = np.asarray(x, dtype=float)
        if out is None:
            out = np.empty((x.shape[0], self.n_terms))
        if len(self.linear):
            whole = len(self.linear) == self.n_terms
            for start in range(0, x.shape[0], self._CHUNK):
                up = self.ramps(x[start:start + self._CHUNK])
                if whole:
                    out[start:start + self._CHUNK] = up
                else:
                    out[start:start + self._CHUNK, self.linear] = up
        for k, term in self.others:
            out[:, k] = term.membership(x)
        return out

    def best(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Index of the highest-membership term of each x (first on ties) and that membership."""
        x = np.asarray(x, dtype=float)
        if len(self.linear) != self.n_terms:
            m = self(x)
            index = m.argmax(axis=1)
            return index, np.take_along_axis(m, index[:, None], axis=1)[:, 0]
        up = self.ramps(x, terms_first=True)
        index = up.argmax(axis=0)
        return index, up[index, np.arange(len(x))]


def interval_possibility(low: np.ndarray, high: np.ndarray, term: FuzzyNumber) -> np.ndarray:
    """Vectorized possibility of closed intervals [low, high] with a term: its highest
    membership on each (:meth:`FuzzyNumber.sup_between`)."""
    return term.sup_between(low, high)
