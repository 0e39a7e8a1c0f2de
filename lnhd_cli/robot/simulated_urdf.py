"""The URDF as PyBullet is given it: the robot's own text where PyBullet reads that as lnhd
reads it, else a copy that says the same in PyBullet's terms.

- Collision meshes are named by absolute paths (the copy lives in a folder of its own), found
  as lnhd finds them (:func:`meshes.mesh_path`: relative, ``file://``, ``package://``). Visual
  meshes are left out: they only draw, nothing draws here, and PyBullet refuses a whole URDF
  for one visual mesh it cannot find or read (a .ply, say), and reads every one it can.
- A Collada (.dae) collision mesh is given as an OBJ of the triangles lnhd read from it, in
  metres and placed by its nodes: PyBullet's own Collada reader takes only ``<triangles>``
  and one transform of each kind per node, and would collide with another shape than the
  one lnhd found the sole on. (PyBullet collides with a mesh's convex hull, whatever its file.)
- A link without ``<inertial>`` has no mass in the URDF; PyBullet would give it 1 kg ("No
  inertial data for link, using mass=1"). On a fixed joint it gets mass 0 (PyBullet adds
  nothing to its parent); the root, and a link a joint turns, get ``MIN_MASS``: PyBullet fixes
  a base of mass 0 in space, and a joint that turns nothing has no inertia to move. A root
  the URDF gives mass 0 gets ``MIN_MASS`` too, for the same reason. :func:`light_links` names
  them, for the robot's notes.
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from lnhd_cli.errors import shown_name
from lnhd_cli.robot.meshes import collada_mesh, mesh_path, obj_text
from lnhd_cli.robot.urdf import Urdf

MIN_MASS = 1e-6  # kg: what a massless root or turning link weighs in PyBullet
MIN_INERTIA = 1e-12  # kg m^2, about each axis, with MIN_MASS
_NO_MASS = ('<inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="{mass!r}"/><inertia '
            'ixx="{inertia!r}" ixy="0" ixz="0" iyy="{inertia!r}" iyz="0" izz="{inertia!r}"/></inertial>')
_COPIES: dict[tuple, str] = {}  # (tree path, tree text) -> the text PyBullet loads
MAX_COPIES = 16
_OBJ_HOME: list = []  # [the process that made the folder, the folder]
_OBJS: dict[tuple, Path] = {}  # (.dae path, size, mtime) -> its OBJ


def light_links(tree: Urdf) -> list[str]:
    """The links that weigh ``MIN_MASS`` in PyBullet though the URDF gives them no mass: the
    root and links on a movable joint, without ``<inertial>`` (the root: or of mass 0)."""
    out = []
    for name, link in tree.links.items():
        joint = tree.parent_joint.get(name)
        if name == tree.root and (not link.inertial or link.mass == 0):
            out.append(name)
        elif not link.inertial and joint is not None and joint.movable:
            out.append(name)
    return out


def simulated_text(tree: Urdf) -> str:
    """The URDF text PyBullet loads for ``tree`` (see the module's docstring)."""
    key = (tree.path, tree.text)
    if key not in _COPIES:
        if len(_COPIES) >= MAX_COPIES:
            _COPIES.clear()
        _COPIES[key] = _copy(tree)
    return _COPIES[key]


def _copy(tree: Urdf) -> str:
    root = ET.fromstring(tree.text)
    light = set(light_links(tree))
    if root.find(".//mesh") is None and not tree.without_inertial and not light:
        return tree.text  # PyBullet reads the file as it is
    folder = Path(tree.path).resolve().parent
    where = f"robot {shown_name(tree.path)}"
    for element in root.findall("link"):
        name = element.get("name")
        _meshes(element, folder, f"{where}: link {name}")
        inertial = element.find("inertial")
        if inertial is None:
            mass = (MIN_MASS, MIN_INERTIA) if name in light else (0.0, 0.0)
            element.insert(0, ET.fromstring(_NO_MASS.format(mass=mass[0], inertia=mass[1])))
        elif name in light and inertial.find("mass") is not None:
            inertial.find("mass").set("value", repr(MIN_MASS))
    return ET.tostring(root, encoding="unicode")


def _meshes(link, folder: Path, where: str) -> None:
    """A link's collision mesh filenames made absolute, a Collada one as an OBJ; its visual
    meshes left out."""
    for element in link.findall("visual"):
        if element.find("geometry/mesh") is not None:
            link.remove(element)
    for element in link.findall("collision"):
        mesh = element.find("geometry/mesh")
        if mesh is not None:
            path = mesh_path(mesh.get("filename") or "", folder, where)
            if path.suffix.lower() == ".dae":
                path = _collada_as_obj(path, where)
            mesh.set("filename", str(path))


def _collada_as_obj(path: Path, where: str) -> Path:
    """An OBJ of the triangles of the Collada file at ``path`` as lnhd reads them, made once
    per process and file version, in a folder of the process removed at exit."""
    stat = path.stat()
    key = (str(path.resolve()), stat.st_size, stat.st_mtime_ns)
    if not _OBJ_HOME or _OBJ_HOME[0] != os.getpid():  # a forked worker makes its own
        _OBJS.clear()
        _OBJ_HOME[:] = [os.getpid(), tempfile.mkdtemp(prefix="lnhd-meshes-")]
        atexit.register(_remove, *_OBJ_HOME)
    if key not in _OBJS or not _OBJS[key].is_file():
        vertices, faces = collada_mesh(path.read_bytes(), f"{where}: mesh {shown_name(path.name)}")
        obj = Path(_OBJ_HOME[1]) / f"mesh{len(_OBJS)}.obj"
        obj.write_text(obj_text(vertices, faces, f"{path} as lnhd reads it"), encoding="utf-8")
        _OBJS[key] = obj
    return _OBJS[key]


def _remove(pid: int, folder: str) -> None:
    if os.getpid() == pid:
        shutil.rmtree(folder, ignore_errors=True)
