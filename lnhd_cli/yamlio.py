"""YAML in and out: the one loader for every YAML file lnhd reads, and canonical output.

Only plain data is read: mappings, sequences, strings, numbers, ``true``/``false``
and ``null``. Refused with the line and column: aliases and anchors (a few
hundred bytes of nested aliases expand to gigabytes), tags other than the
standard ones (``!!str`` and friends), nesting deeper than ``MAX_DEPTH``, files
over ``MAX_BYTES`` (counted in bytes), merge keys (``<<``), numbers that are not
finite (``.inf``, ``.nan``, ``1e400``) and duplicate keys (which PyYAML would
silently merge), also keys that differ in YAML but not once read as text (``1``
and ``'1'``). Loading keeps the line and column of every mapping key and sequence
item, so a validation error deep in a document can name where it is. Scalars are
resolved by YAML 1.2's core schema on libyaml's parser (PyYAML resolves YAML
1.1's): only ``true``/``false`` are booleans (a term called ``NO`` or ``ON`` stays
a name), dates stay text, ``1e-3`` is a number, ``0101`` is 101 and ``1_000``,
``1:30``, ``0b101`` are text. Models are validated strictly: a number field takes
a number, not ``true`` nor a quoted string.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict

from lnhd_cli.errors import InputError

Marks = dict[tuple, tuple[int, int]]

MAX_DEPTH = 64
MAX_BYTES = 8 * 1024 * 1024
# nodes (keys, scalars, lists, mappings) in one file: loading takes some 25 microseconds a
# node, so 8 MB of short values would take a minute; half a million holds a rule table of
# 707 x 707 cells, the largest whose cells lnhd's checks enumerate (MAX_CELLS, counted twice)
MAX_NODES = 500_000
_STANDARD = "tag:yaml.org,2002:"
_PLAIN_TAGS = {_STANDARD + t for t in ("str", "int", "float", "bool", "null", "seq", "map")}


class _Refused(yaml.MarkedYAMLError):
    """YAML that is valid but not plain data."""


class _PlainComposer(yaml.composer.Composer):
    """PyYAML's composer, refusing aliases, anchors, tags, depth and more than MAX_NODES
    nodes as it builds them."""

    _depth = 0
    _nodes = 0

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            raise _Refused(problem=f"YAML aliases (*{event.anchor}) are not allowed: write the "
                           "value out", problem_mark=event.start_mark)
        if getattr(event, "anchor", None) is not None:
            raise _Refused(problem=f"YAML anchors (&{event.anchor}) are not allowed",
                           problem_mark=event.start_mark)
        tag = getattr(event, "tag", None)
        if tag not in (None, "!") and tag not in _PLAIN_TAGS:
            shown = "!!" + tag[len(_STANDARD):] if tag.startswith(_STANDARD) else tag
            raise _Refused(problem=f"YAML tag '{shown}' is not allowed: plain data only",
                           problem_mark=event.start_mark)
        self._nodes += 1
        if self._nodes > MAX_NODES:
            raise _Refused(problem=f"more than {MAX_NODES:,} YAML nodes (keys and values): lnhd "
                           "reads at most that many in one file", problem_mark=event.start_mark)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Refused(problem=f"nesting deeper than {MAX_DEPTH} levels",
                               problem_mark=event.start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


try:  # libyaml's parser when PyYAML has it (ten times faster); the composer stays ours
    from yaml._yaml import CParser as _Parser
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    _Parser = None


if _Parser is not None:
    class _Loader(_PlainComposer, yaml.constructor.SafeConstructor, yaml.resolver.Resolver, _Parser):
        def __init__(self, stream):
            _Parser.__init__(self, stream)
            _PlainComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
else:  # pragma: no cover
    class _Loader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser, _PlainComposer,
                  yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
        def __init__(self, stream):
            yaml.reader.Reader.__init__(self, stream)
            yaml.scanner.Scanner.__init__(self)
            yaml.parser.Parser.__init__(self)
            _PlainComposer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)


# YAML 1.2's core schema (yaml.org/spec/1.2.2, 10.3.2), not PyYAML's YAML 1.1: no yes/no/on/off
# booleans, no dates, no '1_000', '1:30' (base 60), '0b101' or '0101' as octal ('0101' is
# 101, '0o145' is octal, '0x65' hex); '1e-3' is a float. First match wins, ints before floats.
_CORE = [
    ("null", r"(?:~|null|Null|NULL|)", "~nN"),
    ("bool", r"(?:true|True|TRUE|false|False|FALSE)", "tTfF"),
    ("int", r"(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)", "-+0123456789"),
    ("float", r"(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
              r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))", "-+.0123456789"),
]
_CORE_RE = {tag: re.compile(f"^{pattern}$") for tag, pattern, _ in _CORE}
_Loader.yaml_implicit_resolvers = {}
for _tag, _pattern, _first in _CORE:
    _Loader.add_implicit_resolver(_STANDARD + _tag, _CORE_RE[_tag], list(_first) + (
        [""] if _tag == "null" else []))
# '<<' still resolves as a merge key, so that it is refused by name rather than read as text
_Loader.add_implicit_resolver(_STANDARD + "merge", re.compile(r"^(?:<<)$"), ["<"])


def _core_scalar(tag: str):
    """A constructor reading a scalar by the core schema's ``tag`` rule, also when the tag is
    written out (``!!int 1_0`` is refused, not read as PyYAML's 10)."""
    expected = {"int": "a whole number", "float": "a number", "bool": "true or false",
                "null": "null"}[tag]

    def construct(loader, node):
        text = loader.construct_scalar(node)
        if not _CORE_RE[tag].match(text):
            raise yaml.constructor.ConstructorError(None, None, f"'{text}' is not {expected}",
                                                    node.start_mark)
        if tag == "null":
            return None
        if tag == "bool":
            return text.lower() == "true"
        if tag == "int":
            base = {"0o": 8, "0x": 16}.get(text[:2])
            return int(text[2:], base) if base else int(text, 10)  # '010' is ten
        lowered = text.lower()
        if lowered.endswith(".inf"):
            return -math.inf if text.startswith("-") else math.inf
        return math.nan if lowered == ".nan" else float(text)

    return construct


for _tag in ("null", "bool", "int", "float"):
    _Loader.add_constructor(_STANDARD + _tag, _core_scalar(_tag))


def _line_column(text: str, index: int) -> tuple[int, int]:
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


def load_with_marks(text: str, *, file: str, error: type[InputError] = InputError,
                    allow_empty: bool = False) -> tuple[Any, Marks]:
    """Parse one YAML document into plain Python data and a map path -> (line, column).

    An empty document (nothing but blanks and comments) is an error, or None with ``allow_empty``.
    """
    # the limit counts bytes: a character may take up to four in UTF-8
    if len(text) > MAX_BYTES or (4 * len(text) > MAX_BYTES and len(text.encode("utf-8")) > MAX_BYTES):
        raise error(f"larger than {MAX_BYTES // (1024 * 1024)} MB: not a file lnhd reads",
                    file=file)
    loader = _Loader(text)
    try:
        try:
            node = loader.get_single_node()
        except _Refused as exc:
            mark = exc.problem_mark
            raise error(exc.problem, file=file, line=mark.line + 1, column=mark.column + 1) from None
        except yaml.reader.ReaderError as exc:
            line, column = _line_column(text, exc.position)
            character = exc.character if isinstance(exc.character, int) else ord(exc.character)
            raise error(f"character 0x{character:x} is not allowed in YAML", file=file,
                        line=line, column=column) from None
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark or exc.context_mark
            problem = exc.problem or exc.context or "invalid YAML"
            if problem == "but found another document":
                problem = "a second document (---): a file holds one"
            raise error(f"YAML syntax error: {problem}", file=file,
                        line=mark.line + 1 if mark else None,
                        column=mark.column + 1 if mark else None) from None
        except yaml.YAMLError as exc:
            raise error(f"YAML syntax error: {exc}", file=file) from None
        if node is None:
            if allow_empty:
                return None, {}
            raise error("the file is empty", file=file, line=1, column=1)
        marks: Marks = {}
        data = _construct(loader, node, (), marks, file, error)
    finally:
        loader.dispose()
    return data, marks


def _construct(loader, node, path, marks, file, error):
    marks.setdefault(path, (node.start_mark.line + 1, node.start_mark.column + 1))
    if isinstance(node, yaml.MappingNode):
        result = {}
        written: dict[str, tuple[str, int]] = {}  # a key as text (JSON's view) -> as written, line
        for key_node, value_node in node.value:
            where = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
            if key_node.tag == _STANDARD + "merge":
                raise error("YAML merge keys (<<) are not allowed", file=file,
                            line=where[0], column=where[1])
            if not isinstance(key_node, yaml.ScalarNode):
                raise error("a mapping key must be a plain value", file=file,
                            line=where[0], column=where[1])
            key = _scalar(loader, key_node, file, error)
            # 1 and '1' are two keys in YAML but one once the data is read as text (validation
            # goes through JSON, where every key is text): one would silently replace the other
            as_text, as_written = _key_text(key), _written(key_node)
            if as_text in written or key in result:  # Python too takes 1, 1.0 and true as one
                before, line = written.get(as_text) or next(
                    w for k, w in zip(result, written.values()) if k == key)
                again = "" if before == as_written else f" (line {line} has it as {before})"
                raise error(f"duplicate key {as_written}{again}", file=file, line=where[0],
                            column=where[1])
            written[as_text] = (as_written, where[0])
            marks[path + (key,)] = where
            result[key] = _construct(loader, value_node, path + (key,), marks, file, error)
        return result
    if isinstance(node, yaml.SequenceNode):
        return [_construct(loader, item, path + (i,), marks, file, error)
                for i, item in enumerate(node.value)]
    return _scalar(loader, node, file, error)


def _key_text(key) -> str:
    """A key as JSON writes it (every JSON key is text)."""
    return key if isinstance(key, str) else json.dumps(key)


def _written(node) -> str:
    """A key as the file writes it: quoted when it is quoted there or plain text."""
    return f"'{node.value}'" if node.style in ("'", '"') or node.tag == _STANDARD + "str" else node.value


def _scalar(loader, node, file, error):
    try:
        value = loader.construct_object(node, deep=True)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or node.start_mark
        raise error(f"{exc.problem}", file=file, line=mark.line + 1, column=mark.column + 1) from None
    if isinstance(value, float) and not math.isfinite(value):
        raise error(f"'{node.value}' is not a finite number", file=file,
                    line=node.start_mark.line + 1, column=node.start_mark.column + 1)
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 2 ** 63:
        raise error(f"'{node.value}' is too large a number", file=file,
                    line=node.start_mark.line + 1, column=node.start_mark.column + 1)
    return value


def locate(marks: Marks, path: tuple) -> tuple[int | None, int | None]:
    """Line and column of the deepest known node on ``path``."""
    path = tuple(path)
    while path and path not in marks:
        path = path[:-1]
    return marks.get(path, (None, None))


class StrictModel(BaseModel):
    """The base of every model a file is validated against (:func:`validate`): an unknown
    key is refused; a field with an alias (a rule's ``if``) also takes its own name."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)


def validate(model, data, marks: Marks, *, file: str, error: type[InputError]):
    """``model.model_validate(data)``, a pydantic error turned into one located ``error``."""
    from pydantic import ValidationError

    try:
        # through JSON, strictly: numbers must be numbers (not true, not "0.5"), lists may be tuples
        return model.model_validate_json(json.dumps(data), strict=True)
    except ValidationError as exc:
        # the most specific error: for a union (a rule is text or a mapping) the member the
        # data was meant as fails deepest
        errors = exc.errors()
        err = max(errors, key=lambda e: len(_document_path(data, e["loc"])))
        loc = _document_path(data, err["loc"])
        line, column = locate(marks, loc)
        where = ".".join(str(p) for p in loc) or "document"
        raise error(f"{where}: {_message(err)}", file=file, line=line, column=column) from None


_TYPE_TAGS = {"str", "int", "float", "bool", "list", "dict", "tuple", "RuleMappingFile"}


def _document_path(data, loc) -> tuple:
    """The parts of a pydantic location that are keys or indexes in the document.

    pydantic also names union members in locations ("str", "RuleMappingFile"); those
    are not in the data and are dropped. A missing field keeps its name at the end.
    """
    path, node = [], data
    for part in loc:
        if isinstance(node, dict) and part in node:
            path.append(part)
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            path.append(part)
            node = node[part]
        elif (part == loc[-1] and isinstance(node, dict) and isinstance(part, str)
              and part not in _TYPE_TAGS and "[" not in part):
            path.append(part)  # a missing field: name it
    return tuple(path)


_EXPECTED = {"float_type": "a number", "float_parsing": "a number", "int_type": "a whole number",
             "int_from_float": "a whole number", "int_parsing": "a whole number",
             "string_type": "text", "bool_type": "true or false", "list_type": "a list",
             "tuple_type": "a list", "dict_type": "a mapping", "model_type": "a mapping",
             "model_attributes_type": "a mapping", "finite_number": "a finite number"}


def _shown(value) -> str:
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _message(err: dict) -> str:
    if err["type"] in _EXPECTED:
        return f"expected {_EXPECTED[err['type']]}, got {_shown(err.get('input'))}"
    if err["type"] == "extra_forbidden":
        return "unknown field"
    if err["type"] == "missing" and err["loc"] and isinstance(err["loc"][-1], int):
        return f"too few items: needs at least {err['loc'][-1] + 1}"
    if err["type"] == "missing":
        return "required field is missing"
    msg = err["msg"]
    return msg[len("Value error, "):] if msg.startswith("Value error, ") else msg


class _Dumper(yaml.SafeDumper):
    pass


# text that either schema would read as something else is written quoted: the core schema's
# rules (a name '0o17' or '1e3' stays text for lnhd) on top of YAML 1.1's (for other tools)
_Dumper.yaml_implicit_resolvers = {k: list(v) for k, v in yaml.SafeDumper.yaml_implicit_resolvers.items()}
for _tag, _pattern, _first in _CORE:
    _Dumper.add_implicit_resolver(_STANDARD + _tag, _CORE_RE[_tag], list(_first))


def _represent_list(dumper, data):
    flow = all(not isinstance(v, (list, dict)) for v in data) and len(data) <= 12
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


def _represent_dict(dumper, data):
    flow = bool(data) and len(data) <= 6 and all(
        not isinstance(v, (list, dict)) and not (isinstance(v, str) and len(v) > 40)
        for v in data.values()) and getattr(data, "flow", False)
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)


class FlowDict(dict):
    """A mapping written on one line (``{X: PM, DX: NS}``)."""

    flow = True


_Dumper.add_representer(list, _represent_list)
_Dumper.add_representer(tuple, _represent_list)
_Dumper.add_representer(dict, _represent_dict)
_Dumper.add_representer(FlowDict, _represent_dict)


def dump(data: Any) -> str:
    """Canonical YAML: key order as given, short lists inline, stable floats."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)


class _LineDumper(_Dumper):
    """Every collection in flow style, never wrapped: what :func:`dump_lines` writes."""


class _Lines(list):
    """The one block list of :func:`dump_lines`."""


def _flow_list(dumper, data):
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)


def _flow_dict(dumper, data):
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=True)


for _type in (list, tuple):
    _LineDumper.add_representer(_type, _flow_list)
for _type in (dict, FlowDict):
    _LineDumper.add_representer(_type, _flow_dict)
_LineDumper.add_representer(_Lines, lambda dumper, data: dumper.represent_sequence(
    "tag:yaml.org,2002:seq", data, flow_style=False))


def dump_lines(items: list) -> str:
    """A YAML block list with each item on one line of its own, however long (the rules of a
    rule base: docs/formats.md writes one per line); ``[]`` when there are none."""
    if not items:
        return "[]\n"
    return yaml.dump(_Lines(items), Dumper=_LineDumper, sort_keys=False, allow_unicode=True,
                     width=math.inf)
