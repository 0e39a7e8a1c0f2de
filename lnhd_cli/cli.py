"""The ``lnhd`` command line: a thin typer layer over the library.

Every command maps the library's errors to one line on stderr (file:line:column:
message) and an exit code: 2 for bad input, 1 for failed work. ``--debug``
shows the traceback. Heavy modules (pybullet, scipy, matplotlib) are imported
inside the commands that need them.
"""

from __future__ import annotations

import functools
import json
import os
import re
import sys
import traceback
import typing
from pathlib import Path
from typing import List, Optional

import typer
from typer.core import TyperGroup

from lnhd_cli import __version__, console, options
from lnhd_cli.errors import InputError, LnhdError, WorkError, encodable, shown_name
from lnhd_cli.learning.learner import DEFAULT_LEARNER, LEARNERS
from lnhd_cli.robot.channels import CHANNELS, log_columns


class _OneLineUsageErrors(TyperGroup):
    """Usage errors (unknown option, missing argument, bad value) as one stderr line, exit 2;
    every command gets the conventions of :func:`_conventions` (number rule, metavars,
    ``--quiet``/``--debug`` after the command name)."""

    def main(self, *args, standalone_mode: bool = True, **kwargs):
        console.guard_streams()
        console.show_library_warnings()
        usage_error = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "UsageError")
        try:
            code = super().main(*args, standalone_mode=False, **kwargs)
        except usage_error as exc:
            if type(exc).__name__ == "NoArgsIsHelpError":  # bare `lnhd`: the help, as --help
                code = _echo_or_exit_1(exc.format_message())
            else:
                typer.echo(f"error: {' '.join(exc.format_message().split())}", err=True)
                code = exc.exit_code
        except OSError as exc:  # --help or --version on a full or closed stdout
            typer.echo(f"error: cannot write standard output: {exc.strerror or exc}", err=True)
            code = 1
        if not standalone_mode:
            return code
        sys.exit(code if isinstance(code, int) else 0)

    def get_command(self, ctx, cmd_name):
        command = super().get_command(ctx, cmd_name)
        if command is not None and not getattr(command, "_lnhd_conventions", False):
            _conventions(command, self)
        return command


def _echo_or_exit_1(text: str) -> int:
    try:
        typer.echo(text)
    except OSError as exc:
        typer.echo(f"error: cannot write standard output: {exc.strerror or exc}", err=True)
        return 1
    return 0


# what a value looks like in --help, by parameter name (then by type: NUMBER, INTEGER, TEXT)
_METAVARS = {
    "output": "FILE", "report": "FILE", "schema": "FILE", "rules": "FILE", "scenario": "FILE",
    "eval_scenario": "FILE", "evaluation": "FILE", "record_dd": "FILE", "record_id": "FILE",
    "out": "DIR", "weights": "W1,W2,...", "control": "INPUT", "output_variable": "NAME",
    "op": "OP", "kind": "DD|ID", "method": "direct|heuristic", "aggregate": "sum|mean|max",
    "fill": "nearest", "to": "yaml|fll|fis", "controller": "fuzzy|none|demo",
    "feedback": "fuzzy|numeric", "init": "rules|random", "learn": "phase|all",
    "keep": "best|last", "backend": "local|ray",
}
_ARGUMENT_METAVARS = {"data": "LOG", "inputs": "CSV", "folder": "DIR"}
_WHOLE = re.compile(r"\s*[-+]?[0-9]+\s*")


def _conventions(command, group) -> None:
    """What every command shares, set on its parameters in one place: numbers follow the
    one number rule (``0.2_5``, ``1_0``, ``１`` are refused: Python's float() and int() take
    them), help shows FILE, NUMBER and the like instead of Python types, and the global
    ``--quiet``/``--debug`` are accepted after the command name too."""
    for param in command.params:
        annotation = getattr(getattr(param, "type_descriptor", None), "annotation", None)
        kind = typing.get_args(annotation)[0] if typing.get_args(annotation) else annotation
        argument = param.param_type_name == "argument"
        whole = {int: True, float: False}.get(kind)
        if whole is not None or argument:
            param.__class__ = _adapted(type(param), whole, argument)
        if argument:
            name = param.metavar or _ARGUMENT_METAVARS.get(param.name, param.name.upper())
            param.metavar = re.sub(r"[\[\].]", "", name)
        elif param.metavar is None and not getattr(param, "is_flag", False):
            param.metavar = _METAVARS.get(param.name) or {int: "INTEGER", float: "NUMBER"}.get(kind, "TEXT")
    taken = {opt for p in command.params for opt in p.opts}
    for flag in group.params:
        if flag.name in ("quiet", "debug") and not taken & set(flag.opts):
            command.params.append(_global_flag_copy(flag))
    command._lnhd_conventions = True


_ADAPTED: dict = {}


def _adapted(base: type, whole: bool | None, argument: bool) -> type:
    """A subclass of the parameter class ``base``: with ``whole`` not None it checks each
    value's text by the number rule before typer converts it (nan and inf spellings pass:
    the commands say why not); an ``argument`` shows as ``NAME``, ``NAME...`` or
    ``[NAME]...`` in help, without a Python type."""
    key = (base, whole, argument)
    if key in _ADAPTED:
        return _ADAPTED[key]
    methods = {}
    if whole is not None:
        def process_value(self, ctx, value):
            for text in (value if isinstance(value, (list, tuple)) else [value]):
                if isinstance(text, str) and not _number_text(text, whole):
                    what = "a whole number" if whole else "a number"
                    raise typer.BadParameter(f"'{text.strip()}' is not {what}", ctx=ctx, param=self)
            return base.process_value(self, ctx, value)

        methods["process_value"] = process_value
    if argument:
        def shown(self) -> str:
            return self.metavar + ("..." if self.nargs != 1 else "")

        def usage(self) -> str:
            return (self.metavar if self.required else f"[{self.metavar}]") + (
                "..." if self.nargs != 1 else "")

        methods.update(display_type_rich=lambda self, ctx: "", _rich_display_name=shown,
                       _usage_display_name=usage, make_metavar=lambda self, *a, **k: usage(self))
    _ADAPTED[key] = type(f"Lnhd{base.__name__}", (base,), methods)
    return _ADAPTED[key]


def _number_text(text: str, whole: bool) -> bool:
    from lnhd_cli.fuzzy.numbers import looks_like_number

    if whole:
        return bool(_WHOLE.fullmatch(text))
    return looks_like_number(text) or text.strip().lower() in ("nan", "+nan", "-nan")


def _global_flag_copy(flag):
    """The group's ``--quiet`` or ``--debug``, as a flag of a command (``lnhd check -q ...``)."""
    import copy

    copied = copy.copy(flag)
    copied.expose_value = False
    copied.is_eager = True

    def turn_on(ctx, param, value):
        if value:
            console.set_quiet(True) if flag.name == "quiet" else _state.update(debug=True)

    copied.callback = turn_on
    return copied


