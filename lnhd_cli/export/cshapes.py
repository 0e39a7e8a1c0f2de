"""The C form of every term shape an input may have: a helper function per shape and the
call that evaluates one term.

In double precision each helper computes what the shape's ``membership`` in
:mod:`lnhd_cli.fuzzy.shapes` computes, operation by operation (numpy's ``t ** 2`` is
``t * t``, ``t ** 0.5`` a square root, the exponential and cosine the C library's, which
``lnhd_cli.numerics`` calls too), so the memberships are lnhd's to the last bit; the
constants a shape derives from its parameters (``b - a``, ``10 / width``, ``radius ** 2``)
are computed here by Python, as lnhd computes them. Triangles and trapezoids take the
engine's own slopes and offsets (:class:`~lnhd_cli.fuzzy.numbers.TermBank`).

With ``float`` a trapezoid is written ``(x - a) rise``, which is exactly 0 at its foot: the
engine's ``x rise + offset`` leaves a rounding residue there in single precision, a
membership of 1e-8 where lnhd has none (a rule would fire where lnhd's does not).

A new shape needs an entry in :data:`FORMS` (docs/extending.md, "A new term shape");
without one :func:`membership_call` raises :class:`NoCForm` and ``lnhd export`` refuses the
term at its line.
"""

from __future__ import annotations

import math

import numpy as np

from lnhd_cli.export.ctext import Real
from lnhd_cli.fuzzy.numbers import FuzzyNumber

