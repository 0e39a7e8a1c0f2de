"""A corpus of bad inputs, grouped by class: each exits 2 with its exact one-line message
and leaves every file as it was (nothing created, replaced or removed).

Every case runs in a fresh folder holding copies of the shipped rules under short names,
so messages name files as a user would type them. Commands that walk the biped are only
given inputs that fail before any physics starts.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from conftest import ROOT
from lnhd_cli.fuzzy.numbers import OVERFLOWS

SHORT_SCENARIO = "lnhd: 1\nduration: 0.3\n"
DD_LOG = "# kind: DD\n# reliability: 0.8\nX,DX,swing\n0.01,0.002,0.001\n-0.02,0,-0.003\n0,0,0\n"
PROBE = "X,DX\n0,0\n0.05,-0.01\n"


def _balance_rules(error: str, change: str, shift: str) -> str:
    """A small valid balance rule base (the shipped ones take longer to read, case after case)."""
    return (f"lnhd: 1\nname: {shift}-small\nkind: DR\ninputs:\n"
            f"  {error}: {{range: [-0.06, 0.06], terms: [NM, ZE, PM]}}\n"
            f"  {change}: {{range: [-0.02, 0.02], terms: [NM, ZE, PM]}}\n"
            f"outputs:\n  {shift}: {{range: [-0.01, 0.01], terms: [NM, NS, ZE, PS, PM]}}\nrules:\n"
            f"  - IF {error} is NM THEN {shift} is NM\n  - IF {error} is ZE THEN {shift} is ZE\n"
            f"  - IF {error} is PM THEN {shift} is PM\n")


def _prepare(folder: Path) -> None:
    (folder / "sag.yaml").write_text(_balance_rules("X", "DX", "swing"))
    (folder / "fro.yaml").write_text(_balance_rules("Y", "DY", "sway"))
    for short, shipped in (("ir.yaml", "sagittal_model_ir.yaml"), ("eval.yaml", "evaluation.yaml")):
        (folder / short).write_text((ROOT / "rules" / shipped).read_text())
    (folder / "short.yaml").write_text(SHORT_SCENARIO)
    (folder / "dd.csv").write_text(DD_LOG)
    (folder / "probe.csv").write_text(PROBE)
    (folder / "afile").write_text("a regular file\n")
    (folder / "adir").mkdir()
    (folder / "adir" / "rules").write_text("not a folder\n")  # where train writes its rules/
    (folder / "busy").mkdir()
    (folder / "busy" / "trajectory.csv").mkdir()  # a folder where an output file goes
    (folder / "busy" / "checkpoint.json").mkdir()


def _snapshot(folder: Path) -> dict:
    """Every path under ``folder`` with what would change if it were written, replaced or removed."""
    state = {}
    for path in folder.rglob("*"):
        info = path.lstat()
        state[str(path.relative_to(folder))] = (info.st_mode, info.st_ino, info.st_size, info.st_mtime_ns)
    return state


@pytest.fixture
def run(run_fast):
    return run_fast


@pytest.fixture
def work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _prepare(tmp_path)
    return tmp_path


def _failures(run, work, argv, message, files=None, stdin=None) -> list[str]:
    """Run one bad input; what is wrong with how it was handled (nothing: an empty list)."""
    made = []
    for name, content in (files or {}).items():
        path = work / name
        for parent in reversed(path.relative_to(work).parents[:-1]):
            if not (work / parent).exists():
                (work / parent).mkdir()
                made.append(work / parent)
        path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
        made.append(path)
    before = _snapshot(work)
    result = run(*argv, input=stdin)
    after = _snapshot(work)
    for path in reversed(made):
        path.rmdir() if path.is_dir() else path.unlink()
    wrong = []
    if (result.exit_code, result.stderr) != (2, f"error: {message}\n"):
        wrong.append(f"exit {result.exit_code}, stderr {result.stderr!r}, expected {message!r}")
    if result.stdout:
        wrong.append(f"stdout {result.stdout[:80]!r}")
    if after != before:
        changed = sorted(set(after) ^ set(before) | {k for k in after if before.get(k) != after[k]})
        wrong.append(f"files changed: {changed}")
    return [f"{' '.join(map(str, argv))}: {w}" for w in wrong]


def _expect_exit_2(run, work, argv, message, files=None, stdin=None):
    assert _failures(run, work, argv, message, files, stdin) == []


def _expect_all(run, work, cases):
    """``cases``: (argv, message[, files[, stdin]]); every one must exit 2 with its message."""
    wrong = [w for case in cases for w in _failures(run, work, *case)]
    assert wrong == [], f"{len(wrong)} of {len(cases)} cases:\n" + "\n".join(wrong)


# ============================================================================ 1. output targets
FILE_OUTPUTS = {
    "infer -o": ["infer", "sag.yaml", "probe.csv", "-o"],
    "convert -o": ["convert", "sag.yaml", "--to", "fll", "-o"],
    "extract -o": ["extract", "dd.csv", "--schema", "sag.yaml", "-o"],
    "extract --report": ["extract", "dd.csv", "--schema", "sag.yaml", "-o", "n.yaml", "--report"],
    "invert -o": ["invert", "ir.yaml", "--for", "swing", "-o"],
    "invert --report": ["invert", "ir.yaml", "--for", "swing", "-o", "d.yaml", "--report"],
    "fuse -o": ["fuse", "sag.yaml", "sag.yaml", "-o"],
    "fuse --report": ["fuse", "sag.yaml", "sag.yaml", "-o", "u.yaml", "--report"],
    "simulate --record-dd": ["simulate", "--controller", "none", "--scenario", "short.yaml",
                             "--out", "run", "--record-dd"],
    "simulate --record-id": ["simulate", "--controller", "none", "--scenario", "short.yaml",
                             "--out", "run", "--record-id"],
    "train --record-dd": ["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--learn", "all",
                          "--trials", "1", "--out", "run", "--record-dd"],
}
BAD_FILE_TARGETS = [
    (".", "{opt} .: names a folder, not a file"),
    ("adir", "{opt} adir: is a folder, not a file"),
    ("adir/", "{opt} adir/: names a folder, not a file"),
    ("new/", "{opt} new/: names a folder, not a file"),
    ("adir/..", "{opt} adir/..: names a folder, not a file"),
    ("", "{opt}: the file name is empty"),
    ("afile/x.csv", "{opt} afile/x.csv: afile is not a folder"),
    ("afile/deeper/x.csv", "{opt} afile/deeper/x.csv: afile is not a folder"),
    ("loop", "{opt} loop: cannot use it (Too many levels of symbolic links)"),
    ("todir", "{opt} todir: is a folder, not a file"),
    # the kernel's filesystems and descriptors that are not open: bad paths, refused before work
    ("/proc/x.csv", "{opt} /proc/x.csv: /proc is the kernel's proc filesystem, not a place for files"),
    ("/proc/self/comm", "{opt} /proc/self/comm: /proc is the kernel's proc filesystem, not a place for files"),
    ("/sys/x.csv", "{opt} /sys/x.csv: /sys is the kernel's sysfs filesystem, not a place for files"),
    ("/dev/fd/987", "{opt} /dev/fd/987: descriptor 987 is not open"),
    # names that would break the one-line error are quoted, their line breaks escaped
    ("new\nline/", "{opt} 'new\\nline/': names a folder, not a file"),
    ("afile/a b.csv", "{opt} 'afile/a b.csv': afile is not a folder"),
]


@pytest.mark.parametrize("command", FILE_OUTPUTS)
def test_an_output_that_cannot_be_a_file_is_refused_before_any_work(run, work, command):
    os.symlink("loop", work / "loop")
    os.symlink("adir", work / "todir")
    option = command.split()[1]
    _expect_all(run, work, [(FILE_OUTPUTS[command] + [target], message.format(opt=option))
                            for target, message in BAD_FILE_TARGETS])


FOLDER_OUTPUTS = {
    "simulate": ["simulate", "--controller", "none", "--scenario", "short.yaml", "--out"],
    "train": ["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--trials", "1", "--out"],
    "pipeline": ["pipeline", "--quick", "--out"],
}
BAD_FOLDERS = [
    ("-", "--out needs a folder, not '-'"),
    ("", "--out: the folder name is empty"),
    ("afile", "--out afile: exists and is not a folder"),
    ("afile/run", "--out afile/run: afile is not a folder"),
    ("afile/a/b", "--out afile/a/b: afile is not a folder"),
    ("/proc/run", "--out /proc/run: /proc is the kernel's proc filesystem, not a place for files"),
    ("/sys/kernel/run", "--out /sys/kernel/run: /sys is the kernel's sysfs filesystem, not a place for files"),
    ("afile/x\ny", "--out 'afile/x\\ny': afile is not a folder"),
]


@pytest.mark.parametrize("command", FOLDER_OUTPUTS)
def test_an_out_folder_that_cannot_be_one_is_refused(run, work, command):
    _expect_all(run, work, [(FOLDER_OUTPUTS[command] + [target], message) for target, message in BAD_FOLDERS])


CLASHING_OUTPUTS = [
    (["simulate", "--controller", "none", "--scenario", "short.yaml", "--out", "busy"],
     "--out busy/trajectory.csv: is a folder, not a file"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--out", "busy"],
     "--out busy/checkpoint.json: is a folder, not a file"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--out", "adir"],
     "--out adir/rules: exists and is not a folder"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--out", "run"],  # no checkpoint left
     "--out run/rules/fro.yaml: is a folder, not a file", {"run/rules/fro.yaml/x": ""}),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--report", "-"],
     "--report -: standard output already carries -o"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--report", "/dev/stdout"],
     "--report /dev/stdout: standard output already carries -o"),
    (["invert", "ir.yaml", "--for", "swing", "--report", "-"],
     "--report -: standard output already carries -o"),
    (["fuse", "sag.yaml", "sag.yaml", "--report", "-"], "--report -: standard output already carries -o"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "-o", "x.yaml", "--report", "x.yaml"],
     "--report x.yaml: the same file as -o"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "-o", "x.yaml", "--report", "./adir/../x.yaml"],
     "--report ./adir/../x.yaml: the same file as -o"),
    (["fuse", "sag.yaml", "sag.yaml", "-o", "lnk", "--report", "afile"],
     "--report afile: the same file as -o"),
    (["simulate", "--controller", "none", "--scenario", "short.yaml", "--out", "run",
      "--record-dd", "-", "--record-id", "-"], "--record-id -: standard output already carries --record-dd"),
    (["simulate", "--controller", "none", "--scenario", "short.yaml", "--out", "run",
      "--record-dd", "l.csv", "--record-id", "l.csv"], "--record-id l.csv: the same file as --record-dd"),
    (["simulate", "--controller", "none", "--scenario", "short.yaml", "--out", "run",
      "--record-dd", "run/metrics.json"], "--record-dd run/metrics.json: the same file as --out"),
]


def test_two_outputs_on_one_place_are_refused(run, work):
    os.symlink("afile", work / "lnk")
    _expect_all(run, work, CLASHING_OUTPUTS)


ODD_NAMES = [  # one rule for every name in a message: plain names as typed, others quoted
    (["check", "a\nb.yaml"], "'a\\nb.yaml': no such file: 'a\\nb.yaml'", {}),
    (["check", "my rules.yaml"], "'my rules.yaml':1:1: the file is empty", {"my rules.yaml": ""}),
    (["check", "tab\tname.yaml"], "'tab\\tname.yaml':2:1: duplicate key 'lnhd'", {"tab\tname.yaml": "lnhd: 1\nlnhd: 1\n"}),
    (["extract", "x\ny.csv", "--schema", "sag.yaml"], "'x\\ny.csv':1: no header line with column names",
     {"x\ny.csv": ""}),
    (["check", "adir"], "adir: is a directory, not a file: adir", {}),
]


def test_file_names_that_would_break_the_line_are_quoted(run, work):
    _expect_all(run, work, ODD_NAMES)


# ============================================================================ 2. YAML that is not plain data
YAML_READERS = {
    "check": ["check", "bad.yaml"],
    "convert": ["convert", "bad.yaml", "--to", "fll"],
    "infer": ["infer", "bad.yaml", "probe.csv"],
    "extract --schema": ["extract", "dd.csv", "--schema", "bad.yaml"],
    "invert": ["invert", "bad.yaml", "--for", "swing"],
    "fuse 1st": ["fuse", "bad.yaml", "sag.yaml"],
    "fuse 2nd": ["fuse", "sag.yaml", "bad.yaml"],
    "simulate --rules": ["simulate", "--rules", "bad.yaml", "--rules", "fro.yaml",
                         "--scenario", "short.yaml", "--out", "run"],
    "simulate --scenario": ["simulate", "--controller", "none", "--scenario", "bad.yaml", "--out", "run"],
    "train --rules": ["train", "--rules", "sag.yaml", "--rules", "bad.yaml", "--out", "run"],
    "train --evaluation": ["train", "--rules", "sag.yaml", "--rules", "fro.yaml",
                           "--evaluation", "bad.yaml", "--out", "run"],
    "train --scenario": ["train", "--rules", "sag.yaml", "--rules", "fro.yaml",
                         "--scenario", "bad.yaml", "--out", "run"],
    "train --eval-scenario": ["train", "--rules", "sag.yaml", "--rules", "fro.yaml",
                              "--eval-scenario", "bad.yaml", "--out", "run"],
}
NESTED = "x: " + "[" * 70 + "]" * 70 + "\n"
BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"a{i}: &a{i} [{', '.join([f'*a{i - 1}' if i > 1 else '*a'] * 9)}]\n" for i in range(1, 12))
NOT_PLAIN_YAML = [
    ("anchor", "lnhd: 1\nname: &n x\n", "2:7: YAML anchors (&n) are not allowed"),
    ("alias", "lnhd: 1\nname: *n\n", "2:7: YAML aliases (*n) are not allowed: write the value out"),
    ("alias bomb", BOMB, "1:4: YAML anchors (&a) are not allowed"),
    ("custom tag", "lnhd: 1\nname: !foo x\n", "2:7: YAML tag '!foo' is not allowed: plain data only"),
    ("python tag", "lnhd: 1\nname: !!python/object/apply:os.system [ls]\n",
     "2:7: YAML tag '!!python/object/apply:os.system' is not allowed: plain data only"),
    ("binary tag", "lnhd: 1\nname: !!binary aGk=\n", "2:7: YAML tag '!!binary' is not allowed: plain data only"),
    ("set tag", "lnhd: 1\nname: !!set {a: null}\n", "2:7: YAML tag '!!set' is not allowed: plain data only"),
    ("deep nesting", NESTED, "1:67: nesting deeper than 64 levels"),
    ("NUL byte", "lnhd: 1\nna\x00me: x\n", "2:3: control character 0x00 is not allowed in text"),
    ("escape character", "lnhd: 1\nname: \x1b[31mx\n", "2:7: control character 0x1b is not allowed in text"),
    ("not UTF-8", b"lnhd: 1\nname: caf\xe9\n", "2:10: not UTF-8 text: byte 0xe9 cannot be decoded"),
    ("merge key", "lnhd: 1\n<<: {name: x}\n", "2:1: YAML merge keys (<<) are not allowed"),
    ("infinite", "lnhd: 1\nname: x\nlimit: .inf\n", "3:8: '.inf' is not a finite number"),
    ("nan", "lnhd: 1\nlimit: .NaN\n", "2:8: '.NaN' is not a finite number"),
    ("overflow", "lnhd: 1\nlimit: 1e400\n", "2:8: '1e400' is not a finite number"),
    ("huge integer", "lnhd: 1\nlimit: 1" + "0" * 25 + "\n", f"2:8: '1{'0' * 25}' is too large a number"),
    ("two documents", "lnhd: 1\n---\nlnhd: 1\n", "2:1: YAML syntax error: a second document (---): a file holds one"),
    ("syntax", "lnhd: 1\nname: [x\n", "3:1: YAML syntax error: did not find expected ',' or ']'"),
    ("empty", "", "1:1: the file is empty"),
    ("comments only", "# nothing here\n", "1:1: the file is empty"),
    ("duplicate key", "lnhd: 1\nlnhd: 1\n", "2:1: duplicate key 'lnhd'"),
    ("mapping key", "lnhd: 1\n[a, b]: 1\n", "2:1: a mapping key must be a plain value"),
]


@pytest.mark.parametrize("reader", YAML_READERS)
def test_every_yaml_reader_refuses_what_is_not_plain_data(run, work, reader):
    scenario = "scenario" in reader  # an empty scenario is valid: all defaults
    _expect_all(run, work, [(YAML_READERS[reader], f"bad.yaml:{where}", {"bad.yaml": text})
                            for name, text, where in NOT_PLAIN_YAML
                            if not (scenario and name in ("empty", "comments only"))])


def test_yaml_on_stdin_is_located_too(run, work):
    _expect_exit_2(run, work, ["check", "-"], "<stdin>:1:4: YAML anchors (&a) are not allowed", stdin=BOMB)
    _expect_exit_2(run, work, ["check", "-"], "<stdin>:1:4: not UTF-8 text: byte 0xff cannot be decoded",
                   stdin=b"x: \xff\n")


def test_a_yaml_file_over_the_size_limit_is_refused_unread(run, work):
    from lnhd_cli.yamlio import MAX_BYTES

    big = "lnhd: 1\n" + "# padding\n" * (MAX_BYTES // 10 + 1)
    _expect_exit_2(run, work, ["check", "bad.yaml"], "bad.yaml: larger than 8 MB: not a file lnhd reads",
                   files={"bad.yaml": big})


ENDLESS = "/dev/zero"  # an endless source: read up to the limit and one byte more, no further


@pytest.mark.skipif(not os.path.exists(ENDLESS), reason="needs /dev/zero")
def test_an_endless_input_is_refused_at_the_size_limit(run, work):
    _expect_all(run, work, [
        (["check", ENDLESS], f"{ENDLESS}: larger than 8 MB: not a file lnhd reads"),
        (["convert", ENDLESS, "--to", "fis"], f"{ENDLESS}: larger than 8 MB: not a file lnhd reads"),
        (["simulate", "--controller", "none", "--scenario", ENDLESS, "--out", "run"],
         f"{ENDLESS}: larger than 8 MB: not a file lnhd reads"),
        (["infer", ENDLESS, "probe.csv"], f"{ENDLESS}: larger than 8 MB: not a file lnhd reads"),
    ])


def test_every_reader_stops_one_byte_past_its_limit():
    from lnhd_cli.artifacts import read_text
    from lnhd_cli.errors import InputError

    with pytest.raises(InputError) as info:
        read_text(ENDLESS, limit=1000)
    assert info.value.located() == f"{ENDLESS}: larger than 1000 bytes: not a file lnhd reads"
    assert "\nX,DX\n" in read_text(str(ROOT / "data/sagittal_probe.csv"), limit=10_000)[0]


YAML_1_2 = [  # YAML 1.2's core schema, not PyYAML's 1.1: these are text, so not numbers
    ("underscore", "1_01", "expected a whole number, got '1_01'"),
    ("base 60", "1:41", "expected a whole number, got '1:41'"),
    ("binary", "0b1100101", "expected a whole number, got '0b1100101'"),
    ("hex float", "0x1p3", "expected a whole number, got '0x1p3'"),
    ("full-width", "\uff11\uff10\uff11", "expected a whole number, got '\uff11\uff10\uff11'"),
    ("float tag", "!!float 1_01", "'1_01' is not a number"),
    ("int tag", "!!int 0b1", "'0b1' is not a whole number"),
]


def test_yaml_scalars_follow_yaml_1_2_core_schema(run, work):
    head = "lnhd: 1\nname: t\nkind: DR\ninputs:\n  X: {range: [-1, 1], terms: [N, Z, P]}\n" \
           "outputs:\n  u: {range: [-1, 1], terms: [N, Z, P]}\ninference:\n  resolution: "
    _expect_all(run, work, [(["check", "bad.yaml"], f"bad.yaml:9:{3 if 'tag' not in name else 15}: "
                             + (f"inference.resolution: {message}" if "tag" not in name else message),
                             {"bad.yaml": head + value + "\n"}) for name, value, message in YAML_1_2])
    for written, read in (("0101", 101), ("0o145", 101), ("0x65", 101), ("+101", 101)):
        (work / "ok.yaml").write_text(head + written + "\n")
        result = run("convert", "ok.yaml")
        assert result.exit_code == 0 and f"  resolution: {read}\n" in result.stdout, written


COLLIDING_KEYS = [
    ("int and text", "  1: {range: [-1, 1], terms: [N, P]}\n  '1': {range: [0, 1], terms: [N, P]}\n",
     "6:3: duplicate key '1' (line 5 has it as 1)"),
    ("float and int", "  1.0: {range: [-1, 1], terms: [N, P]}\n  1: {range: [0, 1], terms: [N, P]}\n",
     "6:3: duplicate key 1 (line 5 has it as 1.0)"),
    ("octal-looking", "  0101: {range: [-1, 1], terms: [N, P]}\n  101: {range: [0, 1], terms: [N, P]}\n",
     "6:3: duplicate key 101 (line 5 has it as 0101)"),
    ("bool and text", "  true: {range: [-1, 1], terms: [N, P]}\n  \"true\": {range: [0, 1], terms: [N, P]}\n",
     "6:3: duplicate key 'true' (line 5 has it as true)"),
    ("null and tilde", "  null: {range: [-1, 1], terms: [N, P]}\n  ~: {range: [0, 1], terms: [N, P]}\n",
     "6:3: duplicate key ~ (line 5 has it as null)"),
]


def test_keys_that_are_one_once_read_as_text_are_duplicates(run, work):
    head = "lnhd: 1\nname: t\nkind: DR\ninputs:\n"
    tail = "outputs:\n  u: {range: [-1, 1], terms: [N, P]}\n"
    _expect_all(run, work, [(["check", "bad.yaml"], f"bad.yaml:{where}", {"bad.yaml": head + keys + tail})
                            for _, keys, where in COLLIDING_KEYS])


def test_the_yaml_size_limit_counts_bytes_not_characters(run, work):
    from lnhd_cli.yamlio import MAX_BYTES

    wide = "lnhd: 1\n" + ("# " + "\u00e9" * 40 + "\n") * (MAX_BYTES // 82 + 1)  # 82 bytes, 42 characters
    assert len(wide) < MAX_BYTES < len(wide.encode("utf-8"))
    _expect_exit_2(run, work, ["check", "bad.yaml"], "bad.yaml: larger than 8 MB: not a file lnhd reads",
                   files={"bad.yaml": wide})


# ============================================================================ 3. numbers
RULE_HEAD = ("lnhd: 1\nname: t\nkind: DR\ninputs:\n  X: {range: [-1, 1], terms: [N, Z, P]}\n"
             "outputs:\n  u: {range: [-1, 1], terms: [N, Z, P]}\n")
RULE_NUMBERS = [
    ("version true", "lnhd: true\nname: t\n", "1:1: lnhd: the format version is the number 1, not true"),
    ("version text", "lnhd: '1'\nname: t\n", "1:1: lnhd: Input should be 1"),
    ("version 2", "lnhd: 2\nname: t\n", "1:1: lnhd: Input should be 1"),
    ("range infinite", RULE_HEAD.replace("[-1, 1], terms: [N", "[-1, .inf], terms: [N", 1),
     "5:19: '.inf' is not a finite number"),
    ("range quoted", RULE_HEAD.replace("[-1, 1], terms: [N", "['-1', 1], terms: [N", 1),
     "5:15: inputs.X.range.0: expected a number, got '-1'"),
    ("range true", RULE_HEAD.replace("[-1, 1], terms: [N", "[true, 1], terms: [N", 1),
     "5:15: inputs.X.range.0: expected a number, got true"),
    ("range short", RULE_HEAD.replace("[-1, 1], terms: [N", "[1], terms: [N", 1),
     "5:7: inputs.X.range: too few items: needs at least 2"),
    ("WITH nan", RULE_HEAD + "rules:\n  - IF X is N THEN u is P WITH nan\n",
     "9:5: degree of belief 'nan' is not a finite number"),
    ("WITH inf", RULE_HEAD + "rules:\n  - IF X is N THEN u is P WITH inf\n",
     "9:5: degree of belief 'inf' is not a finite number"),
    ("WITH 1e400", RULE_HEAD + "rules:\n  - IF X is N THEN u is P WITH 1e400\n",
     "9:5: degree of belief '1e400' is not a finite number"),
    ("WITH word", RULE_HEAD + "rules:\n  - IF X is N THEN u is P WITH high\n",
     "9:5: degree of belief 'high' is not a number"),
    ("dob true", RULE_HEAD + "rules:\n  - {if: {X: N}, then: P, dob: true}\n",
     "9:27: rules.0.dob: expected a number, got true"),
    ("dob quoted", RULE_HEAD + "rules:\n  - {if: {X: N}, then: P, dob: '0.5'}\n",
     "9:27: rules.0.dob: expected a number, got '0.5'"),
    ("dob nan", RULE_HEAD + "rules:\n  - {if: {X: N}, then: P, dob: .nan}\n", "9:32: '.nan' is not a finite number"),
    ("dob 1e-3 is a number", RULE_HEAD + "rules:\n  - {if: {X: N}, then: P, dob: 2e-0}\n",
     "9:5: degree of belief 2 is outside [0, 1]"),
    ("term infinite", RULE_HEAD.replace("terms: [N, Z, P]}\nout", "terms: {N: 'tri(-1, 0, 1e400)'}}\nout", 1),
     "5:31: term N of X: tri: parameters must be finite numbers"),
    # finite numbers whose difference is not: the width a membership is computed from
    ("term width overflows", RULE_HEAD.replace("terms: [N, Z, P]}\nout", "terms: {N: 'tri(-1e308, 0, 1e308)'}}\nout", 1),
     f"5:31: term N of X: tri(-1e+308, 0, 1e+308): its width c - a {OVERFLOWS}"),
    ("term width overflows inside", RULE_HEAD.replace("terms: [N, Z, P]}\nout", "terms: {N: 'trap(-1e308, 1e308, 1e308, 1e308)'}}\nout", 1),
     f"5:31: term N of X: trap(-1e+308, 1e+308, 1e+308, 1e+308): its width b - a {OVERFLOWS}"),
    ("range width overflows", RULE_HEAD.replace("[-1, 1], terms: [N", "[-1e308, 1e308], terms: [N", 1),
     f"5:7: range of X is [-1e+308, 1e+308]: its width max - min {OVERFLOWS}"),
    ("resolution float", RULE_HEAD + "inference: {resolution: 50.5}\n",
     "8:13: inference.resolution: expected a whole number, got 50.5"),
    ("resolution true", RULE_HEAD + "inference: {resolution: true}\n",
     "8:13: inference.resolution: expected a whole number, got true"),
    ("table dob nan", RULE_HEAD.replace("[-1, 1], terms: [N", "[-1, 1], terms: [N", 1)
     + "  Y: {range: [0, 1], terms: [L]}\n".replace("  Y", "  Y") * 0
     + "table: {rows: X, cols: X, cells: [[N]], dob_table: [[.nan]]}\n", "8:54: '.nan' is not a finite number"),
]


def test_numbers_in_rule_files_must_be_finite_numbers(run, work):
    _expect_all(run, work, [(argv, f"bad.yaml:{where}", {"bad.yaml": text}) for _, text, where in RULE_NUMBERS
                            for argv in (["check", "bad.yaml"], ["fuse", "sag.yaml", "bad.yaml", "-o", "u.yaml"])])


SCENARIO_NUMBERS = [
    ("version true", "lnhd: true\n", "1:1: lnhd: expected a whole number, got true"),
    ("version 2", "lnhd: 2\n", "1:1: lnhd: only format version 1 is known"),
    ("duration zero", "duration: 0\n", "1:1: duration: Input should be greater than 0"),
    ("duration text", "duration: '7'\n", "1:1: duration: expected a number, got '7'"),
    ("duration overflow", "duration: 1e400\n", "1:11: '1e400' is not a finite number"),
    ("seed negative", "seed: -1\n", "1:1: seed: Input should be greater than or equal to 0"),
    ("seed float", "seed: 1.5\n", "1:1: seed: expected a whole number, got 1.5"),
    ("steps true", "gait: {steps: true}\n", "1:8: gait.steps: expected a whole number, got true"),
    ("steps negative", "gait: {steps: -2}\n", "1:8: gait.steps: Input should be greater than or equal to 0"),
    ("control rate float", "control_rate: 60.5\n", "1:1: control_rate: expected a whole number, got 60.5"),
    ("push force infinite", "pushes: [{at: 1, duration: 0.1, force: [.inf, 0, 0]}]\n",
     "1:41: '.inf' is not a finite number"),
    ("push force short", "pushes: [{at: 1, duration: 0.1, force: [1, 0]}]\n",
     "1:33: pushes.0.force: too few items: needs at least 3"),
    ("push at negative", "pushes: [{at: -1, duration: 0.1, force: [1, 0, 0]}]\n",
     "1:11: pushes.0.at: Input should be greater than or equal to 0"),
    ("payload offset nan", "payload: {mass: 0.1, offset: [.nan, 0, 0]}\n", "1:31: '.nan' is not a finite number"),
    ("payload mass text", "payload: {mass: heavy}\n", "1:11: payload.mass: expected a number, got 'heavy'"),
    ("friction zero", "physics: {friction: 0}\n", "1:11: physics.friction: Input should be greater than 0"),
    ("noise negative", "sensor_noise: {zmp_std: -0.1}\n",
     "1:16: sensor_noise.zmp_std: Input should be greater than or equal to 0"),
    ("not a mapping", "- 1\n", "1:1: a scenario is a mapping (lnhd: 1, gait: ...)"),
    ("unknown field", "colour: red\n", "1:1: colour: unknown field"),
    ("double support", "gait: {step_time: 0.5, double_support: 0.6}\n",
     "1:1: gait: double_support must be shorter than step_time"),
    # physical bounds: beyond them the simulation's figures overflow to NaN
    ("payload offset huge", "payload: {mass: 0.1, offset: [1e300, 0, 0]}\n",
     "1:31: payload.offset.0: Input should be less than or equal to 1"),
    ("push force huge", "pushes: [{at: 1, duration: 0.1, force: [0, -1e300, 0]}]\n",
     "1:44: pushes.0.force.1: Input should be greater than or equal to -1000"),
    ("push at huge", "pushes: [{at: 1e300, duration: 0.1, force: [1, 0, 0]}]\n",
     "1:11: pushes.0.at: Input should be less than or equal to 600"),
    # a control tick is a whole number of physics steps, or the rate is not what is asked for
    ("control rate 100 Hz", "control_rate: 100\n", "1:1: control_rate: 100 Hz is not a whole number of "
     "physics steps (240 Hz): use one of 10, 12, 15, 16, 20, 24, 30, 40, 48, 60, 80, 120, 240"),
    ("control rate above physics", "physics: {timestep: 0.004}\ncontrol_rate: 1000\n",
     "2:1: control_rate: 1000 Hz is not a whole number of physics steps (250 Hz): use one of 10, 25, 50, 125, 250"),
    ("control rate default", "physics: {timestep: 0.003}\n", "1:1: control_rate: 60 Hz is not a whole number of "
     "physics steps (333.333333 Hz): no rate from 10 to 1000 Hz does: make physics.timestep 1/N s"),
]


def test_numbers_in_scenarios_must_be_finite_and_in_range(run, work):
    _expect_all(run, work, [(["simulate", "--controller", "none", "--scenario", "bad.yaml", "--out", "run"],
                             f"bad.yaml:{where}", {"bad.yaml": text}) for _, text, where in SCENARIO_NUMBERS])


ROBOT_FILES = [  # errors in the URDF `robot:` names point at that line; a robot file's at its own
    ("not XML", "junk.urdf", "bad.yaml:2:1: robot: cannot read {work}/junk.urdf: syntax error: line 1, "
     "column 0"),
    ("a folder", "adir", "bad.yaml:2:1: robot: cannot read {work}/adir: [Errno 21] Is a directory: "
     "'{work}/adir'"),
    ("missing", "nothing.urdf", "bad.yaml:2:1: robot: no such file: {work}/nothing.urdf"),
    ("no shapes", "bare.urdf", "bad.yaml:2:1: robot {work}/bare.urdf: no link has a collision shape: "
     "nothing would touch the ground"),
    ("not a robot file", "sag.yaml", "{work}/sag.yaml:1:1: urdf: required field is missing"),
]


def test_errors_in_the_robot_file_name_the_scenario_line(run, work):
    (work / "bare.urdf").write_text('<robot name="bare"><link name="trunk"/></robot>\n')
    (work / "junk.urdf").write_text("not xml\n")
    _expect_all(run, work, [(["simulate", "--controller", "none", "--scenario", "bad.yaml", "--out", "run"],
                             where.format(work=work), {"bad.yaml": f"lnhd: 1\nrobot: {robot}\n"})
                            for _, robot, where in ROBOT_FILES])


BAD_CELLS = ["inf", "-inf", "+Infinity", "1e400", "-1e999"]


def test_a_non_finite_cell_is_an_error_in_every_log(run, work):
    # an all-numeric log (read by numpy) and a mixed one (row by row) say the same
    _expect_all(run, work, [(["extract", "bad.csv", "--schema", "sag.yaml", "-o", "n.yaml"],
                             f"bad.csv:3:1: column X: '{cell}' is not a finite number",
                             {"bad.csv": f"X,DX,swing\n0,0,0\n{cell},0,{other}\n"})
                            for cell in BAD_CELLS for other in ("0.001", "PS")])


def test_infer_reads_only_finite_numbers_in_its_input_columns(run, work):
    cells = [(c, "is not a finite number") for c in BAD_CELLS] + [
        (c, "is not a number") for c in ("1_000", "0x10", "fast", "--1")]
    _expect_all(run, work, [(["infer", "sag.yaml", "bad.csv", "-o", "o.csv"],
                             f"bad.csv:3:2: column DX: '{cell}' {reason}", {"bad.csv": f"X,DX\n0,0\n0,{cell}\n"})
                            for cell, reason in cells])


BAD_OPTION_NUMBERS = [
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--alpha", "nan"], "--alpha nan: must be a finite number"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--alpha", "inf"], "--alpha inf: must be a finite number"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--alpha", "1.5"], "--alpha 1.5: must be in [0, 1]"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--alpha", "-0.1"], "--alpha -0.1: must be in [0, 1]"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--weights", "nan,1"],
     "--weights nan,1: an empty or nan item; give a number for each"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--weights", "1,"],
     "--weights 1,: an empty or nan item; give a number for each"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--weights", "inf,1"],
     "--weights inf,1: 'inf' is not a finite number"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--weights", "1e400,1"],
     "--weights 1e400,1: '1e400' is not a finite number"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "owa", "--weights", "a,b"], "--weights a,b: 'a' is not a number"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "owa", "--weights", "-1,2"], "--weights -1: must be in [0, inf]"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "owa", "--weights", "0,0"],
     "--weights 0,0: the weights need a positive sum"),
    (["fuse", "sag.yaml", "sag.yaml", "--reliability", "nan", "--reliability", "1"],
     "--reliability nan: must be a finite number"),
    (["fuse", "sag.yaml", "sag.yaml", "--reliability", "1.2", "--reliability", "1"],
     "--reliability 1.2: must be in [0, 1]"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "median", "--median-a", "nan"],
     "--median-a nan: must be a finite number"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "median", "--median-a", "2"], "--median-a 2: must be in [0, 1]"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--method", "heuristic", "--threshold", "nan"],
     "--threshold nan: must be a finite number"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--method", "heuristic", "--threshold", "0"],
     "--threshold 0: must be in (0, 1]"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--method", "heuristic", "--threshold", "1.01"],
     "--threshold 1.01: must be in (0, 1]"),
    (["simulate", "--controller", "none", "--seed", "-1", "--out", "run"], "--seed -1: must be at least 0"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--seed", "-5", "--out", "run"],
     "--seed must be 0 or more"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--trials", "0", "--out", "run"],
     "--trials must be at least 1"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--target-zmp-rms", "nan", "--out", "run"],
     "--target-zmp-rms nan: must be a finite number"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--target-zmp-rms", "-inf", "--out", "run"],
     "--target-zmp-rms -inf: must be a finite number"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--target-zmp-rms", "0", "--out", "run"],
     "--target-zmp-rms 0: must be in (0, inf]"),
    (["pipeline", "--workers", "0", "--out", "run"], "--workers must be at least 1"),
    (["pipeline", "--seeds", "0", "--out", "run"],
     "--seeds, --trials and --task-walks must be at least 1"),
    (["pipeline", "--task-walks", "0", "--out", "run"],
     "--seeds, --trials and --task-walks must be at least 1"),
]


def test_numbers_in_options_must_be_finite_and_in_range(run, work):
    _expect_all(run, work, BAD_OPTION_NUMBERS)


# digits docs/formats.md does not allow, which Python's float() and int() take
FOREIGN_NUMBERS = ["0.2_5", "1_0", "\uff10.\uff15", "\u0660.\u0665", "\u0966.\u096b", "1e\uff13"]


def test_numbers_with_separators_or_other_scripts_digits_are_refused_everywhere(run, work):
    cases = []
    for text in FOREIGN_NUMBERS:
        cases += [
            (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--alpha", text],
             f"Invalid value for '--alpha': '{text}' is not a number"),
            (["fuse", "sag.yaml", "sag.yaml", "--reliability", "1", "--reliability", text],
             f"Invalid value for '--reliability': '{text}' is not a number"),
            (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--trials", text, "--out", "run"],
             f"Invalid value for '--trials': '{text}' is not a whole number"),
            (["simulate", "--controller", "none", "--seed", text, "--out", "run"],
             f"Invalid value for '--seed': '{text}' is not a whole number"),
            (["extract", "dd.csv", "--schema", "sag.yaml", "--method", "heuristic", "--threshold", text],
             f"Invalid value for '--threshold': '{text}' is not a number"),
            (["fuse", "sag.yaml", "sag.yaml", "--op", "owa", "--weights", f"1,{text}"],
             f"--weights 1,{text}: '{text}' is not a number"),
            (["pipeline", "--workers", text, "--out", "run"],
             f"Invalid value for '--workers': '{text}' is not a whole number"),
            (["simulate", "--controller", "none", "--scenario", "bad.yaml", "--out", "run"],
             f"bad.yaml:1:1: duration: expected a number, got '{text}'", {"bad.yaml": f"duration: {text}\n"}),
            # a log of numbers (numpy's reader declines it) and a mixed one (row by row)
            (["extract", "bad.csv", "--schema", "sag.yaml", "-o", "n.yaml"],
             f"bad.csv:3:1: column X: '{text}' is not a number", {"bad.csv": f"X,DX,swing\n0,0,0\n{text},0,0\n"}),
            (["extract", "bad.csv", "--schema", "sag.yaml", "-o", "n.yaml"],
             f"bad.csv:3:1: column X: '{text}' is not a number", {"bad.csv": f"X,DX,swing\n0,0,PS\n{text},0,PS\n"}),
            (["extract", "bad.csv", "--schema", "sag.yaml", "-o", "n.yaml"],
             f"bad.csv:2:1: column X: interval: '{text}' is not a number",
             {"bad.csv": f'X,DX,swing\n"[0, {text}]",0,PS\n'}),
            (["infer", "sag.yaml", "bad.csv", "-o", "o.csv"], f"bad.csv:3:2: column DX: '{text}' is not a number",
             {"bad.csv": f"X,DX\n0,0\n0,{text}\n"}),
            (["extract", "bad.csv", "--schema", "sag.yaml", "-o", "n.yaml"],
             f"bad.csv:1:1: metadata reliability: '{text}' is not a number in [0, 1]",
             {"bad.csv": f"# reliability: {text}\nX,DX,swing\n0,0,0\n"}),
            (["check", "bad.yaml"], f"bad.yaml:9:5: degree of belief '{text}' is not a number",
             {"bad.yaml": RULE_HEAD + f"rules:\n  - IF X is N THEN u is P WITH {text}\n"}),
            (["check", "bad.yaml"], f"bad.yaml:5:31: term N of X: tri: '{text}' is not a number",
             {"bad.yaml": RULE_HEAD.replace("terms: [N, Z, P]}\nout", f"terms: {{N: 'tri(-1, {text}, 1)'}}}}\nout", 1)}),
        ]
    _expect_all(run, work, cases)


def test_a_seed_with_a_leading_zero_is_decimal_in_the_manifest(run, work):
    result = run("-q", "simulate", "--controller", "none", "--scenario", "short.yaml", "--seed", "010",
                 "--out", "a")
    assert result.exit_code == 0 and json.loads((work / "a/manifest.json").read_text())["seed"] == 10
    (work / "s.yaml").write_text(SHORT_SCENARIO + "seed: 010\n")  # YAML 1.1 would read 8
    result = run("-q", "simulate", "--controller", "none", "--scenario", "s.yaml", "--out", "b")
    assert result.exit_code == 0 and json.loads((work / "b/manifest.json").read_text())["seed"] == 10


# ============================================================================ 4. CSV
BAD_LOGS = [
    ("header only", "X,DX,swing\n", "bad.csv: no data rows after the header: nothing to extract rules from"),
    ("header and blank lines", "X,DX,swing\n\n\n", "bad.csv: no data rows after the header: nothing to extract rules from"),
    ("all missing", "X,DX,swing\n,0,0\nnan,0,0\n0,NaN,PS\n",
     "bad.csv: every one of the 3 rows has a missing cell (empty or nan): nothing to extract rules from"),
    ("all missing numeric", "X,DX,swing\n,0,0\n0,,0\n",
     "bad.csv: every one of the 2 rows has a missing cell (empty or nan): nothing to extract rules from"),
    ("bom header only", "\ufeff# kind: DD\nX,DX,swing\n",
     "bad.csv: no data rows after the header: nothing to extract rules from"),
    ("reliability too big", "# reliability: 1.5\nX,DX,swing\n0,0,0\n",
     "bad.csv:1:1: metadata reliability: '1.5' is not a number in [0, 1]"),
    ("reliability negative", "# kind: DD\n# reliability: -0.1\nX,DX,swing\n0,0,0\n",
     "bad.csv:2:1: metadata reliability: '-0.1' is not a number in [0, 1]"),
    ("reliability nan", "# reliability: nan\nX,DX,swing\n0,0,0\n",
     "bad.csv:1:1: metadata reliability: 'nan' is not a number in [0, 1]"),
    ("reliability empty", "# reliability:\nX,DX,swing\n0,0,0\n",
     "bad.csv:1:1: metadata reliability: '' is not a number in [0, 1]"),
    ("kind empty", "# source: me\n# kind:\nX,DX,swing\n0,0,0\n", "bad.csv:2:1: metadata kind: empty: use DD or ID"),
    ("kind unknown", "# kind: XY\nX,DX,swing\n0,0,0\n", "bad.csv:1:1: metadata kind: 'XY' is not DD or ID"),
    ("kind twice", "# kind: DD\n# kind: DD\nX,DX,swing\n0,0,0\n",
     "bad.csv:2:1: metadata kind is given twice (first on line 1)"),
    ("reliability twice", "# reliability: 1\n# Reliability: 0.5\nX,DX,swing\n0,0,0\n",
     "bad.csv:2:1: metadata reliability is given twice (first on line 1)"),
    ("bom and kind", "\ufeff# kind: ID\nX,DX,swing\n0,0,0\n",
     "bad.csv has kind ID, but sag.yaml is a DR rule base: DD logs go with DR rules (an ID log reads "
     "as DD against an inverted rule base with --kind DD)"),
    ("unclosed quote", 'X,DX,swing\n0,0,0\n0,0,"0\n', "bad.csv:3: bad CSV: a quoted cell is not closed"),
    ("text after quote", 'X,DX,swing\n0,"0"x,0\n', "bad.csv:2: bad CSV: ',' expected after '\"'"),
    ("quoted newline in a cell", 'X,DX,swing\n0,"0\n1",0\n', "bad.csv:2:2: column DX: '0\\n1' is not a number"),
    ("header unclosed quote", 'X,"DX,swing\n0,0,0\n', "bad.csv:1: the header has an unclosed quote"),
    ("header empty name", "X,,swing\n0,0,0\n", "bad.csv:1: the header has an empty column name"),
    ("header duplicate", "X,DX,X,swing\n0,0,0,0\n", "bad.csv:1:3: column 'X' appears twice"),
    ("no header", "# kind: DD\n", "bad.csv:1: no header line with column names"),
    ("empty file", "", "bad.csv:1: no header line with column names"),
    ("missing column", "X,swing\n0,0\n", "bad.csv:1: missing column DX (columns are X, swing)"),
    ("tab-separated", "X\tDX\tswing\n0\t0\t0\n", "bad.csv:1: missing columns X, DX, swing: the header's "
     "'X\\tDX\\tswing' is separated by tabs, but a CSV's separator is a comma"),
    ("semicolon-separated", "# kind: DD\nX;DX;swing\n0;0;0\n", "bad.csv:2: missing columns X, DX, swing: the "
     "header's 'X;DX;swing' is separated by semicolons, but a CSV's separator is a comma"),
    ("short row", "X,DX,swing\n0,0\n", "bad.csv:2: row has 2 cells, the header has 3"),
    ("long row", "X,DX,swing\n0,0,0,0\n", "bad.csv:2: row has 4 cells, the header has 3"),
    ("unknown word", "X,DX,swing\n0,0,fast\n", "bad.csv:2:3: column swing: unknown term 'fast': terms are NM, NS, ZE, PS, PM"),
    ("reversed interval", 'X,DX,swing\n"[0.02, 0.01]",0,0\n',
     "bad.csv:2:1: column X: interval(0.02, 0.01) is out of order: need a <= b"),
    ("infinite interval", 'X,DX,swing\n"[0, 1e400]",0,0\n', "bad.csv:2:1: column X: interval: parameters must be finite numbers"),
    ("width overflows", 'X,DX,swing\n"tri(-1e308, 0, 1e308)",0,0\n',
     f"bad.csv:2:1: column X: tri(-1e+308, 0, 1e+308): its width c - a {OVERFLOWS}"),
    ("NUL byte", "X,DX,swing\n0,0\x00,0\n", "bad.csv:2:4: control character 0x00 is not allowed in text"),
    ("not UTF-8", b"X,DX,swing\n0,0,\xff\n", "bad.csv:2:5: not UTF-8 text: byte 0xff cannot be decoded"),
]


def test_bad_logs_are_located_and_an_empty_result_says_why(run, work):
    _expect_all(run, work, [(["extract", "bad.csv", "--schema", "sag.yaml", "-o", "n.yaml", "--report", "r.json"],
                             message, {"bad.csv": text}) for _, text, message in BAD_LOGS])


def test_a_log_that_matches_no_term_is_an_error_not_an_empty_rule_base(run, work):
    (work / "narrow.yaml").write_text(
        "lnhd: 1\nname: narrow\nkind: DR\ninputs:\n  X: {range: [-0.06, 0.06], terms: {ZE: 'tri(-0.001, 0, 0.001)'}}\n"
        "  DX: {range: [-0.02, 0.02], terms: [N, P]}\noutputs:\n  swing: {range: [-0.01, 0.01], terms: [N, P]}\n")
    _expect_exit_2(run, work, ["extract", "bad.csv", "--schema", "narrow.yaml"],
                   "bad.csv: none of the 2 complete rows matches the schema's terms (2 match no term): no rules",
                   files={"bad.csv": "X,DX,swing\n0.05,0,0\n-0.05,0,0\n"})


BAD_INFER_CSV = [
    ("no header", "", "bad.csv:1: no header line with column names"),
    ("missing column", "X\n0\n", "bad.csv:1: missing input column DX (columns are X)"),
    ("missing column after metadata", "# kind: DD\nX,Y\n0,0\n", "bad.csv:2: missing input column DX (columns are X, Y)"),
    # another tool's separator: the one header name holds the columns
    ("tab-separated", "X\tDX\n0\t0\n",
     "bad.csv:1: missing input columns X, DX: the header's 'X\\tDX' is separated by tabs, but a CSV's separator is a comma"),
    ("semicolon-separated", "X;DX\n0;0\n",
     "bad.csv:1: missing input columns X, DX: the header's 'X;DX' is separated by semicolons, but a CSV's separator is a comma"),
    ("a semicolon in another name", "X,a;b\n0,0\n", "bad.csv:1: missing input column DX (columns are X, a;b)"),
    ("kind empty", "# kind:\nX,DX\n0,0\n", "bad.csv:1:1: metadata kind: empty: use DD or ID"),
    ("unclosed quote", 'X,DX\n"0,0\n', "bad.csv:2: bad CSV: a quoted cell is not closed"),
    ("short row", "X,DX\n0\n", "bad.csv:2: row has 1 cells, the header has 2"),
]


def test_bad_infer_inputs(run, work):
    _expect_all(run, work, [(["infer", "sag.yaml", "bad.csv", "-o", "o.csv"], message, {"bad.csv": text})
                            for _, text, message in BAD_INFER_CSV])


# ============================================================================ 5. options wrong together
BAD_COMBINATIONS = [
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--weights", "1"],
     "--weights 1: needs 2 numbers (one per rule base), got 1"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "owa", "--weights", "1,1,1"],
     "--weights 1,1,1: needs 2 numbers (one per rule base), got 3"),
    (["fuse", "sag.yaml", "sag.yaml", "sag.yaml", "--op", "wavg", "--alpha", "0.3"],
     "--op wavg without --weights fuses exactly two rule bases (--alpha); give --weights for 3"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "owa"],
     "--op owa needs --weights (one per rule base, the largest DOB's first)"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "max", "--alpha", "0.3"], "--alpha is used only by --op wavg, not max"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "owa", "--alpha", "0.3", "--weights", "1,1"],
     "--alpha is used only by --op wavg, not owa"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "wavg", "--alpha", "0.3", "--weights", "1,1"],
     "--alpha and --weights both set wavg's weights: give one of them"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "mean", "--weights", "1,1"],
     "--weights is used only by --op wavg or owa, not mean"),
    (["fuse", "sag.yaml", "sag.yaml", "--weights", "1,1"], "--weights is used only by --op wavg or owa, not max"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "min", "--median-a", "0.3"],
     "--median-a is used only by --op median, not min"),
    (["fuse", "sag.yaml", "sag.yaml", "--reliability", "1"],
     "--reliability was given 1 times for 2 rule bases: give one per rule base, in order"),
    (["fuse", "sag.yaml", "sag.yaml", "--fill", "zero"], "--fill zero: use nearest"),
    (["fuse", "sag.yaml", "sag.yaml", "--op", "average"],
     "--op average: unknown fusion operator; use one of min, prod, lukasiewicz, max, probsum, "
     "boundedsum, mean, geometric, harmonic, quadratic, median, wavg, owa"),
    (["fuse", "sag.yaml"], "fuse needs at least two rule bases"),
    (["fuse", "-", "-"], "standard input ('-') can be read only once"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--threshold", "0.3"],
     "--threshold is used only by --method heuristic"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--method", "direct", "--aggregate", "max"],
     "--aggregate is used only by --method heuristic"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--method", "best"], "--method best: use direct or heuristic"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--method", "heuristic", "--aggregate", "median"],
     "--aggregate median: use sum, mean or max"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--kind", "XD"], "--kind XD: use DD or ID"),
    (["extract", "dd.csv", "--schema", "sag.yaml", "--kind", "ID"],
     "--kind ID does not go with the DR rule base sag.yaml: use --kind DD"),
    (["extract", "-", "--schema", "-"], "standard input ('-') can be read only once"),
    (["infer", "-", "-"], "standard input ('-') can be read only once"),
    (["invert", "ir.yaml", "--for", "nothing"], "--for nothing: not an input of sagittal-model (inputs are X, swing)"),
    (["simulate", "--controller", "none", "--rules", "sag.yaml", "--out", "run"],
     "--rules is used only by --controller fuzzy, not none"),
    (["simulate", "--controller", "demo", "--rules", "sag.yaml", "--rules", "fro.yaml", "--out", "run"],
     "--rules is used only by --controller fuzzy, not demo"),
    (["simulate", "--controller", "pid", "--out", "run"], "--controller pid: use fuzzy, none or demo"),
    (["simulate", "--rules", "eval.yaml", "--rules", "fro.yaml", "--scenario", "short.yaml", "--out", "run"],
     "eval.yaml:12:3: input E is not an observation channel: channels are X, DX, Y, DY, phase, foot, "
     "IX, IY"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--feedback", "numeric",
      "--evaluation", "eval.yaml", "--out", "run"], "--evaluation goes with --feedback fuzzy"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--feedback", "praise", "--out", "run"],
     "--feedback must be numeric or fuzzy, not 'praise'"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--init", "zero", "--out", "run"],
     "--init must be rules or random, not 'zero'"),
    (["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--keep", "first", "--out", "run"],
     "--keep must be best or last, not 'first'"),
    (["train", "--rules", "sag.yaml", "--out", "run"], "--learn phase: no rule base reads the phase channel; "
     "give one (for example rules/sagittal_phase_expert.yaml) or set it to all"),
    (["train", "--rules", "sag.yaml", "--learn", "some", "--out", "run"],
     "--learn must be phase or all, not 'some'"),
]


LEARNER_SETTINGS = [  # checked before any file is read or written
    (["--set", "sigma0=-1"], "--set sigma0: Input should be greater than 0"),
    (["--set", "sigmaO=0.1"], "--set sigmaO: not a setting of the garic learner (its settings: "
     "sigma0, sigma_min, explore_every, step, max_step, response_time, ridge, smoothness, "
     "error_floor, sam_rate, baseline_rate, anchor_best, scale_to_robot, explore, trust, "
     "explore_by_reward, widen)"),
    (["--set", "explore_every=1.5"], "--set explore_every: expected a whole number, got 1.5"),
    (["--set", "step=half"], "--set step: expected a number, got 'half'"),
    (["--set", "step=inf"], "--set step: expected a number, got 'inf'"),
    (["--set", "anchor_best=yes"], "--set anchor_best: expected true or false, got 'yes'"),
    (["--set", "explore=sometimes"], "--set explore: Input should be 'every' or 'stalled'"),
    (["--set", "sigma0"], "--set sigma0: give KEY=VALUE"),
    (["--set", "sigma0="], "--set sigma0: give a value after '='"),
    (["--set", "step=0.2", "--set", "step=0.3"], "--set step: given twice"),
    (["--learner", "fixed", "--set", "step=0.2"], "--set step: not a setting of the fixed "
     "learner (its settings: none)"),
    (["--learner", "magic"], "--learner must be garic, fixed, random_search, experience or cmaes, not 'magic'"),
]


def test_learner_settings_that_are_wrong_name_the_key(run, work):
    _expect_all(run, work, [(["train", "--rules", "bad.yaml", *args, "--out", "run"], message)
                            for args, message in LEARNER_SETTINGS])  # bad.yaml: never read


def test_options_wrong_together_name_the_option(run, work):
    _expect_all(run, work, BAD_COMBINATIONS)


USAGE_ERRORS = [
    (["infer"], "Missing argument 'RULES'."),
    (["simulate", "--out"], "Option '--out' requires an argument."),
    (["check", "sag.yaml", "--colour"], "No such option: --colour"),
    (["bogus"], "No such command 'bogus'."),
    (["train", "--rules", "sag.yaml", "--trials", "many", "--out", "run"],
     "Invalid value for '--trials': 'many' is not a whole number"),
    (["fuse", "sag.yaml", "sag.yaml", "--alpha", "half"],
     "Invalid value for '--alpha': 'half' is not a number"),
    (["simulate", "--seed", "1.5", "--out", "run"], "Invalid value for '--seed': '1.5' is not a whole number"),
]


def test_usage_errors_are_one_line(run, work):
    _expect_all(run, work, USAGE_ERRORS)


# ============================================================================ 6. state
DAMAGED = "run/checkpoint.json: not a checkpoint of lnhd train (damaged or foreign)"
CHECKPOINTS = [
    ("empty", "", DAMAGED),
    ("blank", "\n  \n", DAMAGED),
    ("truncated", '{"fingerprint": "ab", "curve": [', DAMAGED),
    ("not JSON", "fingerprint: x\n", DAMAGED),
    ("a list", "[1, 2]\n", DAMAGED),
    ("foreign object", '{"epoch": 3}\n', DAMAGED),
    ("keys missing", '{"fingerprint": "x", "curve": [], "agent": {}}\n', DAMAGED),
    ("not UTF-8", b"\xff\xfe{}", DAMAGED),
    ("another run", json.dumps({"fingerprint": "x", "curve": [], "agent": {}, "rng": {}, "best": {},
                                "last_walked": []}),
     "run/checkpoint.json: made by another configuration: the rules, scenario, feedback, init, "
     "learn, seed, keep, target, learner or its settings differ"),
]


def test_a_damaged_checkpoint_is_exit_2_naming_the_file(run, work):
    (work / "run").mkdir()
    (work / "run" / "learning_curve.csv").write_text("trial\n1\n")  # left by the earlier run
    _expect_all(run, work, [(["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--feedback", "numeric",
                              "--learn", "all", "--scenario", "short.yaml", "--trials", "2", "--out", "run",
                              "--resume"],
                             message, {"run/checkpoint.json": content}) for _, content, message in CHECKPOINTS])


def test_resume_without_a_checkpoint_creates_nothing(run, work):
    _expect_exit_2(run, work, ["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--learn", "all",
                               "--out", "run", "--resume"],
                   "run/checkpoint.json: no checkpoint to resume from")


def _corrupt(checkpoint: dict, path: tuple, value) -> str:
    """The checkpoint's JSON with the field at ``path`` set to ``value`` (text: raw JSON)."""
    import copy

    data = copy.deepcopy(checkpoint)
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = "@RAW@" if isinstance(value, str) and value.startswith("raw:") else value
    text = json.dumps(data)
    return text.replace('"@RAW@"', value[4:]) if isinstance(value, str) and value.startswith("raw:") else text