app = typer.Typer(
    cls=_OneLineUsageErrors,
    add_completion=False, no_args_is_help=True, rich_markup_mode=None,
    help="lnhd: fuzzy rules from experts and sensor logs, fused, and learned on a PyBullet biped.\n\n"
         "The examples name the shipped rules/, data/, robots/ and sweeps/: run them from the "
         "repository, or from a folder that `lnhd examples DIR` filled.\n\n"
         "Example: lnhd check rules/sagittal_expert.yaml",
)
_state = {"debug": False}


def _version(value: bool):
    if value:
        typer.echo(f"lnhd {__version__}")
        raise typer.Exit()


@app.callback()
def _global(
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No messages or progress on stderr."),
    debug: bool = typer.Option(False, "--debug", help="Show tracebacks on errors."),
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                 help="Print the version and exit."),
):
    console.set_quiet(quiet)
    _state["debug"] = debug


def _reports_errors(fn):
    """Turn the library's exceptions into one stderr line and an exit code (docs/cli.md)."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except typer.Exit:
            raise
        except LnhdError as exc:
            _traceback()
            typer.echo(f"error: {exc.located(_option_of)}", err=True)
            raise typer.Exit(exc.exit_code) from None
        except KeyboardInterrupt:
            typer.echo("error: interrupted", err=True)
            raise typer.Exit(130) from None
        except BrokenPipeError:
            # The reader of stdout went away (| head): stop quietly with exit 0. Not 141: an
            # output that fits the pipe's buffer is written before the reader leaves, so the
            # code would depend on timing; 0 is what every such run can report.
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            raise typer.Exit(0) from None
        except Exception as exc:  # a bug: say so plainly, details with --debug
            _traceback()
            text = encodable(" ".join(str(exc).split()))  # one line whatever the exception says
            typer.echo(f"error: internal error: {type(exc).__name__}: {text} "
                       "(run with --debug for the traceback)", err=True)
            raise typer.Exit(1) from None

    return wrapper


def _traceback() -> None:
    if _state["debug"] and sys.stderr is not None:  # with stderr closed it would go to stdout
        traceback.print_exc()


def _option_of(field: str | None) -> str | None:
    """The command-line option of the running command whose parameter is ``field``
    (its long name), so that the library's errors about its fields (and the fields
    their messages mention) name the option."""
    if field is None:
        return None
    context = options.click_context()
    for param in (context.command.params if context is not None else ()):
        if param.name == field and param.opts:
            return max(param.opts, key=len)
    return None


def _load_rules(path: str):
    from lnhd_cli.artifacts import read_text
    from lnhd_cli.fuzzy.rulebase import load_rule_base
    from lnhd_cli.yamlio import MAX_BYTES

    text, name = read_text(path, limit=MAX_BYTES)
    return load_rule_base(text, name), text


def _single_stdin(paths: list[str]) -> None:
    if sum(p == "-" for p in paths) > 1:
        raise InputError("standard input ('-') can be read only once")


# ----------------------------------------------------------------------------- schema
@app.command()
@_reports_errors
def schema(
    controller: bool = typer.Option(False, "--controller", help="The schema of a balance rule "
                                    "base: inputs are observation channels, the output swing or sway."),
):
    """Print the JSON Schema of the rule-base YAML format.

    Example: lnhd schema --controller > lnhd-balance.schema.json
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs
    from lnhd_cli.fuzzy.rulebase import rule_base_json_schema
    from lnhd_cli.robot.channels import balance_json_schema

    check_outputs(stdout=True)
    atomic_write("-", json.dumps(balance_json_schema() if controller else rule_base_json_schema(),
                                 indent=2) + "\n")


# ----------------------------------------------------------------------------- check
@app.command()
@_reports_errors
def check(
    rules: List[str] = typer.Argument(..., help="Rule-base YAML files ('-' for stdin)."),
    as_json: bool = typer.Option(False, "--json", help="Print the reports as JSON on stdout."),
    controller: bool = typer.Option(False, "--controller", help="Also check each file as a "
                                    "balance rule base: inputs are observation channels ("
                                    f"{', '.join(CHANNELS)}), the output swing or sway."),
):
    """Validate rule bases; report completeness (uncovered cells) and consistency.

    Exit 0 when every file is valid (gaps and conflicts are reported, not errors).

    Example: lnhd check --controller rules/start/sagittal.yaml rules/start/sagittal_phase.yaml
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs
    from lnhd_cli.fuzzy.check import check_report, format_report
    from lnhd_cli.robot.channels import check_balance_rule_base

    check_outputs(stdout=True)
    _single_stdin(rules)
    reports = []
    for path in rules:
        rule_base, _ = _load_rules(path)
        if controller:
            check_balance_rule_base(rule_base)
        reports.append(check_report(rule_base, "<stdin>" if path == "-" else path))
    if as_json:
        atomic_write("-", json.dumps(reports if len(reports) > 1 else reports[0], indent=2) + "\n")
    else:
        atomic_write("-", "\n".join(format_report(r) for r in reports) + "\n")


# ----------------------------------------------------------------------------- infer
@app.command()
@_reports_errors
def infer(
    rules: str = typer.Argument(..., help="Rule-base YAML ('-' for stdin)."),
    inputs: str = typer.Argument("-", help="CSV with one column per input ('-' for stdin)."),
    output: str = typer.Option("-", "-o", "--output", help="Output CSV ('-' for stdout)."),
):
    """Evaluate the rule base on every row of a CSV; write the rows with the output column.

    Inputs outside a variable's range are clipped to it. Where no rule fires the
    output cell is left empty (and counted on stderr).

    Example: lnhd infer rules/sagittal_expert.yaml data/sagittal_probe.csv -o swing.csv
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs, read_text
    from lnhd_cli.knowledge.infer import infer_table

    check_outputs({"-o": output})
    _single_stdin([rules, inputs])
    rule_base, _ = _load_rules(rules)
    text, name = read_text(inputs)
    done = infer_table(rule_base, text, name)
    for warning in done.warnings:
        console.warn(warning)
    atomic_write(output, done.text)


