"""The meshes of a URDF: only the viewer needs them, so a missing one is a warning and a stand-in.

A mesh URI is looked up (:func:`find_mesh`) as

- ``package://pkg/rel``: ``DIR/pkg/rel`` in each package folder, or ``DIR/rel`` when ``DIR``
  is the package ``pkg`` itself; a ``rel`` that climbs out of its package (``../``) is refused;
- ``file:///abs`` or an absolute path: as written;
- a relative path: beside the URDF, then in each package folder;

and where the file is not there as written but is with another case of its name
(``link.STL`` for ``link.stl``), that one is used, with a warning.

The viewer's geometry (:func:`visual_urdf`) keeps each link's visuals whose meshes are found
and readable; a link whose are not is drawn from its collision geometry, else as a box with
the link's inertia (a uniform box of the same mass and principal moments).
"""

from __future__ import annotations

import copy
import math
import posixpath
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

from afsmc.model.urdf_checks import numbers

#: Density of the sphere that stands for a point mass [kg/m^3] (water's), and the smallest side drawn [m].
POINT_MASS_DENSITY, SMALLEST_SIDE = 1000.0, 0.005
STAND_IN_COLOR = "0.7 0.7 0.72 1"


@dataclass(frozen=True)
class MeshLookup:
    """Where a mesh URI led.

    Attributes:
        uri: The URI as the URDF writes it.
        path: The file found, or ``None``.
        note: Why it was not found, or how it was (another case); empty otherwise.
    """

    uri: str
    path: Path | None
    note: str = ""


def find_mesh(uri: str, urdf: Path, package_dirs: Sequence[Path]) -> MeshLookup:
    """Look a mesh URI up (see the module docstring)."""
    if uri.startswith("package://"):
        package, _, rel = uri[len("package://") :].partition("/")
        inside = posixpath.normpath(rel) if rel else ""
        if not rel or inside == ".." or inside.startswith("../") or posixpath.isabs(inside):
            return MeshLookup(uri, None, f"it climbs out of its package {package!r}")
        candidates = [base / package / inside for base in package_dirs]
        candidates += [base / inside for base in package_dirs if base.name == package]
    else:
        path = Path(uri[len("file://") :] if uri.startswith("file://") else uri)
        candidates = (
            [path] if path.is_absolute() else [urdf.parent / path, *(base / path for base in package_dirs)]
        )
    for candidate in candidates:  # absolute: Pinocchio reads a relative path from its own folders
        if candidate.is_file():
            return MeshLookup(uri, candidate.absolute())
    for candidate in candidates:
        other = _other_case(candidate)
        if other is not None:
            return MeshLookup(uri, other.absolute(), f"found as {other.name!r} (another case)")
    return MeshLookup(uri, None, "not found")


def _other_case(path: Path) -> Path | None:
    """The file of ``path``'s folder whose name differs from ``path``'s only by case."""
    try:
        entries = list(path.parent.iterdir()) if path.parent.is_dir() else []
    except OSError:
        return None
    return next((e for e in entries if e.name.lower() == path.name.lower() and e.is_file()), None)


def mesh_uris(root: ElementTree.Element) -> list[str]:
    """The distinct mesh URIs of a URDF tree (visual and collision), in file order."""
    return list(dict.fromkeys(str(m.get("filename")) for m in root.iter("mesh") if m.get("filename")))


def mesh_warnings(lookups: Sequence[MeshLookup], searched: Sequence[Path]) -> list[str]:
    """One line for the meshes not found (the first named), one for those found in another case."""
    missing = [m for m in lookups if m.path is None]
    other_case = [m for m in lookups if m.path is not None and m.note]
    lines = []
    if missing:
        first = missing[0]
        more = f" (and {len(missing) - 1} more of {len(lookups)})" if len(missing) > 1 else ""
        where = ", ".join(dict.fromkeys(str(d) for d in searched)) or "nothing"
        lines.append(
            f"mesh {first.uri!r} {first.note}{more}; searched: {where}: the viewer draws those links "
            "from their collision geometry or inertia (--package-dir DIR finds the meshes)"
        )
    if other_case:
        shown = ", ".join(f"{m.uri!r} {m.note}" for m in other_case[:3])
        lines.append(f"mesh names differ in case from the files: {shown}")
    return lines


@cache
def readable(path: Path) -> str:
    """Empty when the mesh file loads, else why not (the loader's last words)."""
    import coal

    try:
        coal.MeshLoader().load(str(path), np.ones(3))
    except (ValueError, RuntimeError) as exc:
        lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
        return lines[-1] if lines else type(exc).__name__
    return ""


