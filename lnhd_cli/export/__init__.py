"""``lnhd export``: rule bases, and the whole balance controller, as freestanding C.

:func:`export_rules` writes each rule base as a function ``NAME_eval(inputs...)`` that
computes what lnhd's engine computes (docs/deploy.md); :func:`export_controller` writes
the balance controller of ``lnhd simulate`` as ``lnhd_step(state, observation, command)``.
Both give a :class:`~lnhd_cli.export.cfile.CExport`: the .c and .h texts.
"""

from __future__ import annotations

from lnhd_cli.export.cfile import CExport
from lnhd_cli.export.controller import export_controller
from lnhd_cli.export.rules import PRECISIONS, export_rules, file_name

__all__ = ["CExport", "PRECISIONS", "export_controller", "export_rules", "file_name"]
