"""Checks of a URDF that Pinocchio does not make: what it would load wrong, or fail on obscurely.

Run by :meth:`~afsmc.model.robot.RobotModel.from_urdf` before and after Pinocchio builds
the model, so that a bad file is one message naming the link or joint and the value:

- the file is URDF, not an unexpanded xacro (``${...}``, ``<xacro:...>``);
- the links and joints form a tree: every joint names defined links, no link has two
  parent joints, no loop;
- every moving joint has a finite, non-zero axis;
- every ``<mass>`` is a finite number >= 0 (urdfdom turns ``nan`` into a massless link);
- every ``<inertia>`` is finite, positive semi-definite and satisfies the triangle
  inequality of its principal moments (I₁ + I₂ >= I₃);
- after loading, every movable joint moves some mass and the mass matrix B(q) is
  positive definite at the home posture (a zero-mass last link makes it singular).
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

#: Elements whose attributes Pinocchio reads (others, e.g. ``<safety_controller>``, may keep ``${...}``).
READ_ELEMENTS = ("robot", "link", "joint", "parent", "child", "origin", "axis", "limit", "mass", "inertia")
#: Relative tolerance of the inertia checks (URDF values are often rounded to a few digits).
INERTIA_TOLERANCE = 1e-6
INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
MOVING_JOINTS = ("revolute", "continuous", "prismatic")
XACRO_HINT = "run `xacro FILE > robot.urdf` first"


def check_xml(path: Path, root: ElementTree.Element) -> None:
    """Refuse an unexpanded xacro, a joint graph that is not a tree, zero axes and unphysical inertia.

    Raises:
        ModelLoadError: Naming the link or joint and the offending value.
    """
    if any(_unexpanded(e) for e in root.iter()):
        raise ModelLoadError(
            str(path), f"it is an unexpanded xacro file (${{...}} or <xacro:...>); {XACRO_HINT}"
        )
    _check_tree(path, root)
    for joint in root.findall("joint"):
        _check_joint(path, joint)
    for link in root.findall("link"):
        _check_inertial(path, link)


def _unexpanded(element: ElementTree.Element) -> bool:
    """A xacro element (``<xacro:macro>``), or ``${...}`` in an attribute that Pinocchio reads."""
    tag = str(element.tag)
    if tag.startswith("{") and "xacro" in tag.split("}")[0]:
        return True
    return tag in READ_ELEMENTS and any("${" in value or "$(" in value for value in element.attrib.values())


def xml_hint(text: str) -> str:
    """Why a file that is not valid XML may not be: an unexpanded xacro, say."""
    return f" (it looks like an unexpanded xacro file: {XACRO_HINT})" if "xacro" in text else ""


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


def _floats(text: str | None) -> list[float] | None:
    try:
        return [float(x) for x in (text or "").split()]
    except ValueError:
        return None


def _check_joint(path: Path, joint: ElementTree.Element) -> None:
    name = joint.get("name")
    if joint.get("type") not in MOVING_JOINTS:
        return
    axis = joint.find("axis")
    if axis is None:
        return  # URDF's default axis is (1, 0, 0)
    xyz = axis.get("xyz")
    values = _floats(xyz)
    if values is None or len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ModelLoadError(str(path), f"joint {name!r}: axis xyz must be three finite numbers; got {xyz!r}")
    if not any(values):
        raise ModelLoadError(str(path), f"joint {name!r}: axis xyz must be a non-zero vector; got {xyz!r}")


def _check_inertial(path: Path, link: ElementTree.Element) -> None:
    name = link.get("name")
    inertial = link.find("inertial")
    if inertial is None:
        return
    mass_element = inertial.find("mass")
    if mass_element is not None:
        raw = mass_element.get("value")
        mass = _floats(raw)
        if mass is None or len(mass) != 1 or not math.isfinite(mass[0]) or mass[0] < 0.0:
            raise ModelLoadError(
                str(path), f"link {name!r}: mass must be a finite number >= 0 [kg]; got {raw!r}"
            )
    element = inertial.find("inertia")
    if element is None:
        return
    values = {}
    for key in INERTIA_KEYS:
        raw = element.get(key, "0")
        number = _floats(raw)
        if number is None or len(number) != 1 or not math.isfinite(number[0]):
            raise ModelLoadError(
                str(path), f"link {name!r}: inertia {key} must be a finite number; got {raw!r}"
            )
        values[key] = number[0]
    v = values
    tensor = np.array(
        [[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]]
    )
    moments = np.linalg.eigvalsh(tensor)
    tolerance = INERTIA_TOLERANCE * max(float(np.max(np.abs(moments))), 1e-300)
    shown = ", ".join(f"{key}={v[key]:g}" for key in INERTIA_KEYS)
    if moments[0] < -tolerance:
        raise ModelLoadError(
            str(path),
            f"link {name!r}: inertia must be positive semi-definite (principal moments "
            f"{', '.join(f'{m:.4g}' for m in moments)} kg·m²); got {shown}",
        )
    if moments[0] + moments[1] < moments[2] - tolerance:
        raise ModelLoadError(
            str(path),
            f"link {name!r}: inertia violates the triangle inequality I1 + I2 >= I3 (principal moments "
            f"{', '.join(f'{m:.4g}' for m in moments)} kg·m²); got {shown}",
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


def open_empty_ranges(model: pin.Model) -> list[str]:
    """Treat a position range of zero width (``lower = upper``, often meant as none) as no limit.

    Changes ``model`` in place; returns the warning to show, if any.
    """
    low, high = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    empty = [
        (name, joint)
        for name, joint in zip(model.names[1:], model.joints[1:], strict=True)
        if joint.nq == joint.nv
        and joint.nq > 0
        and np.all(low[joint.idx_q : joint.idx_q + joint.nq] >= high[joint.idx_q : joint.idx_q + joint.nq])
    ]
    if not empty:
        return []
    for _, joint in empty:
        span = slice(joint.idx_q, joint.idx_q + joint.nq)
        low[span], high[span] = -np.inf, np.inf
    model.lowerPositionLimit, model.upperPositionLimit = low, high
    names = ", ".join(str(name) for name, _ in empty)
    return [f"joints {names} give an empty position range: taken as unlimited"]