# ----------------------------------------------------------------------------- extract
@app.command()
@_reports_errors
def extract(
    data: List[str] = typer.Argument(..., help="Sensor log CSV ('-' for stdin); several logs "
                                     "with the same kind and reliability are pooled."),
    schema: str = typer.Option(..., "--schema", help="Rule base giving the variables and terms."),
    kind: Optional[str] = typer.Option(None, "--kind", help="DD or ID (default: the log's "
                                       "'# kind:' line, else the schema's DR -> DD, IR -> ID)."),
    method: str = typer.Option("direct", "--method", help="direct (Wang-Mendel) or heuristic."),
    threshold: float = typer.Option(0.5, "--threshold",
                                    help="heuristic: least possibility for a row to count."),
    aggregate: str = typer.Option("sum", "--aggregate", help="heuristic: sum, mean or max."),
    output: str = typer.Option("-", "-o", "--output", help="NFRB YAML ('-' for stdout)."),
    report: Optional[str] = typer.Option(None, "--report", help="Write the extraction report JSON."),
):
    """Extract a rule base with degrees of belief (NFRB) from a DD or ID log (or several,
    their rows pooled).

    Example: lnhd extract data/sagittal_dd_synthetic.csv --schema rules/sagittal_expert.yaml
    -o nfrb.yaml
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs, read_text, write_json
    from lnhd_cli.knowledge.extract import AGGREGATES, METHODS, extract_log, summary

    check_outputs({"-o": output, "--report": report})
    options.choice(kind, "--kind", ("DD", "ID"))
    method = options.choice(method, "--method", METHODS)
    options.finite(threshold, "--threshold", low=0.0, high=1.0, low_open=True)
    aggregate = options.choice(aggregate, "--aggregate", AGGREGATES)
    for name in ("threshold", "aggregate"):
        options.refuse(f"--{name}", "is used only by --method heuristic",
                       when=method == "direct" and options.given(name))
    _single_stdin([*data, schema])
    schema_base, _ = _load_rules(schema)
    logs = [read_text(path) for path in data]
    extractor, warnings = extract_log(logs, None, schema_base, schema_file=schema, kind=kind,
                                      method=method, threshold=threshold, aggregate=aggregate)
    for warning in warnings:
        console.warn(warning)
    console.message(summary(extractor.report_))
    atomic_write(output, extractor.rule_base_.to_yaml())
    if report:
        write_json(report, extractor.report_)


# ----------------------------------------------------------------------------- invert
@app.command()
@_reports_errors
def invert(
    rules: str = typer.Argument(..., help="IR rule base ('-' for stdin)."),
    control: str = typer.Option(..., "--for", help="The input of the IR that is the control."),
    output: str = typer.Option("-", "-o", "--output", help="DR YAML ('-' for stdout)."),
    report: Optional[str] = typer.Option(None, "--report", help="Write the inversion report JSON."),
    term: Optional[str] = typer.Option(None, "--at", metavar="TERM", help="A term of the IR's "
                                       "output: the DR taken at that target, its target input "
                                       "dropped (a controller that aims every state there)."),
):
    """Invert indirect rules (IF state AND control THEN next) into direct rules.

    Cells where the model is not monotone in the control, and targets no control
    reaches, are reported on stderr (and in --report), not guessed. With --at the DR
    keeps the rules for one target (ZE: the next error zero) and reads the state alone.

    Example: lnhd invert rules/sagittal_model_ir.yaml --for swing --at ZE -o dr.yaml
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs, write_json
    from lnhd_cli.knowledge.invert import at_target, invert as invert_rules, report_lines

    check_outputs({"-o": output, "--report": report})
    ir, _ = _load_rules(rules)
    dr, done = invert_rules(ir, control)
    if term is not None:
        dr = at_target(dr, ir.output.name, term)
        # the cells no control reaches that matter now: those of this target
        done = dict(done, unreachable=[cell for cell in done["unreachable"]
                                       if cell[ir.output.name] == term])
    for line in report_lines(done):
        console.warn(line)
    console.message(f"{dr.name}: {len(dr.rules)} rules")
    atomic_write(output, dr.to_yaml())
    if report:
        write_json(report, done)


# ----------------------------------------------------------------------------- fuse
def _fusion_parameter_options(command):
    """One option of ``lnhd fuse`` per parameter the fusion operators declare
    (lnhd_cli/knowledge/fusion_operators.py): ``--NAME``, its help from the declarations; a
    number, or per-source weights typed as comma-separated numbers. None when not
    typed, so that the operator's own default applies and an option it does not take
    is refused."""
    import inspect

    from lnhd_cli.knowledge.fusion_operators import declared_parameters

    added = []
    for name, users in declared_parameters().items():
        per_source = users[0][1].per_source
        meanings = "; ".join(
            f"{op.name}: {p.meaning}" + ("" if p.default is None else f" (default {p.default:g})")
            for op, p in users)
        text = meanings + (". Comma-separated numbers." if per_source else ".")
        added.append(inspect.Parameter(
            name, inspect.Parameter.POSITIONAL_OR_KEYWORD,
            annotation=Optional[str if per_source else float],
            default=typer.Option(None, "--" + name.replace("_", "-"), help=text)))
    signature = inspect.signature(command)
    kept = [p for p in signature.parameters.values() if p.kind is not inspect.Parameter.VAR_KEYWORD]
    at = [p.name for p in kept].index("op") + 1
    command.__signature__ = signature.replace(parameters=kept[:at] + added + kept[at:])
    return command


def _fusion_messages(report: dict) -> list[str]:
    """What ``lnhd fuse`` says of a fusion: each conflict and its choice, and the gaps."""
    from lnhd_cli.fuzzy.rulebase import condition_text

    lines = []
    for clash in report["conflicts"]:
        others = ", ".join(f"{c['then']} ({c['dob']:.3g})" for c in clash["candidates"])
        lines.append(f"conflict where {condition_text(clash['if'])}: {others}; "
                     f"kept {clash['chosen']}")
    if report["gaps"]:
        state = "filled" if report["filled"] else "left open (--fill nearest fills them)"
        lines.append(f"{len(report['gaps'])} uncovered cells {state}")
    return lines


def _operator_names() -> str:
    from lnhd_cli.knowledge.fusion_operators import OPERATORS

    return ", ".join(OPERATORS)


