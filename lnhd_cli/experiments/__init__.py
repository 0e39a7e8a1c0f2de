"""Experiments on top of the library: the main job (``lnhd pipeline``), grids of runs
(``lnhd sweep``) and the results files that README.md and docs/ quote
(``python -m lnhd_cli.experiments.results``). They use fuzzy/, knowledge/, robot/ and
learning/; nothing in those imports them (tests/test_architecture.py).
"""
