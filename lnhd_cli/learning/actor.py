"""The action selection network (ASN): a rule base as a differentiable network.

The actor is a DR rule base with triangular terms evaluated the way GARIC's
local mean of maximum reduces to for them: rule strength w_r = DOB_r x min_i
mu_i (the rule base's own AND), action F = sum_r w_r c_r / sum_r w_r with c_r
the centre of rule r's consequent term. That is exactly the project engine's
``wavg`` with min AND and DOB weighting, so the exported rule base evaluates to
the same F in ``lnhd simulate``; a test checks the two agree. The engine gives
no derivatives, which the updates need, hence this small forward pass.

Learnable parameters: input term centres and left/right spreads (a spread of
0 is an open shoulder and stays one), output term centres, and the rules' DOBs.
Terms keep their order (centres sorted) and stay inside their ranges.
"""

from __future__ import annotations

import numpy as np

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.numbers import FuzzyNumber
from lnhd_cli.fuzzy.rulebase import Inference, Rule, RuleBase

MIN_SPREAD_FRACTION = 0.02  # of the range: a spread never shrinks below this


def _triangle(term: FuzzyNumber, lo: float, hi: float) -> tuple[float, float, float]:
    """(centre, left spread, right spread); trapezoids become the triangle on their core's middle."""
    if term.kind == "tri":
        a, b, c = term.params
    elif term.kind == "trap":
        a, b, c, d = term.params
        b, c = 0.5 * (b + c), d
    else:
        raise InputError(f"the actor needs triangular or trapezoidal terms, not {term.kind}")
    return b, b - a, c - b


