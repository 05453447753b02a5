"""A MuJoCo model of a :class:`~afsmc.model.robot.RobotModel`'s URDF, with physics equal to Pinocchio's.

MuJoCo compiles the same URDF file as Pinocchio. Everything MuJoCo would add on its own
is switched off explicitly, so that both engines integrate the same equation
B(q)q̈ + C(q,q̇)q̇ + g(q) = τ:

- geometry: every ``<visual>`` and ``<collision>`` element is removed before compiling
  (the link inertias are what matters, and ``package://`` mesh paths need not resolve);
  with no geoms, no inertia is inferred from geometry;
- joints: damping, armature, friction loss and stiffness are set to 0 (a URDF's
  ``<dynamics>`` is ignored, as Pinocchio's ABA ignores it) and limits are off;
- constraints: contacts, joint limits and equality constraints (URDF mimic joints) are
  disabled (``mjDSBL_CONSTRAINT | mjDSBL_CONTACT``);
- gravity: the robot's own (``(0, -9.81, 0)`` for the bundled planar arm);
- integrator: MuJoCo's semi-implicit Euler (``mjINT_EULER``), which is afsmc's ``"euler"``;
  the time step is set by whoever steps the model;
- fixed links are fused into their parent bodies (``fusestatic``), inertias are not
  rebalanced (``balanceinertia="false"``): a URDF whose inertias MuJoCo rejects fails.

Joints that the robot keeps locked (a reduced model, e.g. the Panda's fingers) are removed
and their child bodies moved to the locked configuration. A mismatch (mass scale, payload)
is applied to the MuJoCo bodies directly, independently of :meth:`RobotModel.perturbed`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any
from xml.etree import ElementTree

import numpy as np

from afsmc.core.dependencies import optional_import
from afsmc.core.exceptions import InvalidParameterError, ModelLoadError
from afsmc.core.types import Vector
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel

if TYPE_CHECKING:
    import mujoco


def import_mujoco() -> Any:
    """The ``mujoco`` module, or :class:`MissingDependencyError` with the install hint."""
    return optional_import("mujoco", "the MuJoCo plant", "'afsmc[mujoco]'")


def mujoco_model(robot: RobotModel, mismatch: ModelMismatch = ModelMismatch()) -> mujoco.MjModel:
    """Compile ``robot``'s URDF with MuJoCo, with the settings listed in the module docstring.

    Args:
        robot: A model loaded from a URDF file (its gravity and joint reduction are used).
        mismatch: Mass scale and payload applied to the MuJoCo bodies.

    Raises:
        MissingDependencyError: mujoco is not installed (the message has the install hint).
        InvalidParameterError: The robot was not loaded from a URDF file.
        ModelLoadError: MuJoCo cannot compile the URDF (MuJoCo's message is included).
    """
    mj = import_mujoco()
    if robot.urdf is None:
        raise InvalidParameterError("robot", robot.source, "a robot loaded from a URDF file")
    path = Path(robot.urdf)
    try:
        spec = mj.MjSpec.from_string(_geometry_free_urdf(robot))
        _lock_joints(mj, spec, robot)
        _set_physics(mj, spec, robot)
        _apply_mismatch(spec, robot, mismatch)
        return spec.compile()
    except ValueError as exc:  # MuJoCo reports parse and compile errors as ValueError
        message = " ".join(str(exc).split())
        raise ModelLoadError(str(path), f"MuJoCo cannot compile it: {message}") from exc


def _geometry_free_urdf(robot: RobotModel) -> str:
    """The URDF's text as loaded, without visual and collision elements, with afsmc's compiler options."""
    root = robot.urdf_root()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    for element in root.findall("mujoco"):
        root.remove(element)
    options = ElementTree.SubElement(root, "mujoco")
    ElementTree.SubElement(
        options,
        "compiler",
        {"angle": "radian", "discardvisual": "true", "fusestatic": "true", "balanceinertia": "false"},
    )
    return ElementTree.tostring(root, encoding="unicode")


def _set_physics(mj: Any, spec: Any, robot: RobotModel) -> None:
    """Zero every joint term Pinocchio does not model, disable constraints, set gravity."""
    for joint in spec.joints:
        for term in ("damping", "armature", "frictionloss", "stiffness", "springdamper", "ref"):
            setattr(joint, term, np.zeros_like(np.asarray(getattr(joint, term), dtype=float)))
        joint.limited = mj.mjtLimited.mjLIMITED_FALSE
        joint.actfrclimited = mj.mjtLimited.mjLIMITED_FALSE
    option = spec.option
    option.gravity = robot.gravity
    option.integrator = mj.mjtIntegrator.mjINT_EULER
    option.disableflags = int(mj.mjtDisableBit.mjDSBL_CONSTRAINT) | int(mj.mjtDisableBit.mjDSBL_CONTACT)


def _lock_joints(mj: Any, spec: Any, robot: RobotModel) -> None:
    """Remove the joints a reduced robot keeps locked, moving their bodies to the locked pose."""
    if robot.reduction is None:
        return
    kept, q_full = robot.reduction
    for equality in list(spec.equalities):  # mimic joints: disabled anyway, and may name a locked joint
        spec.delete(equality)
    values = _full_joint_values(robot, q_full)
    for joint in list(spec.joints):
        if joint.name in kept:
            continue
        body = joint.parent
        axis = np.asarray(joint.axis, dtype=float)
        axis = axis / np.linalg.norm(axis)
        rotation = _body_rotation(mj, body)
        value = values.get(joint.name, 0.0)
        if joint.type == mj.mjtJoint.mjJNT_HINGE:
            turn = np.zeros(4)
            mj.mju_axisAngle2Quat(turn, axis, value)
            turn_matrix = np.zeros(9)
            mj.mju_quat2Mat(turn_matrix, turn)
            pivot = np.asarray(joint.pos, dtype=float)
            body.pos = np.asarray(body.pos) + rotation @ (pivot - turn_matrix.reshape(3, 3) @ pivot)
            quat = np.zeros(4)
            mj.mju_mulQuat(quat, np.asarray(body.quat, dtype=float), turn)
            body.quat = quat
        elif joint.type == mj.mjtJoint.mjJNT_SLIDE:
            body.pos = np.asarray(body.pos) + rotation @ (axis * value)
        else:
            raise ModelLoadError(str(robot.urdf), f"cannot lock joint {joint.name!r} of type {joint.type}")
        spec.delete(joint)


def _full_joint_values(robot: RobotModel, q_full: np.ndarray) -> dict[str, float]:
    """Angle or offset of each joint of ``robot``'s full URDF model in a full configuration."""
    full = RobotModel.from_urdf(Path(str(robot.urdf)), balance_inertia=robot.balance_inertia)
    kinds = urdf_joint_types(robot)
    angles = joint_angles(q_full, [kinds.get(name) == "continuous" for name in full.joint_names])
    return {name: float(angle) for name, angle in zip(full.joint_names, angles, strict=True)}


def joint_angles(q: Vector, continuous: Sequence[bool]) -> Vector:
    """One angle (or offset) per joint of a Pinocchio configuration, as MuJoCo's qpos has them.

    ``continuous[j]`` says whether joint j is a URDF ``continuous`` joint, which Pinocchio
    stores as (cos, sin) (nq = 2, nv = 1) and MuJoCo as one angle; other joints are copied.
    """
    out = np.empty(len(continuous))
    cursor = 0
    for j, two in enumerate(continuous):
        if two:
            out[j] = np.arctan2(q[cursor + 1], q[cursor])
            cursor += 2
        else:
            out[j] = q[cursor]
            cursor += 1
    return out


def _body_rotation(mj: Any, body: Any) -> np.ndarray:
    """Rotation matrix of a body in its parent's frame."""
    quat = np.asarray(body.quat, dtype=float)
    matrix = np.zeros(9)
    mj.mju_quat2Mat(matrix, quat / np.linalg.norm(quat))
    return matrix.reshape(3, 3)


def _apply_mismatch(spec: Any, robot: RobotModel, mismatch: ModelMismatch) -> None:
    """Scale every body's mass and inertia; add the payload as a point mass at its link."""
    if mismatch.mass_scale != 1.0 or mismatch.inertia_scale != 1.0:
        for body in spec.bodies:
            body.mass = body.mass * mismatch.mass_scale
            body.inertia = np.asarray(body.inertia) * mismatch.inertia_factor
            if not np.any(np.isnan(body.fullinertia)):
                body.fullinertia = np.asarray(body.fullinertia) * mismatch.inertia_factor
    if mismatch.payload > 0.0:
        name = robot.payload_carrier(mismatch.payload_frame)
        carrier = spec.body(name)
        if carrier is None:
            joint = spec.joint(name)
            if joint is None:
                raise ModelLoadError(str(robot.urdf), f"no link or joint {name!r} to carry the payload")
            carrier = joint.parent
        payload = carrier.add_body(name="afsmc_payload_mass")
        payload.mass = mismatch.payload
        payload.inertia = np.zeros(3)
        payload.explicitinertial = True


def urdf_joint_types(robot: RobotModel) -> dict[str, str]:
    """Type of each joint of a robot's URDF (``revolute``, ``continuous``, ``prismatic``, ``fixed``...)."""
    root = robot.urdf_root()
    return {str(j.get("name")): str(j.get("type")) for j in root.iter("joint")}
