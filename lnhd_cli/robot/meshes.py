"""Mesh files as CAD tools and ROS packages ship them: where a URDF's mesh ``filename`` points
(a path relative to the URDF, ``file://``, ``package://NAME/...``) and the vertices of an STL
(binary or text), OBJ or Collada (.dae) file, in metres in the mesh's frame.

A binary STL is told from a text one by its size, 84 + 50 n bytes for its n triangles: CAD
tools (SolidWorks among them) begin the 80-byte header of a binary file with ``solid`` too.
A Collada file is read with its unit (``<unit meter=...>``) and its scene's node transforms,
as PyBullet and RViz place it; its ``up_axis`` is ignored, as both of them ignore it.
"""

from __future__ import annotations

import math
import os
import struct
import xml.etree.ElementTree as ET
from pathlib import Path
from urllib.parse import unquote

import numpy as np

from lnhd_cli import numerics
from lnhd_cli.errors import RobotError, shown_name
from lnhd_cli.robot.geometry import axis_rotation

PACKAGE_PREFIX = "package://"
FILE_PREFIX = "file://"
MESH_SUFFIXES = (".stl", ".obj", ".dae")
_STL_TRIANGLE = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
MAX_NODE_DEPTH = 64  # nested Collada nodes (instance_node can loop)


# --------------------------------------------------------------------------- where a mesh is
def package_folder(name: str, folder: Path) -> Path | None:
    """The folder of the ROS package ``name`` as seen from a URDF in ``folder``: ``folder`` or a
    folder above it that is named ``name`` or holds a package.xml naming it, else a folder so
    named or so marked right inside one of them (a workspace's packages side by side), nearest
    first; then ``$AMENT_PREFIX_PATH``'s ``share/NAME`` and ``$ROS_PACKAGE_PATH``, where a ROS
    installation sets them. None if there is none."""
    for base in (folder, *folder.parents):
        if _is_package(base, name):
            return base
        inside = [base / name] + [child for child in _folders_with_package_xml(base)]
        for child in inside:
            if child.is_dir() and _is_package(child, name):
                return child
    for prefix in _env_paths("AMENT_PREFIX_PATH"):
        if (prefix / "share" / name).is_dir():
            return prefix / "share" / name
    for root in _env_paths("ROS_PACKAGE_PATH"):
        for candidate in (root, root / name, *_folders_with_package_xml(root)):
            if candidate.is_dir() and _is_package(candidate, name):
                return candidate
    return None


def _is_package(folder: Path, name: str) -> bool:
    return folder.name == name or _package_xml_name(folder) == name


def _package_xml_name(folder: Path) -> str | None:
    """The <name> a folder's package.xml gives, if it has a readable one."""
    try:
        root = ET.parse(folder / "package.xml").getroot()
    except (OSError, ET.ParseError, LookupError, ValueError):  # unreadable: not a package here
        return None
    element = root.find("name")
    return element.text.strip() if element is not None and element.text else None


def _folders_with_package_xml(folder: Path) -> list[Path]:
    try:
        return sorted(child for child in folder.iterdir() if (child / "package.xml").is_file())
    except OSError:  # unreadable, or not a folder
        return []


def _env_paths(variable: str) -> list[Path]:
    return [Path(p) for p in os.environ.get(variable, "").split(os.pathsep) if p]


def mesh_path(filename: str, folder: Path, where: str) -> Path:
    """The file a mesh ``filename`` of a URDF in ``folder`` names: a path relative to ``folder``
    (or absolute), ``file://PATH`` the same, ``package://NAME/REST`` as REST in the package
    NAME's folder (:func:`package_folder`), else in ``folder`` or a folder above it that holds
    REST (a package checked out under another name). A :class:`RobotError` naming ``where``
    (the link) and the file(s) tried when there is no such file."""
    name = unquote(filename[len(FILE_PREFIX):]) if filename.startswith(FILE_PREFIX) else filename
    if not name.startswith(PACKAGE_PREFIX):
        candidate = folder / name
        if name and candidate.is_file():
            return candidate
        raise RobotError(f"{where}: mesh {shown_name(filename) if filename else '(no filename)'} "
                         f"not found: no file {shown_name(str(candidate))}")
    package, _, rest = name[len(PACKAGE_PREFIX):].partition("/")
    home = package_folder(package, folder)
    candidates = ([home / rest] if home is not None else []) + [base / rest for base in
                                                                 (folder, *folder.parents)]
    for candidate in candidates:
        if rest and candidate.is_file():
            return candidate
    if home is not None:
        why = f"no file {shown_name(str(home / rest))} (package {package} is {shown_name(str(home))})"
    else:
        why = (f"no package {package} (a folder of that name or with a package.xml naming it) in "
               f"{shown_name(str(folder))} or a folder above it, and no {shown_name(rest)} in any of them")
    raise RobotError(f"{where}: mesh {shown_name(filename)} not found: {why}")


