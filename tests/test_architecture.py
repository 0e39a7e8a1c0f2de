"""Rules of the code that no single feature test would catch: the library names no option of
the command line, and no function is longer than 60 lines (typer's command declarations
aside). Each allow-list names what others still own; an entry no longer needed fails, so
the lists only shrink.

The house in three layers (docs/extending.md, "Where things are"): the library (fuzzy/,
knowledge/, robot/, learning/, and the modules of lnhd_cli/ they share) imports nothing of
the experiments (experiments/) or the command line (cli.py, options.py, console.py); the
experiments import nothing of the command line; and no package's import graph has a circle,
imports inside functions counted (a circle held apart by a function-level import is still
one). Imports under ``if TYPE_CHECKING:`` are annotations, not imports, and are left out."""

import ast
import re
from pathlib import Path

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


# ----------------------------------------------------------------------------- layers and circles
CLI = {"lnhd_cli.cli", "lnhd_cli.options", "lnhd_cli.console", "lnhd_cli.__main__"}
EXPERIMENTS = "lnhd_cli.experiments"


def module_names() -> dict[str, Path]:
    names = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(ROOT).with_suffix("").parts
        names[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return names


def _type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def imports_of(name: str, path: Path, known: dict[str, Path]) -> set[str]:
    """The lnhd_cli modules ``name`` imports anywhere (module level or in a function), but
    under ``if TYPE_CHECKING:``; ``from package import module`` counts as the module."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()

    def visit(node):
        if isinstance(node, ast.If) and _type_checking(node):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("lnhd_cli"))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            if source.startswith("lnhd_cli"):
                for alias in node.names:
                    full = f"{source}.{alias.name}"
                    found.add(full if full in known else source)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text()))
    return {m for m in found if m in known and m != name}


def graph() -> dict[str, set[str]]:
    known = module_names()
    return {name: imports_of(name, path, known) for name, path in known.items()}


def layer(name: str) -> int:
    """0 the library and what it shares, 1 the experiments, 2 the command line."""
    if name in CLI:
        return 2
    if name == EXPERIMENTS or name.startswith(EXPERIMENTS + "."):
        return 1
    return 0


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, found, counter = {}, {}, [], set(), [], [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            strong(v)
    return found


def test_no_layer_imports_one_above_it():
    edges = graph()
    upward = sorted(f"{a} -> {b}" for a, targets in edges.items() for b in targets
                    if layer(b) > layer(a))
    assert upward == []


def test_the_import_graph_has_no_circle_function_level_imports_counted():
    assert circles(graph()) == []


def test_the_checker_finds_a_circle_and_an_upward_import():
    """The checks above can fail: a circle through a function-level import, a library module
    importing the experiments, and an annotation-only import that is not one."""
    edges = {"lnhd_cli.robot.a": {"lnhd_cli.robot.b"}, "lnhd_cli.robot.b": {"lnhd_cli.robot.a"},
             "lnhd_cli.fuzzy.c": {"lnhd_cli.experiments.pipeline"}, "lnhd_cli.experiments.pipeline": set()}
    assert circles(edges) == [["lnhd_cli.robot.a", "lnhd_cli.robot.b"]]
    assert layer("lnhd_cli.experiments.pipeline") > layer("lnhd_cli.fuzzy.c")
    source = ("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from lnhd_cli.cli import app\n"
              "def f():\n    from lnhd_cli.errors import InputError\n")
    path = ROOT / "tests" / "_architecture_probe.py"
    try:
        path.write_text(source)
        assert imports_of("lnhd_cli.probe", path, module_names()) == {"lnhd_cli.errors"}
    finally:
        path.unlink()
