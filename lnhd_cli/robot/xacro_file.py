"""A robot description written in xacro (ROS's XML macros, ``robot.urdf.xacro``) expanded to
its URDF with the ``xacro`` package (``pip install 'lnhd[xacro]'``), ``$(find NAME)`` resolved
as lnhd resolves ``package://NAME`` (:func:`meshes.package_folder`: no ROS installation
needed). Without the package such a file is refused with the command that expands it."""

from __future__ import annotations

import re
from contextlib import contextmanager
from pathlib import Path

from lnhd_cli.errors import RobotError, shown_name
from lnhd_cli.robot.meshes import package_folder

_XACRO_ELEMENT = re.compile(r"<xacro:\w")


def is_xacro(path: str, text: str) -> bool:
    """A xacro file: by its suffix, or by the xacro elements in it."""
    return Path(path).suffix.lower() == ".xacro" or bool(_XACRO_ELEMENT.search(text))


def expand_xacro(path: str) -> str:
    """The URDF text the xacro file at ``path`` expands to (its includes, ``$(find NAME)`` and
    ``$(arg ...)`` defaults resolved); a :class:`RobotError` naming the file if it cannot."""
    where = f"robot {shown_name(path)}"
    try:
        import xacro
    except ImportError:
        urdf = shown_name(str(Path(path).with_suffix("")) if path.endswith(".urdf.xacro")
                          else str(Path(path).with_suffix(".urdf")))
        raise RobotError(f"{where}: a xacro file: expand it to a URDF first (xacro "
                         f"{shown_name(path)} > {urdf}, the xacro command of pip install xacro) "
                         "and give lnhd the URDF, or pip install 'lnhd[xacro]' to read it as it "
                         "is") from None
    missing: list[str] = []
    with _find_as_lnhd_does(Path(path).resolve().parent, missing):
        try:
            document = xacro.process_file(path)
        except Exception as exc:  # xacro's own errors, and the XML parser's
            if missing:
                raise RobotError(f"{where}: $(find {missing[0]}): no package {missing[0]} (a "
                                 "folder of that name or with a package.xml naming it) in its "
                                 "folder or a folder above it") from None
            raise RobotError(f"{where}: xacro cannot expand it: {' '.join(str(exc).split())}") from None
    return document.toprettyxml(indent="  ")


@contextmanager
def _find_as_lnhd_does(folder: Path, missing: list):
    """xacro's ``$(find NAME)`` (ROS's package index) as :func:`package_folder` from ``folder``;
    the names it cannot find go to ``missing``."""
    from xacro import substitution_args

    def find(name: str) -> str:
        home = package_folder(name, folder)
        if home is None:
            missing.append(name)
            raise LookupError(f"no package {name}")
        return str(home)

    saved = substitution_args._eval_find, substitution_args._eval_dict.get("find")
    substitution_args._eval_find = find
    substitution_args._eval_dict["find"] = find
    try:
        yield
    finally:
        substitution_args._eval_find, substitution_args._eval_dict["find"] = saved
