"""YAML in and out: node marks kept for error messages, canonical output.

Loading keeps the line and column of every mapping key and sequence item, so a
validation error deep in a document can name where it is. Duplicate keys, which
PyYAML would silently merge, are errors. Only ``true``/``false`` read as
booleans: a term called ``NO`` or ``ON`` stays a name.
"""

from __future__ import annotations

import re
from typing import Any

import yaml

from lnhd_cli.errors import InputError

Marks = dict[tuple, tuple[int, int]]


class _Loader(yaml.SafeLoader):
    pass


# YAML 1.1 reads yes/no/on/off as booleans; in rule files they are names.
_Loader.yaml_implicit_resolvers = {
    key: [(tag, regexp) for tag, regexp in value if tag != "tag:yaml.org,2002:bool"]
    for key, value in yaml.SafeLoader.yaml_implicit_resolvers.copy().items()
}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))


def load_with_marks(text: str, *, file: str, error: type[InputError] = InputError) -> tuple[Any, Marks]:
    """Parse one YAML document into plain Python data and a map path -> (line, column)."""
    loader = _Loader(text)
    try:
        try:
            node = loader.get_single_node()
        except yaml.MarkedYAMLError as exc:
            mark = exc.problem_mark or exc.context_mark
            problem = exc.problem or exc.context or "invalid YAML"
            raise error(f"YAML syntax error: {problem}", file=file,
                        line=mark.line + 1 if mark else None,
                        column=mark.column + 1 if mark else None) from None
        except yaml.YAMLError as exc:
            raise error(f"YAML syntax error: {exc}", file=file) from None
        if node is None:
            raise error("the file is empty", file=file, line=1, column=1)
        marks: Marks = {}
        data = _construct(loader, node, (), marks, file, error)
    finally:
        loader.dispose()
    return data, marks


def _construct(loader, node, path, marks, file, error):
    marks.setdefault(path, (node.start_mark.line + 1, node.start_mark.column + 1))
    if isinstance(node, yaml.MappingNode):
        loader.flatten_mapping(node)
        result = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            where = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
            if isinstance(key, (list, dict)):
                raise error("a mapping key must be a plain value", file=file,
                            line=where[0], column=where[1])
            if key in result:
                raise error(f"duplicate key '{key}'", file=file, line=where[0], column=where[1])
            marks[path + (key,)] = where
            result[key] = _construct(loader, value_node, path + (key,), marks, file, error)
        return result
    if isinstance(node, yaml.SequenceNode):
        return [_construct(loader, item, path + (i,), marks, file, error)
                for i, item in enumerate(node.value)]
    return loader.construct_object(node, deep=True)


def locate(marks: Marks, path: tuple) -> tuple[int | None, int | None]:
    """Line and column of the deepest known node on ``path``."""
    path = tuple(path)
    while path and path not in marks:
        path = path[:-1]
    return marks.get(path, (None, None))


def validate(model, data, marks: Marks, *, file: str, error: type[InputError]):
    """``model.model_validate(data)``, a pydantic error turned into one located ``error``."""
    from pydantic import ValidationError

    try:
        return model.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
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


def _message(err: dict) -> str:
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
