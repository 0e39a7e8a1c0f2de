"""Fuzzy numbers in the one text notation of docs/formats.md ("Fuzzy numbers").

Every membership function and every fuzzy datum is a :class:`FuzzyNumber`:
parsed here, evaluated here on numpy arrays, compared here by possibility.
Rule files and CSV cells both go through :func:`parse_fuzzy_number`.

Shoulders: ``tri(a, a, c)`` and ``trap(a, a, c, d)`` are open to the left
(membership 1 for every x <= a), ``tri(a, c, c)`` and ``trap(a, b, c, c)`` open
to the right. Inside a variable's range this is the usual end term of a partition.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from lnhd_cli.errors import FuzzyNumberError

# Number of parameters of each shape; "interval" and "crisp" only appear in data cells.
ARITY = {"tri": 3, "trap": 4, "gauss": 2, "gbell": 3, "sigmoid": 2, "singleton": 1,
         "interval": 2, "crisp": 1}
RULE_FILE_KINDS = ("tri", "trap", "gauss", "gbell", "sigmoid", "singleton")
GAUSS_REACH = 8.0  # sigmas: a Gaussian's support for possibility (membership < 1.3e-14 beyond)
GBELL_FLOOR = 1e-6  # a generalized bell's support ends where its membership falls below this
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


@dataclass(frozen=True)
class FuzzyNumber:
    """A fuzzy set on the real line: a shape name and its parameters."""

    kind: str
    params: tuple[float, ...]

    def __post_init__(self):
        _validate(self.kind, self.params)

    # ----- text -------------------------------------------------------------
    def __str__(self) -> str:
        if self.kind == "crisp":
            return format_number(self.params[0])
        body = ", ".join(format_number(p) for p in self.params)
        if self.kind == "interval":
            return f"[{body}]"
        return f"{self.kind}({body})"

    # ----- shape ------------------------------------------------------------
    @property
    def is_point(self) -> bool:
        """A single point: a singleton, a crisp datum, or a triangle with a = c."""
        return self.kind in ("singleton", "crisp") or (
            self.kind == "tri" and self.params[0] == self.params[2])

    @property
    def is_piecewise_linear(self) -> bool:
        """Straight between its breakpoints (possibility is then computed exactly)."""
        return self.kind in ("tri", "trap", "singleton", "crisp", "interval")

    def membership(self, x) -> np.ndarray:
        """Membership degrees of ``x`` (any array shape), as float64 in [0, 1]."""
        x = np.asarray(x, dtype=float)
        k, p = self.kind, self.params
        if self.is_point:
            return (x == p[0]).astype(float)  # exact: a tolerance would disagree with possibility()
        if k in ("tri", "trap"):  # the one piecewise-linear formula, shared with the engine
            return TermBank([self])(x.ravel())[:, 0].reshape(x.shape)
        if k == "interval":
            return ((x >= p[0]) & (x <= p[1])).astype(float)
        if k == "gauss":
            return np.exp(-0.5 * ((x - p[0]) / p[1]) ** 2)
        if k == "gbell":
            a, b, c = p
            return 1.0 / (1.0 + np.abs((x - c) / a) ** (2.0 * b))
        if k == "sigmoid":
            slope, centre = p
            with np.errstate(over="ignore"):
                return 1.0 / (1.0 + np.exp(-slope * (x - centre)))
        raise AssertionError(k)

    def core(self, lo: float = -math.inf, hi: float = math.inf) -> tuple[float, float]:
        """The set where membership is highest, intersected with [lo, hi]."""
        k, p = self.kind, self.params
        if self.is_point or k in ("gauss", "gbell"):
            left = right = p[0] if k != "gbell" else p[2]
        elif k == "tri":
            left = -math.inf if p[0] == p[1] else p[1]
            right = math.inf if p[1] == p[2] else p[1]
        elif k == "trap":
            left = -math.inf if p[0] == p[1] else p[1]
            right = math.inf if p[2] == p[3] else p[2]
        elif k == "interval":
            left, right = p
        else:  # sigmoid: rises towards one end
            left, right = (math.inf, math.inf) if p[0] > 0 else (-math.inf, -math.inf)
        left, right = min(max(left, lo), hi), max(min(right, hi), lo)
        return left, right

    def centre(self, lo: float = -math.inf, hi: float = math.inf) -> float:
        """Mean of maximum inside [lo, hi]: the value ``wavg`` uses for a term."""
        left, right = self.core(lo, hi)
        return 0.5 * (left + right)

    def negated(self) -> "FuzzyNumber":
        """The mirror image x -> -x (a reflected datum or term)."""
        p = self.params
        if self.kind in ("tri", "trap", "interval"):
            return FuzzyNumber(self.kind, tuple(-v for v in reversed(p)))
        if self.kind in ("crisp", "singleton"):
            return FuzzyNumber(self.kind, (-p[0],))
        if self.kind == "gauss":
            return FuzzyNumber("gauss", (-p[0], p[1]))
        if self.kind == "gbell":
            return FuzzyNumber("gbell", (p[0], p[1], -p[2]))
        if self.kind == "sigmoid":
            return FuzzyNumber("sigmoid", (-p[0], -p[1]))
        raise FuzzyNumberError(f"a {self.kind} number cannot be mirrored")

    def scaled(self, factor: float) -> "FuzzyNumber":
        """The shape stretched by ``factor`` > 0 about 0 (x -> factor x): a term in other units."""
        p = self.params
        if self.kind in ("tri", "trap", "interval", "crisp", "singleton", "gauss"):
            return FuzzyNumber(self.kind, tuple(v * factor for v in p))
        if self.kind == "gbell":
            return FuzzyNumber("gbell", (p[0] * factor, p[1], p[2] * factor))
        return FuzzyNumber("sigmoid", (p[0] / factor, p[1] * factor))

    def moved_to(self, centre: float, lo: float = -math.inf, hi: float = math.inf) -> "FuzzyNumber":
        """The same shape moved so that its :meth:`centre` inside [lo, hi] is ``centre``.

        A shoulder open towards a range end would not keep its mean of maximum when
        moved, so it is closed with the spread of its other side first.
        """
        left, right = self.core(lo, hi)
        if self.kind in ("tri", "trap"):
            p = list(self.params)
            a, d = p[0], p[-1]
            b, c = (p[1], p[1]) if self.kind == "tri" else (p[1], p[2])
            if a == b and b <= lo:  # open to the left
                a = b - (d - c)
            if c == d and c >= hi:  # open to the right
                d = c + (b - a)
            shift = centre - 0.5 * (b + c)
            shape = (a, b, d) if self.kind == "tri" else (a, b, c, d)
            return FuzzyNumber(self.kind, tuple(v + shift for v in shape))
        shift = centre - 0.5 * (left + right)
        if self.kind in ("gauss", "singleton"):
            return FuzzyNumber(self.kind, (self.params[0] + shift, *self.params[1:]))
        if self.kind == "gbell":
            a, b, c = self.params
            return FuzzyNumber("gbell", (a, b, c + shift))
        raise FuzzyNumberError(f"a {self.kind} term cannot be moved to a new centre")

    def support(self) -> tuple[float, float]:
        """Where membership is not (practically) zero; infinite for open shapes."""
        k, p = self.kind, self.params
        if self.is_point:
            return p[0], p[0]
        if k == "tri":
            return (-math.inf if p[0] == p[1] else p[0]), (math.inf if p[1] == p[2] else p[2])
        if k == "trap":
            return (-math.inf if p[0] == p[1] else p[0]), (math.inf if p[2] == p[3] else p[3])
        if k == "interval":
            return p
        if k == "gauss":
            return p[0] - GAUSS_REACH * p[1], p[0] + GAUSS_REACH * p[1]
        if k == "gbell":  # 1 / (1 + r^(2b)) < GBELL_FLOOR where r > (1 / GBELL_FLOOR)^(1 / 2b)
            reach = abs(p[0]) * (1.0 / GBELL_FLOOR) ** (1.0 / (2.0 * p[1]))
            return p[2] - reach, p[2] + reach
        return -math.inf, math.inf

    def breakpoints(self) -> list[float]:
        """Where the shape bends or peaks: the points :func:`possibility` examines."""
        k, p = self.kind, self.params
        if k in ("tri", "trap", "interval", "singleton", "crisp"):
            return list(p)
        if k == "gbell":
            return [p[2]]
        return [p[0]] if k == "gauss" else [p[1]]


def _validate(kind: str, params: tuple[float, ...]) -> None:
    if kind not in ARITY:
        raise FuzzyNumberError(
            f"unknown fuzzy number '{kind}': expected one of {', '.join(RULE_FILE_KINDS)}")
    if len(params) != ARITY[kind]:
        raise FuzzyNumberError(f"{kind} takes {ARITY[kind]} numbers, got {len(params)}")
    if not all(math.isfinite(v) for v in params):
        raise FuzzyNumberError(f"{kind}: parameters must be finite numbers")
    if kind in ("tri", "trap", "interval") and any(
            params[i] > params[i + 1] for i in range(len(params) - 1)):
        names = {"tri": "a <= b <= c", "trap": "a <= b <= c <= d", "interval": "a <= b"}[kind]
        shown = ", ".join(format_number(v) for v in params)
        raise FuzzyNumberError(f"{kind}({shown}) is out of order: need {names}")
    if kind == "gauss" and params[1] <= 0:
        raise FuzzyNumberError("gauss(mean, sigma) needs sigma > 0")
    if kind == "gbell" and (params[0] == 0 or params[1] <= 0):
        raise FuzzyNumberError("gbell(a, b, c) needs a != 0 and b > 0")
    if kind == "sigmoid" and params[0] == 0:
        raise FuzzyNumberError("sigmoid(slope, center) needs slope != 0")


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
    if kind not in RULE_FILE_KINDS:
        raise FuzzyNumberError(
            f"unknown fuzzy number '{match.group(1)}': expected one of {', '.join(RULE_FILE_KINDS)}")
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

    Triangles and trapezoids are evaluated together in one broadcast (the common
    case, and the hot path of both inference and extraction); other shapes one by one.
    """

    def __init__(self, terms: list[FuzzyNumber]):
        self.n_terms = len(terms)
        linear, params, self.others = [], [], []
        for k, term in enumerate(terms):
            if term.kind in ("tri", "trap") and not term.is_point:
                p = term.params
                params.append((p[0], p[1], p[1], p[2]) if term.kind == "tri" else p)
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
    """Vectorized possibility of closed intervals [low, high] with a unimodal term.

    For a unimodal membership function the supremum over an interval is 1 where
    the interval meets the core, else the larger of its values at the two ends.
    """
    core_lo, core_hi = term.core()
    meets_core = (low <= core_hi) & (high >= core_lo)
    ends = np.maximum(term.membership(low), term.membership(high))
    return np.where(meets_core, 1.0, ends)