# the helper functions, by name; ``real`` is the export's type, EXP and friends its functions
HELPERS = {
    "trapezoid_double": """\
/* lnhd's one formula for triangles and trapezoids (TermBank):
   clip(min(x rise + rise_offset, x fall_slope + fall_offset), 0, 1) */
static real trapezoid(real x, real rise, real rise_offset, real fall_slope, real fall_offset)
{
    real up = x * rise;
    real down = x * fall_slope;
    real m;
    up += rise_offset;
    down += fall_offset;
    m = up < down ? up : down;
    return m < 0 ? 0 : (m > 1 ? 1 : m);
}
""",
    "trapezoid_float": """\
/* triangles and trapezoids: clip(min((x - a) rise + rise_offset, (d - x) fall + fall_offset), 0, 1);
   an open side has slope 0 and offset 2 */
static real trapezoid(real x, real a, real rise, real rise_offset, real d, real fall,
                      real fall_offset)
{
    real up = (x - a) * rise + rise_offset;
    real down = (d - x) * fall + fall_offset;
    real m = up < down ? up : down;
    return m < 0 ? 0 : (m > 1 ? 1 : m);
}
""",
    "point": """\
/* a single point: 1 there, 0 elsewhere */
static real point(real x, real at)
{
    return x == at ? 1 : 0;
}
""",
    "gauss": """\
static real gauss(real x, real mean, real sigma)
{
    real t = (x - mean) / sigma;
    return EXP((real)-0.5 * (t * t));
}
""",
    "gbell": """\
/* 1 / (1 + |(x - c) / a|^(2b)); numpy takes a power 2 as a square, 0.5 as a root */
static real gbell(real x, real a, real two_b, real c)
{
    real t = FABS((x - c) / a);
    real p = two_b == 2 ? t * t : (two_b == 1 ? t : (two_b == (real)0.5 ? SQRT(t) : POW(t, two_b)));
    return 1 / (1 + p);
}
""",
    "sigmoid": """\
static real sigmoid(real x, real minus_slope, real centre)
{
    return 1 / (1 + EXP(minus_slope * (x - centre)));
}
""",
    "gauss2": """\
static real gauss2(real x, real mean1, real sigma1, real mean2, real sigma2)
{
    real t = (x - mean1) / sigma1;
    real u = (x - mean2) / sigma2;
    real left = x < mean1 ? EXP((real)-0.5 * (t * t)) : 1;
    return left * (x > mean2 ? EXP((real)-0.5 * (u * u)) : 1);
}
""",
    "s_curve": """\
/* MATLAB's smf: 0 up to a, two parabolas meeting at the middle, 1 from b */
static real s_curve(real x, real a, real b, real width, real middle)
{
    real t = (x - a) / width;
    real u = (x - b) / width;
    return x <= a ? 0 : (x <= middle ? 2 * (t * t) : (x < b ? 1 - 2 * (u * u) : 1));
}
""",
    "rectangle": """\
static real rectangle(real x, real start, real end)
{
    return x >= start && x <= end ? 1 : 0;
}
""",
    "binary": """\
/* 1 from start upwards (side > 0) or downwards */
static real binary(real x, real start, real side)
{
    return (side > 0 ? x >= start : x <= start) ? 1 : 0;
}
""",
    "concave": """\
/* rising: (e - i) / (2e - i - x) below end; falling: (i - e) / (i - 2e + x) above it */
static real concave(real x, real end, real numerator, real base, real rising)
{
    if (rising > 0)
        return x < end ? numerator / (base - x) : 1;
    return x > end ? numerator / (base + x) : 1;
}
""",
    "arc_double": """\
static real arc(real x, real start, real end, real radius_squared, real radius, real rising)
{
    real t = x - end;
    real v = radius_squared - t * t;
    real on_arc = SQRT(v > 0 ? v : 0) / radius;
    if (rising > 0)
        return x < start ? 0 : (x > end ? 1 : on_arc);
    return x > start ? 0 : (x < end ? 1 : on_arc);
}
""",
    "arc_float": """\
/* r^2 - (x - end)^2 as (x - start)(2 end - start - x): 0 at the start, where the root of a
   rounding residue would be large */
static real arc(real x, real start, real end, real far, real radius, real rising)
{
    real v = (x - start) * (far - x);
    real on_arc = SQRT(v > 0 ? v : 0) / radius;
    if (rising > 0)
        return x < start ? 0 : (x > end ? 1 : on_arc);
    return x > start ? 0 : (x < end ? 1 : on_arc);
}
""",
    "semiellipse_double": """\
static real semiellipse(real x, real start, real end, real centre, real radius_squared,
                        real radius)
{
    real t = x - centre;
    real v = radius_squared - t * t;
    return x >= start && x <= end ? SQRT(v > 0 ? v : 0) / radius : 0;
}
""",
    "semiellipse_float": """\
/* r^2 - (x - centre)^2 as (x - start)(end - x): 0 at both ends */
static real semiellipse(real x, real start, real end, real radius)
{
    real v = (x - start) * (end - x);
    return x >= start && x <= end ? SQRT(v > 0 ? v : 0) / radius : 0;
}
""",
    "spike": """\
static real spike(real x, real scale, real centre)
{
    return EXP(-FABS(scale * (x - centre)));
}
""",
    "cosine_double": """\
static real cosine(real x, real low, real high, real scale, real centre)
{
    return x >= low && x <= high ? (real)0.5 * (1 + COS(scale * (x - centre))) : 0;
}
""",
    "cosine_float": """\
/* (1 + cos(2 pi (x - centre) / width)) / 2 as sin(pi u / width)^2, u the distance to the
   nearer end: near an end 1 + cos would leave a rounding residue */
static real cosine(real x, real centre, real half_width, real scale)
{
    real u = half_width - FABS(x - centre);
    real s = SIN(scale * u);
    return u >= 0 ? s * s : 0;
}
""",
    "discrete": """\
/* numpy's interp: straight between the points, the first and last y beyond them */
static real discrete(real x, int n, const real *xs, const real *ys, const real *slopes)
{
    int j = n - 1;
    real y;
    if (x > xs[n - 1])
        return ys[n - 1];
    if (x < xs[0])
        return ys[0];
    while (j > 0 && xs[j] > x)
        j--;
    if (j == n - 1 || xs[j] == x)
        return ys[j];
    y = slopes[j] * (x - xs[j]) + ys[j];
    if (y != y) {
        y = slopes[j] * (x - xs[j + 1]) + ys[j + 1];
        if (y != y && ys[j] == ys[j + 1])
            y = ys[j];
    }
    return y;
}
""",
    "sshape": """\
static real sshape(real x, real a, real b, real width, real middle)
{
    return s_curve(x, a, b, width, middle);
}
""",
    "zshape_double": """\
static real zshape(real x, real a, real b, real width, real middle)
{
    return 1 - s_curve(x, a, b, width, middle);
}
""",
    "zshape_float": """\
/* 1 - smf, its tail written out: 1 - (1 - 2u^2) would leave a rounding residue near b */
static real zshape(real x, real a, real b, real width, real middle)
{
    real t = (x - a) / width;
    real u = (x - b) / width;
    return x <= a ? 1 : (x <= middle ? 1 - 2 * (t * t) : (x < b ? 2 * (u * u) : 0));
}
""",
    "pishape_double": """\
static real pishape(real x, real a, real b, real w1, real m1, real c, real d, real w2, real m2)
{
    return s_curve(x, a, b, w1, m1) * (1 - s_curve(x, c, d, w2, m2));
}
""",
    "pishape_float": """\
static real pishape(real x, real a, real b, real w1, real m1, real c, real d, real w2, real m2)
{
    return s_curve(x, a, b, w1, m1) * zshape(x, c, d, w2, m2);
}
""",
    "dsigmoid_double": """\
static real dsigmoid(real x, real s1, real c1, real s2, real c2)
{
    return FABS(sigmoid(x, s1, c1) - sigmoid(x, s2, c2));
}
""",
    "dsigmoid_float": """\
/* |1 / (1 + e1) - 1 / (1 + e2)| as |e2 - e1| / ((1 + e1)(1 + e2)): where both sigmoids are
   near 1 their difference would be a rounding residue */
static real dsigmoid(real x, real s1, real c1, real s2, real c2)
{
    real e1 = EXP(s1 * (x - c1)), e2 = EXP(s2 * (x - c2));
    real p1 = 1 / (1 + e1), p2 = 1 / (1 + e2);
    if (e1 > HUGE_VALF / 2 || e2 > HUGE_VALF / 2)
        return FABS(p1 - p2);
    return FABS(e2 - e1) * p1 * p2;
}
""",
    "psigmoid": """\
static real psigmoid(real x, real s1, real c1, real s2, real c2)
{
    return sigmoid(x, s1, c1) * sigmoid(x, s2, c2);
}
""",
}
# the helpers each helper calls, by precision
NEEDS = {"double": {"sshape": ["s_curve"], "zshape": ["s_curve"], "pishape": ["s_curve"],
                    "dsigmoid": ["sigmoid"], "psigmoid": ["sigmoid"]},
         "float": {"sshape": ["s_curve"], "pishape": ["s_curve", "zshape"],
                   "psigmoid": ["sigmoid"]}}


