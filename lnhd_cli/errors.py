"""The project's exceptions: one base, flat subclasses, each mapped to an exit code.

``InputError`` and its subclasses mean the user gave something invalid (exit 2);
``WorkError`` means valid input but the work could not be done (exit 1).
"""

from __future__ import annotations

import re
from typing import Callable

_PLAIN_NAME = re.compile(r"[\w./+@%=,:~<>-]+")
_ESCAPES = {ord("\\"): "\\\\", ord("'"): "\\'", ord("\n"): "\\n", ord("\r"): "\\r", ord("\t"): "\\t"}


def shown_name(name: str) -> str:
    """A file name as messages show it: as typed when it is plain, else quoted with its
    line breaks and other control characters escaped (``'a\\nb.yaml'``), so that every
    error stays one line and a name with spaces is not read as two words. A byte that is
    not UTF-8 shows as ``\\xNN`` (``'\\xff.yaml'``): the name as bash's ``$'...'`` types it."""
    if _PLAIN_NAME.fullmatch(name):
        return name
    return f"'{''.join(_escaped(c) for c in name.translate(_ESCAPES))}'"


def _escaped(c: str) -> str:
    """One character of a quoted name: itself if printable, else its escape."""
    code = ord(c)
    if c.isprintable() or c == " ":
        return c
    if 0xDC80 <= code <= 0xDCFF:  # a byte that is not UTF-8, as Python keeps it (surrogateescape)
        return f"\\x{code - 0xDC00:02x}"
    return f"\\x{code:02x}" if code <= 0xFF else f"\\u{code:04x}" if code <= 0xFFFF else f"\\U{code:08x}"


_SURROGATE = re.compile("[\ud800-\udfff]")


def encodable(text: str) -> str:
    """``text`` with every lone surrogate written as its escape (``\\xff`` for a byte of a file
    name that is not UTF-8), so that it can be written as UTF-8. Only a file name (an
    argument, a folder's listing) brings one in: read_text refuses text that is not UTF-8."""
    return _SURROGATE.sub(lambda m: _escaped(m.group()), text)


# Marks the name of another field inside a message (see :func:`mention`): a control character,
# which the text of a file never holds (read_text refuses them) and a file name shows escaped
# (shown_name); in a value typed on the command line it is dropped from the message.
_MENTION = "\x1f"


def mention(field: str) -> str:
    """Another field named inside a message: the library shows its name, the command line its
    option, as for the error's own ``field``::

        InputError(f"and {mention('weights')} both set wavg's weights", field="alpha")

    reads ``alpha and weights both set ...`` from Python, ``--alpha and --weights ...`` on the
    command line.
    """
    return f"{_MENTION}{field}{_MENTION}"


def _named(text: str, name_of: Callable[[str], str | None]) -> str:
    """``text`` with every :func:`mention` replaced by ``name_of(field)`` (or the field)."""
    if _MENTION not in text:
        return text
    parts = text.split(_MENTION)
    return "".join(part if k % 2 == 0 else (name_of(part) or part)
                   for k, part in enumerate(parts))


class LnhdError(Exception):
    """Base of every error lnhd raises on purpose."""

    exit_code = 1

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None,
                 column: int | None = None, path: tuple = (), field: str | None = None):
        super().__init__(message)
        self._template = message  # with the marks of mention()
        self.message = _named(message, lambda field: None)
        self.file = file
        self.line = line  # 1-based
        self.column = column  # 1-based
        self.path = tuple(path)  # location inside a document, resolved to line/column by loaders
        # the library parameter the error is about (``trials``, ``alpha``): the message reads
        # after its name, and the command line puts the option's name there (``--trials``)
        self.field = field

    def located(self, field_name: str | Callable[[str], str | None] | None = None) -> str:
        """One line: ``file:line:column: message`` with whatever location is known; an error
        about a field reads ``NAME message``, NAME ``field_name`` if given, else the field.

        ``field_name`` may also map any field to its name (the command line: to its option),
        for the error's field and the fields its message mentions.
        """
        name_of = field_name if callable(field_name) else (lambda field: None)
        own = field_name if isinstance(field_name, str) else None
        where = ""
        if self.file is not None:
            where = shown_name(self.file)
            if self.line is not None:
                where += f":{self.line}"
                if self.column is not None:
                    where += f":{self.column}"
            where += ": "
        # one line whatever the message quotes (a CSV cell may hold a line break)
        message = _named(self._template, name_of).replace("\r", "\\r").replace("\n", "\\n")
        if self.field is not None:
            message = f"{own or name_of(self.field) or self.field} {message}"
        return encodable(f"{where}{message}")

    def __str__(self) -> str:
        return self.located()


class InputError(LnhdError):
    """Invalid input from the user: files, options, values (exit 2)."""

    exit_code = 2


class RuleBaseError(InputError):
    """A rule base that does not follow docs/formats.md ("Rule bases")."""


class FuzzyNumberError(InputError):
    """Text that is not a fuzzy number in the notation of docs/formats.md ("Fuzzy numbers")."""


class DataError(InputError):
    """A sensor log that does not follow docs/formats.md ("Sensor logs")."""


class ScenarioError(InputError):
    """A scenario file that does not follow docs/formats.md ("Scenarios")."""


class RobotError(InputError):
    """A URDF or robot file in which lnhd finds no biped it can walk (see docs/biped.md,
    "Your own robot", and docs/formats.md, "Robot files")."""


class MismatchError(InputError):
    """Rule bases that should share variables and terms but do not."""


class WorkError(LnhdError):
    """Valid input, but the work failed (exit 1)."""


class LibraryWarning(UserWarning):
    """What a library below lnhd said that the user should see (PyBullet's warnings while it
    loads a robot): the command line shows it as one ``warning:`` line on stderr."""


class SimulationError(WorkError):
    """The simulation could not run to its end."""


class SweepError(InputError):
    """A sweep file (``lnhd sweep``) that does not follow its format."""
