"""The files lnhd ships: rule bases (rules/), logs (data/), the biped and its scenarios (robots/),
sweep files (sweeps/).

In the repository (and an editable install) they are the top-level folders; a
wheel carries copies under ``lnhd_cli/_shipped/`` (see setup.py). Either way
:func:`shipped_path` gives a real path, so that relative paths inside the files
(a scenario's ``robot: ../urdf/biped.urdf``) resolve as they do in the repository.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from lnhd_cli.errors import WorkError


def shipped_root() -> Path:
    """The folder holding rules/, data/, robots/ and sweeps/."""
    packaged = resources.files("lnhd_cli").joinpath("_shipped")
    if packaged.is_dir():
        return Path(str(packaged))
    return Path(str(resources.files("lnhd_cli"))).parent  # the repository's top level


def shipped_path(relative: str) -> Path:
    """The path of a shipped file, e.g. ``shipped_path("rules/sagittal_expert.yaml")``."""
    path = shipped_root() / relative
    if not path.exists():
        raise WorkError(f"shipped file {relative} is missing from this installation ({path})")
    return path
