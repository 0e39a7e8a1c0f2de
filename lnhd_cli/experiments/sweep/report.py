"""What a sweep writes of its results: ``results.csv`` (one row per point and evaluation
scenario), and ``summary.md`` with the figure: per training scenario and feedback, a
table per start and the answer to the sweep's question (which fusion beat the plain
mean, by how much, where)."""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from lnhd_cli.learning.measures import millimetres, zmp_score
from lnhd_cli.experiments.sweep.grid import dimensions, point_id, swept_parameters
from lnhd_cli.experiments.sweep.point import PointResult

if TYPE_CHECKING:
    from lnhd_cli.experiments.sweep.spec import Sweep

MEASURES = ("scenario", "trials", "zmp_rms_x_before_mm", "zmp_rms_y_before_mm", "fell_before",
            "zmp_rms_x_after_mm", "zmp_rms_y_after_mm", "fell_after", "walks", "error")


def result_columns() -> list[str]:
    return [*dimensions(), *MEASURES]


def result_rows(results: list[PointResult], trials: int, scenarios: list[str]) -> list[dict]:
    """One row per point and evaluation scenario, in ``scenarios``' order (a point that failed
    before any walk: one row)."""
    rows = []
    for r in results:
        names = [s for s in scenarios if s in (r.before or {})] or [None]
        for name in names:
            row = dict(r.grid, scenario=name, trials=trials, walks=r.walks, error=r.error)
            for stage in ("before", "after"):
                m = (getattr(r, stage) or {}).get(name)
                row[f"zmp_rms_x_{stage}_mm"] = millimetres(m and m.zmp_rms_x_m)
                row[f"zmp_rms_y_{stage}_mm"] = millimetres(m and m.zmp_rms_y_m)
                row[f"fell_{stage}"] = None if m is None else int(m.fell)
            rows.append(row)
    return rows


def results_csv(rows: list[dict]) -> str:
    columns = result_columns()
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow(["" if row[c] is None else f"{row[c]:.4f}" if isinstance(row[c], float)
                         else row[c] for c in columns])
    return buffer.getvalue()


# ----------------------------------------------------------------------------- summary
def start_of(row: dict) -> tuple:
    """The start a row walked: (sources, op, the operator's swept parameters...)."""
    return (row["sources"], row["op"], *(row[name] for name in swept_parameters()))


def label(config: tuple) -> str:
    """A start (:func:`start_of`) as a reader says it: ``expert only``, ``wavg alpha 0.25``."""
    sources, op, *values = config
    if sources != "both":
        return f"{sources} only"
    return " ".join([op, *(f"{name} {value:g}" for name, value in zip(swept_parameters(), values)
                           if value is not None)])


def _score(row: dict, stage: str) -> float:
    """The row's score at ``stage`` (mm; NaN where not measured)."""
    return zmp_score(row[f"zmp_rms_x_{stage}_mm"], row[f"zmp_rms_y_{stage}_mm"])


@dataclass
class Cell:
    """One configuration at one stage, over seeds and evaluation scenarios."""

    mean: float  # mean score over seeds and scenarios (mm)
    spread: float  # standard deviation over seeds of the per-seed mean over scenarios
    x: float
    y: float
    falls: int
    walked: int  # walks behind the figures
    failed: int  # points that failed
    per_scenario: dict[str, float]


def aggregate(rows: list[dict]) -> dict[tuple, dict[tuple, dict[str, Cell]]]:
    """(train, feedback) -> start (:func:`start_of`) -> stage -> :class:`Cell`."""
    groups: dict[tuple, dict[tuple, list[dict]]] = {}
    for row in rows:
        g = groups.setdefault((row["train"], row["feedback"]), {})
        g.setdefault(start_of(row), []).append(row)
    out = {}
    for group, configs in groups.items():
        out[group] = {}
        for config, members in configs.items():
            out[group][config] = {stage: _cell(members, stage) for stage in ("before", "after")}
    return out


