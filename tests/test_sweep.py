"""lnhd sweep: the sweep file, the grid's points, backends, resume, failures, the answer."""

import csv
import importlib.util
import json
import math
import os

import pytest

from conftest import ROOT

from lnhd_cli.experiments import sweep as sw
from lnhd_cli.experiments.pipeline import QUICK
from lnhd_cli.experiments.results import read_results

SHORT = "lnhd: 1\nduration: 1.0\ngait: {steps: 2}\n"  # a 1 s walk: the tests' scenario


@pytest.fixture
def folder(tmp_path):
    (tmp_path / "short.yaml").write_text(SHORT)
    (tmp_path / "other.yaml").write_text(SHORT.replace("steps: 2", "steps: 1"))
    return tmp_path


def spec(folder, text: str):
    path = folder / "sweep.yaml"
    path.write_text(text)
    return path


TINY = ("lnhd: 1\nsweep:\n  op: [mean]\n  sources: [expert, both]\ntrials: 0\n"
        "train: short.yaml\nevaluate: [short.yaml, other.yaml]\n")


ONE = "lnhd: 1\nsweep: {sources: [expert]}\ntrials: 0\nevaluate: [short.yaml]\n"  # one walk


def rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


@pytest.mark.parametrize("body, where, message", [
    ("sweep:\n  op: [mean, avg]\n", "3:14", "sweep.op.1: unknown fusion operator 'avg': use one of "
     "min, prod, lukasiewicz, max, probsum, boundedsum, mean, geometric, harmonic, quadratic, "
     "median, wavg, owa"),
    ("sweep:\n  op: [owa]\n", "3:8", "sweep.op.0: owa needs weights, which a sweep does not "
     "give: use wavg or a mean"),
    ("sweep:\n  alpha: [0.5, 1.5]\n", "3:16", "sweep.alpha.1: Input should be less than or "
     "equal to 1"),
    ("sweep:\n  median_a: [-1]\n", "3:14", "sweep.median_a.0: Input should be greater than or "
     "equal to 0"),
    ("sweep:\n  seed: [0, 1, 0]\n", "3:16", "sweep.seed.2: 0 is given twice"),
    ("sweep:\n  op: [prod, product]\n", "3:14", "sweep.op.1: prod is given twice"),
    ("sweep:\n  sources: [expert, nobody]\n", "3:21", "sweep.sources.1: Input should be "
     "'expert', 'data', 'both', 'experience', 'expert+experience' or 'lnhd'"),
    ("sweep:\n  opp: [mean]\n", "3:3", "sweep.opp: unknown field"),
    ("trials: -1\n", "2:1", "trials: Input should be greater than or equal to 0"),
    ("evaluate: [short.yaml, nope.yaml]\n", "2:24", "evaluate.1: no such file: nope.yaml"),
    ("quick: {sweep: {seed: [3, 3]}}\n", "2:27", "quick.sweep.seed.1: 3 is given twice"),
])
def test_sweep_file_errors_are_located(run, folder, body, where, message):
    text = "lnhd: 1\n" + body
    for key, value in (("trials", "trials: 0\n"), ("train", "train: short.yaml\n"),
                       ("evaluate", "evaluate: [short.yaml]\n")):
        if f"{key}:" not in body:
            text += value
    path = spec(folder, text)
    result = run("sweep", path, "--out", folder / "out")
    assert result.exit_code == 2
    assert result.stderr == f"error: {path}:{where}: {message}\n"


@pytest.mark.parametrize("args, message", [
    (["--backend", "slurm"], "--backend: unknown value 'slurm': use local or ray"),
    (["--workers", "0"], "--workers must be at least 1"),
])
def test_the_options_are_checked_before_the_sweep_file(run, folder, args, message):
    result = run("sweep", folder / "missing.yaml", "--out", folder / "out", *args)
    assert (result.exit_code, result.stderr) == (2, f"error: {message}\n")
    assert not (folder / "out").exists()


@pytest.mark.parametrize("output", ["results.csv", "summary.md", "fusion.png", "points.json",
                                    "manifest.json"])
def test_every_output_is_checked_before_any_point_runs(run, folder, output):
    out = folder / "out"
    (out / output).mkdir(parents=True)
    result = run("sweep", spec(folder, TINY), "--out", out)
    assert (result.exit_code, result.stderr) == (
        2, f"error: --out {out / output}: is a folder, not a file\n")
    assert [p.name for p in out.iterdir()] == [output]  # nothing written


