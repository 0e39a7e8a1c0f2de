"""Every command's --help carries an example, and every example runs from the repository root.

Like sqlite-utils' test_docs: the examples are read from the help text itself, so an
example that stops working fails here. They run in-process with CliRunner, in a
folder that links to the repository's ``rules``, ``data``, ``robots`` and ``sweeps`` (so the
relative paths of the examples resolve as from the root) and takes their outputs.
"""

import os
import shlex

import pytest
import typer

from lnhd_cli.cli import app

from conftest import ROOT

COMMANDS = sorted(typer.main.get_command(app).commands)

# The learning examples train for minutes as written; these options, appended (the
# last value of an option wins), keep the same commands to a few seconds.
SHORT_SCENARIO = "lnhd: 1\nduration: 1.5\ngait: {steps: 1}\n"
CHEAP = {
    "train": ["--trials", "1", "--scenario", "short.yaml"],
    "pipeline": ["--quick", "--seeds", "1", "--trials", "1", "--task-walks", "1", "--workers", "1"],
}


def example(help_text: str) -> str:
    """The text after 'Example:' up to the next blank line, its lines joined."""
    assert "Example:" in help_text, help_text
    paragraph = help_text.split("Example:", 1)[1].strip().split("\n\n")[0]
    return " ".join(line.strip() for line in paragraph.splitlines())


def run_example(run, command_line: str, extra: list[str], messages: list | None = None):
    """Run ``lnhd A | lnhd B > FILE`` stage by stage: each stage's stdout is the next one's stdin
    (``messages`` collects each stage's stderr)."""
    stages = [shlex.split(stage) for stage in command_line.split(" | ")]
    target = None
    if ">" in stages[-1]:
        at = stages[-1].index(">")
        stages[-1], target = stages[-1][:at], stages[-1][at + 1]
    stdin = None
    outputs = []
    for words in stages:
        assert words[0] == "lnhd", command_line
        args = words[1:] + (extra if words[1] in CHEAP else [])
        result = run(*args, input=stdin)
        assert result.exit_code == 0, f"{command_line}\n{result.stderr}"
        if messages is not None:
            messages.append(result.stderr)
        stdin = result.stdout
        outputs += [args[i + 1] for i, a in enumerate(args[:-1]) if a in ("-o", "--out")]
    if target is not None:
        with open(target, "w") as handle:
            handle.write(stdin)
        outputs.append(target)
    return outputs


@pytest.fixture
def at_root_copy(tmp_path, monkeypatch):
    for name in ("rules", "data", "robots", "sweeps"):
        (tmp_path / name).symlink_to(ROOT / name)
    (tmp_path / "short.yaml").write_text(SHORT_SCENARIO)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_main_help_has_an_example_that_runs(run, at_root_copy):
    result = run("--help")
    assert result.exit_code == 0
    assert example(result.stdout).startswith("lnhd check ")
    run_example(run, example(result.stdout), [])


def stray_file_in_the_out_folder(folder, line):
    """A file the pipeline did not write, already in its --out folder."""
    words = shlex.split(line)
    out = folder / words[words.index("--out") + 1]
    out.mkdir(parents=True)
    (out / "unrelated.txt").write_text("not the pipeline's\n")


