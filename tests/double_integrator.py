"""A one-joint double integrator I q̈ = τ − d(t), closed by a controller at every step.

The joint turns about the vertical axis with its centre of mass on it, so the model has no
gravity, Coriolis or friction term: with u_eq on the exact model the sliding variable obeys
ṡ = −b (u_r − d) with b = K_d/I, the setting the sliding-mode laws are analysed in.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afsmc import Controller, CosineTrajectory, RobotModel, SurfaceGains, Tracking

#: Inertia about the axis [kg·m²].
INERTIA = 2.0
#: Surface gains (λ = 20 rad/s), so b = K_d/I = 0.5.
GAINS = SurfaceGains.create(40.0, 400.0, 1.0, 1)
#: b = K_d/I, the control coefficient of the sliding dynamics.
B = float(GAINS.kd[0] / INERTIA)
#: The desired motion [rad].
MOTION = CosineTrajectory(1, amplitude=0.5, omega=2.0)
#: The disturbance d(t) = D0 + A sin(ωt) [N·m]: |d| ≤ 5 N·m, its rate at most Aω = 12 N·m/s.
D0, A, OMEGA = 2.0, 3.0, 4.0


def disturbance(t: float) -> float:
    """d(t) [N·m]."""
    return D0 + A * float(np.sin(OMEGA * t))


URDF = f"""<?xml version="1.0"?>
<robot name="rotor">
  <link name="base"/>
  <joint name="axis" type="revolute">
    <parent link="base"/><child link="rotor"/><axis xyz="0 0 1"/>
    <limit lower="-100" upper="100" effort="1e6" velocity="1e3"/>
  </joint>
  <link name="rotor">
    <inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="{INERTIA}"/></inertial>
  </link>
</robot>
"""


def rotor(folder: Path) -> RobotModel:
    """The one-joint model, written to ``folder``."""
    path = folder / "rotor.urdf"
    path.write_text(URDF)
    return RobotModel.from_urdf(path)


def tracking(robot: RobotModel) -> Tracking:
    """The motion and surface every law of the tests is built on."""
    return Tracking(robot, MOTION, GAINS)


@dataclass(frozen=True)
class Run:
    """Arrays of a closed-loop run, one value per step.

    Attributes:
        t: Time [s].
        s: Sliding variable.
        s_rate: Its exact rate K_p ė + K_i e + K_d ë.
        u_r: Reaching torque [N·m].
    """

    t: np.ndarray
    s: np.ndarray
    s_rate: np.ndarray
    u_r: np.ndarray


def closed_loop(
    controller: Controller,
    disturbance: Callable[[float], float],
    duration: float,
    dt: float = 2e-5,
    offset: float = 0.05,
    on_step: Callable[[float], None] | None = None,
) -> Run:
    """Simulate I q̈ = τ − d(t) from q_d(0) + ``offset`` at the desired speed (semi-implicit Euler)."""
    controller.reset()
    q_d, dq_d, _ = MOTION(0.0)
    q, dq = q_d + offset, dq_d.copy()
    steps = round(duration / dt)
    t = np.arange(steps) * dt
    s, s_rate, u_r = (np.zeros(steps) for _ in range(3))
    g = GAINS
    for k, tk in enumerate(t):
        out = controller.step(float(tk), q, dq)
        ddq = (out.tau - disturbance(float(tk))) / INERTIA
        q_d, dq_d, ddq_d = MOTION(float(tk))
        s[k], u_r[k] = out.s[0], out.u_r[0]
        s_rate[k] = (g.kp * (dq_d - dq) + g.ki * (q_d - q) + g.kd * (ddq_d - ddq))[0]
        if on_step is not None:
            on_step(float(tk))
        dq = dq + dt * ddq
        q = q + dt * dq
    return Run(t, s, s_rate, u_r)


def settled_from(values: np.ndarray, t: np.ndarray, tolerance: float) -> float:
    """The first time after which |values| stays within ``tolerance`` (inf if it never does)."""
    outside = np.flatnonzero(np.abs(values) > tolerance)
    if outside.size == 0:
        return float(t[0])
    return float(t[outside[-1] + 1]) if outside[-1] + 1 < t.size else float("inf")