@app.command()
@_reports_errors
@_fusion_parameter_options
def fuse(
    rules: List[str] = typer.Argument(..., help="Two or more rule bases ('-' once for stdin); "
                                      "the first is the expert's for wavg's alpha."),
    op: str = typer.Option("max", "--op", help=f"Fusion operator: {_operator_names()}; its "
                           "parameters are the options below."),
    reliability: Optional[List[float]] = typer.Option(None, "--reliability", help="Repeat once per "
                                                      "rule base, in order (--reliability 1 "
                                                      "--reliability 0.7); multiplies its DOBs."),
    fill: Optional[str] = typer.Option(None, "--fill", help="'nearest' fills gaps from the "
                                       "nearest covered cells."),
    output: str = typer.Option("-", "-o", "--output", help="UFRB YAML ('-' for stdout)."),
    report: Optional[str] = typer.Option(None, "--report", help="Write every decision as JSON "
                                         "(per rule: what each source said before and after "
                                         "normalizing)."),
    normalize: bool = typer.Option(True, "--normalize/--no-normalize", help="Normalize the "
                                   "sources first (complete, consistent, a DOB for every term: "
                                   "docs/method.md, \"Normalizing\"); --no-normalize fuses the "
                                   "rules as written."),
    **parameters,
):
    """Fuse expert and data rule bases into one uniform rule base (UFRB).

    Example: lnhd extract data/sagittal_dd_synthetic.csv --schema rules/sagittal_expert.yaml
    | lnhd fuse rules/sagittal_expert.yaml - --op wavg --alpha 0.5 > ufrb.yaml
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs, write_json
    from lnhd_cli.knowledge.fuse import check_fusion, fuse as fuse_rules, source_labels
    from lnhd_cli.knowledge.fusion_operators import declared_parameters

    check_outputs({"-o": output, "--report": report})
    for name, users in declared_parameters().items():  # per-source weights are typed as text
        if users[0][1].per_source:
            parameters[name] = options.number_list(parameters[name], f"--{name.replace('_', '-')}")
    check_fusion(len(rules), op=op, reliability=reliability, fill=fill, **parameters)
    _single_stdin(rules)
    bases = [_load_rules(path)[0] for path in rules]
    labels = source_labels(rules)
    fused, done = fuse_rules(bases, labels, op=op, reliability=reliability, fill=fill,
                             normalize=normalize, **parameters)
    for line in _fusion_messages(done):
        console.message(line)
    atomic_write(output, fused.to_yaml())
    if report:
        write_json(report, done)


# ----------------------------------------------------------------------------- diff
@app.command()
@_reports_errors
def diff(
    before: str = typer.Argument(..., help="Rule base A, before ('-' for stdin)."),
    after: str = typer.Argument(..., help="Rule base B, after ('-' for stdin)."),
    as_json: bool = typer.Option(False, "--json", help="Print the comparison as JSON."),
    output: str = typer.Option("-", "-o", "--output", help="Where to write ('-' for stdout)."),
):
    """Compare two rule bases over the same inputs, rule by rule.

    Per rule (paired by antecedent): the consequent in A and in B, as the term's
    name and value (its centre, in the output's unit at the scale the header
    states), and the DOB in A and in B; rules only in A are removed, only in B
    added. Rule bases with other inputs (names, ranges or terms), another kind
    or another output variable or unit are exit 2.

    Example: lnhd diff rules/sagittal_phase_expert.yaml rules/start/sagittal_phase.yaml
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs
    from lnhd_cli.knowledge.diff import diff_markdown, diff_rule_bases, diff_summary

    check_outputs({"-o": output})
    _single_stdin([before, after])
    a, b = _load_rules(before)[0], _load_rules(after)[0]
    labels = tuple("<stdin>" if path == "-" else path for path in (before, after))
    done = diff_rule_bases(a, b, labels)
    console.message(diff_summary(done))
    if as_json:
        atomic_write(output, json.dumps(done, indent=2) + "\n")
    else:  # the files named as messages name them ('my rules.yaml'); JSON holds them as given
        atomic_write(output, diff_markdown({**done, "a": shown_name(labels[0]),
                                            "b": shown_name(labels[1])}))


