"""Checks of command-line option values, shared by every command.

Each raises :class:`InputError` with one line that names the option, so that a
command can check all its options before it reads a file or writes anything. The
checks of values are :mod:`lnhd_cli.fields`' (an option's name serves as the field);
this module adds what only the command line has: lists typed as text, options that
the rest of the command line makes meaningless. Numbers follow the one number rule of
:func:`lnhd_cli.fuzzy.numbers.read_number`: finite, ``nan`` is missing (and an option
is never missing once given).
:func:`given` tells an option typed on the command line from its default, for
options that only make sense together.
"""

from __future__ import annotations

import importlib

from lnhd_cli.errors import FuzzyNumberError, InputError
from lnhd_cli.fields import at_least, choice, each, finite  # noqa: F401 (the checks of values)
from lnhd_cli.fuzzy.numbers import read_number


def seed(value: int | None, option: str = "--seed") -> int | None:
    """A seed: a whole number >= 0 (numpy's Generators take no negative seeds)."""
    return at_least(value, option, 0)


def number_list(text: str | None, option: str, *, count: int | None = None,
                low: float | None = None, high: float | None = None) -> list[float] | None:
    """Comma-separated finite numbers (``1,0.5``); ``count`` of them if given (None passes)."""
    if text is None:
        return None
    values = []
    for part in text.split(","):
        try:
            value = read_number(part)
        except FuzzyNumberError as exc:
            raise InputError(f"{option} {text}: {exc.message}") from None
        if value is None:
            raise InputError(f"{option} {text}: an empty or nan item; give a number for each")
        values.append(value)
    if count is not None and len(values) != count:
        raise InputError(f"{option} {text}: needs {count} numbers (one per rule base), "
                         f"got {len(values)}")
    for value in values:
        finite(value, option, low=low, high=high)
    return values


def refuse(option: str, reason: str, when: bool = True) -> None:
    """An option that the rest of the command line makes meaningless: one line naming it."""
    if when:
        raise InputError(f"{option} {reason}")


def given(name: str) -> bool:
    """Whether the option whose parameter is ``name`` was typed (not left at its default).

    Outside a running command (the library called from Python) nothing counts as given.
    """
    context = click_context()
    if context is None:
        return False
    source = context.get_parameter_source(name)
    return source is not None and source.name in ("COMMANDLINE", "ENVIRONMENT", "PROMPT")


def click_context():
    """The running command's click context, or None outside a command."""
    return _click_globals().get_current_context(silent=True)


def _click_globals():
    """click's context stack, wherever this typer takes click from (its own copy or click)."""
    import typer

    core = next(c.__module__ for c in typer.Context.__mro__
                if c.__module__.endswith(".core") and c.__module__ != "typer.core")
    return importlib.import_module(core.rsplit(".", 1)[0] + ".globals")
