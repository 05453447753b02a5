"""Spatial algebra (Featherstone's, in Pinocchio's conventions) on generated scalars.

Motions are (v, ω) and forces (f, n), linear part first, as six scalars; a rigid transform
M = (R, p) maps a point of the child frame to the parent frame, x_parent = R x + p (Pinocchio's
``liMi``). Each function writes its arithmetic into a :class:`~afsmc.codegen.expressions.Code`,
so that a number known when the code is generated (a zero of a joint axis, an identity
rotation) costs nothing at run time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from afsmc.codegen.expressions import Code, Scalar

Vec3 = list[Scalar]
Mat3 = list[list[Scalar]]
#: Six scalars, linear part first: a motion (v, ω) or a force (f, n).
Spatial = list[Scalar]
#: A symmetric 6x6 matrix as full rows (entries (i, j) and (j, i) are the same value).
Matrix6 = list[list[Scalar]]

ZERO3: Vec3 = [0.0, 0.0, 0.0]
IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


@dataclass(frozen=True)
class Transform:
    """A rigid transform (R, p): x_parent = R x_child + p.

    Attributes:
        rotation: R, rows.
        translation: p [m].
    """

    rotation: Mat3
    translation: Vec3


def cross(code: Code, a: Sequence[Scalar], b: Sequence[Scalar]) -> Vec3:
    """a × b."""
    return [
        code.dot([(1.0, a[1], b[2]), (-1.0, a[2], b[1])]),
        code.dot([(1.0, a[2], b[0]), (-1.0, a[0], b[2])]),
        code.dot([(1.0, a[0], b[1]), (-1.0, a[1], b[0])]),
    ]


def plus(code: Code, a: Sequence[Scalar], b: Sequence[Scalar]) -> list[Scalar]:
    """a + b, element by element."""
    return [code.add(x, y) for x, y in zip(a, b, strict=True)]


def rotate(code: Code, r: Mat3, x: Sequence[Scalar]) -> Vec3:
    """R x."""
    return [code.dot([(1.0, r[i][k], x[k]) for k in range(3)]) for i in range(3)]


def rotate_back(code: Code, r: Mat3, x: Sequence[Scalar]) -> Vec3:
    """Rᵀ x."""
    return [code.dot([(1.0, r[k][i], x[k]) for k in range(3)]) for i in range(3)]


def motion_to_child(code: Code, m: Transform, motion: Spatial) -> Spatial:
    """A motion of the parent frame in the child frame: ω' = Rᵀω, v' = Rᵀ(v − p × ω) (``actInv``)."""
    v, w = motion[:3], motion[3:]
    moved = [code.sub(v[i], c) for i, c in enumerate(cross(code, m.translation, w))]
    return rotate_back(code, m.rotation, moved) + rotate_back(code, m.rotation, w)


def force_to_parent(code: Code, m: Transform, force: Spatial) -> Spatial:
    """A force of the child frame in the parent frame: f' = R f, n' = R n + p × f' (``act``)."""
    f = rotate(code, m.rotation, force[:3])
    n = rotate(code, m.rotation, force[3:])
    return f + plus(code, n, cross(code, m.translation, f))


def motion_cross(code: Code, v: Spatial, m: Spatial) -> Spatial:
    """v × m of two motions: (ω × m_v + v_v × m_ω, ω × m_ω)."""
    linear = plus(code, cross(code, v[3:], m[:3]), cross(code, v[:3], m[3:]))
    return linear + cross(code, v[3:], m[3:])


def force_cross(code: Code, v: Spatial, f: Spatial) -> Spatial:
    """v ×* f of a motion and a force: (ω × f, ω × n + v × f)."""
    return cross(code, v[3:], f[:3]) + plus(code, cross(code, v[3:], f[3:]), cross(code, v[:3], f[:3]))


def matrix_times(code: Code, matrix: Matrix6, x: Sequence[Scalar]) -> Spatial:
    """M x for a 6x6 matrix."""
    return [code.dot([(1.0, row[k], x[k]) for k in range(6)]) for row in matrix]