# ----------------------------------------------------------------------------- convert
@app.command()
@_reports_errors
def convert(
    source: str = typer.Argument(..., help="Rule base: .yaml, .fll (fuzzylite) or .fis (MATLAB); "
                                 "'-' for stdin (format from the content)."),
    output: str = typer.Option("-", "-o", "--output", help="Where to write ('-' for stdout)."),
    to: Optional[str] = typer.Option(None, "--to", help="yaml, fll or fis (default: from the "
                                     "output's extension; YAML on stdout)."),
    output_variable: Optional[str] = typer.Option(None, "--output-variable", help="Of an FLL "
                                                  "or .fis file with several outputs, the one "
                                                  "to convert."),
):
    """Convert a rule base between lnhd YAML, fuzzylite FLL and MATLAB .fis.

    What the target cannot state is refused (exit 2, the line in the source);
    what it states only approximately is a warning on stderr.

    Example: lnhd convert rules/sagittal_expert.yaml -o sagittal.fis
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs, read_text
    from lnhd_cli.yamlio import MAX_BYTES
    from lnhd_cli.fuzzy.interchange import (FORMATS, detect_format, format_of_path,
                                            read_rule_base, write_rule_base)

    check_outputs({"-o": output})
    target = to.lower() if to else (format_of_path(output) if output != "-" else "yaml")
    if target is None:
        raise InputError(f"-o {output}: cannot tell the format from the extension: give --to "
                         f"{'|'.join(FORMATS)}")
    if target not in FORMATS:
        raise InputError(f"--to {to}: use {', '.join(FORMATS)}")
    text, name = read_text(source, limit=MAX_BYTES)
    loaded = read_rule_base(text, name, detect_format(source, text),
                            output_variable=output_variable)
    converted, warnings = write_rule_base(loaded, target)
    for line in loaded.warnings + warnings:
        console.warn(line)
    atomic_write(output, converted)


# ----------------------------------------------------------------------------- export
@app.command()
@_reports_errors
def export(
    more_rules: Optional[List[str]] = typer.Argument(None, metavar="[RULES]...", help="Rule bases "
                                                     "('-' once for stdin); with --controller, "
                                                     "more balance rule bases, so that --rules "
                                                     "DIR/*.yaml works."),
    to: str = typer.Option("c", "--to", metavar="c", help="The language: c (C99, <math.h> only)."),
    output: str = typer.Option(".", "-o", "--output", metavar="DIR", help="Folder for NAME.c and "
                               "NAME.h; '-' writes both as one C file on stdout."),
    prefix: Optional[str] = typer.Option(None, "--prefix", metavar="NAME", help="Names the files "
                                         "and starts every C name (default: the rule base's file "
                                         "name; lnhd for several rule bases or --controller)."),
    single: bool = typer.Option(False, "--float", help="Single precision (float): about 1e-4 of "
                                "each output's range from lnhd's figures (default: double, lnhd's)."),
    controller: bool = typer.Option(False, "--controller", help="The whole balance controller of "
                                    "lnhd simulate: PREFIX_step(state, observation, command)."),
    rules: Optional[List[str]] = typer.Option(None, "--rules", help="With --controller: balance rule "
                                              "bases, any number (default: the LNHD start for the "
                                              "robot, scaled to it, as lnhd simulate walks it)."),
    robot: Optional[str] = typer.Option(None, "--robot", metavar="URDF|ROBOT.yaml", help="With "
                                        "--controller: the robot, for its hip-shift bounds and the "
                                        "start's scale (default: the shipped biped)."),
    scenario: Optional[str] = typer.Option(None, "--scenario", help="With --controller: the "
                                           "scenario whose control rate, physics step and robot the "
                                           "controller runs at (default: lnhd simulate's)."),
):
    """Write rule bases, or the balance controller, as freestanding C: a .c and a .h.

    Each rule base becomes NAME_eval(inputs...) computing what lnhd computes (double: to
    rounding; --float: to about 1e-4 of the range), its inputs in the rule base's order,
    documented in the header. A shape or operator C cannot take is exit 2 at its line.
    docs/deploy.md takes a learned controller onto a robot.

    Example: lnhd export rules/start/sagittal.yaml -o c_sagittal
    """
    from lnhd_cli.artifacts import atomic_write, check_outputs
    from lnhd_cli.export import export_controller, export_rules, file_name

    options.choice(to, "--to", ("c",))
    given = (rules or []) + (more_rules or [])
    for option, value in (("--rules", rules), ("--robot", robot), ("--scenario", scenario)):
        options.refuse(option, "is used only by --controller", when=bool(value) and not controller)
    options.refuse("--robot", "and --scenario both give the robot: the scenario names one",
                   when=robot is not None and scenario is not None)
    if not given and not controller:
        raise InputError("give the rule bases to export (RULES...), or --controller")
    _single_stdin(given + ([scenario] if scenario else []))
    name = file_name(given or ["lnhd"], prefix, controller=controller)
    if output == "-":
        check_outputs(stdout=True)
    else:
        check_outputs(folder=output, folder_option="-o", folder_files=[f"{name}.c", f"{name}.h"])
    precision = "float" if single else "double"
    bases = [_load_rules(path)[0] for path in given]
    if controller:
        scene, model = _export_scene(scenario, robot)
        if not given:  # the start lnhd simulate walks on this robot
            from lnhd_cli.knowledge.start import start_for

            bases, given = start_for(model)
        done = export_controller(bases, given, model, scene, prefix=prefix, precision=precision)
    else:
        done = export_rules(bases, given, prefix=prefix, precision=precision)
    if output == "-":
        atomic_write("-", done.single())
    else:
        for file, text in done.files.items():
            atomic_write(Path(output) / file, text)
    where = "standard output" if output == "-" else f"{name}.c and {name}.h in {output}"
    console.message(f"{where}: {precision} precision, {len(bases)} rule base"
                    f"{'s' * (len(bases) != 1)}" + (" and the controller's step" if controller else ""))


def _export_scene(scenario: Optional[str], robot: Optional[str]):
    """The scenario and robot an exported controller runs at: --scenario's, else lnhd simulate's
    default scenario on --robot (or the shipped biped)."""
    from lnhd_cli.robot.biped import load_robot

    scene = _scenario(scenario)
    if robot is not None:
        if robot == "-":
            raise InputError("--robot: a robot file names files relative to itself: give its "
                             "path, not '-'")
        if not Path(robot).is_file():
            raise InputError(f"--robot: no such file: {robot}")
        scene = scene.model_copy(update={"robot": str(Path(robot).resolve())})
    return scene, load_robot(scene.robot)  # its gait is not walked here: not checked


# ----------------------------------------------------------------------------- robot
@app.command()
@_reports_errors
def robot(
    path: str = typer.Argument(..., metavar="URDF|ROBOT.yaml", help="A URDF, or a robot file "
                               "naming one (docs/formats.md, \"Robot files\")."),
    as_json: bool = typer.Option(False, "--json", help="Print the findings as JSON."),
):
    """Show the biped found in a URDF: trunk, legs and joint roles, feet, mass, COM.

    Prints what the walker will use (the trunk, each leg's joints with their roles and
    how they are solved, the foot's sole, the total mass, the standing COM height, the
    held joints) and what it could not decide. A URDF that is not such a biped is exit 2
    with one line saying what is missing or ambiguous.

    Example: lnhd robot robots/urdf/biped.urdf --json
    """
    from lnhd_cli.robot.describe import describe, describe_text

    if path == "-":
        raise InputError("a robot file names files relative to itself: give its path, not '-'")
    if not Path(path).is_file():
        raise InputError(f"robot: no such file: {shown_name(path)}")
    from lnhd_cli.knowledge.start import has_experience

    info = describe(path)
    # which shipped start lnhd simulate and lnhd train walk on this robot without --rules
    info["start_rules"] = ("rules/start/" if has_experience(info["urdf"]) else
                           "rules/start_without_experience/ (no experience of this robot)")
    typer.echo(json.dumps(info, indent=2) if as_json else describe_text(info), nl=as_json)


# ----------------------------------------------------------------------------- simulate
def _scenario(path: Optional[str]):
    from lnhd_cli.artifacts import read_text
    from lnhd_cli.robot.scenario import load_scenario
    from lnhd_cli.yamlio import MAX_BYTES

    if path is None:
        return load_scenario(None)
    text, name = read_text(path, limit=MAX_BYTES)
    base = Path.cwd() if path == "-" else Path(path).resolve().parent
    return load_scenario(text, name, base)


@app.command()
@_reports_errors
def simulate(
    more_rules: Optional[List[str]] = typer.Argument(None, metavar="[RULES]...", help="More rule "
                                                     "bases, so that --rules DIR/*.yaml works."),
    rules: Optional[List[str]] = typer.Option(None, "--rules", help="Balance rule bases, any "
                                              "number, in any order: each drives the plane its "
                                              "output names (swing, sway). Default: the LNHD start "
                                              "in rules/start/ (rules/start_without_experience/ "
                                              "on another robot than the shipped biped)."),
    scenario: Optional[str] = typer.Option(None, "--scenario", help="Scenario YAML (default: "
                                           "a short straight walk on flat ground)."),
    controller: str = typer.Option("fuzzy", "--controller", help="fuzzy, none or demo."),
    seed: Optional[int] = typer.Option(None, "--seed", help="Overrides the scenario's seed."),
    perturb: int = typer.Option(0, "--perturb", help="Which perturbed start (the spawn pose "
                                "tilted by about 1e-9 rad, docs/biped.md): walk 0 to 9 to see "
                                "how far a figure moves."),
    out: str = typer.Option(..., "--out", help="Folder for trajectory.csv, metrics.json, "
                            "zmp.png, manifest.json."),
    record_dd: Optional[str] = typer.Option(None, "--record-dd", help="Write the ticks as a DD "
                                            f"log ({', '.join(log_columns('DD'))})."),
    record_id: Optional[str] = typer.Option(None, "--record-id", help="Write the ticks as an ID "
                                            f"log ({', '.join(log_columns('ID'))})."),
    fail_on_fall: bool = typer.Option(False, "--fail-on-fall", help="Exit 1 if the robot falls."),
):
    """Walk the URDF biped in PyBullet with a balance controller; write the artifacts.

    The fuzzy controller evaluates its rule bases at the scenario's control rate
    (60 Hz by default) on the observation channels they name (ZMP error, its
    change, gait phase, support foot); outputs driving one plane add. A fall ends
    the run and is recorded in metrics.json (exit 0 unless --fail-on-fall).

    Example: lnhd simulate --rules rules/start/sagittal.yaml --rules rules/start/frontal.yaml
    --scenario robots/scenarios/payload.yaml --out runs/payload
    """
    import sys as _sys

    from lnhd_cli.artifacts import check_out_dir, check_outputs, write_manifest
    from lnhd_cli.knowledge.start import start_for
    from lnhd_cli.robot.controllers import make_controller
    from lnhd_cli.robot.simulate import record_logs, summary, walk, write_run

    controller = options.choice(controller, "--controller", ("fuzzy", "none", "demo"))
    rules = (rules or []) + (more_rules or [])
    options.refuse("--rules", f"is used only by --controller fuzzy, not {controller}",
                   when=bool(rules) and controller != "fuzzy")
    options.seed(seed)
    options.seed(perturb, "--perturb")
    check_outputs({"--record-dd": record_dd, "--record-id": record_id}, folder=out,
                  folder_files=["trajectory.csv", "metrics.json", "zmp.png", "manifest.json"])
    _single_stdin(rules + ([scenario] if scenario else []))
    rule_bases = [_load_rules(path)[0] for path in rules] if rules else None
    scene = _scenario(scenario)
    if controller == "fuzzy" and not rules:  # given rules are walked as given
        rule_bases, rules = start_for(scene.biped)
    control = make_controller(controller, rule_bases, scale=_robot_scale(scene))
    out_dir = check_out_dir(out)
    with console.progress("walking", scene.duration * scene.control_rate) as advance:
        walker, ticks = walk(scene, control, seed=seed, advance=advance, perturbation=perturb)
    label = {"fuzzy": "fuzzy rules", "none": "no controller", "demo": "demonstrator"}[controller]
    metrics = write_run(out_dir, walker, label, f"ZMP, controller {controller}")
    source = f"lnhd simulate --controller {controller}, seed {walker.seed}" + (
        f", perturbed start {perturb}" if perturb else "")
    record_logs(ticks, dd=record_dd, id_=record_id, source=source)
    inputs = {"robot": scene.robot}
    if scenario and scenario != "-":
        inputs["scenario"] = scenario
    for k, path in enumerate(rules or []):
        if path != "-":
            inputs[f"rules_{k + 1}"] = path
    write_manifest(out_dir, command=["lnhd", *_sys.argv[1:]], inputs=inputs,
                   outputs=["trajectory.csv", "metrics.json", "zmp.png"], seed=walker.seed,
                   perturbation=perturb)
    console.message(summary(metrics))
    if fail_on_fall and metrics["fell"]:
        raise WorkError(f"the robot fell at {metrics['fall_time_s']:.2f} s: {metrics['fall_reason']}")


def _robot_scale(scene) -> tuple[float, float]:
    return scene.biped.scale


def _shipped_start() -> List[str]:
    """The shipped biped's start (rules/start/), one file per rule base."""
    from lnhd_cli.knowledge.start import start_paths

    return start_paths()


