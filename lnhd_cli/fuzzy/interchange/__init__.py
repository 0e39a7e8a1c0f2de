"""Rule bases to and from other tools: fuzzylite's FLL and MATLAB's .fis.

:func:`read_rule_base` turns the text of a YAML, FLL or FIS file into a
:class:`Source`: the :class:`~lnhd_cli.fuzzy.rulebase.RuleBase` plus, for every
part of it (a variable, a term, a rule, an inference option), the line and
column it came from. :func:`write_rule_base` writes a source in any of the three
formats; what the target cannot express is refused with a
:class:`~lnhd_cli.errors.RuleBaseError` located in the *source* file, and what it
can only approximate comes back as warning lines.

Nothing is converted into something that infers differently inside the
variables' ranges: each shape's class (:mod:`lnhd_cli.fuzzy.shapes`) says how it
travels, and docs/interchange.md ("What does not convert") what does not.
What the FLL and .fis converters share is in :mod:`.source`.
"""

from __future__ import annotations

import re
from pathlib import PurePath

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.interchange.source import Source

__all__ = ["FORMATS", "Source", "detect_format", "format_of_path", "read_rule_base",
           "write_rule_base"]

FORMATS = ("yaml", "fll", "fis")
_EXTENSIONS = {".yaml": "yaml", ".yml": "yaml", ".fll": "fll", ".fis": "fis"}


def format_of_path(path: str) -> str | None:
    """The format an extension names, or None."""
    return _EXTENSIONS.get(PurePath(path).suffix.lower())


def detect_format(path: str, text: str) -> str:
    """The format of an input file: from its extension, else from its first lines."""
    by_name = format_of_path(path) if path != "-" else None
    if by_name:
        return by_name
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped or stripped[0] in "#%":
            continue
        if stripped.lower().startswith("[system]"):
            return "fis"
        if re.match(r"(Engine|InputVariable|OutputVariable|RuleBlock)\s*:", stripped):
            return "fll"
        return "yaml"
    return "yaml"


def read_rule_base(text: str, file: str, fmt: str, output_variable: str | None = None) -> Source:
    """Text in ``fmt`` -> :class:`Source`; a malformed file is a located RuleBaseError.

    ``output_variable`` picks one output of an FLL or .fis file that has several (its
    rules that conclude nothing about it are left out: they take no part in its inference).
    """
    if fmt == "yaml":
        if output_variable is not None:
            raise InputError("picks an output of an FLL or .fis file; a YAML rule base has one",
                             field="output_variable")
        return _read_yaml(text, file)
    if fmt == "fll":
        from lnhd_cli.fuzzy.interchange.fll import read_fll

        return read_fll(text, file, output_variable)
    if fmt == "fis":
        from lnhd_cli.fuzzy.interchange.fis import read_fis

        return read_fis(text, file, output_variable)
    raise InputError(f"unknown format '{fmt}': use {', '.join(FORMATS)}")


def write_rule_base(source: Source, fmt: str) -> tuple[str, list[str]]:
    """The rule base of ``source`` as ``fmt`` text, and warnings for what is approximated."""
    if fmt == "yaml":
        return source.rule_base.to_yaml(), []
    if fmt not in ("fll", "fis"):
        raise InputError(f"unknown format '{fmt}': use {', '.join(FORMATS)}")
    if fmt == "fll":
        from lnhd_cli.fuzzy.interchange.fll import write_fll as write
    else:
        from lnhd_cli.fuzzy.interchange.fis import write_fis as write
    text, warnings = write(source)
    mirror = source.rule_base.output.mirror
    if mirror is not None:
        warnings.append(f"mirror: {mirror}: the other tool evaluates the rules as written; "
                        "the mirroring is lnhd's controller's (kept in the lnhd comment)")
    return text, warnings


def _read_yaml(text: str, file: str) -> Source:
    from lnhd_cli.fuzzy.rulebase import load_rule_base

    rule_base = load_rule_base(text, file)
    _, marks = rule_base._source
    # rules from the table have no line of their own: point at the table
    written = sum(1 for key in marks if len(key) == 2 and key[0] == "rules")
    for index in range(written, len(rule_base.rules)):
        if ("table",) in marks:
            marks[("rules", index)] = marks[("table",)]
    return Source(rule_base, file, "yaml")