def _cell(rows: list[dict], stage: str) -> Cell:
    measured = [r for r in rows if r[f"zmp_rms_x_{stage}_mm"] is not None]
    failed = len({r["seed"] for r in rows if r["error"]})
    if not measured:
        return Cell(math.nan, math.nan, math.nan, math.nan, 0, 0, failed, {})
    seeds = sorted({r["seed"] for r in measured}, key=str)
    per_seed = [np.mean([_score(r, stage) for r in measured if r["seed"] == s]) for s in seeds]
    scenarios = list(dict.fromkeys(r["scenario"] for r in measured))
    return Cell(float(np.mean(per_seed)), float(np.std(per_seed)),
                float(np.mean([r[f"zmp_rms_x_{stage}_mm"] for r in measured])),
                float(np.mean([r[f"zmp_rms_y_{stage}_mm"] for r in measured])),
                sum(r[f"fell_{stage}"] for r in measured), len(measured), failed,
                {s: float(np.mean([_score(r, stage) for r in measured if r["scenario"] == s]))
                 for s in scenarios})


def plain_mean(configs) -> tuple | None:
    """The plain average of expert and data DOBs: op mean, else wavg with alpha 0.5."""
    for op, params in (("mean", {}), ("wavg", {"alpha": 0.5})):
        config = ("both", op, *(params.get(name) for name in swept_parameters()))
        if config in configs:
            return config
    return None


def answer(configs: dict[tuple, dict[str, Cell]], stage: str) -> str:
    """Which fusion beat the plain mean at ``stage``, by how much, where (one sentence group)."""
    when = "before learning" if stage == "before" else "after learning"
    base_key = plain_mean(configs)
    if base_key is None:
        return (f"{when.capitalize()}: the grid has no plain mean (op mean, or wavg with alpha "
                "0.5) to compare with.")
    base = configs[base_key][stage]
    if math.isnan(base.mean):
        return f"{when.capitalize()}: the plain mean has no measured walk."
    n = len(base.per_scenario)
    rivals = {k: c[stage] for k, c in configs.items()
              if k != base_key and k[0] == "both" and not math.isnan(c[stage].mean)}
    winners = {k: c for k, c in rivals.items()
               if c.mean < base.mean and c.falls <= base.falls and not c.failed}
    head = (f"{when.capitalize()}, the plain mean scored {base.mean:.2f} mm (mean ZMP RMS error "
            f"of both planes over {n} evaluation scenario{'s' * (n != 1)}"
            f"{'' if stage == 'before' else ' and the seeds'}, {base.falls} falls)")
    if not rivals:
        text = head + "; the grid has no other fusion to compare with it."
    elif not winners:
        closest = min(rivals, key=lambda k: rivals[k].mean)
        c = rivals[closest]
        others = "the other fusion did not" if len(rivals) == 1 else \
            f"none of the {len(rivals)} other fusions"
        text = (head + f"; {others} beat it: the closest, "
                f"{label(closest)}, scored {c.mean:.2f} mm ({c.mean - base.mean:+.2f} mm, "
                f"{100 * (c.mean / base.mean - 1):+.1f} %, {c.falls} falls).")
    else:
        best = min(winners, key=lambda k: winners[k].mean)
        c = winners[best]
        better = [s for s, v in c.per_scenario.items() if v < base.per_scenario.get(s, math.inf)]
        text = (head + f"; {len(winners)} of {len(rivals)} other fusions beat it "
                f"({', '.join(label(k) for k in sorted(winners, key=lambda k: winners[k].mean))}). "
                f"The best, {label(best)}, scored {c.mean:.2f} mm, {base.mean - c.mean:.2f} mm "
                f"({100 * (1 - c.mean / base.mean):.1f} %) lower, and was lower on "
                f"{len(better)} of {n} scenarios ({', '.join(better) or 'none'})")
        if stage == "after":
            text += (f"; the spread over seeds was {c.spread:.2f} mm for it and "
                     f"{base.spread:.2f} mm for the plain mean")
        text += "."
    alone = [f"{label(k)} {configs[k][stage].mean:.2f} mm" for k in configs
             if k[0] != "both" and not math.isnan(configs[k][stage].mean)]
    if alone:
        text += f" Without fusion: {', '.join(alone)}."
    return text