# ----------------------------------------------------------------------------- train
@app.command()
@_reports_errors
def train(
    more_rules: Optional[List[str]] = typer.Argument(None, metavar="[RULES]...", help="More rule "
                                                     "bases, so that --rules DIR/*.yaml works."),
    rules: Optional[List[str]] = typer.Option(None, "--rules", help="Start rule bases, any number "
                                              "(default: the LNHD start in rules/start/; "
                                              "rules/start_without_experience/ on another "
                                              "robot than the shipped biped)."),
    feedback: str = typer.Option("fuzzy", "--feedback", help="fuzzy (evaluation rules) or numeric."),
    evaluation: Optional[str] = typer.Option(None, "--evaluation", help="Evaluation rule base for "
                                             "fuzzy feedback (default: rules/evaluation.yaml)."),
    init: str = typer.Option("rules", "--init", help="rules (start from them) or random "
                             "(same structure, the learned rules' consequents random)."),
    learn: str = typer.Option("phase", "--learn", help="phase: learn the rule bases that read "
                              "the gait phase, keep the others; all: learn every rule base."),
    trials: int = typer.Option(25, "--trials", help="Walks to train (every second one explores)."),
    seed: int = typer.Option(0, "--seed", help="Seed of every random draw."),
    scenario: Optional[str] = typer.Option(None, "--scenario", help="Training scenario YAML."),
    eval_scenario: Optional[List[str]] = typer.Option(None, "--eval-scenario", help="Scenarios to "
                                                      "walk the initial and trained controllers on "
                                                      "(several allowed; the training one always)."),
    keep: str = typer.Option("best", "--keep", help="best: the rules of the best walk without "
                             "exploration (the start included); last: the rules of the last walk."),
    target: Optional[float] = typer.Option(None, "--target-zmp-rms", help="Stop once a "
                                                   "walk without exploration has at most this ZMP "
                                                   "RMS error (mm) in both planes."),
    out: str = typer.Option(..., "--out", help="Folder for rules/, the learning curve, critic, "
                            "metrics, plot, manifest and checkpoint."),
    resume: bool = typer.Option(False, "--resume", help="Continue from OUT/checkpoint.json."),
    learner: str = typer.Option(DEFAULT_LEARNER, "--learner", help="The learner: "
                                f"{', '.join(LEARNERS)} (docs/learning.md, \"Learners\")."),
    settings: Optional[List[str]] = typer.Option(None, "--set", metavar="KEY=VALUE", help="A "
                                                 "setting of the learner (repeat for several), "
                                                 "for example --set sigma0=0.003."),
    fail_on_fall: bool = typer.Option(False, "--fail-on-fall", help="Exit 1 (after writing "
                                      "everything) if a training walk, or a walk of the "
                                      "trained rules, fell."),
    record_dd: Optional[str] = typer.Option(None, "--record-dd", help="Write the kept rules' "
                                            "walk on the training scenario (no exploration) as "
                                            "a DD log: experience for lnhd extract."),
):
    """Improve balance rules by fuzzy reinforcement learning (GARIC-style actor-critic).

    Writes OUT/rules/*.yaml (every rule base, trained or kept), which
    `lnhd simulate --rules OUT/rules/*.yaml --scenario S.yaml` walks exactly as the learner
    walked them on S.yaml. A walk that falls is scored and learned from; training goes on.

    Example: lnhd train --scenario robots/scenarios/payload.yaml --feedback fuzzy --trials 25
    --seed 0 --out runs/train
    """
    import sys as _sys

    from lnhd_cli.artifacts import check_out_dir, check_outputs, write_manifest
    from lnhd_cli.knowledge.fuse import source_labels
    from lnhd_cli.knowledge.start import start_for
    from lnhd_cli.learning.learner import parse_settings
    from lnhd_cli.learning.train import (TRAINING_FILES, TrainingOptions, build_trainer,
                                         earlier_rule_files, rule_file_names, write_training)
    from lnhd_cli.shipped import shipped_path

    given = (rules or []) + (more_rules or [])
    # the default start's file names are the same on every robot
    names = rule_file_names(given or _shipped_start())
    check_outputs({"--record-dd": record_dd}, folder=out, folder_dirs=["rules"],
                  folder_files=["checkpoint.json", *TRAINING_FILES, "manifest.json", *names])
    options.finite(target, "--target-zmp-rms", low=0.0, low_open=True)  # mm, as printed
    training = TrainingOptions(
        feedback=feedback, init=init, learn=learn, seed=seed, trials=trials, keep=keep,
        target=None if target is None else (target / 1000,) * 2,  # the library keeps metres
        learner=learner, settings=parse_settings(settings or []))
    training.check()
    _single_stdin(given + [p for p in (scenario, evaluation, *(eval_scenario or [])) if p])
    if evaluation is not None and feedback != "fuzzy":
        raise InputError("--evaluation goes with --feedback fuzzy")
    own_evaluation = evaluation is not None
    evaluation = evaluation or str(shipped_path("rules/evaluation.yaml"))
    rule_bases, rules = [_load_rules(path)[0] for path in given], given
    evaluation_base = _load_rules(evaluation)[0] if feedback == "fuzzy" else None
    scene = _scenario(scenario)
    if not given:  # given rules are walked as given
        rule_bases, rules = start_for(scene.biped)
    if evaluation_base is not None and not own_evaluation:
        from lnhd_cli.knowledge.start import scaled_evaluation

        evaluation_base = scaled_evaluation(evaluation_base, scene.biped)
    evaluations = {"training": scene}
    eval_labels = source_labels(["training"] + list(eval_scenario or []))[1:]
    for label, path in zip(eval_labels, eval_scenario or []):
        evaluations[label] = _scenario(path)  # unique names: a stem may repeat or be "training"
    trainer = build_trainer(rule_bases, scene, training, evaluation=evaluation_base)
    trainer.validate()
    out_dir = check_out_dir(out)
    stale = earlier_rule_files(out_dir, names)
    with console.progress(f"training ({feedback} feedback)", trials) as advance:
        trainer.fit(checkpoint=out_dir / "checkpoint.json", resume=resume, advance=advance)
    before, after = write_training(out_dir, trainer, names, evaluations, replaces=stale)
    if record_dd:
        from lnhd_cli.learning.train import record_kept_walk

        record_kept_walk(trainer, record_dd, "stdin" if scenario == "-" else
                         shown_name(scenario) if scenario else "the default scenario")
    inputs = {f"rules_{k + 1}": p for k, p in enumerate(rules) if p != "-"}
    if evaluation_base is not None and evaluation != "-":
        inputs["evaluation"] = evaluation
    if scenario and scenario != "-":
        inputs["scenario"] = scenario
    write_manifest(out_dir, command=["lnhd", *_sys.argv[1:]], inputs=inputs,
                   outputs=names + list(TRAINING_FILES), seed=seed, walk_seed=trainer.walk_seed_)
    for name in evaluations:
        console.message(f"{name}: ZMP RMS {_zmp_text(before[name])} before, "
                        f"{_zmp_text(after[name])} after (sagittal/frontal)")
    falls = _falls(trainer.curve_, after)
    if falls and fail_on_fall:
        raise WorkError(falls)
    if falls:
        console.message(falls)