# --------------------------------------------------------------------------- what a mesh holds
def mesh_vertices(path: Path, where: str) -> np.ndarray:
    """(n, 3) vertices of an STL (binary or text), OBJ or Collada mesh, in the mesh's frame
    (metres for Collada; the file's own numbers for STL and OBJ, which carry no unit)."""
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise RobotError(f"{where}: mesh {shown_name(path.name)}: only STL, OBJ and Collada (.dae) "
                         "meshes are read")
    raw = _read(path, where)
    if suffix == ".stl":
        vertices = _stl_vertices(raw)
    elif suffix == ".obj":
        vertices = _text_vertices(raw, b"v")
    else:
        vertices = collada_mesh(raw, f"{where}: mesh {shown_name(path.name)}")[0]
    vertices = np.asarray(vertices, dtype=float).reshape(-1, 3)
    if not len(vertices) or not np.isfinite(vertices).all():
        raise RobotError(f"{where}: mesh {shown_name(path.name)} has no vertices")
    return vertices


def _read(path: Path, where: str) -> bytes:
    try:
        return path.read_bytes()
    except OSError as exc:
        raise RobotError(f"{where}: cannot read mesh {shown_name(str(path))}: {exc.strerror}") from None


def is_binary_stl(raw: bytes) -> bool:
    """An STL is binary when its size is 84 + 50 n bytes for the n triangles its header counts,
    whatever its first word; else binary when it does not begin with ``solid`` and is at least
    that long (bytes after the triangles are left), text otherwise."""
    if len(raw) < 84:
        return False
    size = 84 + 50 * struct.unpack("<I", raw[80:84])[0]
    return len(raw) == size or (raw[:5].lower() != b"solid" and len(raw) >= size)


def _stl_vertices(raw: bytes):
    if is_binary_stl(raw):
        count = struct.unpack("<I", raw[80:84])[0]
        data = np.frombuffer(raw, dtype=_STL_TRIANGLE, count=count, offset=84)
        return data["v"].reshape(-1, 3).astype(float)
    if raw[:5].lower() != b"solid":
        return []  # a binary file cut short: no vertices
    return _text_vertices(raw, b"vertex")


def _text_vertices(raw: bytes, key: bytes) -> list:
    """The points of the lines ``KEY x y z`` of a text STL (``vertex``) or an OBJ (``v``)."""
    vertices = []
    for line in raw.splitlines():
        parts = line.split()
        if len(parts) >= 4 and parts[0].lower() == key:
            try:
                vertices.append([float(v) for v in parts[1:4]])
            except ValueError:
                pass
    return vertices


# --------------------------------------------------------------------------- Collada
def collada_mesh(raw: bytes, where: str) -> tuple[np.ndarray, np.ndarray]:
    """The triangles of a Collada file: (n, 3) vertices in metres, placed by the visual scene's
    nodes (every geometry as it is if the file has no scene), and (m, 3) vertex indices."""
    try:
        root = ET.fromstring(raw)
    except (ET.ParseError, LookupError, ValueError) as exc:  # LookupError: an unknown encoding
        raise RobotError(f"{where}: not a Collada file ({exc})") from None
    for element in root.iter():  # COLLADA's namespace off every tag
        if isinstance(element.tag, str):
            element.tag = element.tag.rsplit("}", 1)[-1]
    if root.tag != "COLLADA":
        raise RobotError(f"{where}: not a Collada file (its root element is <{root.tag}>)")
    unit = root.find("asset/unit")
    metres = _floats(unit.get("meter", "1") if unit is not None else "1", where, "unit meter", 1)[0]
    geometries = {g.get("id"): g for g in root.iter("geometry")}
    placed = _scene_instances(root, where) or [(g, np.eye(4)) for g in geometries]
    points, faces = [], []
    for geometry, transform in placed:
        if geometry not in geometries:
            continue
        vertices, triangles = _geometry_triangles(geometries[geometry], where)
        if not len(triangles):
            continue
        homogeneous = np.column_stack([vertices, np.ones(len(vertices))])
        faces.append(triangles + sum(len(p) for p in points))
        points.append(numerics.matmul(homogeneous, transform.T)[:, :3] * metres)
    if not points:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=int)
    return np.vstack(points), np.vstack(faces)


