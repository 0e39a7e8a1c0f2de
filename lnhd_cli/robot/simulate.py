"""``lnhd simulate``: walk a scenario with a balance controller and write the artifacts.

trajectory.csv (one row per control tick), metrics.json, zmp.png and
manifest.json in the output folder; optionally DD and ID sensor logs of the
controller's ticks, in the CSV of docs/formats.md, ready for ``lnhd extract``.
"""

from __future__ import annotations

from pathlib import Path

from lnhd_cli.artifacts import atomic_write, write_json
from lnhd_cli.fuzzy.numbers import format_number
from lnhd_cli.robot.channels import CHANNELS, log_columns, log_layout
from lnhd_cli.robot.walker import TRAJECTORY_COLUMNS, Walker
from lnhd_cli.robot.scenario import Scenario


def walk(scenario: Scenario, controller, *, seed: int | None = None, advance=None,
         perturbation: int | None = 0):
    """Run one walk; returns (walker, ticks) where ticks are (observation, command) pairs.
    ``seed``: the sensor noise's (default the scenario's); ``perturbation``: which perturbed
    start (:class:`Walker`; None: the exact, symmetric one)."""
    walker = Walker(scenario, seed=seed, perturbation=perturbation)
    try:
        obs = walker.reset()
        controller.reset()
        ticks = []
        while not walker.done:
            command = controller(obs)
            ticks.append((obs, command))
            obs = walker.step(*command)
            if advance is not None:
                advance(1)
        ticks.append((obs, (0.0, 0.0)))
        return walker, ticks
    finally:
        walker.close()


PERTURBED_WALKS = 10  # perturbed starts a figure of one walk is checked over


def perturbed_walks(scenario: Scenario, make_controller, count: int = PERTURBED_WALKS, *,
                    seed: int | None = None) -> list[dict]:
    """The metrics of ``count`` walks of ``scenario``, each from a perturbed start
    (perturbation 0, 1, ...: :class:`Walker`), the controller made anew by
    ``make_controller()`` for each: what a figure of one walk is once the last bits of its
    start no longer decide it (docs/biped.md, "Same walks on every machine")."""
    return [walk(scenario, make_controller(), seed=seed, perturbation=k)[0].metrics()
            for k in range(count)]


def _cell(value) -> str:
    return "" if value is None or value != value else format_number(float(value))


def csv_text(columns: list[str], rows, meta: dict[str, str] | None = None) -> str:
    """CSV with ``# key: value`` metadata lines; None and NaN cells empty."""
    lines = [f"# {k}: {v}" for k, v in (meta or {}).items()]
    lines.append(",".join(columns))
    lines += [",".join(_cell(v) for v in row) for row in rows]
    return "\n".join(lines) + "\n"


def log_rows(ticks, kind: str):
    """The rows of a DD or ID log (columns ``log_columns(kind)``) of a walk's ticks: every
    tick whose ZMP was measured (ID: and the next tick's too)."""
    channels = CHANNELS.of_walk([obs for obs, _ in ticks])
    layout = log_layout(kind)
    for k, (obs, command) in enumerate(ticks[:-1]):
        if obs.zmp_defined and (kind == "DD" or ticks[k + 1][0].zmp_defined):
            yield tuple(channels[k, i] if what == "channel" else command[i]
                        if what == "command" else channels[k + 1, i] for _, what, i in layout)


def write_run(out: Path, walker: Walker, label: str, title: str) -> dict:
    """trajectory.csv, metrics.json and zmp.png of one walk; returns the metrics."""
    from lnhd_cli.robot.plots import zmp_figure

    rows = walker.trajectory()
    atomic_write(out / "trajectory.csv", csv_text(TRAJECTORY_COLUMNS, rows))
    metrics = walker.metrics()
    write_json(out / "metrics.json", metrics)
    zmp_figure(out / "zmp.png", [(label, rows)], TRAJECTORY_COLUMNS, title)
    return metrics


def record_logs(ticks, *, dd: str | None, id_: str | None, source: str) -> None:
    """Write the walk's ticks as a DD and/or an ID sensor log (``-``: standard output)."""
    for kind, target in (("DD", dd), ("ID", id_)):
        if target:
            atomic_write(target, csv_text(log_columns(kind), log_rows(ticks, kind),
                                          {"kind": kind, "source": source, "reliability": "1.0"}))


def summary(metrics: dict) -> str:
    """One sentence on a walk for people: errors, steps, distance, fall, speed."""
    fell = (f"FELL at {metrics['fall_time_s']:.2f} s ({metrics['fall_reason']})"
            if metrics["fell"] else "no fall")
    if metrics["zmp_rms_x_m"] is None:  # a run that ended before any ZMP was measured
        zmp = "ZMP RMS error not measured (no ZMP reading after the settle); "
    else:
        zmp = (f"ZMP RMS error {1000 * metrics['zmp_rms_x_m']:.1f} mm sagittal, "
               f"{1000 * metrics['zmp_rms_y_m']:.1f} mm frontal; ")
    bad = metrics.get("commands_not_finite", 0)
    held = f"; {bad} hip-shift commands not finite (held at 0)" if bad else ""
    return (zmp +
            f"{metrics['steps_taken']}/{metrics['steps_planned']} steps, "
            f"{metrics['distance_walked_m']:.3f} m; {fell}{held}; "
            f"{metrics['real_time_factor'] or 0:.1f}x real time")
