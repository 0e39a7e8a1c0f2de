"""One point, anywhere: a :class:`~lnhd_cli.experiments.sweep.grid.Job` in, a :class:`PointResult`
out, a failure recorded in it rather than raised (the sweep goes on)."""

from __future__ import annotations

import tempfile
from pathlib import Path


from lnhd_cli.errors import LnhdError
from lnhd_cli.experiments.sweep.grid import Job
from lnhd_cli.robot.scenario import Scenario
from lnhd_cli.yamlio import StrictModel

METRICS = ("zmp_rms_x_m", "zmp_rms_y_m", "fell")


class WalkMeasure(StrictModel):
    """What a point keeps of one walk."""

    zmp_rms_x_m: float | None
    zmp_rms_y_m: float | None
    fell: bool


class PointResult(StrictModel):
    """A point's outcome, as ``points.json`` keeps it: the walks before and after learning
    per evaluation scenario (None: not walked), the walks done, the error of a failure."""

    id: str
    fingerprint: str
    grid: dict[str, str | int | float | None]
    before: dict[str, WalkMeasure] | None
    after: dict[str, WalkMeasure] | None
    walks: int
    error: str | None
    kept_trial: int | None = None  # the walk whose rules training kept

    def stored(self) -> dict:
        """As ``points.json`` holds it (``kept_trial`` only for a point that learned)."""
        return self.model_dump(exclude={"kept_trial"} if self.kept_trial is None else set())


def failed(job: Job, exc: BaseException) -> PointResult:
    """The result of a point whose process or node died with ``exc``."""
    return PointResult(id=job.id, fingerprint=job.fingerprint, grid=job.grid, before=None,
                       after=None, walks=0, error=_error_text(exc))


def _error_text(exc: BaseException) -> str:
    text = exc.located() if isinstance(exc, LnhdError) else str(exc)
    return f"{type(exc).__name__}: {text}".replace("\n", " ")


def run_point(job: Job) -> PointResult:
    """Walk the point's start on every evaluation scenario, train, walk them again."""
    result = PointResult(id=job.id, fingerprint=job.fingerprint, grid=job.grid, before=None,
                         after=None, walks=0, error=None)
    try:
        with tempfile.TemporaryDirectory(prefix="lnhd-point-") as scratch:
            _walk_point(job, result, Path(scratch))
    except Exception as exc:  # recorded with the point (and what it walked); the sweep goes on
        result.error = _error_text(exc)
    return result


def _walk_point(job: Job, result: PointResult, scratch: Path) -> None:
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.learning.train import TrainingOptions, build_trainer, evaluate

    robots = _robots_here(job.robots, scratch)

    def scene(dump: dict) -> Scenario:
        return Scenario.model_validate({**dump, "robot": robots[dump["robot"]]})

    scenes = {name: scene(dump) for name, dump in job.evaluate.items()}
    rules = [load_rule_base(text) for text in job.rules]
    result.before = _kept(evaluate(rules, scenes))
    result.walks = len(scenes)
    if not job.trials:
        return
    grid = job.grid
    evaluation = load_rule_base(job.evaluation) if job.evaluation else None
    options = TrainingOptions(feedback=grid["feedback"], learn=job.learn, seed=grid["seed"],
                              trials=job.trials, learner=job.learner_name, settings=job.learner)
    trainer = build_trainer(rules, scene(job.train_scenario), options, evaluation=evaluation)
    trainer.fit()
    result.walks += len(trainer.curve_)
    result.after = _kept(evaluate(trainer.learned_rule_bases_, scenes))
    result.walks += len(scenes)
    result.kept_trial = trainer.kept_trial_


def _robots_here(robots: dict[str, str], scratch: Path) -> dict[str, str]:
    """Each robot path of the job -> a path on this machine with that text (the same path
    where the file is there and unchanged; otherwise a copy in ``scratch``). A robot file
    is copied, naming its URDF's copy, where its URDF is copied."""
    from lnhd_cli.robot.biped import is_urdf

    here = {}
    files = sorted(robots.items(), key=lambda item: not is_urdf(*item))  # URDFs first, by path
    for index, (path, text) in enumerate(files):
        if not is_urdf(path, text):
            text = _naming_urdf(text, path, here)
        try:
            same = Path(path).read_text() == text
        except (OSError, UnicodeDecodeError):
            same = False
        if not same:
            copy = scratch / f"{index}_{Path(path).name}"
            copy.write_text(text)
            path_here = str(copy)
        else:
            path_here = path
        here[path] = path_here
    return here


def _naming_urdf(text: str, path: str, here: dict[str, str]) -> str:
    """A robot file's text, its ``urdf:`` naming the URDF's copy where that was copied."""
    from lnhd_cli import yamlio

    data, _ = yamlio.load_with_marks(text, file=path)
    urdf = Path(data["urdf"])
    urdf = str(urdf if urdf.is_absolute() else Path(path).resolve().parent / urdf)
    if here.get(urdf, urdf) == urdf:
        return text
    return yamlio.dump({**data, "urdf": here[urdf]})


def _kept(metrics: dict[str, dict]) -> dict[str, WalkMeasure]:
    return {name: WalkMeasure(**{k: m[k] for k in METRICS}) for name, m in metrics.items()}
