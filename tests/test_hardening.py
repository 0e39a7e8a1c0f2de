"""What bad-input hardening must keep working: output kinds, the number rule on good
input, CSV quoting, messages, a closed stdout, and random mutations of the shipped files."""

from __future__ import annotations

import json
import os
import random
import re
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from conftest import ROOT

SAGITTAL = ROOT / "rules/sagittal_expert.yaml"


@pytest.fixture
def run(run_fast):
    return run_fast


# ----------------------------------------------------------------------------- output kinds
def test_a_new_output_gets_the_mode_the_umask_gives(run, tmp_path):
    old = os.umask(0o027)
    try:
        assert run("infer", SAGITTAL, "-", "-o", tmp_path / "a.csv", input="X,DX\n0,0\n").exit_code == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.csv").stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["a.csv"]  # no temporary file left


def test_a_symlink_is_written_through_and_stays_a_link(run, tmp_path):
    (tmp_path / "target.csv").write_text("old\n")
    (tmp_path / "link.csv").symlink_to("target.csv")
    assert run("infer", SAGITTAL, "-", "-o", tmp_path / "link.csv", input="X,DX\n0,0\n").exit_code == 0
    assert (tmp_path / "link.csv").is_symlink()
    assert (tmp_path / "target.csv").read_text().startswith("X,DX,swing\n0,0,")


def test_a_fifo_is_written_in_place(run, tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()))
    reader.start()
    result = run("infer", SAGITTAL, "-", "-o", fifo, input="X,DX\n0,0\n")
    reader.join(timeout=10)
    assert result.exit_code == 0 and received[0].startswith("X,DX,swing\n")
    assert stat.S_ISFIFO(fifo.lstat().st_mode)


def test_dev_null_stays_a_device_and_dev_stdout_is_stdout(run, tmp_path):
    result = run("infer", SAGITTAL, "-", "-o", "/dev/null", input="X,DX\n0,0\n")
    assert result.exit_code == 0 and result.stdout == ""
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    result = run("infer", SAGITTAL, "-", "-o", "/dev/stdout", input="X,DX\n0,0\n")
    assert result.exit_code == 0 and result.stdout.startswith("X,DX,swing\n")


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_write_the_system_refuses_is_exit_1_with_one_line(run):
    result = run("infer", SAGITTAL, "-", "-o", "/dev/full", input="X,DX\n0,0\n")
    assert (result.exit_code, result.stderr) == (1, "error: cannot write /dev/full: No space left on device\n")


def test_dash_is_stdout_for_every_output(run, tmp_path):
    dd = ROOT / "data/sagittal_dd_synthetic.csv"
    result = run("extract", dd, "--schema", SAGITTAL, "-o", tmp_path / "n.yaml", "--report", "-")
    assert result.exit_code == 0 and json.loads(result.stdout)["rules"] == 25
    result = run("--quiet", "simulate", "--controller", "none", "--scenario", "-", "--out", tmp_path / "run",
                 "--record-dd", "-", input="duration: 0.3\n")
    assert result.exit_code == 0 and result.stdout.startswith("# kind: DD\n")
    assert not (tmp_path / "-").exists()


def test_missing_parent_folders_are_made_only_when_writing(run, tmp_path):
    result = run("infer", SAGITTAL, "-", "-o", tmp_path / "a/b/c.csv", input="X,DX\n0,0\n")
    assert result.exit_code == 0 and (tmp_path / "a/b/c.csv").exists()
    result = run("infer", SAGITTAL, "-", "-o", tmp_path / "d/e.csv", input="X,DX\n0,zz\n")
    assert result.exit_code == 2 and not (tmp_path / "d").exists()


# ----------------------------------------------------------------------------- good input the rules accept
def test_nan_and_empty_cells_are_missing_and_counted(run):
    result = run("extract", "-", "--schema", SAGITTAL, "--report", "/dev/stderr", "-o", "/dev/null",
                 input="X,DX,swing\nnan,0,0\n0.01,,0\n0.02,0.005,0.002\n0.01,NaN,PS\n")
    assert result.exit_code == 0
    report = json.loads(result.stderr[result.stderr.index("{"):])
    assert (report["rows_read"], report["rows_missing"], report["rules"]) == (4, 3, 1)