def _floats(text: str | None, where: str, what: str, count: int | None = None) -> list[float]:
    try:
        values = [float(v) for v in (text or "").split()]
    except ValueError:
        values = None
    if values is None or (count is not None and len(values) != count) or not all(
            math.isfinite(v) for v in values):
        raise RobotError(f"{where}: {what} '{' '.join((text or '').split())[:40]}' is not "
                         f"{count if count is not None else 'a list of'} number{'s' * (count != 1)}")
    return values


def _ints(text: str | None, where: str, what: str = "an index list of a primitive") -> np.ndarray:
    try:
        return np.array([int(v) for v in (text or "").split()], dtype=int)
    except ValueError:
        raise RobotError(f"{where}: {what} '{' '.join((text or '').split())[:40]}' is not whole "
                         "numbers") from None


def _int_attribute(element, name: str, default: int, where: str) -> int:
    value = element.get(name)
    if value is None:
        return default
    numbers = _ints(value, where, f"<{element.tag} {name}>")
    if len(numbers) != 1 or numbers[0] < 0:
        raise RobotError(f"{where}: <{element.tag} {name}> '{value}' is not a whole number of 0 or more")
    return int(numbers[0])


def _scene_instances(root, where: str) -> list[tuple[str, np.ndarray]]:
    """(geometry id, 4x4 transform) of every instance_geometry under the scene's nodes."""
    scenes = {s.get("id"): s for s in root.iter("visual_scene")}
    chosen = root.find("scene/instance_visual_scene")
    scene = scenes.get((chosen.get("url") or "").lstrip("#")) if chosen is not None else None
    scene = scene if scene is not None else next(iter(scenes.values()), None)
    if scene is None:
        return []
    library = {n.get("id"): n for n in root.iter("node") if n.get("id")}
    out: list = []
    for node in scene.findall("node"):
        _place(node, np.eye(4), library, out, where, 0)
    return out


def _place(node, parent: np.ndarray, library: dict, out: list, where: str, depth: int) -> None:
    if depth > MAX_NODE_DEPTH:
        raise RobotError(f"{where}: its scene nodes nest deeper than {MAX_NODE_DEPTH} (a loop?)")
    transform = parent
    for step in node:  # the transforms in the order the file gives them
        local = _node_transform(step, where)
        if local is not None:
            transform = numerics.matmul(transform, local)
    for instance in node.findall("instance_geometry"):
        out.append(((instance.get("url") or "").lstrip("#"), transform))
    for child in node.findall("node"):
        _place(child, transform, library, out, where, depth + 1)
    for instance in node.findall("instance_node"):
        target = library.get((instance.get("url") or "").lstrip("#"))
        if target is not None:
            _place(target, transform, library, out, where, depth + 1)


def _node_transform(step, where: str) -> np.ndarray | None:
    local = np.eye(4)
    if step.tag == "matrix":
        local = np.array(_floats(step.text, where, "<matrix>", 16)).reshape(4, 4)
    elif step.tag == "translate":
        local[:3, 3] = _floats(step.text, where, "<translate>", 3)
    elif step.tag == "scale":
        local[:3, :3] = np.diag(_floats(step.text, where, "<scale>", 3))
    elif step.tag == "rotate":
        x, y, z, degrees = _floats(step.text, where, "<rotate>", 4)
        norm = math.sqrt(x * x + y * y + z * z)
        if norm > 0:
            local[:3, :3] = axis_rotation((x / norm, y / norm, z / norm), math.radians(degrees))
    else:
        return None
    return local


