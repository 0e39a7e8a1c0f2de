"""``lnhd sweep``: a grid of fusions, sources, seeds and feedback, each point walked and trained.

A sweep file (YAML) names the grid and the scenarios::

    lnhd: 1
    sweep:                       # every combination is one point
      op: [mean, wavg, max]      # fusion operators (lnhd_cli.knowledge.fusion_operators)
      alpha: [0.25, 0.75]        # a parameter of the operators that declare it (wavg);
                                 # the others run once; median_a: median's a
      sources: [expert, data, both]   # expert rules alone, the NFRB alone, or both fused
      seed: [0, 1, 2]
      feedback: [fuzzy, numeric]
    trials: 25                   # walks of learning per point; 0: walk the start only
    train: robots/scenarios/payload.yaml      # one file or a list (a dimension of the grid)
    evaluate: [robots/scenarios/heldout_shove.yaml]
    learn: phase                 # optional: phase | all
    learner: garic               # optional: a registered learner (lnhd train --learner)
    settings: {sigma0: 0.003}    # optional: its settings that differ from its defaults
    experts: {sagittal: rules/sagittal_expert.yaml, ...}   # optional: the shipped ones
    demonstration: data/biped_demo_dd.csv     # optional: the shipped DD log
    evaluation: rules/evaluation.yaml         # optional: fuzzy feedback's rules
    quick: {sweep: {seed: [0]}, trials: 2}    # optional: what a quick run changes
    max_points: 10000            # optional: a larger grid is refused (its size is said first)

Relative paths are relative to the sweep file. One point builds its start (the
expert's rules and the NFRB extracted from the demonstration, per part, fused
with the point's operator), walks every evaluation scenario, trains on the
training scenario and walks them again, all without exploration outside
training. With ``trials: 0`` neither seed nor feedback is used, and each
remaining combination runs once.

A point is plain data in and plain data out (rule bases as YAML text, scenarios
as dicts, the robot's URDF as text), so it runs in any process on any machine:
a local process pool or a Ray cluster, with the same results. A point that
raises is recorded with its error; the others go on. Finished points are kept
in ``points.json`` (written after each point), which ``resume`` reads back.

The package by concern: :mod:`.spec` (the file and its loading), :mod:`.grid` (the
points, planned lazily), :mod:`.point` (one point, anywhere), :mod:`.backends`
(local processes, Ray), :mod:`.run` (the run and ``points.json``) and :mod:`.report`
(``results.csv``, ``summary.md``, the figure).
"""

from lnhd_cli.experiments.sweep.backends import BACKENDS, run_local, run_ray
from lnhd_cli.experiments.sweep.grid import Job, dimensions, jobs, point_id, size, swept_parameters
from lnhd_cli.experiments.sweep.point import PointResult, WalkMeasure, run_point
from lnhd_cli.experiments.sweep.report import (Cell, aggregate, answer, figure, label, plain_mean,
                                            result_columns, result_rows, results_csv,
                                            summary_markdown)
from lnhd_cli.experiments.sweep.run import FIGURE, OUTPUTS, STATE, Counts, check_run, run_sweep
from lnhd_cli.experiments.sweep.spec import Grid, Sweep, SweepFile, load_sweep

__all__ = [
    "BACKENDS", "Cell", "Counts", "FIGURE", "Grid", "Job", "OUTPUTS", "PointResult", "STATE",
    "Sweep", "SweepFile", "WalkMeasure", "aggregate", "answer", "check_run", "dimensions",
    "figure", "jobs", "label", "load_sweep", "plain_mean", "point_id", "result_columns",
    "result_rows", "results_csv", "run_local", "run_point", "run_ray", "run_sweep", "size",
    "summary_markdown", "swept_parameters",
]
