"""Checks of a library parameter's value (a *field*: ``alpha``, ``trials``, ``backend``).

Each raises :class:`InputError` with ``field`` set, so that the message reads after the
field's name from Python (``alpha 1.5: must be in [0, 1]``) and after the option of the
running command on the command line (``--alpha 1.5: must be in [0, 1]``); the library
never names an option. Numbers follow the one number rule of
:func:`lnhd_cli.fuzzy.numbers.read_number`: finite, and ``nan`` is missing (never a value).
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

from lnhd_cli.errors import InputError
from lnhd_cli.fuzzy.numbers import format_number


def shown(value) -> str:
    """A value as messages show it (numbers without a trailing ``.0``)."""
    if isinstance(value, float):
        return format_number(value) if math.isfinite(value) else str(value)
    return str(value)


def span(low: float | None, high: float | None, low_open: bool = False,
         high_open: bool = False) -> str:
    """An interval as messages show it: ``[0, 1]``, ``(0, inf]``."""
    left, right = "(" if low_open else "[", ")" if high_open else "]"
    return (f"{left}{shown(float(low)) if low is not None else '-inf'}, "
            f"{shown(float(high)) if high is not None else 'inf'}{right}")


def finite(value: float | None, field: str, *, low: float | None = None,
           high: float | None = None, low_open: bool = False,
           high_open: bool = False) -> float | None:
    """``value`` unchanged if it is finite and inside the bounds (None passes: not given)."""
    if value is None:
        return None
    if not math.isfinite(value):
        raise InputError(f"{shown(value)}: must be a finite number", field=field)
    too_low = low is not None and (value <= low if low_open else value < low)
    too_high = high is not None and (value >= high if high_open else value > high)
    if too_low or too_high:
        raise InputError(f"{shown(value)}: must be in {span(low, high, low_open, high_open)}",
                         field=field)
    return value


def each(values: Iterable[float] | None, field: str, **bounds) -> None:
    """:func:`finite` on every value of a repeated field."""
    for value in values or ():
        finite(value, field, **bounds)


def at_least(value: int | None, field: str, minimum: int) -> int | None:
    """A whole number that must be >= ``minimum`` (None passes)."""
    if value is not None and value < minimum:
        raise InputError(f"{value}: must be at least {minimum}", field=field)
    return value


def choice(value: str | None, field: str, choices: Sequence[str]) -> str | None:
    """``value`` in lower case if it is one of ``choices`` (case-insensitive; None passes)."""
    if value is None:
        return None
    if value.lower() not in [c.lower() for c in choices]:
        raise InputError(f"{value}: use {alternatives(choices)}", field=field)
    return value.lower()


def alternatives(choices: Sequence[str]) -> str:
    """``a, b or c``."""
    choices = list(choices)
    return choices[0] if len(choices) == 1 else f"{', '.join(choices[:-1])} or {choices[-1]}"