def test_a_byte_order_mark_does_not_hide_the_metadata(run):
    text = "\ufeff# kind: DD\n# reliability: 0.5\nX,DX,swing\n0.01,0.005,0.002\n"
    result = run("extract", "-", "--schema", SAGITTAL, "--report", "-", "-o", "/dev/null", input=text.encode())
    assert result.exit_code == 0 and json.loads(result.stdout)["reliability"] == 0.5
    result = run("check", "-", input=b"\xef\xbb\xbf" + SAGITTAL.read_bytes())
    assert result.exit_code == 0


def test_a_quoted_newline_stays_one_row_through_infer(run):
    text = 'X,DX,note\n0,0,"two\nlines, one cell"\n0.05,0.01,plain\n'
    result = run("infer", SAGITTAL, "-", input=text)
    assert result.exit_code == 0
    import csv
    import io

    rows = list(csv.reader(io.StringIO(result.stdout)))
    assert [r[:3] for r in rows] == [["X", "DX", "note"], ["0", "0", "two\nlines, one cell"],
                                      ["0.05", "0.01", "plain"]]
    assert rows[0][3] == "swing" and float(rows[2][3]) > 0


def test_lines_ending_in_cr_alone_read_as_lines(run):
    log = "# kind: DD\n# reliability: 0.5\nX,DX,swing\n0.01,0.005,0.002\n-0.02,0,PS\n"
    lf = run("extract", "-", "--schema", SAGITTAL, input=log)
    cr = run("extract", "-", "--schema", SAGITTAL, input=log.replace("\n", "\r"))
    assert lf.exit_code == cr.exit_code == 0 and cr.stdout == lf.stdout
    probe = "X,DX\n0,0\n0.03,-0.006\n"
    lf = run("infer", SAGITTAL, "-", input=probe)
    for ending in ("\r", "\r\n"):
        assert run("infer", SAGITTAL, "-", input=probe.replace("\n", ending)).stdout == lf.stdout
    bad = run("infer", SAGITTAL, "-", input="X,DX\r0,0\r0,zz\r")  # a CR counts as a line
    assert (bad.exit_code, bad.stderr) == (2, "error: <stdin>:3:2: column DX: 'zz' is not a number\n")


def test_the_result_column_never_repeats_a_column_of_the_input(run):
    rules = ROOT / "rules/sagittal_expert.yaml"
    for header, named in (("X,DX,swing", "swing_inferred"), ("X,DX,swing,swing_inferred", "swing_inferred_2"),
                          ("X,DX,swing,swing_inferred,swing_inferred_2", "swing_inferred_3"),
                          ("X,DX,swing_inferred", "swing")):
        cells = ",".join(["0"] * len(header.split(",")))
        result = run("infer", rules, "-", input=f"{header}\n{cells}\n")
        assert result.exit_code == 0
        assert result.stdout.splitlines()[0] == f"{header},{named}"
        assert result.stderr == ("" if named == "swing" else f"warning: <stdin> already has a column "
                                 f"swing; the result is written as {named}\n")


def test_yaml_1_2_numbers_and_plain_words(run, tmp_path):
    text = SAGITTAL.read_text().replace("WITH 1", "WITH 1e-0", 1)
    result = run("check", "-", "--json", input=text)
    assert result.exit_code == 0
    assert run("check", "-", input=text.replace("name: ", "name: 2024-01-01 #", 1)).exit_code == 0


# ----------------------------------------------------------------------------- messages and pipes
def test_summaries_go_to_a_redirected_stderr_and_quiet_silences_them(run):
    dd = ROOT / "data/sagittal_dd_synthetic.csv"
    loud = run("extract", dd, "--schema", SAGITTAL, "-o", "/dev/null")
    assert loud.exit_code == 0 and "25 rules" in loud.stderr  # CliRunner's stderr is not a terminal
    quiet = run("--quiet", "extract", dd, "--schema", SAGITTAL, "-o", "/dev/null")
    assert quiet.exit_code == 0 and quiet.stderr == ""