def _falls(curve: list[dict], after: dict[str, dict]) -> str:
    """What fell during training and after it, in a sentence ('' if nothing did)."""
    parts = []
    fell = [row["trial"] for row in curve if row["fell"]]
    if fell:
        parts.append(f"{len(fell)} of {len(curve)} training walks fell (walk "
                     f"{', '.join(map(str, fell[:5]))}{', ...' if len(fell) > 5 else ''})")
    after_fell = [name for name, metrics in after.items() if metrics["fell"]]
    if after_fell:
        parts.append(f"the trained rules fell on {', '.join(after_fell)}")
    return "; ".join(parts)


def _zmp_text(metrics: dict) -> str:
    """A walk's ZMP RMS error per plane as the summary prints it: ``12.3/17.1 mm (fell)``."""
    if metrics["zmp_rms_x_m"] is None:
        return "undefined"
    fell = " (fell)" if metrics["fell"] else ""
    return f"{1000 * metrics['zmp_rms_x_m']:.1f}/{1000 * metrics['zmp_rms_y_m']:.1f} mm{fell}"


# ----------------------------------------------------------------------------- examples
@app.command()
@_reports_errors
def examples(
    folder: str = typer.Argument(..., help="Folder to write rules/, data/, robots/ and sweeps/ "
                                 "into (made if needed)."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace files there that differ "
                                   "from the shipped ones (default: refuse, write nothing)."),
):
    """Write the shipped rules/, data/, robots/ and sweeps/ into a folder: the examples of
    README.md and docs/ run from there (an installed wheel carries them, but not in your folder).

    Example: lnhd examples lnhd-examples
    """
    from lnhd_cli.shipped import SHIPPED, copy_examples

    written, kept = copy_examples(folder, overwrite=overwrite, option="examples")
    console.message(f"{written} file{'s' * (written != 1)} written into {folder} "
                    f"({', '.join(f + '/' for f in SHIPPED)})"
                    + (f", {kept} already there" if kept else "")
                    + f"; run the examples of README.md and docs/ from there: cd {folder}")


