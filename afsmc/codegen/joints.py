"""A Pinocchio model as the numbers the generators need: per joint its parent, placement, axis and body.

Pinocchio has already folded the bodies of fixed joints into their parents (the URDF
parser merges them, and a reduced model locks joints the same way), so a model's joints are
its moving ones. The generators handle one-degree-of-freedom joints: revolute about an axis
(``JointModelRX/RY/RZ`` and ``RevoluteUnaligned``), continuous (``RUBX/RUBY/RUBZ`` and
``RevoluteUnboundedUnaligned``, whose configuration is (cos θ, sin θ)) and prismatic
(``PX/PY/PZ`` and ``PrismaticUnaligned``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from afsmc.codegen.expressions import snapped
from afsmc.codegen.spatial import Matrix6, Transform, inertia_matrix
from afsmc.core.exceptions import InvalidParameterError

_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}
#: Pinocchio's joint types the generators know: short name -> (kind, axis; ``None``: the joint's own).
JOINT_TYPES: dict[str, tuple[str, tuple[float, float, float] | None]] = {
    **{f"JointModelR{a}": ("revolute", axis) for a, axis in _AXES.items()},
    **{f"JointModelRUB{a}": ("continuous", axis) for a, axis in _AXES.items()},
    **{f"JointModelP{a}": ("prismatic", axis) for a, axis in _AXES.items()},
    "JointModelRevoluteUnaligned": ("revolute", None),
    "JointModelRevoluteUnboundedUnaligned": ("continuous", None),
    "JointModelPrismaticUnaligned": ("prismatic", None),
}


@dataclass(frozen=True)
class Joint:
    """One joint of the model and the body it carries.

    Attributes:
        name: Joint name.
        kind: ``"revolute"``, ``"continuous"`` or ``"prismatic"``.
        axis: Unit axis in the joint frame.
        parent: Index of the parent joint in the model's list (−1: the base).
        idx_q: Index of its configuration in q (two entries, cos and sin, for continuous).
        idx_v: Index of its velocity in v.
        placement: Joint frame in the parent joint's frame (constant).
        inertia: Spatial inertia of its body in the joint frame (numbers).
        armature: Rotor inertia added to the joint's diagonal [kg·m² or kg].
    """

    name: str
    kind: str
    axis: tuple[float, float, float]
    parent: int
    idx_q: int
    idx_v: int
    placement: Transform
    inertia: Matrix6
    armature: float


def model_joints(model: pin.Model) -> tuple[Joint, ...]:
    """The joints of a Pinocchio model, in its order (parents before children).

    Raises:
        InvalidParameterError: A joint of a type the generators do not handle (its name and
            type are given, with the types that are).
    """
    joints = []
    for i in range(1, model.njoints):
        joint = model.joints[i]
        short = joint.shortname()
        if short not in JOINT_TYPES:
            known = "revolute, continuous or prismatic joints (" + ", ".join(JOINT_TYPES) + ")"
            raise InvalidParameterError(f"joint {model.names[i]}", short, known)
        kind, axis = JOINT_TYPES[short]
        if axis is None:
            axis = _axis(model, i, kind)
        placement = model.jointPlacements[i]
        body = model.inertias[i]
        joints.append(
            Joint(
                name=str(model.names[i]),
                kind=kind,
                axis=axis,
                parent=int(model.parents[i]) - 1,
                idx_q=int(joint.idx_q),
                idx_v=int(joint.idx_v),
                placement=Transform(
                    [[snapped(x) for x in row] for row in np.asarray(placement.rotation).tolist()],
                    [float(x) for x in np.asarray(placement.translation)],
                ),
                inertia=inertia_matrix(
                    float(body.mass), body.lever.tolist(), np.asarray(body.inertia).tolist()
                ),
                armature=float(model.armature[joint.idx_v]),
            )
        )
    return tuple(joints)


def _axis(model: pin.Model, i: int, kind: str) -> tuple[float, float, float]:
    """The unit axis of joint i, from its motion subspace (the bindings do not give every type's axis)."""
    joint = model.joints[i]
    data = joint.createData()
    joint.calc(data, pin.neutral(model))
    subspace = np.asarray(data.S, dtype=float).reshape(6)
    axis = subspace[:3] if kind == "prismatic" else subspace[3:]
    return float(axis[0]), float(axis[1]), float(axis[2])


def gravity(model: pin.Model) -> tuple[float, float, float]:
    """The model's gravity in the world frame [m/s²]."""
    g = np.asarray(model.gravity.linear, dtype=float)
    return float(g[0]), float(g[1]), float(g[2])
