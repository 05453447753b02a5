"""The recursive Newton-Euler algorithm and the articulated-body algorithm, unrolled for one model.

Both follow Featherstone (*Rigid Body Dynamics Algorithms*, 2008, tables 5.1 and 7.1) in the
joint frames, as Pinocchio's ``rnea`` and ``aba`` do, with Pinocchio's conventions: the base
accelerates at −g instead of carrying gravity on every body, and a joint's armature adds to
its diagonal (τ_i += a_i·q̈_i in RNEA, D_i += a_i in ABA). A joint's transform to its parent
is its constant placement times the joint's own motion, applied in two steps so that the
placement's zeros and ones fold away.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from afsmc.codegen.expressions import Code, Scalar, Term
from afsmc.codegen.joints import Joint
from afsmc.codegen.spatial import (
    IDENTITY,
    ZERO3,
    Mat3,
    Matrix6,
    Spatial,
    Transform,
    force_cross,
    force_to_parent,
    inertia_to_parent,
    matrix_times,
    motion_cross,
    motion_to_child,
    plus,
)


def joint_motion(code: Code, joint: Joint, q: str) -> Transform:
    """The joint's own transform at configuration ``q`` (the name of the C array)."""
    u = joint.axis
    if joint.kind == "prismatic":
        x = f"{q}[{joint.idx_q}]"
        return Transform(IDENTITY, [code.mul(u[k], x) for k in range(3)])
    if joint.kind == "continuous":
        c: Scalar = f"{q}[{joint.idx_q}]"
        s: Scalar = f"{q}[{joint.idx_q + 1}]"
    else:
        c = code.call("cos", f"{q}[{joint.idx_q}]")
        s = code.call("sin", f"{q}[{joint.idx_q}]")
    skew = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]]
    aligned = sorted(abs(x) for x in u) == [0.0, 0.0, 1.0]
    versine = 0.0 if aligned else code.sub(1.0, c)
    rotation: Mat3 = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            along = u[i] * u[j]
            if aligned and i == j and along == 1.0:
                rotation[i][j] = 1.0  # the axis itself does not move
                continue
            diagonal = 1.0 if i == j else 0.0
            rotation[i][j] = code.dot([(diagonal, c, 1.0), (skew[i][j], s, 1.0), (along, versine, 1.0)])
    return Transform(rotation, list(ZERO3))


def subspace(joint: Joint) -> Spatial:
    """The joint's motion subspace S (a unit twist, numbers)."""
    axis: Spatial = [float(x) for x in joint.axis]
    zero: Spatial = [0.0, 0.0, 0.0]
    return axis + zero if joint.kind == "prismatic" else zero + axis


def _scaled(code: Code, s: Spatial, x: Scalar) -> Spatial:
    return [code.mul(e, x) for e in s]


def _sdot(code: Code, s: Spatial, f: Sequence[Scalar]) -> Scalar:
    return code.dot([(1.0, e, x) for e, x in zip(s, f, strict=True)])


def _base_acceleration(gravity: Sequence[float]) -> Spatial:
    """−g as a motion: Pinocchio's base acceleration, which puts gravity on every body."""
    linear: Spatial = [-float(g) for g in gravity]
    return [*linear, 0.0, 0.0, 0.0]


class _Frames:
    """Each joint's two-step transform to its parent, computed once for the code."""

    def __init__(self, code: Code, joints: Sequence[Joint], q: str) -> None:
        self.code = code
        self.motions = [joint_motion(code, j, q) for j in joints]
        self.joints = joints

    def to_child(self, i: int, motion: Spatial) -> Spatial:
        """A motion of joint i's parent frame in joint i's frame."""
        placed = motion_to_child(self.code, self.joints[i].placement, motion)
        return motion_to_child(self.code, self.motions[i], placed)

    def to_parent(self, i: int, force: Spatial) -> Spatial:
        """A force of joint i's frame in its parent's frame."""
        moved = force_to_parent(self.code, self.motions[i], force)
        return force_to_parent(self.code, self.joints[i].placement, moved)

    def inertia_to_parent(self, i: int, matrix: Matrix6) -> Matrix6:
        """An inertia of joint i's frame in its parent's frame."""
        moved = inertia_to_parent(self.code, self.motions[i], matrix)
        return inertia_to_parent(self.code, self.joints[i].placement, moved)


def _parent_motion(values: list[Spatial], joint: Joint, base: Spatial) -> Spatial:
    return base if joint.parent < 0 else values[joint.parent]