def pipeline_report_is_complete(out, messages):
    """The pipeline example doubles as the pipeline's test (one run of it in the suite)."""
    import json
    import re

    report = (out / "report.md").read_text()
    for needle in ("## Goals", "## Learning on a new task, as a robot pays for it",
                   "### heldout_stride\n\nTarget ", "| LNHD start (expert + demonstrator + "
                   "experience) |", "## The fused start against each single source",
                   "## Transfer: trained on one scenario, walked on scenarios never used",
                   "| error-map UFRB |", "| after fuzzy RL on payload |",
                   "## The learned gait-phase and integral rules", "zmp_fuzzy_rl.png",
                   "### sagittal-phase\n\nA: LNHD start; B: after fuzzy RL. Values of swing in "
                   "1e-3 m", "| rule (A / B) | IF | THEN in A | THEN in B |"):
        assert needle in report, needle
    for name in ("zmp_before.png", "zmp_numeric_rl.png", "zmp_fuzzy_rl.png", "learning_curves.png",
                 "phase_rules.png", "metrics.json", "manifest.json", "ufrb_sagittal_phase.yaml",
                 "nfrb_demonstration_frontal.yaml", "nfrb_experience_sagittal_integral.yaml",
                 "learned_fuzzy/frontal_phase.yaml"):
        assert (out / name).exists(), name
    metrics = json.loads((out / "metrics.json").read_text())
    assert all(part["same_as_shipped"] for part in metrics["integration"].values())
    assert all(isinstance(g["met"], bool) for g in metrics["goals"])
    assert [g["id"] for g in metrics["goals"]] == [  # the quick run walks one unseen scenario
        "learning-pays", "learning-safe", "fusion-pays", "transfer-heldout_stride",
        "standing-heldout_stride", "fuzzy-feedback-sagittal", "fuzzy-feedback-frontal", "time"]
    table = metrics["tasks"]["heldout_stride"]
    assert [s["id"] for s in metrics["starts"]] == ["lnhd", "expert", "demonstrator", "experience",
                                                    "expert+demonstrator", "expert+experience",
                                                    "random"]
    assert set(table["measures"]) == {s["id"] for s in metrics["starts"]}
    assert set(table["against_random"]["lnhd"]) == {"walks", "cost"}
    # results.md: the figures README.md quotes, named by block, with the command that made them
    from lnhd_cli.experiments.results import read_results

    figures = read_results((out / "results.md").read_text())
    assert figures.command.startswith("lnhd pipeline --out ") and " --quick " in figures.command
    assert list(figures.blocks) == ["goals", "time", "learning", "learning-notes", "fusion",
                                    "transfer", "transfer-notes"]
    assert figures.blocks["time"].machine and not figures.blocks["learning"].machine
    assert figures.blocks["learning"].text.splitlines()[2].startswith("| heldout_stride | ")
    # the manifest lists what this run wrote, and only that
    listed = set(json.loads((out / "manifest.json").read_text())["outputs"])
    made = {p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()}
    assert listed == made - {"manifest.json", "unrelated.txt"}
    # stderr is not a terminal here: a line per training run, with the time so far
    lines = messages[-1].splitlines()
    runs = [l for l in lines if l.startswith("training runs: ")]
    assert len(runs) == 9 and all(re.fullmatch(r"training runs: \d of 9 done \(\d+ (min \d\d )?s\)", l)
                                  for l in runs), lines
    assert lines[0].startswith("pipeline: 9 training runs (") and lines[-1].startswith("report: ")


BEFORE = {"pipeline": stray_file_in_the_out_folder}
AFTER = {"pipeline": pipeline_report_is_complete}


# the quick pipeline and a sweep of process pools: a fifth of the suite's minute between them
SLOW_EXAMPLES = {"pipeline", "sweep"}


@pytest.mark.parametrize("command", [
    pytest.param(c, marks=pytest.mark.skipif(not os.environ.get("LNHD_SLOW"),
                                             reason="set LNHD_SLOW=1 (.ci/run)"))
    if c in SLOW_EXAMPLES else c for c in COMMANDS])
def test_every_command_help_example_runs(run, at_root_copy, command):
    result = run(command, "--help")
    assert result.exit_code == 0 and result.stderr == ""
    line = example(result.stdout)
    assert line.startswith(f"lnhd {command} ") or f"| lnhd {command} " in line, line
    if command in BEFORE:
        BEFORE[command](at_root_copy, line)
    messages = []
    outputs = run_example(run, line, CHEAP.get(command, []), messages)
    for output in outputs:
        assert (at_root_copy / output).exists(), output
    if command in AFTER:
        AFTER[command](at_root_copy / outputs[0], messages)


@pytest.mark.parametrize("package", ["lnhd_cli", "lnhd_cli.fuzzy", "lnhd_cli.knowledge",
                                     "lnhd_cli.robot", "lnhd_cli.learning"])
def test_every_public_name_imports_and_has_a_docstring(package):
    import importlib

    module = importlib.import_module(package)
    for name in module.__all__:
        value = getattr(module, name)
        if callable(value):
            assert value.__doc__, f"{value.__module__}.{value.__qualname__}"


def test_every_citation_of_the_docs_names_a_file_and_heading_that_exist():
    import re

    cited = re.compile(r'docs/(\w+)\.md(?:,? \(?"([^"]+)"\)?)?')
    texts = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")),
             *sorted((ROOT / "lnhd_cli").rglob("*.py"))]
    found = 0
    for path in texts:
        for name, section in cited.findall(path.read_text()):
            section = " ".join(section.split())  # a citation wrapped over lines, as prose is
            doc = ROOT / "docs" / f"{name}.md"
            assert doc.exists(), (path, name)
            if section:
                headings = re.findall(r"^#+ (.+)$", doc.read_text(), re.M)
                assert any(h.strip("`").startswith(section) for h in headings), (path, name, section)
            found += 1
    assert found >= 20  # the docstrings and the README cite the docs