def _fmt(value: float, spread: float | None = None) -> str:
    if math.isnan(value):
        return "-"
    return f"{value:.2f}" if spread is None else f"{value:.2f} ± {spread:.2f}"


def summary_markdown(rows: list[dict], sweep: Sweep, figure_name: str) -> str:
    table = aggregate(rows)
    stages = ("before", "after") if sweep.trials else ("before",)
    n_points = len({tuple(r[k] for k in dimensions()) for r in rows})
    learning = (f"{sweep.trials} walks of learning each on {', '.join(sweep.train)}"
                if sweep.trials else "no learning (trials 0)")
    lines = ["# Sweep: when does fusion beat the plain mean?", "",
             f"Sweep file `{Path(sweep.file).name}`: {n_points} point{'s' * (n_points != 1)}, "
             f"{learning}, evaluated on {', '.join(sweep.evaluate)} (walks without exploration). "
             "Score: the mean of the sagittal and frontal ZMP RMS error (mm), lower is better; "
             "mean over the evaluation scenarios and the seeds, ± its standard deviation over "
             "seeds." + (" Before learning every seed walks the same rules." if sweep.trials
                         else ""), ""]
    for (train, feedback), configs in table.items():
        heading = f"trained on {train}" + (f", {feedback} feedback" if feedback else "")
        lines += [f"## {heading.capitalize() if sweep.trials else 'The starts, no learning'}", ""]
        lines += ["**Answer.** " + " ".join(answer(configs, stage) for stage in stages), ""]
        head = "| start |" + "".join(
            f" {s}: score (mm) | {s}: sagittal / frontal (mm) | {s}: falls |" for s in stages)
        lines += [head + " failed points |",
                  "|" + " --- |" * (1 + 3 * len(stages) + 1)]
        for config, cells in configs.items():
            cols = "".join(f" {_fmt(cells[s].mean, cells[s].spread)} | {_fmt(cells[s].x)} / "
                           f"{_fmt(cells[s].y)} | {cells[s].falls} |" for s in stages)
            lines.append(f"| {label(config)} |{cols} {cells['before'].failed} |")
        lines.append("")
        scenarios = list(dict.fromkeys(r["scenario"] for r in rows if r["scenario"]))
        for stage in stages:
            lines += [f"Per scenario, {stage} learning (score, mm, mean over seeds):", "",
                      "| start | " + " | ".join(scenarios) + " |",
                      "|" + " --- |" * (1 + len(scenarios))]
            for config, cells in configs.items():
                cells_here = cells[stage].per_scenario
                lines.append(f"| {label(config)} | " + " | ".join(
                    _fmt(cells_here.get(s, math.nan)) for s in scenarios) + " |")
            lines.append("")
    errors = [r for r in rows if r["error"]]
    if errors:
        lines += ["## Failed points", ""]
        for r in {point_id(r): r for r in errors}.values():
            lines.append(f"- {point_id(r)}: {r['error']}")
        lines.append("")
    lines += [f"![score per start]({figure_name})", ""]
    return "\n".join(lines)