def rnea(code: Code, joints: Sequence[Joint], gravity: Sequence[float]) -> None:
    """``tau = B(q) a + C(q, v) v + g(q)`` from the C arrays ``q``, ``v``, ``a`` into ``tau``."""
    frames = _Frames(code, joints, "q")
    velocities: list[Spatial] = []
    accelerations: list[Spatial] = []
    forces: list[Spatial] = []
    base = _base_acceleration(gravity)
    for i, joint in enumerate(joints):
        s = subspace(joint)
        joint_velocity = _scaled(code, s, f"v[{joint.idx_v}]")
        v_parent = _parent_motion(velocities, joint, [0.0] * 6)
        v = plus(code, frames.to_child(i, v_parent), joint_velocity)
        a = frames.to_child(i, _parent_motion(accelerations, joint, base))
        a = plus(
            code, plus(code, a, _scaled(code, s, f"a[{joint.idx_v}]")), motion_cross(code, v, joint_velocity)
        )
        momentum = matrix_times(code, joint.inertia, v)
        forces.append(plus(code, matrix_times(code, joint.inertia, a), force_cross(code, v, momentum)))
        velocities.append(v)
        accelerations.append(a)
    for i in reversed(range(len(joints))):
        joint = joints[i]
        torque = code.dot(
            [(1.0, e, x) for e, x in zip(subspace(joint), forces[i], strict=True)]
            + [(joint.armature, f"a[{joint.idx_v}]", 1.0)]
        )
        code.assign(f"tau[{joint.idx_v}]", torque)
        if joint.parent >= 0:
            forces[joint.parent] = plus(code, forces[joint.parent], frames.to_parent(i, forces[i]))


def _symmetric(code: Code, terms: Callable[[int, int], list[Term]]) -> Matrix6:
    """The symmetric 6x6 matrix whose entry (i, j), i ≤ j, is the sum of ``terms(i, j)``."""
    rows: Matrix6 = [[0.0] * 6 for _ in range(6)]
    for i in range(6):
        for j in range(i, 6):
            rows[i][j] = rows[j][i] = code.dot(terms(i, j))
    return rows


def _minus_outer(code: Code, m: Matrix6, x: Spatial, y: Spatial) -> Matrix6:
    """M − x yᵀ, for a symmetric result."""
    return _symmetric(code, lambda i, j: [(1.0, m[i][j], 1.0), (-1.0, x[i], y[j])])


def _sum(code: Code, a: Matrix6, b: Matrix6) -> Matrix6:
    """A + B of two symmetric matrices."""
    return _symmetric(code, lambda i, j: [(1.0, a[i][j], 1.0), (1.0, b[i][j], 1.0)])


def aba(code: Code, joints: Sequence[Joint], gravity: Sequence[float]) -> None:
    """``ddq = B(q)⁻¹ (tau − C(q, v) v − g(q))`` from the C arrays ``q``, ``v``, ``tau`` into ``ddq``."""
    frames = _Frames(code, joints, "q")
    velocities: list[Spatial] = []
    bias: list[Spatial] = []
    inertias: list[Matrix6] = []
    forces: list[Spatial] = []
    for i, joint in enumerate(joints):
        s = subspace(joint)
        joint_velocity = _scaled(code, s, f"v[{joint.idx_v}]")
        v = plus(code, frames.to_child(i, _parent_motion(velocities, joint, [0.0] * 6)), joint_velocity)
        velocities.append(v)
        bias.append(motion_cross(code, v, joint_velocity))
        inertias.append([list(row) for row in joint.inertia])
        forces.append(force_cross(code, v, matrix_times(code, joint.inertia, v)))
    gains: list[Spatial] = [[] for _ in joints]  # U_i / D_i
    columns: list[Spatial] = [[] for _ in joints]  # U_i
    pushes: list[Scalar] = [0.0 for _ in joints]  # u_i / D_i
    for i in reversed(range(len(joints))):
        joint = joints[i]
        s = subspace(joint)
        u_column = matrix_times(code, inertias[i], s)
        inverse = code.div(
            1.0, code.dot([(1.0, e, x) for e, x in zip(s, u_column, strict=True)], joint.armature)
        )
        effort = code.sub(f"tau[{joint.idx_v}]", _sdot(code, s, forces[i]))
        gain = [code.mul(x, inverse) for x in u_column]
        columns[i], gains[i], pushes[i] = u_column, gain, code.mul(effort, inverse)
        if joint.parent < 0:
            continue
        reduced = _minus_outer(code, inertias[i], gain, u_column)
        force = plus(code, forces[i], matrix_times(code, reduced, bias[i]))
        force = plus(code, force, [code.mul(x, effort) for x in gain])
        moved = frames.inertia_to_parent(i, reduced)
        inertias[joint.parent] = _sum(code, inertias[joint.parent], moved)
        forces[joint.parent] = plus(code, forces[joint.parent], frames.to_parent(i, force))
    accelerations: list[Spatial] = []
    base = _base_acceleration(gravity)
    for i, joint in enumerate(joints):
        a = plus(code, frames.to_child(i, _parent_motion(accelerations, joint, base)), bias[i])
        ddq = code.dot([(-1.0, g, x) for g, x in zip(gains[i], a, strict=True)], pushes[i])
        code.assign(f"ddq[{joint.idx_v}]", ddq)
        accelerations.append(plus(code, a, _scaled(code, subspace(joint), ddq)))