def _geometry_triangles(geometry, where: str) -> tuple[np.ndarray, np.ndarray]:
    """A <geometry>'s positions and the triangles of its <triangles>, <polylist>, <polygons>,
    <trifans> and <tristrips> (as fans and strips; lines and points hold no area)."""
    mesh = geometry.find("mesh")
    if mesh is None:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=int)
    sources = {s.get("id"): s for s in mesh.findall("source")}
    vertices = {v.get("id"): v for v in mesh.findall("vertices")}
    blocks, faces, count = [], [], 0
    for primitive in mesh:
        if primitive.tag not in ("triangles", "polylist", "polygons", "trifans", "tristrips"):
            continue
        positions, offset, stride = _primitive_positions(primitive, sources, vertices, where)
        if positions is None:
            continue
        for polygon in _polygons(primitive, offset, stride, where):
            triangles = _triangulated(polygon, primitive.tag)
            inside = ((triangles >= 0) & (triangles < len(positions))).all(axis=1)
            faces.extend(triangles[inside] + count)  # an index past the positions: no face
        blocks.append(positions)
        count += len(positions)
    if not blocks:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=int)
    triangles = np.array(faces, dtype=int).reshape(-1, 3)
    return np.vstack(blocks), triangles


def _primitive_positions(primitive, sources: dict, vertices: dict, where: str):
    """The (n, 3) positions a primitive indexes, the offset of its index and the stride."""
    inputs = primitive.findall("input")
    stride = max((_int_attribute(i, "offset", 0, where) for i in inputs), default=0) + 1
    for item in inputs:
        semantic, ref = item.get("semantic"), (item.get("source") or "").lstrip("#")
        if semantic == "VERTEX" and ref in vertices:
            position = next((i for i in vertices[ref].findall("input")
                             if i.get("semantic") == "POSITION"), None)
            ref = (position.get("source") or "").lstrip("#") if position is not None else ""
        elif semantic != "POSITION":
            continue
        source = sources.get(ref)
        if source is None or source.find("float_array") is None:
            continue
        values = _floats(source.find("float_array").text, where, "a <float_array>")
        accessor = source.find("technique_common/accessor")
        width = _int_attribute(accessor, "stride", 3, where) if accessor is not None else 3
        if width < 3:
            raise RobotError(f"{where}: positions of {width} numbers each: not 3-D")
        table = np.array(values[:len(values) // width * width], dtype=float).reshape(-1, width)[:, :3]
        return table, _int_attribute(item, "offset", 0, where), stride
    return None, 0, stride


def _polygons(primitive, offset: int, stride: int, where: str) -> list[np.ndarray]:
    """Position indices per polygon (<triangles>: per three), fan or strip of the primitive."""
    papers = [p for p in primitive.findall("p")] + [p for ph in primitive.findall("ph")
                                                    for p in ph.findall("p")]
    lists = [_ints(p.text, where)[offset::stride] for p in papers]
    if primitive.tag == "triangles":
        flat = np.concatenate(lists) if lists else np.zeros(0, dtype=int)
        return [flat[: len(flat) // 3 * 3]]
    if primitive.tag == "polylist":
        flat = lists[0] if lists else np.zeros(0, dtype=int)
        counts = _ints(primitive.findtext("vcount"), where, "a <vcount>")
        counts = counts[counts > 0]
        ends = np.cumsum(counts)
        return [flat[end - n:end] for n, end in zip(counts, ends) if end <= len(flat)]
    return lists


def _triangulated(polygon: np.ndarray, kind: str) -> np.ndarray:
    n = len(polygon)
    if kind == "triangles":
        return polygon.reshape(-1, 3)
    if n < 3:
        return np.zeros((0, 3), dtype=int)
    if kind == "tristrips":
        return np.array([polygon[k:k + 3] for k in range(n - 2)])
    return np.array([[polygon[0], polygon[k], polygon[k + 1]] for k in range(1, n - 1)])


def obj_text(vertices: np.ndarray, faces: np.ndarray, title: str) -> str:
    """A Wavefront OBJ of ``vertices`` and triangles ``faces`` (0-based), numbers in full."""
    lines = [f"# {title}"] + [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces.tolist()]
    return "\n".join(lines) + "\n"

