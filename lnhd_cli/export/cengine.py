"""The C that every exported rule base shares: the AND, the firing of the output terms,
the weighted average, the sampled defuzzifiers and the fast centroid's clip tables, as
``lnhd_cli/fuzzy/engine.py`` computes them.

Sums are numpy's pairwise sums, in numpy's order (8 accumulators on blocks of up to 128
numbers, halves above that), so that a rule base's sums are the engine's own to the last
bit, and are fast: 8 independent additions at a time. The grid is numpy's ``linspace``
(``k step + lo``, the last point ``hi``); the aggregated membership is computed where a
fired term is not 0, and 0 elsewhere adds nothing (x + 0 = x). Only the sections a rule
base uses are written (:func:`engine_source`).
"""

from __future__ import annotations

from lnhd_cli.export.ctext import Real
from lnhd_cli.fuzzy import engine as lnhd_engine
from lnhd_cli.fuzzy import operators as lnhd_operators

# the engine's thresholds; in single precision a tie is within a few float steps, not 1e-9
NEGLIGIBLE = lnhd_engine._NEGLIGIBLE
EMPTY_AREA = lnhd_engine._EMPTY_AREA
AT_TOP = {"double": lnhd_operators._AT_TOP, "float": 1.0 - 1e-6}
HALF = {"double": lnhd_operators._HALF, "float": 0.5 * (1.0 - 1e-5)}
# the operators of lnhd_cli.fuzzy.operators' registries the C below computes, by their key
OPERATORS = {"and": ("min", "prod", "lukasiewicz"), "implication": ("min", "prod"),
             "aggregation": ("max", "sum", "probsum"),
             "defuzzifier": ("centroid", "bisector", "mom", "som", "lom", "wavg")}

# the aggregated membership at a grid point from the fired (term, level) pairs
AGGREGATIONS = ("max", "sum", "probsum")
IMPLICATIONS = {"min": "level < m ? level : m", "prod": "level * m"}
_COMBINE = {"max": ("0", "a[k - start] = c > a[k - start] ? c : a[k - start];", ""),
            "sum": ("0", "a[k - start] += c;", ""),
            "probsum": ("1", "a[k - start] *= 1 - c;",
                        "\n    for (j = 0; j < n; j++)\n        a[j] = 1 - a[j];")}
# in single precision 1 - (1 - c) loses a small c to rounding: a + c - a c keeps it
_PROBSUM_FLOAT = ("0", "a[k - start] = a[k - start] + c - a[k - start] * c;", "")

PRELUDE = """\
#define NEGLIGIBLE {negligible}  /* firing strengths below this count as zero (rounding dust) */
#define EMPTY_AREA {empty}  /* an output area at or below this is no output */
#define AT_TOP {at_top}  /* mom, som, lom: within this share of the top is at the top */
#define HALF {half}  /* bisector: within this share of half an area counts as half */
"""

PAIRWISE = """\
/* numpy's pairwise summation of a[i], or of a[i] * value[terms[i]] when value is given:
   its order of additions, so its sums to the last bit */
static real pairwise_sum(const real *a, const real *value, const term_index *terms, long n)
{
    real r[8], res;
    long i, j, whole, half;
    if (n < 8) {
        res = 0;
        for (i = 0; i < n; i++)
            res += value ? a[i] * value[terms[i]] : a[i];
        return res;
    }
    if (n > 128) {
        half = n / 2;
        half -= half % 8;
        return pairwise_sum(a, value, terms, half)
            + pairwise_sum(a + half, value, value ? terms + half : terms, n - half);
    }
    for (j = 0; j < 8; j++)
        r[j] = value ? a[j] * value[terms[j]] : a[j];
    whole = n - n % 8;
    for (i = 8; i < whole; i += 8)
        for (j = 0; j < 8; j++)
            r[j] += value ? a[i + j] * value[terms[i + j]] : a[i + j];
    res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (i = whole; i < n; i++)
        res += value ? a[i] * value[terms[i]] : a[i];
    return res;
}
"""