class FuzzyActor:
    """An ASN for one plane, built from a DR rule base with two inputs (any count works)."""

    def __init__(self, rule_base: RuleBase):
        if rule_base.kind != "DR":
            raise InputError(f"{rule_base.name} is {rule_base.kind}: the actor needs a DR rule base")
        self.template = rule_base
        self.input_names = rule_base.input_names
        self.ranges = np.array([v.range for v in rule_base.inputs.values()])
        self.centres, self.left, self.right = [], [], []
        for var in rule_base.inputs.values():
            shapes = np.array([_triangle(t, *var.range) for t in var.terms.values()])
            self.centres.append(shapes[:, 0].copy())
            self.left.append(shapes[:, 1].copy())
            self.right.append(shapes[:, 2].copy())
        out = rule_base.output
        self.out_range = out.range
        shapes = np.array([_triangle(t, *out.range) for t in out.terms.values()])
        self.out_centres, self.out_left, self.out_right = (shapes[:, 0].copy(), shapes[:, 1].copy(),
                                                           shapes[:, 2].copy())
        names = self.input_names
        self.antecedent = np.array([[rule_base.inputs[n].term_names.index(r.antecedent[n])
                                     if n in r.antecedent else -1 for n in names]
                                    for r in rule_base.rules], dtype=np.int64).reshape(-1, len(names))
        self.consequent = np.array([out.term_names.index(r.consequent) for r in rule_base.rules],
                                   dtype=np.int64)
        self.dob = np.array([r.dob for r in rule_base.rules], dtype=float)
        if not len(self.dob):
            raise InputError(f"{rule_base.name} has no rules to learn from")

    # ------------------------------------------------------------------ forward
    def _memberships(self, x):
        """Per input: memberships of its terms at x_i and their derivatives (centre, left, right)."""
        out = []
        for i, xi in enumerate(x):
            lo, hi = self.ranges[i]
            xi = min(max(xi, lo), hi)
            b, sl, sr = self.centres[i], self.left[i], self.right[i]
            d = xi - b
            mu = np.ones_like(b)
            db, dl, dr = np.zeros_like(b), np.zeros_like(b), np.zeros_like(b)
            rising = (d < 0) & (sl > 0)
            falling = (d >= 0) & (sr > 0)
            mu[rising] = 1.0 + d[rising] / sl[rising]
            db[rising] = -1.0 / sl[rising]
            dl[rising] = -d[rising] / sl[rising] ** 2
            mu[falling] = 1.0 - d[falling] / sr[falling]
            db[falling] = 1.0 / sr[falling]
            dr[falling] = d[falling] / sr[falling] ** 2
            outside = mu <= 0
            mu[outside], db[outside], dl[outside], dr[outside] = 0.0, 0.0, 0.0, 0.0
            out.append((mu, db, dl, dr))
        return out

    def forward(self, x) -> tuple[float, dict]:
        """F at the input vector x, and what :meth:`gradient` needs."""
        terms = self._memberships(x)
        n_rules, n_inputs = self.antecedent.shape
        per_input = np.ones((n_rules, n_inputs))
        for i, (mu, *_rest) in enumerate(terms):
            cared = self.antecedent[:, i] >= 0
            per_input[cared, i] = mu[self.antecedent[cared, i]]
        weakest = per_input.argmin(axis=1)
        firing = per_input[np.arange(n_rules), weakest]
        w = self.dob * firing
        total = w.sum()
        centres = self.out_centres[self.consequent]
        f = float(w @ centres / total) if total > 0 else 0.0
        return f, {"terms": terms, "weakest": weakest, "firing": firing, "w": w, "total": total,
                   "centres": centres, "f": f}

    def __call__(self, x) -> float:
        return self.forward(x)[0]

    def gradient(self, cache: dict) -> dict[str, object]:
        """dF/dp for every parameter group (same shapes as the parameters)."""
        total, w, f = cache["total"], cache["w"], cache["f"]
        grads = {"out_centres": np.zeros_like(self.out_centres), "dob": np.zeros_like(self.dob),
                 "centres": [np.zeros_like(c) for c in self.centres],
                 "left": [np.zeros_like(c) for c in self.left],
                 "right": [np.zeros_like(c) for c in self.right]}
        if total <= 0:
            return grads
        np.add.at(grads["out_centres"], self.consequent, w / total)
        # dF/dw_r = (c_r - F) / total; w_r = dob_r * firing_r
        dfdw = (cache["centres"] - f) / total
        grads["dob"] = dfdw * cache["firing"]
        dfdmu = dfdw * self.dob  # through the weakest antecedent of each rule
        for r, i in enumerate(cache["weakest"]):
            term = self.antecedent[r, i]
            if term < 0:
                continue
            _, db, dl, dr = cache["terms"][i]
            grads["centres"][i][term] += dfdmu[r] * db[term]
            grads["left"][i][term] += dfdmu[r] * dl[term]
            grads["right"][i][term] += dfdmu[r] * dr[term]
        return grads

    def pack(self, grads: dict, step: dict[str, float]) -> np.ndarray:
        """A gradient as one vector, each group scaled by its learning rate ``step``."""
        parts = [step["out"] * grads["out_centres"], step["dob"] * grads["dob"]]
        for i in range(len(self.centres)):
            parts += [step["in"] * grads["centres"][i], step["in"] * grads["left"][i],
                      step["in"] * grads["right"][i]]
        return np.concatenate(parts)

    def apply(self, delta: np.ndarray) -> None:
        """Add a packed change to the parameters, then keep the terms well-formed."""
        n_out, n_rules = len(self.out_centres), len(self.dob)
        self.out_centres = self.out_centres + delta[:n_out]
        self.dob = np.clip(self.dob + delta[n_out:n_out + n_rules], 0.01, 1.0)
        at = n_out + n_rules
        for i in range(len(self.centres)):
            n = len(self.centres[i])
            self.centres[i] = self.centres[i] + delta[at:at + n]
            open_left, open_right = self.left[i] == 0, self.right[i] == 0
            self.left[i] = self.left[i] + delta[at + n:at + 2 * n]
            self.right[i] = self.right[i] + delta[at + 2 * n:at + 3 * n]
            at += 3 * n
            lo, hi = self.ranges[i]
            floor = MIN_SPREAD_FRACTION * (hi - lo)
            self.centres[i] = np.sort(np.clip(self.centres[i], lo, hi))
            self.left[i] = np.where(open_left, 0.0, np.maximum(self.left[i], floor))
            self.right[i] = np.where(open_right, 0.0, np.maximum(self.right[i], floor))
        lo, hi = self.out_range
        self.out_centres = np.sort(np.clip(self.out_centres, lo, hi))

    # ------------------------------------------------------------------ state
    def parameters(self) -> dict:
        return {"centres": [c.tolist() for c in self.centres], "left": [c.tolist() for c in self.left],
                "right": [c.tolist() for c in self.right], "out_centres": self.out_centres.tolist(),
                "dob": self.dob.tolist(), "consequent": self.consequent.tolist()}

    def load_parameters(self, params: dict) -> None:
        self.centres = [np.array(c) for c in params["centres"]]
        self.left = [np.array(c) for c in params["left"]]
        self.right = [np.array(c) for c in params["right"]]
        self.out_centres = np.array(params["out_centres"])
        self.dob = np.array(params["dob"])
        self.consequent = np.array(params["consequent"], dtype=np.int64)

    def randomize_consequents(self, rng: np.random.Generator) -> None:
        """The random-start baseline: same structure, consequents drawn uniformly, DOB 1."""
        self.consequent = rng.integers(0, len(self.out_centres), size=len(self.consequent))
        self.dob = np.ones_like(self.dob)

    def to_rule_base(self, *, source: str = "learned", meta: dict | None = None) -> RuleBase:
        """The actor as a rule base in the project's format (``wavg``, min AND, DOB multiply)."""
        t = self.template
        inputs = {}
        for i, (name, var) in enumerate(t.inputs.items()):
            terms = {}
            for k, term_name in enumerate(var.term_names):
                b, sl, sr = float(self.centres[i][k]), float(self.left[i][k]), float(self.right[i][k])
                # an open shoulder (spread 0) is written as a == b or b == c, as it is read
                terms[term_name] = FuzzyNumber("tri", (b - sl, b, b + sr))
            inputs[name] = var.with_terms(terms)
        lo, hi = t.output.range
        out_terms = {}
        for k, term_name in enumerate(t.output.term_names):
            b = float(self.out_centres[k])
            sl, sr = float(self.out_left[k]), float(self.out_right[k])
            # wavg uses a term's mean of maximum: a shoulder moved off the range's end would
            # move its centre too, so it is closed with the other side's spread
            if sl == 0 and b > lo:
                sl = sr
            if sr == 0 and b < hi:
                sr = sl
            out_terms[term_name] = FuzzyNumber("tri", (b - sl, b, b + sr))
        output = t.output.with_terms(out_terms)
        rules = [Rule(antecedent={n: t.inputs[n].term_names[k] for n, k in zip(self.input_names, row) if k >= 0},
                      consequent=t.output.term_names[int(c)], dob=float(np.clip(d, 0.0, 1.0)))
                 for row, c, d in zip(self.antecedent, self.consequent, self.dob)]
        return t.replace(name=f"{t.name}-learned" if not t.name.endswith("-learned") else t.name,
                         source=source, rules=rules, inputs=inputs, output=output,
                         inference=Inference(**{"and": "min", "implication": "min", "aggregation": "max",
                                                "defuzzifier": "wavg", "weights": "multiply"}),
                         description=f"{t.name} after fuzzy reinforcement learning (GARIC-style ASN).",
                         meta=meta)
