import os
from pathlib import Path

import pytest
from hypothesis import settings
from typer.testing import CliRunner

from lnhd_cli.cli import app

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("MPLBACKEND", "Agg")

# No per-example deadline: a deadline measures the machine's load, not the code.
settings.register_profile("lnhd", deadline=None)
settings.load_profile("lnhd")


@pytest.fixture
def root() -> Path:
    return ROOT


@pytest.fixture
def run():
    """Call the CLI as a user would: run(*args, input=None) -> result with exit_code, stdout, stderr."""
    runner = CliRunner()

    def invoke(*args, input=None):
        return runner.invoke(app, [str(a) for a in args], input=input, catch_exceptions=False,
                             prog_name="lnhd")

    return invoke


@pytest.fixture(scope="module")
def run_fast():
    """As ``run``, with the click command built once: typer rebuilds it on every call (about
    20 ms), which dominates tables of hundreds of quick cases."""
    import typer.main
    import typer.testing

    command = typer.main.get_command(app)
    runner = CliRunner()
    saved = getattr(typer.testing, "_get_command", None)
    typer.testing._get_command = lambda _app: command
    try:
        yield lambda *args, input=None: runner.invoke(app, [str(a) for a in args], input=input,
                                                       catch_exceptions=False)
    finally:
        typer.testing._get_command = saved


def rule_base_text(inputs: dict, output: tuple, rules: list[str], inference: dict | None = None) -> str:
    """A small rule base in YAML, for tests."""
    lines = ["lnhd: 1", "name: test", "kind: DR", "inputs:"]
    for name, (lo, hi, terms) in inputs.items():
        lines.append(f"  {name}:")
        lines.append(f"    range: [{lo}, {hi}]")
        lines.append(_terms(terms))
    out_name, (lo, hi, terms) = output
    lines += ["outputs:", f"  {out_name}:", f"    range: [{lo}, {hi}]", _terms(terms)]
    if inference:
        lines.append("inference:")
        lines += [f"  {k}: {v}" for k, v in inference.items()]
    lines.append("rules:")
    lines += [f"  - {r}" for r in rules]
    return "\n".join(lines) + "\n"


def _terms(terms) -> str:
    if isinstance(terms, dict):
        return "    terms:\n" + "\n".join(f"      {k}: {v}" for k, v in terms.items())
    return f"    terms: [{', '.join(terms)}]"