RULES = """\
/* a rule base's rules: per rule, the membership column of each input (the last column,
   always 1, where the rule leaves the input out), its weight and its consequent term */
struct rules {
    int n_rules;
    int n_inputs;
    int n_terms;
    const column_index *columns;
    const real *weights;
    const term_index *terms;
};

static real clip(real x, real lo, real hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}
"""

STRENGTHS = {
    "min": """\
/* firing strengths: the minimum of the rule's memberships, times its weight */
static void strengths_min(const struct rules *rb, const real *mu, real *s)
{
    int r, i;
    for (r = 0; r < rb->n_rules; r++) {
        const column_index *c = rb->columns + r * rb->n_inputs;
        real v = mu[c[0]];
        for (i = 1; i < rb->n_inputs; i++)
            v = mu[c[i]] < v ? mu[c[i]] : v;
        v *= rb->weights[r];
        s[r] = v < NEGLIGIBLE ? 0 : v;
    }
}
""",
    "prod": """\
/* firing strengths: the product of the rule's memberships, times its weight */
static void strengths_prod(const struct rules *rb, const real *mu, real *s)
{
    int r, i;
    for (r = 0; r < rb->n_rules; r++) {
        const column_index *c = rb->columns + r * rb->n_inputs;
        real v = mu[c[0]];
        for (i = 1; i < rb->n_inputs; i++)
            v *= mu[c[i]];
        v *= rb->weights[r];
        s[r] = v < NEGLIGIBLE ? 0 : v;
    }
}
""",
    "lukasiewicz_double": """\
/* firing strengths: max(0, sum of the rule's memberships - (inputs - 1)), times its weight */
static void strengths_lukasiewicz(const struct rules *rb, const real *mu, real *s)
{
    real v[MAX_INPUTS];
    int r, i;
    for (r = 0; r < rb->n_rules; r++) {
        const column_index *c = rb->columns + r * rb->n_inputs;
        real sum;
        for (i = 0; i < rb->n_inputs; i++)
            v[i] = mu[c[i]];
        sum = pairwise_sum(v, 0, 0, rb->n_inputs) - (real)(rb->n_inputs - 1);
        sum = (sum > 0 ? sum : 0) * rb->weights[r];
        s[r] = sum < NEGLIGIBLE ? 0 : sum;
    }
}
""",
    "lukasiewicz_float": """\
/* firing strengths: max(0, sum of the rule's memberships - (inputs - 1)), times its weight,
   as the smallest membership less the others' shortfalls from 1: a small strength is not
   the rounding residue of 1 + m - 1. Each membership is a float's rounding of lnhd's, so
   where lnhd's strength is 0 (the memberships add up to inputs - 1) a float's is within a
   few rounding steps per input of it: below that it is no firing */
#define ROUNDING (4 * 1.1920929e-7f)
static void strengths_lukasiewicz(const struct rules *rb, const real *mu, real *s)
{
    int r, i, low;
    for (r = 0; r < rb->n_rules; r++) {
        const column_index *c = rb->columns + r * rb->n_inputs;
        real v, shortfall = 0;
        for (low = 0, i = 1; i < rb->n_inputs; i++)
            low = mu[c[i]] < mu[c[low]] ? i : low;
        for (i = 0; i < rb->n_inputs; i++)
            shortfall += i == low ? 0 : 1 - mu[c[i]];
        v = mu[c[low]] - shortfall;
        v = (v > (real)(rb->n_inputs - 1) * ROUNDING ? v : 0) * rb->weights[r];
        s[r] = v < NEGLIGIBLE ? 0 : v;
    }
}
""",
}

WAVG = """\
/* sum(strength x the consequent's value) / sum(strength); NaN where no rule fires */
static real wavg(const struct rules *rb, const real *s, const real *value)
{
    real total = pairwise_sum(s, 0, 0, rb->n_rules);
    real weighted = pairwise_sum(s, value, rb->terms, rb->n_rules);
    return total > 0 ? weighted / total : NAN;
}
"""

LINEAR = """\
/* Takagi-Sugeno: each term's value at the inputs, c1 x1 + ... + cn xn + k */
static void linear_values(const struct rules *rb, const real *x, const real *coefficients,
                          const real *constants, real *value)
{
    int t, i;
    for (t = 0; t < rb->n_terms; t++) {
        real v = x[0] * coefficients[t * rb->n_inputs];
        for (i = 1; i < rb->n_inputs; i++)
            v += x[i] * coefficients[t * rb->n_inputs + i];
        value[t] = v + constants[t];
    }
}
"""

