"""Rule bases as C: one function per rule base, named after its file.

One rule base read from ``sagittal.yaml`` gives ``sagittal.c`` and ``sagittal.h`` with
``double sagittal_eval(double X, double DX)``; several give ``lnhd.c`` and ``lnhd.h`` with
``lnhd_sagittal_eval``, ``lnhd_frontal_eval``, ...; a ``prefix`` names the files and
starts every name instead.
"""

from __future__ import annotations

from pathlib import Path

from lnhd_cli.errors import InputError
from lnhd_cli.export.cfile import CExport, header_text, source_text
from lnhd_cli.export.crules import RuleBaseC
from lnhd_cli.export.ctext import Real, identifier, is_identifier
from lnhd_cli.fuzzy.rulebase import RuleBase
from lnhd_cli.shipped import shipped_root

PRECISIONS = ("double", "float")
DEFAULT_PREFIX = "lnhd"


def check_prefix(prefix: str | None) -> None:
    """An InputError (field ``prefix``) unless ``prefix`` can start C names and name files."""
    if prefix is not None and not is_identifier(prefix):
        raise InputError(f"{prefix!r} is not a C identifier (a letter, then letters, digits and "
                         "single underscores, not ending in one; no C keyword)", field="prefix")


def stems(sources: list[str]) -> list[str]:
    """Distinct C names for rule bases read from ``sources`` (file names; ``-``: stdin), from
    their stems; a name two files share is numbered (``sagittal_2``)."""
    names: list[str] = []
    for source in sources:
        name = identifier("stdin" if source == "-" else Path(source).stem, "rules")
        base, k = name, 1
        while name.lower() in (n.lower() for n in names):
            k += 1
            name = f"{base}_{k}"
        names.append(name)
    return names


def symbols(sources: list[str], prefix: str | None, *, always_prefixed: bool) -> tuple[str, list[str]]:
    """(file name, each rule base's symbol): one rule base alone is named by ``prefix`` or
    its stem; otherwise every symbol is ``prefix_stem``."""
    check_prefix(prefix)
    names = stems(sources)
    if len(names) == 1 and not always_prefixed:
        return prefix or names[0], [prefix or names[0]]
    prefix = prefix or DEFAULT_PREFIX
    return prefix, [f"{prefix}_{name}" for name in names]


def file_name(sources: list[str], prefix: str | None, *, controller: bool = False) -> str:
    """The name of the files (NAME.c, NAME.h) an export of rule bases read from ``sources``
    writes: ``prefix``, else the one rule base's stem (``lnhd`` for several, or a controller)."""
    if controller:
        check_prefix(prefix)
        return prefix or DEFAULT_PREFIX
    return symbols(sources, prefix, always_prefixed=False)[0]


def prepared(rule_bases: list[RuleBase], sources: list[str], names: list[str],
             precision: str) -> list[RuleBaseC]:
    """Each rule base with its engine, checked for a C form (a located error if not)."""
    if precision not in PRECISIONS:
        raise InputError(f"{precision!r}: use {' or '.join(PRECISIONS)}", field="precision")
    real = Real(precision)
    return [RuleBaseC(base, name, shown_source(source), real)
            for base, source, name in zip(rule_bases, sources, names)]


def shown_source(path: str) -> str:
    """A rule file as the comments name it: a shipped one from the shipped folder
    (``rules/start/sagittal.yaml``), any other as given."""
    if path == "-":
        return "<stdin>"
    try:
        return Path(path).resolve().relative_to(shipped_root()).as_posix()
    except ValueError:
        return path


def export_rules(rule_bases: list[RuleBase], sources: list[str], *, prefix: str | None = None,
                 precision: str = "double") -> CExport:
    """The C of ``rule_bases`` (read from ``sources``, which name them): a ``NAME_eval``
    per rule base, in ``precision`` (``double`` or ``float``)."""
    if not rule_bases:
        raise InputError("nothing to export: give at least one rule base")
    name, names = symbols(sources, prefix, always_prefixed=False)
    bases = prepared(rule_bases, sources, names, precision)
    provenance = ["from"] + [b.source for b in bases]
    body = "\n".join(base.header() for base in bases)
    return CExport(name, header_text(name, provenance, body, bases[0].real),
                   source_text(name, provenance, bases, bases[0].real))
