"""Gains and loop settings the user gives are held to the limits the derived ones meet, or refused
with the limit.

- **The surface.** Its bandwidth, ``max(K_p/(2 K_d), sqrt(K_i/K_d))`` per joint (both equal λ
  for the derived surface, K_p = 2λK_d and K_i = λ²K_d), lies between the derived design's
  floor, :data:`~afsmc.design.conditions.SLOWEST_BANDWIDTH`, and a tenth of the reaching
  loop's bandwidth (the time-scale separation of :mod:`afsmc.design.conditions`).
- **The reaching gains.** K_r, K_f and the supervisor's K_high are at most the torque budget
  b = τ̄ − max|u_eq| where the URDF states τ̄ and the plant saturates at it (the derived
  K_high is b itself): a larger gain only saturates the actuator.

- **The velocity estimator.** A filtered difference's lag limits the loop to 1/(4τ) rad/s and
  the surface to a tenth of that, which must reach the floor; an observer is at least as
  fast as the floor.

The paper's own gains are the ``paper`` preset and are not checked here (the certificate
reports them); a gain named in the scenario is.
"""

from __future__ import annotations

import numpy as np

from afsmc.control.sliding_surface import SurfaceGains
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Mask, Vector
from afsmc.design.conditions import SLOWEST_BANDWIDTH, TIME_SCALE_SEPARATION
from afsmc.design.scenario import Scenario
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.robot import RobotModel


def surface_bandwidth(gains: SurfaceGains) -> Vector:
    """max(K_p/(2 K_d), sqrt(K_i/K_d)) per joint: the faster of the surface's two time scales [rad/s]."""
    with np.errstate(over="ignore", divide="ignore"):
        return np.maximum(gains.kp / (2.0 * gains.kd), np.sqrt(gains.ki / gains.kd))


def check_surface(scenario: Scenario, gains: SurfaceGains, cap: Vector | float, robot: RobotModel) -> None:
    """Refuse given surface gains whose bandwidth is below the floor or above ``cap`` [rad/s].

    Args:
        scenario: Says which of K_p, K_i, K_d were given.
        gains: The surface, with the given gains and the design's others.
        cap: The largest bandwidth of each joint's surface [rad/s].
        robot: For the joint names.

    Raises:
        InvalidParameterError: Naming the given gain and the range it must lie in.
    """
    named = [name for name in ("kp", "ki", "kd") if getattr(scenario, name) is not None]
    if not named:
        return
    cap = np.broadcast_to(np.asarray(cap, dtype=float), gains.kp.shape)
    lam = surface_bandwidth(gains)
    bad = np.nonzero(~((lam >= SLOWEST_BANDWIDTH) & (lam <= cap * (1.0 + 1e-9))))[0]
    if bad.size == 0:
        return
    j = int(bad[0])
    kp, ki, kd, top = float(gains.kp[j]), float(gains.ki[j]), float(gains.kd[j]), float(cap[j])
    low = SLOWEST_BANDWIDTH
    slow = not lam[j] >= low
    with np.errstate(over="ignore", divide="ignore"):
        bounds = {  # the gain's bound that brings the surface back in range, the others held
            "kp": (
                kp / (2.0 * kd) > top or slow,
                f"at least {2.0 * kd * low:.4g}" if slow else f"at most {2.0 * kd * top:.4g}",
            ),
            "ki": (
                np.sqrt(ki / kd) > top or slow,
                f"at least {kd * low * low:.4g}" if slow else f"at most {kd * top * top:.4g}",
            ),
            "kd": (
                True,
                f"at most {max(kp / (2.0 * low), ki / low**2):.4g}"
                if slow
                else f"at least {max(kp / (2.0 * top), ki / top**2):.4g}",
            ),
        }
    field = next((name for name in named if bounds[name][0]), named[0])
    raise InvalidParameterError(
        field,
        getattr(scenario, field),
        f"{bounds[field][1]} (the surface's bandwidth max(K_p/(2 K_d), sqrt(K_i/K_d)) on joint "
        f"{robot.joint_names[j]} must lie between {low:g} and {top:.4g} rad/s, a tenth of its reaching "
        "loop's)",
    )


def check_reaching(
    scenario: Scenario, budget: Vector, stated: Mask, kf_high: Vector, robot: RobotModel
) -> None:
    """Refuse a given K_r, K_f or K_high above the torque budget of a joint that saturates (``stated``).

    Raises:
        InvalidParameterError: Naming the gain, the joint and its budget [N·m].
    """
    given = {name: getattr(scenario, name) for name in ("k_r", "k_f") if getattr(scenario, name) is not None}
    values = {name: np.broadcast_to(np.asarray(v, dtype=float), budget.shape) for name, v in given.items()}
    if scenario.kf_range is not None:
        given["kf_range"], values["kf_range"] = scenario.kf_range, kf_high
    for name, value in values.items():
        over = np.nonzero(stated & (budget > 0.0) & (value > budget * (1.0 + 1e-9)))[0]
        if over.size:
            j = int(over[0])
            raise InvalidParameterError(
                name,
                given[name],
                f"at most the torque budget of joint {robot.joint_names[j]}, τ̄ − max|u_eq| = "
                f"{budget[j]:.4g} N·m (a larger gain only saturates its actuator)",
            )


def check_loop(loop: DigitalLoop) -> None:
    """Refuse a given filter time or observer bandwidth too slow for the slowest surface a design takes.

    Raises:
        InvalidParameterError: Naming the setting and its bound.
    """
    if loop.velocity_filter_time is not None:
        slowest = max(np.atleast_1d(np.asarray(loop.velocity_filter_time, dtype=float)))
        longest = 0.25 * TIME_SCALE_SEPARATION / SLOWEST_BANDWIDTH
        if slowest > longest:
            raise InvalidParameterError(
                "velocity_filter_time",
                loop.velocity_filter_time,
                f"at most {longest:g} s (its lag limits the loop to 1/(4τ) rad/s, and the surface to a "
                f"tenth of that, at least {SLOWEST_BANDWIDTH:g} rad/s)",
            )
    bandwidth = loop.observer_bandwidth
    if bandwidth is not None and min(np.atleast_1d(np.asarray(bandwidth, dtype=float))) < SLOWEST_BANDWIDTH:
        raise InvalidParameterError(
            "observer_bandwidth",
            bandwidth,
            f"at least {SLOWEST_BANDWIDTH:g} rad/s (the slowest surface a design takes)",
        )