FIRED = """\
/* what fired: (output term, level) pairs; per term (max, or sum with prod) or per rule */
struct fired {
    int n;
    int term[MAX_FIRED];
    real level[MAX_FIRED];
};
"""

FIRE = {
    "max": """\
/* each output term's level: the largest strength of the rules that conclude it */
static void fire_max(const struct rules *rb, const real *s, struct fired *f)
{
    real level[MAX_FIRED];
    int r, t;
    for (t = 0; t < rb->n_terms; t++)
        level[t] = 0;
    for (r = 0; r < rb->n_rules; r++)
        if (s[r] > level[rb->terms[r]])
            level[rb->terms[r]] = s[r];
    f->n = 0;
    for (t = 0; t < rb->n_terms; t++)
        if (level[t] > 0) {
            f->term[f->n] = t;
            f->level[f->n++] = level[t];
        }
}
""",
    "sum": """\
/* each output term's level: the sum of the strengths of the rules that conclude it
   (numpy's reduceat: the first, plus the pairwise sum of the others) */
static void fire_sum(const struct rules *rb, const real *s, struct fired *f)
{
    real mine[MAX_FIRED];
    int r, t, n;
    f->n = 0;
    for (t = 0; t < rb->n_terms; t++) {
        real level;
        for (n = 0, r = 0; r < rb->n_rules; r++)
            if (rb->terms[r] == t)
                mine[n++] = s[r];
        level = n ? mine[0] + pairwise_sum(mine + 1, 0, 0, n - 1) : 0;
        if (level > 0) {
            f->term[f->n] = t;
            f->level[f->n++] = level;
        }
    }
}
""",
    "rule": """\
/* every rule that fired, in rule order: its consequent and strength */
static void fire_rules(const struct rules *rb, const real *s, struct fired *f)
{
    int r;
    f->n = 0;
    for (r = 0; r < rb->n_rules; r++)
        if (s[r] > 0) {
            f->term[f->n] = rb->terms[r];
            f->level[f->n++] = s[r];
        }
}
""",
}

GRID = """\
/* a sampled output: the grid y_k = k step + lo (the last point hi), and each term's
   memberships on it, stored from its first to its last point above 0 */
struct grid {
    long n_points;
    real lo, hi, step;
    const long *first;
    const long *count;
    const long *start;
    const real *values;
    real empty;  /* an area at or below this is no output */
    int aggregation;
};

static real grid_point(const struct grid *g, long k)
{
    real y;
    if (k == g->n_points - 1)
        return g->hi;
    y = (real)k * g->step;
    return y + g->lo;
}

/* the grid points [lo, hi] where a fired term is above 0: 0 if there are none */
static int fired_span(const struct grid *g, const struct fired *f, long *lo, long *hi)
{
    int i;
    *lo = g->n_points;
    *hi = -1;
    for (i = 0; i < f->n; i++) {
        long first = g->first[f->term[i]], last = first + g->count[f->term[i]] - 1;
        if (g->count[f->term[i]] > 0 && first < *lo)
            *lo = first;
        if (g->count[f->term[i]] > 0 && last > *hi)
            *hi = last;
    }
    return *hi >= *lo;
}
"""

AGGREGATE = """\
static void aggregate_{name}(const struct grid *g, const struct fired *f, long start, long n,
                             real *restrict a)
{{
    long j, k, to;
    int i;
    for (j = 0; j < n; j++)
        a[j] = {start};
    for (i = 0; i < f->n; i++) {{
        long first = g->first[f->term[i]], last = first + g->count[f->term[i]];
        const real *restrict v = g->values + g->start[f->term[i]];
        real level = f->level[i];
        k = first > start ? first : start;
        to = last < start + n ? last : start + n;
        for (; k < to; k++) {{
            real m = v[k - first];
            real c = {implication};
            {combine}
        }}
    }}{finish}
}}
"""