@pytest.mark.parametrize("body, shipped", [
    ("evaluate: [bad.txt]\n", None),
    ("trials: 1\ntrain: bad.txt\n", None),
    ("evaluation: bad.txt\n", "rules/evaluation.yaml"),
    ("experts: {sagittal: bad.txt}\n", "rules/sagittal_expert.yaml"),
    ("demonstration: bad.txt\n", "data/biped_demo_dd.csv")])
def test_a_file_the_sweep_names_that_is_not_utf8_is_refused_naming_it(run, folder, root, body,
                                                                     shipped):
    bad = folder / "bad.txt"
    text = (root / shipped).read_text() if shipped else SHORT
    bad.write_bytes(text.encode() + b"# caf\xe9\n")
    if "evaluate:" not in body:
        body += "evaluate: [short.yaml]\n"
    if "trials:" not in body:
        body += "trials: 0\n"
    result = run("sweep", spec(folder, "lnhd: 1\nsweep: {sources: [expert]}\n" + body),
                 "--out", folder / "out")
    assert (result.exit_code, result.stderr) == (
        2, f"error: {bad}:{text.count(chr(10)) + 1}:6: not UTF-8 text: byte 0xe9 cannot be "
           "decoded\n")


def test_a_grid_larger_than_max_points_is_refused_at_once(run, folder):
    values = ", ".join(str(k) for k in range(1000))
    huge = spec(folder, f"lnhd: 1\nsweep:\n  op: [wavg]\n  seed: [{values}]\n"
                        f"  alpha: [{', '.join(str(k / 1000) for k in range(1000))}]\n"
                        "trials: 1\ntrain: short.yaml\nevaluate: [short.yaml]\n")
    result = run("sweep", huge, "--out", folder / "out")
    assert (result.exit_code, result.stderr) == (
        2, f"error: {huge}:2:1: sweep: the grid has 1000000 points, more than max_points "
           "(10000): set max_points: 1000000 to run them all\n")
    small = spec(folder, "lnhd: 1\nsweep: {sources: [expert, data, both]}\nmax_points: 2\n"
                         "trials: 0\nevaluate: [short.yaml]\n")
    result = run("sweep", small, "--out", folder / "out")
    assert result.stderr == (f"error: {small}:2:1: sweep: the grid has 3 points, more than "
                             "max_points (2): set max_points: 3 to run them all\n")
    assert not (folder / "out").exists()


def test_learning_needs_a_training_scenario(run, folder):
    path = spec(folder, "lnhd: 1\ntrials: 2\nevaluate: [short.yaml]\n")
    result = run("sweep", path, "--out", folder / "out")
    assert (result.exit_code, result.stderr) == (2, f"error: {path}:1:1: train: required when "
                                                    "trials is 2 (learning needs a training "
                                                    "scenario)\n")
    plan = sw.load_sweep("lnhd: 1\ntrials: 0\nevaluate: [short.yaml]\n", "s.yaml", folder)
    assert [job.id for job in sw.jobs(plan)] == ["sources=both op=wavg alpha=0.5"]


def test_missing_evaluate_and_stdin(run, folder):
    path = spec(folder, "lnhd: 1\ntrain: short.yaml\n")
    result = run("sweep", path, "--out", folder / "out")
    assert (result.exit_code, result.stderr) == (2, f"error: {path}:1:1: evaluate: required "
                                                    "field is missing\n")
    result = run("sweep", "-", "--out", folder / "out", input=TINY)
    assert (result.exit_code, result.stderr) == (2, "error: a sweep file names files relative "
                                                    "to itself: give its path, not '-'\n")


def test_grid_points_use_only_what_matters(folder):
    text = ("lnhd: 1\nsweep:\n  op: [mean, wavg, max]\n  alpha: [0.25, 0.75]\n"
            "  sources: [expert, data, both]\n  seed: [0, 1]\ntrials: 3\ntrain: short.yaml\n"
            "evaluate: [short.yaml]\nquick: {sweep: {seed: [5]}, trials: 0}\n")
    plan = sw.load_sweep(text, "s.yaml", folder)
    ids = [job.id for job in sw.jobs(plan)]
    assert sw.size(plan.spec) == len(ids)
    # expert, data: once each; mean, max: alpha unused; wavg at both alphas; times 2 seeds
    assert len(ids) == (1 + 1 + 2 + 2) * 2 and len(set(ids)) == len(ids)
    assert "train=short sources=both op=wavg alpha=0.25 feedback=fuzzy seed=1" in ids
    assert "train=short sources=expert feedback=fuzzy seed=0" in ids
    quick = list(sw.jobs(sw.load_sweep(text, "s.yaml", folder, quick=True)))
    # trials 0: seed and feedback unused, each start once; scenarios shortened
    assert [job.id for job in quick] == ["sources=expert", "sources=data", "sources=both op=mean",
                                       "sources=both op=wavg alpha=0.25",
                                       "sources=both op=wavg alpha=0.75", "sources=both op=max"]
    assert quick[0].evaluate["short"]["duration"] == 1.0  # already shorter than --quick's