CLOSED_OR_FULL = [  # (shell redirections, arguments, exit code, stderr, what stdout starts with)
    ("<&-", "check -", 2, "error: <stdin>: standard input is closed: nothing to read\n", ""),
    (">&-", "check {rules}", 2, "error: standard output is closed: the result goes there\n", ""),
    (">&-", "infer {rules} {probe}", 2, "error: -o -: standard output is closed\n", ""),
    (">&-", "extract {dd} --schema {rules} -o /dev/null", 0, None, ""),  # stdout not used: fine
    (">/dev/full", "check {rules}", 1, "error: cannot write standard output: No space left on device\n", ""),
    (">/dev/full", "--help", 1, "error: cannot write standard output: No space left on device\n", ""),
    # stderr closed: the messages are dropped, never written into the data on stdout
    ("2>&-", "extract {dd} --schema {rules}", 0, None, "lnhd: 1\nname: sagittal-balance-nfrb\n"),
    ("2>&-", "fuse {rules} {rules}", 0, None, "lnhd: 1\nname: sagittal-balance+sagittal-balance\n"),
    ("2>&-", "convert {rules} --to fis", 0, None, "% lnhd: "),
    ("2>&-", "--debug check no-such.yaml", 2, None, ""),
]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
@pytest.mark.skipif(not os.environ.get("LNHD_SLOW"),
                    reason="a subprocess per case, 5 s: set LNHD_SLOW=1 (.ci/run)")
def test_closed_or_full_standard_streams_are_one_line_errors_and_data_stays_apart(tmp_path):
    names = {"rules": SAGITTAL, "probe": ROOT / "data/sagittal_probe.csv",
             "dd": ROOT / "data/sagittal_dd_synthetic.csv"}
    wrong = []
    for redirect, args, code, stderr, stdout in CLOSED_OR_FULL:
        line = f"{sys.executable} -m lnhd_cli {args.format(**names)}"
        if redirect.startswith("2"):  # stdout to a file we read: the shell's 2>&- keeps it
            line, out = f"{line} {redirect} >out.txt", "out.txt"
        else:
            line, out = f"{line} {redirect}", None
        done = subprocess.run(line, shell=True, executable="/bin/bash", cwd=tmp_path,
                              capture_output=True, text=True, timeout=60)
        seen = (tmp_path / out).read_text() if out else done.stdout
        if done.returncode != code or (stderr is not None and done.stderr != stderr) \
                or not seen.startswith(stdout) or (not stdout and seen) or "Traceback" in seen:
            wrong.append(f"{redirect} {args}: exit {done.returncode}, stderr {done.stderr!r}, stdout {seen[:80]!r}")
    assert wrong == []


def test_a_walk_with_stdout_and_stderr_closed_writes_all_its_results(tmp_path):
    (tmp_path / "tiny.yaml").write_text("duration: 0.05\n")
    line = f"{sys.executable} -m lnhd_cli simulate --controller none --scenario tiny.yaml --out run"
    # both closed in one run (a walk takes a second): each was an internal error, exit 1
    done = subprocess.run(f"{line} >&- 2>&-", shell=True, executable="/bin/bash", cwd=tmp_path,
                          capture_output=True, timeout=60)
    assert done.returncode == 0  # nothing was asked of either: the messages are dropped
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == [
        "manifest.json", "metrics.json", "trajectory.csv", "zmp.png"]


