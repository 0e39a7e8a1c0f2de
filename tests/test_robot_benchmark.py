"""benchmarks/robots.py: the sentence under its table says what the table holds (the walks
themselves are walked by hand)."""

import sys

from conftest import ROOT

sys.path.insert(0, str(ROOT / "benchmarks"))

import robots  # noqa: E402


def _walks(sagittal, frontal, fell=False):
    return [{"zmp_rms_x_m": x, "zmp_rms_y_m": y, "fell": fell}
            for x, y in zip(sagittal, frontal)]


def _robot(start, bare, change, fell=False):
    return {"start": _walks(*start, fell=fell), "bare": _walks(*bare), "changes": [change]}


LOW = ([0.010, 0.011, 0.012], [0.010, 0.011, 0.012])
HIGH = ([0.020, 0.021, 0.022], [0.020, 0.021, 0.022])


def test_the_notes_count_robots_and_name_the_smaller_cut():
    found = {"a": _robot(LOW, HIGH, [-30.0, -26.0]), "b": _robot(LOW, HIGH, [-10.0, -40.0]),
             "c": _robot(HIGH, LOW, [-20.0, -5.0], fell=True)}
    assert robots.notes(found, [0]) == (
        "The start walked the default scenario without a fall on 2 of 3 robots (fell: c) (every "
        "perturbed start), below no control in both planes by more than the interval on 2 of "
        "them (a, b). Learning cut the error by at least a quarter in both planes with seed 0 "
        "on 1 of them (a); the smaller cut of the two planes was -10 % to -5 % on b, c.")
    none = {"a": _robot(LOW, HIGH, [-24.0, -29.0])}
    assert robots.notes(none, [0]) == (
        "The start walked the default scenario without a fall on 1 of 1 robots (every perturbed "
        "start), below no control in both planes by more than the interval on 1 of them (a). "
        "Learning cut the error by at least a quarter in both planes with seed 0 on none of "
        "them; the smaller cut of the two planes was -24 % to -24 %.")
