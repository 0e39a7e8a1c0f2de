"""Names that say where a consequent is on its output's scale.

docs/learning.md, "Names of learned terms", states the scheme for users.

Learning moves the rules' consequent centres, and the expert's names (NS, ZE, PS)
stop saying where the terms are. :func:`relabel` renames the consequents of a
learned rule base after the original's scale and changes nothing else:

- the *scale* is the original output's terms ordered by centre; when their names
  are the usual ``NB NM NS ZE PS PM PB`` in that order, it goes on beyond the
  outermost terms with the names that come next, spaced like the outermost two
  (so ``NS ZE PS`` on a range of +-15 mm goes on as ``PM`` at 8 mm, ``PB`` at 12 mm);
- rules that ended on the same value share one term (with ``wavg``, the value is the
  centre; with other defuzzifiers, only identical shapes are merged);
- a value takes the name of the nearest point of the scale; when several values
  share a nearest point, the closest one takes the plain name and the others
  ``NAME_lo``, ``NAME_lo2``, ... below it and ``NAME_hi``, ``NAME_hi2``, ... above
  it, numbered outwards;
- a value more than half a spacing beyond the scale's last point is
  ``beyond_NAME`` (``beyond_NAME_2``, ... further out);
- original terms no rule ends on stay, under their names, when no value took them.

The rules keep their order, antecedents, DOBs and meta, and every rule keeps its
consequent's shape (of one of the rules ending on that value), so with ``wavg``
the relabelled rule base infers exactly, to the bit, what the learned one does.
"""

from __future__ import annotations

from lnhd_cli.errors import MismatchError
from lnhd_cli.fuzzy.engine import Engine
from lnhd_cli.fuzzy.rulebase import RuleBase

VOCABULARY = ("NB", "NM", "NS", "ZE", "PS", "PM", "PB")  # the usual scale, negative to positive


def relabel(learned: RuleBase, original: RuleBase) -> RuleBase:
    """``learned`` with each consequent named by its place on ``original``'s output scale."""
    if learned.output.name != original.output.name:
        raise MismatchError(f"outputs differ: the learned rule base has {learned.output.name}; "
                            f"the original has {original.output.name}")
    out = learned.output
    engine = Engine(learned)
    centres = engine.rule_centre
    by_centre = engine.defuzzifier.reads_centres  # wavg reads only each term's centre
    groups: dict[object, list[int]] = {}  # one term per value: key -> the rules ending there
    for r, rule in enumerate(learned.rules):
        key = float(centres[r]) if by_centre else out.terms[rule.consequent]
        groups.setdefault(key, []).append(r)
    values = {key: float(centres[members[0]]) for key, members in groups.items()}
    points, below, above = scale(original)
    names = place_names(values, points, below, above, reserved=set(original.output.terms))
    terms = {}
    for key in sorted(groups, key=lambda k: values[k]):
        shapes = [out.terms[learned.rules[r].consequent] for r in groups[key]]
        mine = original.output.terms.get(names[key])
        # an unchanged rule keeps the original's shape, so its text does not change either
        terms[names[key]] = mine if mine in shapes else shapes[0]
    every = [*terms.items(), *((n, t) for n, t in original.output.terms.items() if n not in terms)]
    at = out.with_terms(dict(every)).centres()
    ordered = [every[k] for k in sorted(range(len(every)), key=lambda k: at[k])]
    consequent = {r: names[key] for key, members in groups.items() for r in members}
    rules = [rule.model_copy(update={"consequent": consequent[r]})
             for r, rule in enumerate(learned.rules)]
    return learned.replace(output=out.with_terms(dict(ordered)), rules=rules)


def scale(original: RuleBase) -> tuple[list[tuple[str, float]], float, float]:
    """The points (name, centre) of ``original``'s output scale in increasing order,
    continued by the vocabulary where it applies, and the spacings below and above."""
    out = original.output
    lo, hi = out.range
    points: list[tuple[str, float]] = []
    for name, centre in sorted(zip(out.term_names, out.centres()), key=lambda nc: nc[1]):
        if not points or centre != points[-1][1]:  # a second term on one centre is no new point
            points.append((name, centre))
    if len(points) > 1:
        below, above = points[1][1] - points[0][1], points[-1][1] - points[-2][1]
    else:
        below = above = (hi - lo) / 4
    ranks = [VOCABULARY.index(n) if n in VOCABULARY else None for n, _ in points]
    if None in ranks or ranks != sorted(set(ranks)):
        return points, below, above
    top, bottom = points[-1], points[0]
    for k, name in enumerate(VOCABULARY[ranks[-1] + 1:], start=1):
        if top[1] + (k - 0.5) * above >= hi:  # no value in the range would be nearest to it
            break
        points.append((name, top[1] + k * above))
    for k, name in enumerate(reversed(VOCABULARY[:ranks[0]]), start=1):
        if bottom[1] - (k - 0.5) * below <= lo:
            break
        points.insert(0, (name, bottom[1] - k * below))
    return points, below, above


def place_names(values: dict, points: list[tuple[str, float]], below: float, above: float,
                reserved: set[str] = frozenset()) -> dict:
    """A unique name for each value (key -> centre) by its place among ``points``; a
    derived name never repeats a point's name or one of ``reserved``."""
    places: dict[tuple, list] = {}
    for key, v in values.items():
        if v > points[-1][1] + above / 2:
            place = ("beyond", *points[-1])
        elif v < points[0][1] - below / 2:
            place = ("beyond", *points[0])
        else:
            place = ("near", *min(points, key=lambda p: (abs(v - p[1]), p[1])))  # tie: lower
        places.setdefault(place, []).append(key)
    names: dict = {}
    derived: list[tuple[object, str]] = []
    for (kind, name, centre), keys in places.items():
        keys.sort(key=lambda k: (abs(values[k] - centre), values[k]))
        if kind == "near":
            names[keys[0]] = name
            lows = highs = 0
            for key in keys[1:]:
                if values[key] <= centre:
                    lows += 1
                    derived.append((key, f"{name}_lo{lows if lows > 1 else ''}"))
                else:
                    highs += 1
                    derived.append((key, f"{name}_hi{highs if highs > 1 else ''}"))
        else:
            derived += [(key, f"beyond_{name}" + (f"_{i + 1}" if i else ""))
                        for i, key in enumerate(keys)]
    taken = set(reserved) | {name for name, _ in points} | set(names.values())
    for key, name in derived:
        while name in taken:  # only when the original already uses such a name
            name += "_"
        names[key] = name
        taken.add(name)
    return names
