"""The ``lnhd`` command line: a thin typer layer over the library.

Every command maps the library's errors to one line on stderr (file:line:column:
message) and an exit code: 2 for bad input, 1 for failed work. ``--debug``
shows the traceback. Heavy modules (pybullet, scipy, matplotlib) are imported
inside the commands that need them.
"""

from __future__ import annotations

import functools
import json
import sys
import traceback
from pathlib import Path
from typing import List, Optional

import typer

from lnhd_cli import __version__, console
from lnhd_cli.errors import InputError, LnhdError

app = typer.Typer(
    add_completion=False, no_args_is_help=True, rich_markup_mode=None,
    help="lnhd: fuzzy rules from experts and sensor logs, fused, and learned on a PyBullet biped.\n\n"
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
    """Turn the library's exceptions into one stderr line and the FORMAT.md exit code."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except typer.Exit:
            raise
        except LnhdError as exc:
            if _state["debug"]:
                traceback.print_exc()
            typer.echo(f"error: {exc.located()}", err=True)
            raise typer.Exit(exc.exit_code) from None
        except KeyboardInterrupt:
            typer.echo("error: interrupted", err=True)
            raise typer.Exit(130) from None
        except Exception as exc:  # a bug: say so plainly, details with --debug
            if _state["debug"]:
                traceback.print_exc()
            typer.echo(f"error: internal error: {type(exc).__name__}: {exc} "
                       "(run with --debug for the traceback)", err=True)
            raise typer.Exit(1) from None

    return wrapper


def _load_rules(path: str):
    from lnhd_cli.artifacts import read_text
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    text, name = read_text(path)
    return load_rule_base(text, name), text


def _single_stdin(paths: list[str]) -> None:
    if sum(p == "-" for p in paths) > 1:
        raise InputError("standard input ('-') can be read only once")


# ----------------------------------------------------------------------------- schema
@app.command()
@_reports_errors
def schema():
    """Print the JSON Schema of the rule-base YAML format.

    Example: lnhd schema > lnhd-rules.schema.json
    """
    from lnhd_cli.fuzzy.rulebase import rule_base_json_schema

    typer.echo(json.dumps(rule_base_json_schema(), indent=2))


# ----------------------------------------------------------------------------- check
@app.command()
@_reports_errors
def check(
    rules: List[str] = typer.Argument(..., help="Rule-base YAML files ('-' for stdin)."),
    as_json: bool = typer.Option(False, "--json", help="Print the reports as JSON on stdout."),
):
    """Validate rule bases; report completeness (uncovered cells) and consistency.

    Exit 0 when every file is valid (gaps and conflicts are reported, not errors).

    Example: lnhd check rules/sagittal_expert.yaml rules/frontal_expert.yaml --json
    """
    from lnhd_cli.fuzzy.check import check_report, format_report

    _single_stdin(rules)
    reports = []
    for path in rules:
        rule_base, _ = _load_rules(path)
        reports.append(check_report(rule_base, "<stdin>" if path == "-" else path))
    if as_json:
        typer.echo(json.dumps(reports if len(reports) > 1 else reports[0], indent=2))
    else:
        typer.echo("\n".join(format_report(r) for r in reports))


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

    Example: lnhd infer rules/sagittal_expert.yaml data/sagittal_dd.csv -o out.csv
    """
    import numpy as np

    from lnhd_cli.artifacts import read_text, write_output
    from lnhd_cli.fuzzy.engine import Engine
    from lnhd_cli.fuzzy.numbers import format_number
    from lnhd_cli.knowledge.logs import read_numeric_table, split_header

    _single_stdin([rules, inputs])
    rule_base, _ = _load_rules(rules)
    text, name = read_text(inputs)
    _, header, table, _ = read_numeric_table(text, name)
    missing = [n for n in rule_base.input_names if n not in header]
    if missing:
        raise InputError(f"missing input column{'s' if len(missing) > 1 else ''} "
                         f"{', '.join(missing)} (columns are {', '.join(header)})", file=name)
    x = table[:, [header.index(n) for n in rule_base.input_names]]
    values = Engine(rule_base)(x) if len(x) else np.zeros(0)
    out_name = rule_base.output.name
    if out_name in header:
        out_name = f"{out_name}_inferred"
        console.warn(f"{name} already has a column {rule_base.output.name}; "
                     f"the result is written as {out_name}")
    _, _, body, _ = split_header(text, name)
    rows = [line for line in body.splitlines() if line.strip()]
    lines = [",".join(header + [out_name])]
    lines += [f"{row},{'' if np.isnan(v) else format_number(v)}" for row, v in zip(rows, values)]
    unfired = int(np.isnan(values).sum())
    if unfired:
        console.warn(f"no rule fired (or an input was missing) on {unfired} of {len(values)} rows: "
                     "their output cell is empty")
    write_output(output, "\n".join(lines) + "\n")


def main():
    app()


if __name__ == "__main__":
    main()