SPAN = """\
#define BLOCK 128  /* numpy's pairwise block: the grid is aggregated this many points at a time */

/* the aggregated output membership at the grid points [start, start + n), n <= BLOCK */
static void aggregate(const struct grid *g, const struct fired *f, long start, long n, real *a)
{{
    switch (g->aggregation) {{
{cases}
    }}
}}

/* what a pass over the grid sums: SUM_CENTROID the area and the moment, SUM_AREA the area,
   SUM_TOP the grid points at the top (mom) */
enum {{ SUM_CENTROID, SUM_AREA, SUM_TOP }};
struct pass {{
    const struct grid *g;
    const struct fired *f;
    long lo, hi;
    int what;
    real top;
}};

/* what the pass adds at the grid points [start, start + n): e0[i] and, SUM_CENTROID, e1[i]
   the moment */
static void elements(const struct pass *p, long start, long n, real *restrict e0,
                     real *restrict e1)
{{
    long i;
    aggregate(p->g, p->f, start, n, e0);
    if (p->what == SUM_CENTROID) {{
        real step = p->g->step, lo = p->g->lo;
        for (i = 0; i < n; i++) {{
            real y = (real)(start + i) * step;
            e1[i] = e0[i] * (y + lo);
        }}
        if (start + n == p->g->n_points)
            e1[n - 1] = e0[n - 1] * p->g->hi;
        return;
    }}
    for (i = 0; i < n; i++) {{
        e1[i] = 0;
        if (p->what == SUM_TOP)
            e0[i] = e0[i] >= p->top ? grid_point(p->g, start + i) : 0;
    }}
}}

/* numpy's pairwise sum of one block of at most 128 grid points, [start, start + n): its 8
   accumulators (the points outside the fired terms' add 0) */
static void block_sums(const struct pass *p, long start, long n, real *sum)
{{
    real e0[BLOCK], e1[BLOCK], r0[8], r1[8];
    long i, from, to, whole;
    int j;
    from = start > p->lo ? start : p->lo;
    to = start + n < p->hi + 1 ? start + n : p->hi + 1;
    for (i = 0; i < from - start; i++)
        e0[i] = e1[i] = 0;
    elements(p, from, to - from, e0 + (from - start), e1 + (from - start));
    for (i = to - start; i < n; i++)
        e0[i] = e1[i] = 0;
    sum[0] = sum[1] = 0;
    if (n < 8) {{
        for (i = 0; i < n; i++) {{
            sum[0] += e0[i];
            sum[1] += e1[i];
        }}
        return;
    }}
    for (j = 0; j < 8; j++) {{
        r0[j] = e0[j];
        r1[j] = e1[j];
    }}
    whole = n - n % 8;
    for (i = 8; i < whole; i += 8)
        for (j = 0; j < 8; j++) {{
            r0[j] += e0[i + j];
            r1[j] += e1[i + j];
        }}
    sum[0] = ((r0[0] + r0[1]) + (r0[2] + r0[3])) + ((r0[4] + r0[5]) + (r0[6] + r0[7]));
    sum[1] = ((r1[0] + r1[1]) + (r1[2] + r1[3])) + ((r1[4] + r1[5]) + (r1[6] + r1[7]));
    for (i = whole; i < n; i++) {{
        sum[0] += e0[i];
        sum[1] += e1[i];
    }}
}}

/* numpy's pairwise sums over the grid points [start, start + n) of what p says: blocks of up
   to 128 points, halves above that (a part that no fired term reaches adds 0) */
static void grid_sums(const struct pass *p, long start, long n, real *sum)
{{
    real left[2], right[2];
    long half;
    sum[0] = sum[1] = 0;
    if (start > p->hi || start + n <= p->lo)
        return;
    if (n <= BLOCK) {{
        block_sums(p, start, n, sum);
        return;
    }}
    half = n / 2;
    half -= half % 8;
    grid_sums(p, start, half, left);
    grid_sums(p, start + half, n - half, right);
    sum[0] = left[0] + right[0];
    sum[1] = left[1] + right[1];
}}

static int start_pass(struct pass *p, const struct grid *g, const struct fired *f, int what)
{{
    p->g = g;
    p->f = f;
    p->what = what;
    p->top = 0;
    return fired_span(g, f, &p->lo, &p->hi);
}}
"""