def test_every_number_an_operator_declares_is_a_grid_dimension(folder):
    text = ("lnhd: 1\nsweep:\n  op: [median, wavg, mean]\n  median_a: [0.3, 0.7]\n"
            "  alpha: [0.25]\ntrials: 0\nevaluate: [short.yaml]\n")
    plan = sw.load_sweep(text, "s.yaml", folder)
    jobs = list(sw.jobs(plan))
    assert [job.id for job in jobs] == [
        "sources=both op=median median_a=0.3", "sources=both op=median median_a=0.7",
        "sources=both op=wavg alpha=0.25", "sources=both op=mean"] and sw.size(plan.spec) == 4
    assert jobs[0].rules != jobs[1].rules
    assert sw.result_columns()[:7] == ["train", "sources", "op", "median_a", "alpha",
                                       "feedback", "seed"]
    assert sw.label(("both", "median", 0.3, None)) == "median median_a 0.3"


def test_start_rule_bases_by_source():
    from lnhd_cli.knowledge.start import build_start, start_paths, start_rule_bases

    parts = build_start()
    default = start_rule_bases(parts, "lnhd")
    assert [b.to_yaml() for b in default] == [open(p).read() for p in start_paths()]
    # the default start: the maps with the demonstrator's rules, the rest with experience
    assert [b.to_yaml() for b in default[:2]] == [b.to_yaml() for b in start_rule_bases(
        parts, "both")[:2]]
    assert [b.to_yaml() for b in default[2:]] == [b.to_yaml() for b in start_rule_bases(
        parts, "expert+experience")[2:]]
    assert start_rule_bases(parts, "expert")[0] is parts[0].expert
    assert start_rule_bases(parts, "data")[0] is parts[0].nfrb
    assert start_rule_bases(parts, "experience")[0] is parts[0].experience
    other = start_rule_bases(parts, "both", op="wavg", alpha=0.9)
    assert [b.to_yaml() for b in other] != [b.to_yaml() for b in start_rule_bases(parts, "both")]


def test_shipped_sweep_validates():
    from lnhd_cli.shipped import shipped_path

    path = shipped_path("sweeps/fusion.yaml")
    full = sw.load_sweep(path.read_text(), str(path), path.parent)
    assert set(full.evaluate) == {"heldout_stride", "heldout_load", "heldout_shove",
                                  "heldout_downhill"} and list(full.train) == ["payload"]
    assert len(list(sw.jobs(full))) == sw.size(full.spec) == 60
    quick = sw.load_sweep(path.read_text(), str(path), path.parent, quick=True)
    assert len(list(sw.jobs(quick))) == sw.size(quick.spec) == 2
    assert quick.evaluate["heldout_shove"].duration == QUICK["duration"]


@pytest.mark.skipif(not os.environ.get("LNHD_SLOW"),
                    reason="three sweeps and a process pool, 3 s: set LNHD_SLOW=1 (.ci/run)")