def visual_urdf(root: ElementTree.Element, urdf: Path, package_dirs: Sequence[Path]) -> tuple[str, list[str]]:
    """The URDF text the viewer loads: meshes as absolute paths, stand-ins where a mesh fails.

    Returns:
        The text, and the warnings (meshes missing, in another case, unreadable).
    """
    root = copy.deepcopy(root)
    lookups = {uri: find_mesh(uri, urdf, package_dirs) for uri in mesh_uris(root)}
    unreadable = {
        uri: reason for uri, m in lookups.items() if m.path is not None and (reason := readable(m.path))
    }
    for link in root.findall("link"):
        _visuals_of(link, lookups, unreadable)
    root.append(_stand_in_material())
    warnings = mesh_warnings(list(lookups.values()), [urdf.parent, *package_dirs])
    if unreadable:
        uri, reason = next(iter(unreadable.items()))
        more = f" (and {len(unreadable) - 1} more)" if len(unreadable) > 1 else ""
        warnings.append(f"mesh {uri!r} cannot be read ({reason}){more}: the viewer draws a stand-in")
    return ElementTree.tostring(root, encoding="unicode"), warnings


def _visuals_of(
    link: ElementTree.Element, lookups: dict[str, MeshLookup], unreadable: dict[str, str]
) -> None:
    """Replace ``link``'s visuals by its collision geometry or its inertia box where a mesh fails."""

    def drawable(element: ElementTree.Element) -> bool:
        uris = [m.get("filename", "") for m in element.iter("mesh")]
        return all(lookups[u].path is not None and u not in unreadable for u in uris)

    visuals, collisions = link.findall("visual"), link.findall("collision")
    if all(drawable(v) for v in visuals):  # a link without visuals stays unseen
        shown = visuals
    else:
        for visual in visuals:
            link.remove(visual)
        if collisions and all(drawable(c) for c in collisions):
            shown = [_as_visual(c) for c in collisions]
        else:
            box = _inertia_box(link)
            shown = [] if box is None else [box]
        for element in shown:
            link.append(element)
    for element in shown:
        for mesh in element.iter("mesh"):
            mesh.set("filename", str(lookups[mesh.get("filename", "")].path))


def _as_visual(collision: ElementTree.Element) -> ElementTree.Element:
    visual = copy.deepcopy(collision)
    visual.tag = "visual"
    visual.attrib.pop("name", None)
    visual.append(ElementTree.Element("material", {"name": "afsmc_stand_in"}))
    return visual


def _stand_in_material() -> ElementTree.Element:
    material = ElementTree.Element("material", {"name": "afsmc_stand_in"})
    material.append(ElementTree.Element("color", {"rgba": STAND_IN_COLOR}))
    return material


def _inertia_box(link: ElementTree.Element) -> ElementTree.Element | None:
    """A box with the link's mass and principal moments, on its principal axes (a point mass: a sphere)."""
    inertial = link.find("inertial")
    mass_element = None if inertial is None else inertial.find("mass")
    mass = None if mass_element is None else numbers(mass_element.get("value"))
    if inertial is None or not mass or mass[0] <= 0.0:
        return None
    origin = inertial.find("origin")
    xyz = (numbers(origin.get("xyz")) if origin is not None else None) or [0.0, 0.0, 0.0]
    rpy = (numbers(origin.get("rpy")) if origin is not None else None) or [0.0, 0.0, 0.0]
    element = inertial.find("inertia")
    v = {k: 0.0 for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    if element is not None:
        v.update({k: (numbers(element.get(k, "0")) or [0.0])[0] for k in v})
    tensor = np.array(
        [[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]]
    )
    moments, axes = np.linalg.eigh(tensor)
    if np.linalg.det(axes) < 0.0:
        axes[:, 0] = -axes[:, 0]
    sides = [math.sqrt(max(6.0 * (moments.sum() - 2.0 * m) / mass[0], 0.0)) for m in moments]
    visual = ElementTree.Element("visual")
    turn = " ".join(repr(float(a)) for a in _rpy(_rotation(rpy) @ axes))
    visual.append(ElementTree.Element("origin", {"xyz": " ".join(map(repr, xyz)), "rpy": turn}))
    geometry = ElementTree.SubElement(visual, "geometry")
    if max(sides) < SMALLEST_SIDE:
        radius = (3.0 * mass[0] / (4.0 * math.pi * POINT_MASS_DENSITY)) ** (1.0 / 3.0)
        ElementTree.SubElement(geometry, "sphere", {"radius": repr(radius)})
    else:
        size = " ".join(repr(max(s, SMALLEST_SIDE)) for s in sides)
        ElementTree.SubElement(geometry, "box", {"size": size})
    visual.append(ElementTree.Element("material", {"name": "afsmc_stand_in"}))
    return visual


def _rotation(rpy: Sequence[float]) -> np.ndarray:
    """URDF's rotation of roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    (cr, cp, cy), (sr, sp, sy) = np.cos(rpy), np.sin(rpy)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _rpy(rotation: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw of a rotation matrix (the inverse of :func:`_rotation`) [rad]."""
    pitch = math.atan2(-rotation[2, 0], math.hypot(rotation[0, 0], rotation[1, 0]))
    if math.hypot(rotation[0, 0], rotation[1, 0]) < 1e-12:  # gimbal lock: put the turn in roll
        return math.atan2(-rotation[1, 2], rotation[1, 1]), pitch, 0.0
    return math.atan2(rotation[2, 1], rotation[2, 2]), pitch, math.atan2(rotation[1, 0], rotation[0, 0])
