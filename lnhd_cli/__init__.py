"""lnhd: linguistic and numerical heterogeneous data integration for humanoid balance.

The library lives in sub-packages by concern:

- ``lnhd_cli.fuzzy``: fuzzy numbers, the rule-base model and the one inference engine;
- ``lnhd_cli.knowledge``: sensor logs, rule extraction, inversion and fusion;
- ``lnhd_cli.robot``: the PyBullet biped, its gait, ZMP and balance controllers;
- ``lnhd_cli.learning``: the GARIC-style fuzzy actor-critic and the pipeline;
- ``lnhd_cli.cli``: the typer command line, a thin layer over the above.

The names a Python user needs most are importable from here (``from lnhd_cli
import load_rule_base, Engine``); they are imported on first use, so that
``lnhd --help`` does not load numpy, pydantic or pybullet.
"""

from importlib import import_module

__version__ = "0.1.0"

_EXPORTS = {
    "LnhdError": "lnhd_cli.errors", "InputError": "lnhd_cli.errors", "WorkError": "lnhd_cli.errors",
    "FuzzyNumber": "lnhd_cli.fuzzy", "RuleBase": "lnhd_cli.fuzzy", "Rule": "lnhd_cli.fuzzy",
    "Variable": "lnhd_cli.fuzzy", "Engine": "lnhd_cli.fuzzy", "load_rule_base": "lnhd_cli.fuzzy",
    "parse_fuzzy_number": "lnhd_cli.fuzzy",
    "read_log": "lnhd_cli.knowledge", "RuleExtractor": "lnhd_cli.knowledge",
    "invert": "lnhd_cli.knowledge", "fuse": "lnhd_cli.knowledge",
    "Scenario": "lnhd_cli.robot", "load_scenario": "lnhd_cli.robot",
    "BipedBalanceEnv": "lnhd_cli.robot",
}

__all__ = ["__version__", *_EXPORTS]


def _lazy_exports(exports: dict[str, str], package: str):
    """A module ``__getattr__`` that imports each exported name from its module on first use."""

    def __getattr__(name: str):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(import_module(exports[name]), name)

    return __getattr__


__getattr__ = _lazy_exports(_EXPORTS, __name__)