DEFUZZIFIERS = {
    "centroid": """\
static real centroid(const struct grid *g, const struct fired *f)
{
    struct pass p;
    real sum[2];
    if (!start_pass(&p, g, f, SUM_CENTROID))
        return NAN;
    grid_sums(&p, 0, g->n_points, sum);
    return sum[0] > g->empty ? sum[1] / sum[0] : NAN;
}
""",
    "bisector": """\
/* the first grid point where the cumulated area reaches half the area */
static real bisector(const struct grid *g, const struct fired *f)
{
    struct pass p;
    real sum[2], a[BLOCK], cumulated = 0;
    long k, i, n;
    if (!start_pass(&p, g, f, SUM_AREA))
        return NAN;
    grid_sums(&p, 0, g->n_points, sum);
    if (!(sum[0] > 0))
        return NAN;
    for (k = p.lo; k <= p.hi; k += BLOCK) {
        n = p.hi - k + 1 < BLOCK ? p.hi - k + 1 : BLOCK;
        aggregate(g, f, k, n, a);
        for (i = 0; i < n; i++) {
            cumulated += a[i];
            if (cumulated >= HALF * sum[0])
                return grid_point(g, k + i);
        }
    }
    return grid_point(g, 0);
}
""",
    "maximum": """\
/* mom (which 0), som (1), lom (2): the mean, first or last grid point at the top */
static real maximum(const struct grid *g, const struct fired *f, int which)
{
    struct pass p;
    real sum[2], a[BLOCK], top = 0;
    long k, i, n, count = 0, first = -1, last = -1;
    if (!start_pass(&p, g, f, SUM_TOP))
        return NAN;
    for (k = p.lo; k <= p.hi; k += BLOCK) {
        n = p.hi - k + 1 < BLOCK ? p.hi - k + 1 : BLOCK;
        aggregate(g, f, k, n, a);
        for (i = 0; i < n; i++)
            if (a[i] > top)
                top = a[i];
    }
    if (!(top > 0))
        return NAN;
    p.top = top * AT_TOP;
    for (k = p.lo; k <= p.hi; k += BLOCK) {
        n = p.hi - k + 1 < BLOCK ? p.hi - k + 1 : BLOCK;
        aggregate(g, f, k, n, a);
        for (i = 0; i < n; i++)
            if (a[i] >= p.top) {
                count++;
                last = k + i;
                if (first < 0)
                    first = k + i;
            }
    }
    if (which == 1)
        return grid_point(g, first);
    if (which == 2)
        return grid_point(g, last);
    grid_sums(&p, 0, g->n_points, sum);
    return sum[0] / (real)count;
}
""",
}


CLIP_TABLES = """\
/* the engine's fast centroid (min implication with max or sum aggregation): per table, the
   memberships of a fixed function on the grid, sorted, and the cumulated sums of m, y m and y
   over them, so that the area and moment of the function clipped at h are two reads */
struct clip_tables {
    const long *size;    /* per table: its grid points above 0 */
    const long *offset;  /* where its sorted memberships begin (its sums: offset + table) */
    const real *m;
    const real *cum_m;
    const real *cum_ym;
    const real *cum_y;
    int n_tables;
    const int *first;    /* max: the terms whose minimum table k holds, first[k] on */
    const int *count;
    const term_index *terms;
    const real *sign;    /* inclusion-exclusion: + for an odd number of terms, - for even */
};

static void clip_sums(const struct clip_tables *c, int k, real h, real *area, real *moment)
{
    const real *m = c->m + c->offset[k];
    const long sums = c->offset[k] + k, n = c->size[k];
    long lo = 0, hi = n;
    while (lo < hi) {  /* Python's bisect_left: the points below h */
        long mid = (lo + hi) / 2;
        if (m[mid] < h)
            lo = mid + 1;
        else
            hi = mid;
    }
    *area = c->cum_m[sums + lo] + h * (real)(n - lo);
    *moment = c->cum_ym[sums + lo] + h * (c->cum_y[sums + n] - c->cum_y[sums + lo]);
}
"""