def test_one_and_two_workers_give_the_same_results_and_resume_skips(run, folder):
    path = spec(folder, TINY)
    one, two = folder / "one", folder / "two"
    result = run("sweep", path, "--out", one, "--workers", 1)
    assert result.exit_code == 0, result.stderr
    assert result.stderr.endswith(f"2 points: 2 run, 0 kept from before, 0 failed; summary: "
                                  f"{one / 'summary.md'}\n")
    assert run("sweep", path, "--out", two, "--workers", 2).exit_code == 0
    for name in ("results.csv", "points.json", "summary.md", "fusion.png"):
        assert (one / name).read_bytes() == (two / name).read_bytes(), name
    # results.md: the same figures and fingerprint; its header names each run's own --out
    mine, theirs = (read_results((f / "results.md").read_text()) for f in (one, two))
    assert mine.fingerprint == theirs.fingerprint and mine.blocks == theirs.blocks
    assert list(mine.blocks) == ["no-learning-starts", "no-learning-answer"]
    assert mine.command == f"lnhd sweep {path} --out {one}"
    table = rows(one / "results.csv")
    assert [(r["sources"], r["op"], r["scenario"]) for r in table] == [
        ("expert", "", "short"), ("expert", "", "other"), ("both", "mean", "short"),
        ("both", "mean", "other")]
    assert all(float(r["zmp_rms_x_before_mm"]) > 0 and r["zmp_rms_x_after_mm"] == ""
               and r["walks"] == "2" and r["error"] == "" for r in table)
    manifest = json.loads((one / "manifest.json").read_text())
    assert set(manifest["outputs"]) == {"results.csv", "summary.md", "results.md", "fusion.png",
                                        "points.json"}
    assert manifest["inputs"]["sweep"]["path"] == str(path)

    # one point lost (as if interrupted): --resume runs that one only, to the same rows
    state = json.loads((two / "points.json").read_text())
    state["points"] = state["points"][:1]
    (two / "points.json").write_text(json.dumps(state))
    (two / "results.csv").unlink()
    result = run("sweep", path, "--out", two, "--resume")
    assert result.exit_code == 0, result.stderr
    assert "2 points: 1 run, 1 kept from before, 0 failed" in result.stderr
    assert (two / "results.csv").read_bytes() == (one / "results.csv").read_bytes()


def test_no_more_worker_processes_than_points(run, folder, monkeypatch):
    from concurrent.futures import ProcessPoolExecutor

    from lnhd_cli.experiments.sweep import backends

    asked = []

    class Pool(ProcessPoolExecutor):
        def __init__(self, max_workers):
            asked.append(max_workers)
            super().__init__(max_workers)

    monkeypatch.setattr(backends, "ProcessPoolExecutor", Pool)
    assert run("sweep", spec(folder, ONE), "--out", folder / "out", "--workers", 16).exit_code == 0
    assert asked == [1]


def test_resume_needs_points(run, folder):
    path = spec(folder, TINY)
    result = run("sweep", path, "--out", folder / "new", "--resume")
    assert (result.exit_code, result.stderr) == (
        2, f"error: {folder / 'new' / 'points.json'}: --resume: no points.json in {folder / 'new'}\n")


DAMAGED_POINTS = [  # what is done to the first stored point -> the message after the file
    (lambda p: p.pop("before"), "point 1: before: Field required"),
    (lambda p: p.update(walks="4"), "point 1: walks: Input should be a valid integer"),
    (lambda p: p["before"]["short"].update(fell="no"),
     "point 1: before.short.fell: Input should be a valid boolean"),
    (lambda p: p.update(extra=1), "point 1: extra: Extra inputs are not permitted"),
    (lambda p: p.clear(), "point 1: id: Field required"),
]


@pytest.mark.skipif(not os.environ.get("LNHD_SLOW"),
                    reason="a resumed sweep per damage, 3 s: set LNHD_SLOW=1 (.ci/run)")
def test_a_damaged_points_file_is_refused_naming_it(run, folder):
    path = spec(folder, ONE)
    out = folder / "out"
    assert run("sweep", path, "--out", out).exit_code == 0
    state = out / "points.json"
    good = state.read_text()
    for damage, message in DAMAGED_POINTS:
        stored = json.loads(good)
        damage(stored["points"][0])
        state.write_text(json.dumps(stored))
        result = run("sweep", path, "--out", out, "--resume")
        assert (result.exit_code, result.stderr) == (
            2, f"error: {state}: --resume: not a points.json of lnhd sweep (damaged or foreign): "
               f"{message}\n"), message
    for text in ("{", '{"points": 3}', "[]"):
        state.write_text(text)
        result = run("sweep", path, "--out", out, "--resume")
        assert (result.exit_code, result.stderr) == (
            2, f"error: {state}: --resume: not a points.json of lnhd sweep (damaged or foreign)\n")


