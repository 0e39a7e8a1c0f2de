"""Measures of a walk, shared by training, the pipeline and sweeps.

A walk's metrics (:meth:`lnhd_cli.robot.walker.Walker.metrics`) give the ZMP RMS error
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


def spread(values) -> dict:
    """The mean, smallest, largest and standard deviation of some figures (NaN dropped; all
    NaN where none is left)."""
    import numpy as np

    v = np.asarray([math.nan if x is None else x for x in values], dtype=float)
    v = v[~np.isnan(v)]
    if not len(v):
        return {"mean": math.nan, "low": math.nan, "high": math.nan, "std": math.nan, "n": 0}
    return {"mean": float(v.mean()), "low": float(v.min()), "high": float(v.max()),
            "std": float(v.std()), "n": int(len(v))}


def spread_text(values, digits: int = 1) -> str:
    """``mean (low to high)`` of some figures, as a table cell shows them."""
    s = spread(values)
    if not s["n"]:
        return "n/a"
    return f"{s['mean']:.{digits}f} ({s['low']:.{digits}f} to {s['high']:.{digits}f})"


# ----------------------------------------------------------------------------- what learning costs
FALL_COST = 0.1  # m: what a walk that falls costs in the cost of learning (worse than any that stands)
RESAMPLES = 10_000  # bootstrap resamples of the seeds
NO_DIFFERENCE = "no measurable difference"


def within(row: dict, target: tuple[float, float]) -> bool:
    """A curve row (or metrics) of a walk without a fall at or below ``target`` (m) in both
    planes."""
    return (not row["fell"] and row["zmp_rms_x_m"] is not None
            and row["zmp_rms_x_m"] <= target[0] and row["zmp_rms_y_m"] <= target[1])


def walks_to_target(curve: list[dict], target: tuple[float, float]) -> int | None:
    """The number of the first walk without exploration within ``target``; None: never."""
    return next((row["trial"] for row in curve if not row["explored"] and within(row, target)),
                None)


def learning_cost(curve: list[dict], walks: int, fall_cost: float = FALL_COST) -> float:
    """What the first ``walks`` walks of a curve cost (m): the mean over them, exploring ones
    included, of each walk's mean ZMP RMS error over the two planes, a walk that fell
    counting ``fall_cost``."""
    costs = [fall_cost if row["fell"] or row["zmp_rms_x_m"] is None
             else zmp_score(row["zmp_rms_x_m"], row["zmp_rms_y_m"]) for row in curve[:walks]]
    return float(sum(costs) / len(costs))


def bootstrap_difference(a, b, rng, resamples: int = RESAMPLES) -> tuple[float, float, float]:
    """mean(a) - mean(b) and its 95 % percentile interval, the seeds resampled with
    replacement, paired (a[k] and b[k] share seed k: the same walks' sensor noise)."""
    import numpy as np

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    picks = rng.integers(0, len(a), size=(resamples, len(a)))
    differences = a[picks].mean(axis=1) - b[picks].mean(axis=1)
    low, high = np.percentile(differences, [2.5, 97.5])
    return float(a.mean() - b.mean()), float(low), float(high)


def bootstrap_unpaired(a, b, rng, resamples: int = RESAMPLES) -> tuple[float, float, float]:
    """mean(a) - mean(b) and its 95 % percentile interval, each group's seeds resampled on
    their own: for two sides whose seed k shares nothing (PPO's seeds and a fuzzy learner's,
    a learner's training walks and walks without control)."""
    import numpy as np

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    differences = (a[rng.integers(0, len(a), size=(resamples, len(a)))].mean(axis=1)
                   - b[rng.integers(0, len(b), size=(resamples, len(b)))].mean(axis=1))
    low, high = np.percentile(differences, [2.5, 97.5])
    return float(a.mean() - b.mean()), float(low), float(high)


def verdict(low: float, high: float) -> str:
    """``lower`` or ``higher`` when the interval excludes 0, else "no measurable difference"."""
    return "lower" if high < 0 else "higher" if low > 0 else NO_DIFFERENCE


def phase_split(ticks, settle: float) -> dict:
    """A walk's ZMP RMS error (m) per plane while standing (the phase channel at -1, after
    ``settle``) and while walking, and the standing share of the scored ticks."""
    import numpy as np

    after = [obs for obs, _ in ticks][1:]
    error = np.array([obs.zmp_error for obs in after]).reshape(-1, 2)
    scored = np.array([obs.zmp_defined and obs.time >= settle for obs in after], dtype=bool)
    standing = scored & np.array([obs.phase < 0 for obs in after], dtype=bool)

    def rms(mask):
        return [float(v) for v in np.sqrt((error[mask] ** 2).mean(axis=0))] if mask.any() else [None, None]

    return {"standing_m": rms(standing), "walking_m": rms(scored & ~standing),
            "standing_share": float(standing.sum() / max(1, scored.sum()))}