def inertia_matrix(mass: float, lever: Sequence[float], inertia: Sequence[Sequence[float]]) -> Matrix6:
    """A body's spatial inertia in its frame: [[m I, −m[c]×], [m[c]×, I_c − m[c]×[c]×]] (numbers)."""
    c = [float(x) for x in lever]
    skew = [[0.0, -c[2], c[1]], [c[2], 0.0, -c[0]], [-c[1], c[0], 0.0]]
    square = [[sum(skew[i][k] * skew[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    rows: Matrix6 = [[0.0] * 6 for _ in range(6)]
    for i in range(3):
        for j in range(3):
            rows[i][j] = mass if i == j else 0.0
            rows[i][3 + j] = -mass * skew[i][j]
            rows[3 + i][j] = mass * skew[i][j]
            rows[3 + i][3 + j] = float(inertia[i][j]) - mass * square[i][j]
    return rows


def _symmetric(entry: Callable[[int, int], Scalar]) -> Mat3:
    """A symmetric 3x3 matrix from ``entry(i, j)`` evaluated for i ≤ j only."""
    rows: Mat3 = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(i, 3):
            rows[i][j] = rows[j][i] = entry(i, j)
    return rows


def _product(code: Code, a: Mat3, b: Mat3) -> Mat3:
    """A B of two 3x3 matrices."""
    return [[code.dot([(1.0, a[i][k], b[k][j]) for k in range(3)]) for j in range(3)] for i in range(3)]


def _transpose(a: Mat3) -> Mat3:
    return [[a[j][i] for j in range(3)] for i in range(3)]


def _skew(p: Sequence[Scalar], code: Code) -> Mat3:
    """[p]× (its negated entries as temporaries where they are run-time)."""
    minus = [code.mul(-1.0, x) for x in p]
    return [[0.0, minus[2], p[1]], [p[2], 0.0, minus[0]], [minus[1], p[0], 0.0]]


def inertia_to_parent(code: Code, m: Transform, matrix: Matrix6) -> Matrix6:
    """Xᵀ I X of a symmetric 6x6 inertia of the child frame, X the motion map parent → child.

    With I = [[A, B], [Bᵀ, C]]: rotated, A' = R A Rᵀ, B' = R B Rᵀ, C' = R C Rᵀ; then moved
    by p, A'' = A', B'' = B' − A'[p]×, C'' = C' + [p]×B' + ([p]×B')ᵀ − [p]×A'[p]×.
    """
    r = m.rotation
    a = [row[:3] for row in matrix[:3]]
    b = [row[3:] for row in matrix[:3]]
    c = [row[3:] for row in matrix[3:]]
    rt = _transpose(r)
    if r != IDENTITY:
        ra, rb, rc = _product(code, r, a), _product(code, r, b), _product(code, r, c)
        a = _symmetric(lambda i, j: code.dot([(1.0, ra[i][k], rt[k][j]) for k in range(3)]))
        b = _product(code, rb, rt)
        c = _symmetric(lambda i, j: code.dot([(1.0, rc[i][k], rt[k][j]) for k in range(3)]))
    if m.translation != ZERO3:
        px = _skew(m.translation, code)
        apx = _product(code, a, px)
        k = _product(code, px, b)
        b = [[code.sub(b[i][j], apx[i][j]) for j in range(3)] for i in range(3)]
        c = _symmetric(
            lambda i, j: code.dot(
                [
                    (1.0, c[i][j], 1.0),
                    (1.0, k[i][j], 1.0),
                    (1.0, k[j][i], 1.0),
                    *((-1.0, px[i][n], apx[n][j]) for n in range(3)),
                ]
            ),
        )
    rows: Matrix6 = [[0.0] * 6 for _ in range(6)]
    for i in range(3):
        for j in range(3):
            rows[i][j], rows[i][3 + j] = a[i][j], b[i][j]
            rows[3 + i][j], rows[3 + i][3 + j] = b[j][i], c[i][j]
    return rows
