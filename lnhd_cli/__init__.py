"""lnhd: linguistic and numerical heterogeneous data integration for humanoid balance.

The library lives in sub-packages by concern:

- ``lnhd_cli.fuzzy``: fuzzy numbers, the rule-base model and the one inference engine;
- ``lnhd_cli.knowledge``: sensor logs, rule extraction, inversion and fusion;
- ``lnhd_cli.robot``: the PyBullet biped, its gait, ZMP and balance controllers;
- ``lnhd_cli.learning``: the GARIC-style fuzzy actor-critic and the pipeline;
- ``lnhd_cli.cli``: the typer command line, a thin layer over the above.
"""

__version__ = "0.1.0"
