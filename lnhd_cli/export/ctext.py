"""C text: numbers as literals that read back as the same value, names as identifiers,
tables as arrays, comments that cannot end early.

Every number lnhd computed is written so that the C compiler reads back the very value
(the shortest decimal that round-trips, as :func:`~lnhd_cli.fuzzy.numbers.format_number`
writes rule files); with ``float`` it is the nearest float to lnhd's double, written with
``f``.
"""

from __future__ import annotations

import keyword
import math
import re
import textwrap
from dataclasses import dataclass

import numpy as np

# C99's keywords and the names <math.h> may define as functions or macros: a generated name
# never equals one (a parameter called `exp` would hide the function)
_RESERVED = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while", "_Bool", "_Complex", "_Imaginary",
    "exp", "log", "pow", "sqrt", "cos", "sin", "tan", "fabs", "floor", "ceil", "fmin", "fmax",
    "round", "trunc", "y0", "y1", "yn", "j0", "j1", "jn", "gamma", "erf", "erfc", "nan",
    "isnan", "isinf", "signbit", "real", "main", "class", "new", "delete", "this", "template",
    "namespace", "operator", "bool", "true", "false", "private", "public", "protected",
}
_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


def identifier(text: str, fallback: str) -> str:
    """``text`` as a C identifier: other characters become ``_``, runs of ``_`` one, a name
    that does not start with a letter gets ``fallback`` in front, a reserved one a ``_``
    after it (C and C++ reserve names with ``__`` or a leading ``_``)."""
    name = re.sub(r"_+", "_", re.sub(r"[^A-Za-z0-9_]", "_", text)).strip("_")
    if not name or not name[0].isalpha():
        name = f"{fallback}_{name}".rstrip("_")
    if name in _RESERVED or keyword.iskeyword(name):
        name += "_"
    return name


def is_identifier(text: str) -> bool:
    """A plain C identifier: a letter, then letters, digits and single ``_`` (no ``__``, which
    C++ reserves, and no ``_`` at the end, which a generated suffix would double)."""
    return bool(_IDENTIFIER.fullmatch(text)) and "__" not in text and not text.endswith("_") \
        and text not in _RESERVED


def comment(text: str) -> str:
    """Text safe inside ``/* */``: one line, no ``*/`` (nor ``/*``, which -Wcomment flags)."""
    text = " ".join(str(text).split())
    return text.replace("*/", "* /").replace("/*", "/ *")


def block(paragraphs: list[str], width: int = 92) -> str:
    """A ``/* ... */`` comment of the paragraphs, each wrapped to ``width``; a paragraph
    starting with spaces keeps them (a list item) and indents its next lines."""
    lines = []
    for paragraph in paragraphs:
        indent = " " * (len(paragraph) - len(paragraph.lstrip()))
        lines += textwrap.wrap(comment(paragraph), width - 3, initial_indent=indent,
                               subsequent_indent=indent + ("  " if indent else ""),
                               break_on_hyphens=False) or [""]
    return "\n".join(("/* " if k == 0 else " * ") + line for k, line in enumerate(lines)).replace(
        " * \n", " *\n") + "\n */"


@dataclass(frozen=True)
class Real:
    """The floating-point type of an export: ``double`` (lnhd's own) or ``float`` (single precision)."""

    name: str  # "double" or "float"

    @property
    def single(self) -> bool:
        return self.name == "float"

    def value(self, v: float) -> float:
        """``v`` as this type holds it (a double rounded to the nearest float)."""
        return float(np.float32(v)) if self.single else float(v)

    def literal(self, v: float) -> str:
        """A C literal of ``v`` in this type: the shortest decimal that reads back the same."""
        v = float(v)
        if math.isnan(v):
            return "NAN"
        if math.isinf(v):
            return "HUGE_VAL" if v > 0 and not self.single else (
                "HUGE_VALF" if v > 0 else ("-HUGE_VALF" if self.single else "-HUGE_VAL"))
        if self.single:
            text = str(np.float32(v))  # the shortest decimal that reads back as that float
        else:
            text = repr(v)
        if "e" not in text and "." not in text:
            text += ".0"
        if self.single:
            text += "f"
        return text

    def array(self, values) -> str:
        """The values as the initializer of an array of this type, six to a line."""
        return _rows([self.literal(v) for v in values], 6)


def integers(values) -> str:
    """Whole numbers as the initializer of an array, twenty to a line."""
    return _rows([str(int(v)) for v in values], 20)


def _rows(items: list[str], per_line: int) -> str:
    if not items:
        return "{0}"
    lines = [", ".join(items[k:k + per_line]) for k in range(0, len(items), per_line)]
    if len(lines) == 1:
        return "{" + lines[0] + "}"
    return "{\n    " + ",\n    ".join(lines) + "\n}"


def index_type(largest: int) -> str:
    """The smallest unsigned C type that holds every index up to ``largest``."""
    if largest <= 255:
        return "unsigned char"
    if largest <= 65535:
        return "unsigned short"
    return "unsigned long"