CLIP_CENTROID = {
    "max": """\
/* max aggregation: sum_y max_t min(level_t, term_t(y)) by inclusion-exclusion over the sets
   of terms that overlap on the grid, as Engine.evaluate_one adds them */
static real centroid_tables_max(const struct clip_tables *c, const struct rules *rb,
                                const real *s)
{
    real level[MAX_FIRED], area = 0, moment = 0, a, mo, h;
    int r, t, k, i;
    for (t = 0; t < rb->n_terms; t++)
        level[t] = 0;
    for (r = 0; r < rb->n_rules; r++)
        if (s[r] > level[rb->terms[r]])
            level[rb->terms[r]] = s[r];
    for (k = 0; k < c->n_tables; k++) {
        const term_index *terms = c->terms + c->first[k];
        h = level[terms[0]];
        for (i = 1; i < c->count[k]; i++)
            if (level[terms[i]] < h)
                h = level[terms[i]];
        if (h <= 0)
            continue;
        if (h > 1)
            h = 1;
        clip_sums(c, k, h, &a, &mo);
        area += c->sign[k] * a;
        moment += c->sign[k] * mo;
    }
    return area > EMPTY_AREA ? moment / area : NAN;
}
""",
    "sum": """\
/* sum aggregation: each rule's term clipped at its strength, the areas and moments added */
static real centroid_tables_sum(const struct clip_tables *c, const struct rules *rb,
                                const real *s)
{
    real area = 0, moment = 0, a, mo;
    int r;
    for (r = 0; r < rb->n_rules; r++)
        if (s[r] > 0) {
            clip_sums(c, rb->terms[r], s[r] < 1 ? s[r] : 1, &a, &mo);
            area += a;
            moment += mo;
        }
    return area > EMPTY_AREA ? moment / area : NAN;
}
""",
}


def aggregation_key(aggregation: str, implication: str) -> str:
    """The name of the aggregate function of a combination, ``max_min`` and the like."""
    return f"{aggregation}_{implication}"


def _aggregate_functions(keys: list[str], real: Real) -> str:
    parts = []
    for key in keys:
        aggregation, implication = key.split("_")
        start, combine, finish = _COMBINE[aggregation]
        if aggregation == "probsum" and real.single:
            start, combine, finish = _PROBSUM_FLOAT
        parts.append(AGGREGATE.format(name=key, start=start, implication=IMPLICATIONS[implication],
                                      combine=combine, finish=finish))
    cases = "\n".join(f"    case {k}:\n        aggregate_{key}(g, f, start, n, a);\n        break;"
                      for k, key in enumerate(keys))
    return "\n".join(parts) + "\n" + SPAN.format(cases=cases)


def engine_source(real: Real, *, ands: set[str], wavg: bool, linear: bool, fires: set[str],
                  aggregations: list[str], defuzzifiers: set[str], clips: set[str]) -> str:
    """The shared C a set of rule bases needs: their ANDs, the weighted average (and its
    Takagi-Sugeno values), how their output terms fire and their grids' aggregations and
    defuzzifiers (``maximum`` for mom, som and lom), the fast centroids' (``max``, ``sum``)."""
    parts = [PRELUDE.format(negligible=real.literal(NEGLIGIBLE), empty=real.literal(EMPTY_AREA),
                            at_top=real.literal(real.value(AT_TOP[real.name])),
                            half=real.literal(real.value(HALF[real.name]))), RULES]
    if wavg or ("lukasiewicz" in ands and not real.single) or "sum" in fires:
        parts.append(PAIRWISE)
    parts += [text for name, text in STRENGTHS.items()
              if name.split("_")[0] in ands and name.split("_")[-1] in ("min", "prod", real.name)]
    if wavg:
        parts.append(WAVG)
    if linear:
        parts.append(LINEAR)
    if aggregations:
        parts += [FIRED] + [FIRE[name] for name in FIRE if name in fires]
        parts += [GRID, _aggregate_functions(aggregations, real)]
        parts += [DEFUZZIFIERS[name] for name in DEFUZZIFIERS if name in defuzzifiers]
    if clips:
        parts += [CLIP_TABLES] + [CLIP_CENTROID[name] for name in CLIP_CENTROID if name in clips]
    return "\n".join(parts)