# ----------------------------------------------------------------------------- pipeline
@app.command()
@_reports_errors
def pipeline(
    out: str = typer.Option("runs/pipeline", "--out", help="Folder for report.md and the rest."),
    quick: bool = typer.Option(False, "--quick", help="Seconds, not minutes: short walks, "
                               "1 seed, few walks per run, 1 held-out scenario."),
    seeds: Optional[int] = typer.Option(None, "--seeds", help="Seeds per comparison "
                                        "(default 10, quick 1)."),
    trials: Optional[int] = typer.Option(None, "--trials", help="Walks per transfer run on the "
                                         "training scenario (default 25, quick 3)."),
    task_walks: Optional[int] = typer.Option(None, "--task-walks", help="Walks per run on each "
                                             "held-out task (default 10, quick 2)."),
    workers: int = typer.Option(2, "--workers", help="Training processes at a time."),
):
    """The whole chain on the shipped rules and data, ending in report.md.

    Build the LNHD start (the expert's rules fused with NFRBs from the demonstrator's log and
    from lnhd's experience logs), train every start (the LNHD start, each source alone, the
    expert with one source, random rules) on each held-out task itself and measure what
    learning costs there (walks to a target, cost of the first walks, falls, with bootstrap
    intervals), then train the LNHD start on the training scenario and walk it on scenarios
    never used in training or tuning.

    Example: lnhd pipeline --quick --out runs/pipeline-quick
    """
    import sys as _sys
    import time

    from lnhd_cli.artifacts import check_out_dir, recording_writes, write_manifest
    from lnhd_cli.knowledge.start import DEMONSTRATION, EXPERT_SOURCES, experience_logs
    from lnhd_cli.experiments.pipeline import (SEEN, TASK_WALKS, TRAINING, UNSEEN, count_runs,
                                            run_pipeline, scenario_path)
    from lnhd_cli.shipped import shipped_path

    n_seeds = seeds if seeds is not None else (1 if quick else 10)
    n_trials = trials if trials is not None else (3 if quick else 25)
    n_walks = task_walks if task_walks is not None else (2 if quick else TASK_WALKS)
    if n_seeds < 1 or n_trials < 1 or n_walks < 1:
        raise InputError("--seeds, --trials and --task-walks must be at least 1")
    if workers < 1:
        raise InputError("--workers must be at least 1")
    out_dir = check_out_dir(out)
    started = time.monotonic()  # minutes of work: a line per stage and run, with the time so far
    runs = count_runs(n_seeds, quick)
    console.message(f"pipeline: {runs} training runs ({n_walks} walks on a held-out task, "
                    f"{n_trials} on {TRAINING}), {workers} at a time, into {out_dir}")
    with console.progress("training runs", runs, lines=True) as advance, \
            recording_writes() as written:
        metrics = run_pipeline(out_dir, seeds=n_seeds, trials=n_trials, task_walks=n_walks,
                               quick=quick, workers=workers, advance=advance,
                               command=_pipeline_command(out, quick, seeds, trials, task_walks),
                               message=lambda text: console.message(
                                   f"{text} ({console.elapsed(started)})"))
    real_out = Path(os.path.realpath(out_dir))  # only what this run wrote, not what was there
    outputs = sorted({str(p.relative_to(real_out)) for p in written
                      if p.is_relative_to(real_out) and p.name != "manifest.json"})
    inputs = {name: str(shipped_path(path)) for name, path in EXPERT_SOURCES.items()}
    inputs["evaluation"] = str(shipped_path("rules/evaluation.yaml"))
    inputs["demonstration"] = str(shipped_path(DEMONSTRATION))
    inputs.update({f"experience_{Path(p).stem}": p for p in experience_logs()})
    for name in (TRAINING, *UNSEEN, *SEEN):
        inputs[f"scenario_{name}"] = str(scenario_path(name))
    write_manifest(out_dir, command=["lnhd", *_sys.argv[1:]], inputs=inputs, outputs=outputs,
                   seed=None)
    met = sum(g["met"] for g in metrics["goals"])
    console.message(f"report: {out_dir / 'report.md'}; {met} of {len(metrics['goals'])} goals met "
                    f"({console.elapsed(started)})")


def _pipeline_command(out: str, quick: bool, seeds, trials, task_walks) -> str:
    """The pipeline's command line as its results file names it (the options that choose its
    figures; --workers does not)."""
    import shlex

    words = ["lnhd", "pipeline", "--out", out] + (["--quick"] if quick else [])
    for option, value in (("--seeds", seeds), ("--trials", trials), ("--task-walks", task_walks)):
        words += [option, str(value)] if value is not None else []
    return shlex.join(words)


# ----------------------------------------------------------------------------- sweep
@app.command()
@_reports_errors
def sweep(
    spec: str = typer.Argument(..., help="Sweep file (YAML): the grid, trials, training and "
                               "evaluation scenarios."),
    out: str = typer.Option(..., "--out", help="Folder for results.csv, summary.md, fusion.png, "
                            "points.json, manifest.json."),
    backend: str = typer.Option("local", "--backend", help="local (a process pool) or ray "
                                "(pip install 'lnhd[ray]'; the cluster at RAY_ADDRESS if set, "
                                "else a local Ray)."),
    workers: Optional[int] = typer.Option(None, "--workers", help="Points at a time (default: "
                                          "the CPUs here; with ray, the cluster's)."),
    resume: bool = typer.Option(False, "--resume", help="Keep the points OUT/points.json holds "
                                "for the same jobs; run the rest (and the failed ones) again."),
    quick: bool = typer.Option(False, "--quick", help="Short scenarios and the file's quick: "
                               "grid, for a check in seconds."),
):
    """Fuse, walk, train and walk again over a grid: which fusion beats the plain mean?

    One point per combination of the file's operators, their parameters (alpha,
    median_a, ...), sources (expert, data, both), seeds, feedback and training
    scenarios; every point walks the evaluation scenarios before and after
    learning. A grid over the file's max_points (10000) is refused. A point that
    fails is recorded and the sweep goes on (exit 1 at the end).

    Example: lnhd sweep sweeps/fusion.yaml --quick --out runs/sweep-quick
    """
    import shlex
    import sys as _sys

    from lnhd_cli.artifacts import check_outputs, read_text, write_manifest
    from lnhd_cli.experiments.sweep import OUTPUTS, check_run, load_sweep, run_sweep, size

    check_run(backend, workers)  # the options first, then the outputs, then the files
    out_dir = check_outputs(folder=out, folder_files=[*OUTPUTS, "manifest.json"])
    if spec == "-":
        raise InputError("a sweep file names files relative to itself: give its path, not '-'")
    text, name = read_text(spec)
    plan = load_sweep(text, name, Path(spec).resolve().parent, quick=quick)
    with console.progress("sweep points", size(plan.spec)) as advance:
        counts = run_sweep(plan, out_dir, backend=backend, workers=workers, resume=resume,
                           advance=advance, message=console.warn,
                           command=shlex.join(["lnhd", "sweep", spec, "--out", out]
                                              + (["--quick"] if quick else [])),
                           options=_sweep_options(plan, quick))
    write_manifest(out_dir, command=["lnhd", *_sys.argv[1:]], inputs=plan.inputs,
                   outputs=list(OUTPUTS), seed=None)
    n = counts.points
    console.message(f"{n} point{'s' * (n != 1)}: {counts.run} run, {counts.skipped} kept "
                    f"from before, {counts.failed} failed; summary: {out_dir / 'summary.md'}")
    if counts.failed:
        raise WorkError(f"{counts.failed} of {counts.points} points failed: their errors "
                        f"are in {out_dir / 'results.csv'}")


def _sweep_options(plan, quick: bool) -> dict:
    """What chooses a sweep's figures, for its results file: the sweep file as loaded, quick,
    and the bytes of every file it reads (the shipped ones are fingerprinted anyway)."""
    import hashlib

    read = {role: hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]
            for role, path in sorted(plan.inputs.items()) if Path(path).is_file()}
    return {"sweep": plan.spec.model_dump(mode="json"), "quick": quick, "files": read}


def main():
    app()


if __name__ == "__main__":
    main()