def test_a_failing_point_is_recorded_and_the_sweep_goes_on(run, folder):
    # a URDF that passes the scenario's checks, which pybullet refuses when the point walks
    urdf = (ROOT / "robots/urdf/biped.urdf").read_text()
    (folder / "broken.urdf").write_text(urdf.replace(  # a revolute joint without its limits
        '<limit lower="-0.6" upper="0.6" effort="12.0" velocity="12.0"/>', "", 1))
    (folder / "broken.yaml").write_text("lnhd: 1\nrobot: broken.urdf\nduration: 1.0\n")
    path = spec(folder, "lnhd: 1\nsweep: {sources: [expert]}\ntrials: 1\n"
                        "train: [short.yaml, broken.yaml]\nevaluate: [short.yaml]\n")
    out = folder / "out"
    result = run("sweep", path, "--out", out)
    assert result.exit_code == 1
    assert result.stderr.splitlines()[-1] == (f"error: 1 of 2 points failed: their errors are "
                                              f"in {out / 'results.csv'}")
    good, bad = rows(out / "results.csv")
    assert (good["train"], good["error"], good["walks"]) == ("short", "", "3")
    assert good["zmp_rms_x_after_mm"] != ""
    assert bad["train"] == "broken" and bad["zmp_rms_x_after_mm"] == ""
    assert bad["error"].startswith(f"RobotError: robot {folder / 'broken.urdf'}: pybullet cannot load it")
    assert "Joint is of type REVOLUTE but it does not specify limits" in bad["error"]  # its reason
    assert "## Failed points" in (out / "summary.md").read_text()


def _row(op, alpha, seed, scenario, before, after, sources="both"):
    return {"train": "t", "sources": sources, "op": op, "median_a": None, "alpha": alpha,
            "feedback": "fuzzy",
            "seed": seed, "scenario": scenario, "error": None,
            "zmp_rms_x_before_mm": before, "zmp_rms_y_before_mm": before, "fell_before": 0,
            "zmp_rms_x_after_mm": after, "zmp_rms_y_after_mm": after, "fell_after": 0}


def test_the_answer_names_the_fusion_that_beat_the_plain_mean():
    table = [_row("mean", None, s, sc, 10.0, 8.0 + s) for s in (0, 1) for sc in ("a", "b")]
    table += [_row("wavg", 0.75, s, "a", 10.0, 7.0) for s in (0, 1)]
    table += [_row("wavg", 0.75, s, "b", 10.0, 9.5) for s in (0, 1)]
    table += [_row("max", None, s, sc, 11.0, 9.0) for s in (0, 1) for sc in ("a", "b")]
    table += [_row(None, None, s, sc, 12.0, 12.0, sources="expert") for s in (0, 1)
              for sc in ("a", "b")]
    configs = sw.aggregate(table)[("t", "fuzzy")]
    assert configs[("both", "mean", None, None)]["after"].spread == 0.5
    assert sw.answer(configs, "after") == (
        "After learning, the plain mean scored 8.50 mm (mean ZMP RMS error of both planes over 2 "
        "evaluation scenarios and the seeds, 0 falls); 1 of 2 other fusions beat it (wavg alpha "
        "0.75). The best, wavg alpha 0.75, scored 8.25 mm, 0.25 mm (2.9 %) lower, and was lower "
        "on 1 of 2 scenarios (a); the spread over seeds was 0.00 mm for it and 0.50 mm for the "
        "plain mean. Without fusion: expert only 12.00 mm.")
    assert sw.answer(configs, "before") == (
        "Before learning, the plain mean scored 10.00 mm (mean ZMP RMS error of both planes over "
        "2 evaluation scenarios, 0 falls); none of the 2 other fusions beat it: the closest, wavg "
        "alpha 0.75, scored 10.00 mm (+0.00 mm, +0.0 %, 0 falls). Without fusion: expert only "
        "12.00 mm.")
    assert math.isnan(sw.aggregate([dict(table[0], zmp_rms_x_after_mm=None)])[("t", "fuzzy")][
        ("both", "mean", None, None)]["after"].mean)


@pytest.mark.skipif(importlib.util.find_spec("ray") is not None, reason="ray is installed")
def test_ray_backend_without_ray(run, folder):
    result = run("sweep", folder / "missing.yaml", "--out", folder / "out", "--backend", "ray")
    assert (result.exit_code, result.stderr) == (2, "error: --backend ray needs Ray: pip install "
                                                    "'lnhd[ray]'\n")


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_ray_backend_gives_the_local_results(run, folder, monkeypatch):
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    path = spec(folder, TINY)
    assert run("sweep", path, "--out", folder / "local", "--workers", 2).exit_code == 0
    result = run("sweep", path, "--out", folder / "ray", "--backend", "ray", "--workers", 2)
    assert result.exit_code == 0, result.stderr
    assert ((folder / "ray" / "results.csv").read_bytes()
            == (folder / "local" / "results.csv").read_bytes())