class NoCForm(Exception):
    """A shape the C export has no form of."""


def _s_args(a: float, b: float) -> list[float]:
    return [a, b, b - a, 0.5 * (a + b)]  # _s_curve's width and middle, as lnhd computes them


def _trapezoid(term, bank, k, real: Real):
    """The engine's slopes and offsets of a trapezoid (double), or the float form's."""
    at = int(np.flatnonzero(bank.linear == k)[0])
    rise, rise_offset = float(bank.rise[at]), float(bank.rise_offset[at])
    fall_slope, fall_offset = float(bank.fall_slope[at]), float(bank.fall_offset[at])
    if not real.single:
        return "trapezoid", [rise, rise_offset, fall_slope, fall_offset]
    a, _, _, d = term.trapezoid()
    cap = 3e38  # a float's largest slope: a slope of inf would make 0 * inf at the foot
    return "trapezoid", [a if rise else 0.0, min(rise, cap), 0.0 if rise else 2.0,
                         d if fall_slope else 0.0, min(-fall_slope, cap), 0.0 if fall_slope else 2.0]


def _arc(p, real: Real):
    start, end = p
    radius = end - start
    rising = 1.0 if start < end else -1.0
    if real.single:
        return "arc", [start, end, 2.0 * end - start, abs(radius), rising]
    return "arc", [start, end, radius ** 2, abs(radius), rising]


def _concave(p):
    i, e = p
    if i < e:
        return "concave", [e, e - i, 2.0 * e - i, 1.0]
    return "concave", [e, i - e, i - 2.0 * e, -1.0]