CORRUPTIONS = [  # a real checkpoint with one field made wrong: each was an internal error
    (("curve",), "abc"), (("curve", 0, "trial"), "1"), (("curve", 0, "zmp_rms_x_m"), "raw:1e400"),
    (("curve", 0, "fell"), True), (("curve", 0, "steps"), -3), (("curve", 0, "mean_reward"), "raw:NaN"),
    (("agent", "sigma"), -1.0), (("agent", "sigma"), "raw:1e999"), (("agent", "centres"), [1, 2]),
    (("agent", "critic", "responses", 0, "gram"), "x"), (("agent", "critic", "rule_baseline"), [None]),
    (("agent", "explore_next"), "yes"), (("agent", "best"), {"score": 1.0, "centres": "abc"}),
    (("rng", "state", "state"), 2**200), (("rng", "bit_generator"), "MT19937"), (("rng",), []),
    (("best", "rules"), ["lnhd: 1\nname: [\n"]), (("best", "rules"), []), (("best", "trial"), 99),
    (("best", "score"), "raw:Infinity"), (("last_walked",), None), (("last_walked", "trial"), 10**400),
]


def test_a_checkpoint_with_fields_of_wrong_types_or_values_is_exit_2_naming_the_file(run, work):
    argv = ["train", "--rules", "sag.yaml", "--rules", "fro.yaml", "--feedback", "numeric", "--learn",
            "all", "--scenario", "short.yaml", "--trials", "1", "--out", "run"]
    assert run(*argv).exit_code == 0
    checkpoint = json.loads((work / "run/checkpoint.json").read_text())
    assert checkpoint["agent"]["critic"]["rule_baseline"]  # the cases below change real fields
    _expect_all(run, work, [(argv[:-4] + ["--trials", "2", "--out", "run", "--resume"], DAMAGED,
                             {"run/checkpoint.json": _corrupt(checkpoint, path, value)})
                            for path, value in CORRUPTIONS])