def test_a_file_name_that_is_not_utf8_shows_escaped_in_messages_and_reports(run, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    name = os.fsdecode(b"\xff.yaml")  # what Python makes of bash's $'\xff.yaml'
    Path(name).write_bytes(SAGITTAL.read_bytes())
    Path(os.fsdecode(b"d\xfe.csv")).write_bytes((ROOT / "data/sagittal_dd_synthetic.csv").read_bytes())
    checked = run("check", name)
    assert checked.exit_code == 0
    assert checked.stdout.startswith("'\\xff.yaml': valid DR rule base 'sagittal-balance'")
    compared = run("diff", name, name)
    assert compared.exit_code == 0 and compared.stdout.startswith("A: '\\xff.yaml'; B: '\\xff.yaml'.")
    extracted = run("extract", os.fsdecode(b"d\xfe.csv"), "--schema", name, "-o", "n.yaml")
    assert extracted.exit_code == 0 and extracted.stderr.startswith("d\\xfe.csv: 400 rows used")
    missing = run("check", os.fsdecode(b"\xfd.yaml"))
    assert (missing.exit_code, missing.stderr) == (2, "error: '\\xfd.yaml': no such file: '\\xfd.yaml'\n")


def test_quiet_and_debug_may_follow_the_command_name(run):
    dd = ROOT / "data/sagittal_dd_synthetic.csv"
    for flag in ("--quiet", "-q"):
        quiet = run("extract", dd, "--schema", SAGITTAL, "-o", "/dev/null", flag)
        assert (quiet.exit_code, quiet.stderr) == (0, "")
    debug = run("check", "no-such.yaml", "--debug")
    assert debug.exit_code == 2 and debug.stderr.startswith("Traceback (most recent call last):")
    assert debug.stderr.endswith("\nerror: no-such.yaml: no such file: no-such.yaml\n")


def test_help_names_what_values_are_not_python_types(run):
    from lnhd_cli.cli import app
    import typer

    for command in sorted(typer.main.get_command(app).commands):
        text = run(command, "--help").stdout
        assert not re.search(r"<(?:str|int|float|bool|list\[\w+\])>", text), (command, text)
    fuse = " ".join(run("fuse", "--help").stdout.split())
    for shown in (" fuse [OPTIONS] RULES... ", "Arguments: RULES... ", "--alpha NUMBER ",
                  "--reliability NUMBER ", "-o, --output FILE ", "--weights W1,W2,... ",
                  "(--reliability 1 --reliability 0.7)"):
        assert shown in fuse, shown
    assert "--trials INTEGER " in run("train", "--help").stdout
    assert "--out DIR " in run("simulate", "--help").stdout


def test_a_reader_that_stops_early_ends_the_command_with_exit_0(tmp_path):
    rows = "X,DX\n" + "0.01,0.002\n" * 20000  # far more than a pipe holds
    (tmp_path / "in.csv").write_text(rows)
    done = subprocess.run(f"{sys.executable} -m lnhd_cli infer {SAGITTAL} in.csv | head -1; "
                          "echo \"status ${PIPESTATUS[0]}\"", shell=True, executable="/bin/bash",
                          cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert done.stdout == "X,DX,swing\nstatus 0\n" and done.stderr == ""


# ----------------------------------------------------------------------------- random mutations
TOKENS = ["&a ", "*a", "!foo ", "!!python/object:os.system ", "<<: ", "nan", "1e400", ".inf", "-", "~",
          "\x00", "\x07", "\ufeff", '"', "'", ",", ":", "[", "]", "{", "}", "#", "\n", "\t", "  ",
          "true", "yes", "null", "-1", "1e-3", "0x10", "2024-01-01", "inf", "tri(", ")", "[0.1, ",
          "é", "\r\n", "9" * 30, "---\n", "? ", "|\n", "&b [1]", "IF ", " WITH ", " is "]
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")


def mutate(text: str, rng: random.Random) -> str:
    """One to three random edits: cut, insert a nasty token, repeat or truncate a line,
    replace a number with a strange one, upper-case a line."""
    for _ in range(rng.randint(1, 3)):
        op, i = rng.randrange(6), rng.randrange(len(text) + 1)
        if op == 0:
            text = text[:i] + text[i + rng.randint(1, 20):]
        elif op == 1:
            text = text[:i] + rng.choice(TOKENS) + text[i:]
        elif op == 2:
            lines = text.split("\n")
            lines.insert(rng.randrange(len(lines)), rng.choice(lines))
            text = "\n".join(lines)
        elif op == 3:
            text = text[:i]
        elif op == 4:
            numbers = list(NUMBER.finditer(text))
            if numbers:
                m = rng.choice(numbers)
                text = text[:m.start()] + rng.choice(["nan", "1e400", "-1", "0", "1e9", "", "x", "true"]) + text[m.end():]
        else:
            lines = text.split("\n")
            k = rng.randrange(len(lines))
            lines[k] = lines[k].upper()
            text = "\n".join(lines)
    return text


def _assert_clean(result, outputs: list[Path], what: str) -> None:
    assert result.exit_code in (0, 2), (what, result.exit_code, result.stderr[-400:])
    assert "internal error" not in result.stderr and "Traceback" not in result.stderr, what
    if result.exit_code == 2:
        assert result.stderr.startswith("error: ") and result.stderr.count("\n") == 1, (what, result.stderr)
        assert not any(p.exists() for p in outputs), what


def test_random_mutations_of_the_shipped_files_exit_0_or_2_and_write_nothing_on_2(run, tmp_path, monkeypatch):
    rng = random.Random(20261213)
    rules = sorted((ROOT / "rules").glob("*.yaml"))
    logs = [(ROOT / "data" / name, ROOT / "rules" / schema) for name, schema in (
        ("sagittal_dd_synthetic.csv", "sagittal_expert.yaml"), ("sagittal_dd_observer.csv", "sagittal_expert.yaml"),
        ("sagittal_id.csv", "sagittal_model_ir.yaml"), ("biped_demo_dd.csv", "frontal_expert.yaml"))]
    for k in range(80):  # check: rule bases, mutated
        text = mutate(rng.choice(rules).read_text(), rng)
        _assert_clean(run("check", "-", input=text), [], f"check {text!r}")
    for k in range(80):  # extract: a mutated log against its schema, or the log against a mutated schema
        log, schema = rng.choice(logs)
        head = "".join(log.read_text().splitlines(keepends=True)[:40])
        out, report = tmp_path / f"n{k}.yaml", tmp_path / f"r{k}.json"
        if rng.random() < 0.7:
            result = run("extract", "-", "--schema", schema, "-o", out, "--report", report, input=mutate(head, rng))
        else:
            (tmp_path / "schema.yaml").write_text(mutate(schema.read_text(), rng))
            (tmp_path / "log.csv").write_text(head)
            result = run("extract", tmp_path / "log.csv", "--schema", tmp_path / "schema.yaml", "-o", out,
                         "--report", report)
        _assert_clean(result, [out, report], f"extract {log.name}")
    from lnhd_cli.errors import InputError
    from lnhd_cli.robot.scenario import load_scenario

    scenarios = sorted((ROOT / "robots/scenarios").glob("*.yaml"))
    walks = 0
    for k in range(40):  # simulate: a mutated scenario, made short
        path = rng.choice(scenarios)
        text = mutate(re.sub(r"(?m)^duration: .*$", "duration: 0.3", path.read_text()), rng)
        try:
            if load_scenario(text, "s", path.parent).duration > 0.5 or walks >= 1:
                continue  # valid and long: a walk would only cost time
            walks += 1
        except InputError:
            pass
        out = tmp_path / f"run{k}"
        monkeypatch.chdir(path.parent)  # a scenario on stdin resolves its robot path from here
        result = run("--quiet", "simulate", "--controller", "demo", "--scenario", "-", "--out", out, input=text)
        _assert_clean(result, [out], f"simulate {text!r}")


# ----------------------------------------------------------------------------- silent choices, now stated
def test_hip_shift_commands_that_are_not_finite_are_held_at_0_and_counted():
    from lnhd_cli.robot.scenario import Scenario
    from lnhd_cli.robot.walker import TRAJECTORY_COLUMNS, Walker

    walker = Walker(Scenario(duration=0.2))
    try:
        walker.reset()
        for command in ((float("nan"), 0.0), (float("inf"), float("-inf")), (0.001, 0.0)):
            walker.step(*command)
        metrics = walker.metrics()
    finally:
        walker.close()
    assert metrics["commands_not_finite"] == 3
    assert walker.record.rows[0][TRAJECTORY_COLUMNS.index("swing_x")] == 0.0  # the NaN held at 0


def test_progress_lines_where_stderr_is_not_a_terminal_and_none_with_quiet(capsys):
    from lnhd_cli import console

    for quiet in (False, True):
        console.set_quiet(quiet)
        try:
            with console.progress("training runs", 2, lines=True) as advance:
                advance()
                advance()
            with console.progress("walking", 2) as advance:  # ticks: no line each
                advance()
        finally:
            console.set_quiet(False)
        lines = [re.sub(r"\(.*\)$", "(TIME)", line) for line in capsys.readouterr().err.splitlines()]
        assert lines == ([] if quiet else ["training runs: 1 of 2 done (TIME)", "training runs: 2 of 2 done (TIME)"])