def figure(path: Path, rows: list[dict], trials: int) -> None:
    """Score per start (operator x alpha, no-fusion starts), before and after, with spread."""
    from lnhd_cli.robot.plots import pyplot, save_figure

    plt = pyplot()
    table = aggregate(rows)
    stages = ("before", "after") if trials else ("before",)
    fig, axes = plt.subplots(len(table), 1, figsize=(max(6.0, 0.7 * max(
        len(c) for c in table.values()) + 2), 3.6 * len(table)), squeeze=False)
    colours = {"before": "#7f8c8d", "after": "#c0392b"}
    for ax, ((train, feedback), configs) in zip(axes[:, 0], table.items()):
        keys = list(configs)
        xs = np.arange(len(keys))
        for offset, stage in zip((-0.12, 0.12) if trials else (0.0,), stages):
            means = [configs[k][stage].mean for k in keys]
            spreads = [configs[k][stage].spread for k in keys]
            ax.errorbar(xs + offset, means, yerr=spreads, fmt="o", capsize=3,
                        color=colours[stage], label=f"{stage} learning")
            base = plain_mean(configs)
            if base is not None:
                ax.axhline(configs[base][stage].mean, color=colours[stage], lw=0.8, ls=":")
        ax.set_xticks(xs, [label(k) for k in keys], rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("ZMP RMS, mean of planes (mm)")
        title = f"trained on {train}, {feedback} feedback" if trials else "starts, no learning"
        ax.set_title(f"{title}\ndotted: the plain mean; bars: standard deviation over seeds",
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


# ----------------------------------------------------------------------------- results.md
SOURCES = ["lnhd_cli/experiments/sweep/report.py", "lnhd_cli/experiments/sweep/point.py",
           "lnhd_cli/experiments/sweep/grid.py"]  # what writes the figures beyond the probe's code


def _merged(configs: dict[tuple, dict[str, Cell]], stages) -> list[tuple[list[tuple], list[str]]]:
    """The starts with their figures as printed, starts that print the same figures on one row."""
    rows: dict[tuple, list[tuple]] = {}
    for config, cells in configs.items():
        printed = tuple(_fmt(cells[s].mean, cells[s].spread if s == "after" else None)
                        for s in stages)
        rows.setdefault(printed, []).append(config)
    return [(members, list(printed)) for printed, members in rows.items()]


def results_blocks(rows: list[dict], sweep: Sweep) -> list:
    """Per training scenario and feedback: the table of starts (``TRAIN-FEEDBACK-starts``) and
    the answer (``TRAIN-FEEDBACK-answer``), for the results file docs/sweeps.md quotes."""
    from lnhd_cli.experiments.results import Block

    stages = ("before", "after") if sweep.trials else ("before",)
    blocks = []
    for (train, feedback), configs in aggregate(rows).items():
        key = "-".join(str(part) for part in (train, feedback) if part) or "no-learning"
        lines = ["| start |" + "".join(f" {s} learning (mm) |" for s in stages),
                 "|" + " --- |" * (1 + len(stages))]
        lines += [f"| {', '.join(label(c) for c in members)} | " + " | ".join(printed) + " |"
                  for members, printed in _merged(configs, stages)]
        falls = sum(cells[s].falls for cells in configs.values() for s in stages)
        failed = sum(cells["before"].failed for cells in configs.values())
        note = ("No walk fell" if not falls else f"{falls} walks fell") + (
            f"; {failed} points failed." if failed else ".")
        blocks += [Block(f"{key}-starts", "\n".join(lines) + "\n\n" + note),
                   Block(f"{key}-answer", " ".join(answer(configs, s) for s in stages))]
    return blocks


def write_results_file(path: Path, rows: list[dict], sweep: Sweep, command: str,
                       options: dict) -> None:
    """``results.md``: :func:`results_blocks` with the fingerprint of the code and ``options``."""
    from lnhd_cli.experiments.results import write_results

    write_results(path, "sweep", command, results_blocks(rows, sweep), options=options,
                  sources=SOURCES, title=f"The answer of `lnhd sweep {Path(sweep.file).name}`",
                  intro="Score: the mean of the sagittal and frontal ZMP RMS error (mm), mean "
                        "over the evaluation scenarios and the seeds, after learning ± its "
                        "standard deviation over seeds; starts with the same figures share a "
                        "row. `summary.md` beside it has the scores per scenario and the plot.")
