"""Measures of a walk, shared by training, the pipeline and sweeps.

A walk's metrics (:meth:`lnhd_cli.robot.sim.Walker.metrics`) give the ZMP RMS error
per plane in metres (None where nothing was measured, a fall before the first
tick) and whether the robot fell.
"""

from __future__ import annotations

import math


def millimetres(metres: float | None) -> float | None:
    """Metres as millimetres, as every printed figure is (None stays None)."""
    return None if metres is None else 1000.0 * metres


def zmp_score(x: float | None, y: float | None) -> float:
    """The score a walk is ranked by, lower is better: the mean of its sagittal and frontal
    ZMP RMS errors (in their unit); NaN where a plane was not measured."""
    return math.nan if x is None or y is None else 0.5 * (x + y)
