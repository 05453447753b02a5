"""Checks of a URDF's structure that Pinocchio does not make: what it would load wrong, or fail on obscurely.

Run by :meth:`~afsmc.model.robot.RobotModel.from_urdf` on the tree that
:func:`~afsmc.model.urdf_text.read_urdf` read, before and after Pinocchio builds the model,
so that a bad file is one message naming the link or joint and the value:

- the links and joints form a tree: every joint names defined links, no link has two
  parent joints, no loop;
- every number Pinocchio or the viewer reads (origins, axes, limits, masses, inertias,
  dynamics, mimic, geometry sizes, colours) is a finite number: urdfdom turns ``nan`` into
  a value silently;
- every moving joint has a non-zero axis, and limits with lower <= upper and effort and
  velocity >= 0;
- after loading, every movable joint moves some mass and the mass matrix B(q) is
  positive definite at the home posture (a zero-mass last link makes it singular).

The masses and inertias are checked by :mod:`afsmc.model.inertial_checks`.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin

from afsmc.core.exceptions import ModelLoadError

MOVING_JOINTS = ("revolute", "continuous", "prismatic")
#: Numeric attributes of URDF elements, with the count of numbers each takes (0: any count).
NUMBERS: dict[str, dict[str, int]] = {
    "origin": {"xyz": 3, "rpy": 3},
    "axis": {"xyz": 3},
    "limit": {"lower": 1, "upper": 1, "effort": 1, "velocity": 1},
    "mass": {"value": 1},
    "inertia": {key: 1 for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")},
    "dynamics": {"damping": 1, "friction": 1},
    "mimic": {"multiplier": 1, "offset": 1},
    "safety_controller": {"soft_lower_limit": 1, "soft_upper_limit": 1, "k_position": 1, "k_velocity": 1},
    "calibration": {"rising": 1, "falling": 1},
    "box": {"size": 3},
    "cylinder": {"radius": 1, "length": 1},
    "sphere": {"radius": 1},
    "mesh": {"scale": 0},
    "color": {"rgba": 4},
}


def numbers(text: str | None) -> list[float] | None:
    """The numbers of an attribute (space-separated), or ``None`` if one is not a number."""
    try:
        return [float(x) for x in (text or "").split()]
    except ValueError:
        return None


def check_structure(path: Path, root: ElementTree.Element) -> None:
    """Refuse a joint graph that is not a tree, a non-finite number, a zero axis and inverted limits.

    Raises:
        ModelLoadError: Naming the link or joint and the offending value.
    """
    _check_tree(path, root)
    for element in [*root.findall("link"), *root.findall("joint"), *root.findall("material")]:
        _check_numbers(path, element)
    for joint in root.findall("joint"):
        _check_joint(path, joint)


def _check_tree(path: Path, root: ElementTree.Element) -> None:
    links = [str(link.get("name")) for link in root.findall("link")]
    parent_of: dict[str, str] = {}
    joint_of: dict[str, str] = {}
    for joint in root.findall("joint"):
        name = str(joint.get("name"))
        ends = {}
        for end in ("parent", "child"):
            element = joint.find(end)
            link = None if element is None else element.get("link")
            if link not in links:
                raise ModelLoadError(
                    str(path), f"joint {name!r}: {end} link {link!r} is not a <link> of the file"
                )
            ends[end] = str(link)
        child = ends["child"]
        if child in joint_of:
            raise ModelLoadError(
                str(path),
                f"link {child!r} is the child of joints {joint_of[child]!r} and {name!r}: "
                "a URDF must be a tree (closed kinematic loops are not supported)",
            )
        parent_of[child], joint_of[child] = ends["parent"], name
    for start in parent_of:
        seen, link = [start], start
        while link in parent_of:
            link = parent_of[link]
            if link in seen:  # a loop, through ``start`` or above it
                loop = " -> ".join(joint_of[x] for x in seen[seen.index(link) :])
                raise ModelLoadError(str(path), f"joints {loop} form a closed loop: a URDF must be a tree")
            seen.append(link)


def _check_numbers(path: Path, owner: ElementTree.Element) -> None:
    """Every numeric attribute under a ``<link>``, ``<joint>`` or ``<material>`` is finite."""
    kind, name = owner.tag, owner.get("name")

    def walk(element: ElementTree.Element, where: str) -> None:
        for child in element:
            inside = f"{where}<{child.tag}>"
            for attribute, count in NUMBERS.get(str(child.tag), {}).items():
                raw = child.get(attribute)
                if raw is None:
                    continue
                values = numbers(raw)
                if (
                    values is None
                    or not values
                    or not all(math.isfinite(v) for v in values)
                    or (count and len(values) != count)
                ):
                    expected = "a finite number" if count == 1 else f"{count or 'one or more'} finite numbers"
                    raise ModelLoadError(
                        str(path), f"{kind} {name!r}: {inside} {attribute} must be {expected}; got {raw!r}"
                    )
            walk(child, inside)

    walk(owner, "")


def _check_joint(path: Path, joint: ElementTree.Element) -> None:
    name = joint.get("name")
    if joint.get("type") not in MOVING_JOINTS:
        return
    axis = joint.find("axis")
    if axis is not None and not any(numbers(axis.get("xyz")) or [1.0]):  # URDF's default axis is (1, 0, 0)
        raise ModelLoadError(
            str(path), f"joint {name!r}: axis xyz must be a non-zero vector; got {axis.get('xyz')!r}"
        )
    limit = joint.find("limit")
    if limit is None:
        return
    value = {key: (numbers(limit.get(key)) or [0.0])[0] for key in ("lower", "upper", "effort", "velocity")}
    unit = "m" if joint.get("type") == "prismatic" else "rad"
    if joint.get("type") != "continuous" and value["lower"] > value["upper"]:
        raise ModelLoadError(
            str(path),
            f"joint {name!r}: limit lower {value['lower']:g} > upper {value['upper']:g} [{unit}]: "
            "swap them (lower must be <= upper)",
        )
    for key, rate in (("effort", "N·m or N"), ("velocity", f"{unit}/s")):
        if value[key] < 0.0:
            raise ModelLoadError(
                str(path), f"joint {name!r}: limit {key} must be >= 0 [{rate}]; got {limit.get(key)!r}"
            )


def check_model(source: str, model: pin.Model, q: np.ndarray) -> None:
    """Refuse a singular mass matrix: a joint that moves no mass, or B(q) not positive definite.

    Raises:
        ModelLoadError: Naming the joint.
    """
    subtree_mass = [float(model.inertias[i].mass) for i in range(model.njoints)]
    for i in range(model.njoints - 1, 0, -1):  # children have larger indices than their parents
        subtree_mass[model.parents[i]] += subtree_mass[i]
    for i in range(1, model.njoints):
        if subtree_mass[i] <= 0.0:
            raise ModelLoadError(
                source,
                f"joint {model.names[i]!r} moves no mass (every link it moves has mass 0): "
                "give the moving links a mass > 0 and an inertia",
            )
    data = model.createData()
    upper = pin.crba(model, data, q)
    mass_matrix = np.triu(upper) + np.triu(upper, 1).T
    try:
        np.linalg.cholesky(mass_matrix)
    except np.linalg.LinAlgError:
        diagonal = np.diag(mass_matrix)
        worst = int(np.argmin(diagonal))
        joint = next(
            model.names[j]
            for j in range(1, model.njoints)
            if model.joints[j].idx_v <= worst < model.joints[j].idx_v + model.joints[j].nv
        )
        raise ModelLoadError(
            source,
            f"the mass matrix B(q) is singular at the home posture (joint {joint!r} has inertia "
            f"{diagonal[worst]:.3g} about its axis): give the links it moves a mass and an inertia",
        ) from None


@contextmanager
def native_stderr() -> Iterator[list[str]]:
    """Capture what C++ libraries (urdfdom) write to file descriptor 2 while the body runs.

    The lines are appended to the yielded list, so that a message can quote the one that
    matters instead of letting the parser's raw output through.
    """
    lines: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as capture:
        os.dup2(capture.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            capture.seek(0)
            text = capture.read().decode("utf-8", errors="replace")
            lines.extend(line.strip() for line in text.splitlines() if line.strip())


def parser_reason(exc: Exception, lines: list[str]) -> str:
    """One line saying why Pinocchio refused a URDF: its message, else urdfdom's first error line."""
    errors = [line for line in lines if line.lower().startswith("error")]
    message = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    if errors:
        detail = errors[0].split(":", 1)[-1].strip()
        return f"{message}: {detail}" if detail and detail not in message else message
    return message
