"""Rules of the code that no single feature test would catch: the library names no option of
the command line, and no function is longer than 60 lines (typer's command declarations
aside). Each allow-list names what others still own; an entry no longer needed fails, so
the lists only shrink."""

import ast
import re

import typer

from lnhd_cli.cli import app

from conftest import ROOT

PACKAGE = ROOT / "lnhd_cli"
LIBRARY = ("fuzzy", "knowledge", "robot", "learning", "export")
MAX_LINES = 60

# module -> why it may still name options (the engineer who is changing it)
OPTIONS_ALLOWED = {
    "learning/train.py": "the trainer's rebuild (h/core) turns its checks into field errors",
}
# module:function -> why it may still be longer than MAX_LINES
LENGTH_ALLOWED: dict[str, str] = {}


def _modules(folders=None):
    paths = sorted(PACKAGE.rglob("*.py"))
    for path in paths:
        name = path.relative_to(PACKAGE).as_posix()
        if folders is None or name.split("/")[0] in folders:
            yield name, ast.parse(path.read_text())


def command_options() -> set[str]:
    """Every long option of every lnhd command (not the global ones: --quiet, --debug)."""
    found = set()
    for command in typer.main.get_command(app).commands.values():
        for param in command.params:
            found.update(o for o in param.opts if o.startswith("--") and o != "--help")
    return found


def test_no_library_module_names_a_command_line_option():
    options = command_options()
    assert {"--alpha", "--trials", "--median-a", "--backend", "--for"} <= options
    named = {}
    for module, tree in _modules(LIBRARY):
        texts = [n.value for n in ast.walk(tree)
                 if isinstance(n, ast.Constant) and isinstance(n.value, str)]
        found = {o for text in texts for o in re.findall(r"(?<![\w-])--[a-z][a-z-]*", text)
                 if o in options}
        if found:
            named[module] = sorted(found)
    assert not {m: o for m, o in named.items() if m not in OPTIONS_ALLOWED}, (
        "library modules name options of the command line: raise InputError(..., field=NAME) "
        "and name other fields with errors.mention(NAME)")
    stale = sorted(set(OPTIONS_ALLOWED) - set(named))
    assert not stale, f"remove from OPTIONS_ALLOWED, they name no option now: {stale}"


def _functions(tree, prefix=""):
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield f"{prefix}{node.name}", node
            yield from _functions(node, f"{prefix}{node.name}.")
        elif isinstance(node, ast.ClassDef):
            yield from _functions(node, f"{prefix}{node.name}.")


def _is_command(node) -> bool:
    """A typer command declaration: ``@app.command()`` (its options make it long)."""
    return any(isinstance(d, ast.Call) and isinstance(d.func, ast.Attribute)
               and d.func.attr == "command" for d in node.decorator_list)


def test_no_function_is_longer_than_60_lines():
    long = {}
    for module, tree in _modules():
        for name, node in _functions(tree):
            lines = node.end_lineno - node.lineno + 1
            if lines > MAX_LINES and not _is_command(node):
                long[f"{module}:{name}"] = lines
    assert not {k: v for k, v in long.items() if k not in LENGTH_ALLOWED}, (
        f"functions longer than {MAX_LINES} lines (split them into named steps)")
    stale = sorted(set(LENGTH_ALLOWED) - set(long))
    assert not stale, f"remove from LENGTH_ALLOWED, they are short enough now: {stale}"
