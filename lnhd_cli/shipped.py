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

from lnhd_cli.errors import InputError, WorkError, shown_name

SHIPPED = ("rules", "data", "robots", "sweeps")  # the folders the docs' examples name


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


def shipped_files() -> list[str]:
    """Every shipped file, relative to :func:`shipped_root` (``rules/evaluation.yaml``, ...)."""
    root = shipped_root()
    return sorted(p.relative_to(root).as_posix() for folder in SHIPPED for p in (root / folder).rglob("*")
                  if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc")


def copy_examples(folder: str, *, overwrite: bool = False, option: str = "folder") -> tuple[int, int]:
    """Write the shipped ``rules/``, ``data/``, ``robots/`` and ``sweeps/`` into ``folder``, so
    that the examples of README.md and docs/ run there after a wheel install. A file already there
    with the same bytes is left alone; one with other bytes is an :class:`InputError` (nothing
    written) unless ``overwrite``. Returns (files written, files that were already there)."""
    from lnhd_cli.artifacts import atomic_write, check_out_dir, check_outputs

    out = check_out_dir(folder, option)
    names = shipped_files()
    check_outputs(folder=folder, folder_option=option, folder_files=names)
    root = shipped_root()
    contents = {name: (root / name).read_bytes() for name in names}
    same = {name for name in names if (out / name).is_file() and (out / name).read_bytes() == contents[name]}
    differ = [name for name in names if name not in same and (out / name).exists()]
    if differ and not overwrite:
        shown = ", ".join(differ[:3]) + (f" and {len(differ) - 3} more" if len(differ) > 3 else "")
        raise InputError(f"{option} {shown_name(folder)}: holds other versions of {shown} "
                         "(--overwrite replaces them)")
    for name in names:
        if name not in same:
            atomic_write(out / name, contents[name])
    return len(names) - len(same), len(same)