def _semiellipse(p, real: Real):
    start, end = p
    radius, centre = 0.5 * (end - start), 0.5 * (start + end)
    if real.single:
        return "semiellipse", [start, end, radius]
    return "semiellipse", [start, end, centre, radius ** 2, radius]


def _cosine(p, real: Real):
    centre, width = p
    if real.single:
        return "cosine", [centre, 0.5 * width, np.pi / width]
    return "cosine", [centre - 0.5 * width, centre + 0.5 * width, 2.0 / width * np.pi, centre]


# shape -> (helper, its parameters after x) from the term's parameters
FORMS = {
    "gauss": lambda p: ("gauss", list(p)),
    "gbell": lambda p: ("gbell", [p[0], 2.0 * p[1], p[2]]),
    "sigmoid": lambda p: ("sigmoid", [-p[0], p[1]]),
    "gauss2": lambda p: ("gauss2", list(p)),
    "sshape": lambda p: ("sshape", _s_args(*p)),
    "zshape": lambda p: ("zshape", _s_args(*p)),
    "pishape": lambda p: ("pishape", _s_args(p[0], p[1]) + _s_args(p[2], p[3])),
    "dsigmoid": lambda p: ("dsigmoid", [-p[0], p[1], -p[2], p[3]]),
    "psigmoid": lambda p: ("psigmoid", [-p[0], p[1], -p[2], p[3]]),
    "rectangle": lambda p: ("rectangle", list(p)),
    "binary": lambda p: ("binary", list(p)),
    "concave": _concave,
    "arc": _arc,  # these three take the precision: their float form differs
    "semiellipse": _semiellipse,
    "spike": lambda p: ("spike", [10.0 / p[1], p[0]]),
    "cosine": _cosine,
}
def membership_call(term: FuzzyNumber, bank, k: int, x: str, real: Real,
                    tables: list[str], table_name: str) -> tuple[str, str]:
    """(helper, C expression) of term ``k`` of an input's :class:`TermBank` ``bank`` at the
    C expression ``x``. A discrete term appends its arrays to ``tables`` (named from
    ``table_name``). Raises :class:`NoCForm` for a shape without a C form."""
    if term.trapezoid() is not None:
        helper, args = _trapezoid(term, bank, k, real)
    elif term.is_point:
        helper, args = "point", [term.params[0]]
    elif term.kind == "discrete":
        return "discrete", _discrete(term, x, real, tables, table_name)
    elif term.kind in ("arc", "semiellipse", "cosine"):
        helper, args = FORMS[term.kind](term.params, real)
    elif term.kind in FORMS:
        helper, args = FORMS[term.kind](term.params)
    else:
        raise NoCForm(term.kind)
    return helper, f"{helper}({x}, {', '.join(real.literal(real.value(a)) for a in args)})"


def _discrete(term, x: str, real: Real, tables: list[str], name: str) -> str:
    xs, ys = list(term.params[0::2]), list(term.params[1::2])
    slopes = []
    for j in range(len(xs) - 1):  # numpy's interp: (y[j+1] - y[j]) / (x[j+1] - x[j])
        gap = xs[j + 1] - xs[j]
        slopes.append((ys[j + 1] - ys[j]) / gap if gap else 0.0)  # a vertical step: never read
    slopes.append(0.0)
    for suffix, values in (("x", xs), ("y", ys), ("slope", slopes)):
        values = [real.value(v) for v in values]
        finite = [v if math.isfinite(v) else (3e38 if v > 0 else -3e38) for v in values]
        tables.append(f"static const real {name}_{suffix}[{len(values)}] = {real.array(finite)};")
    return f"discrete({x}, {len(xs)}, {name}_x, {name}_y, {name}_slope)"


def helper_sources(names: set[str], real: Real) -> str:
    """The C of the helpers ``names`` (and those they call), in a fixed order."""
    wanted = set(names)
    for name in names:
        wanted.update(NEEDS[real.name].get(name, []))
    parts = []
    for name, text in HELPERS.items():
        base, _, precision = name.rpartition("_") if name.endswith(("_double", "_float")) \
            else (name, "", "")
        if base in wanted and (not precision or precision == real.name):
            parts.append(text)
    return "\n".join(parts)
