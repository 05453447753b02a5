"""The robustness protocol: what each perturbation changes, over which range, and how a run is judged.

Each controller is designed once per robot, on the nominal scenario at the nominal control
period with the ideal loop, and keeps that design (its nominal model, its gains) at every
point. A perturbation changes one thing of the plant or of the loop at a time:

========================  =====================================================  ===============
perturbation              what changes                                           default range
========================  =====================================================  ===============
``mass_scale``            every link's mass and inertia, times the value          0.5 – 2
``payload``               a point mass at the end effector, share of robot_mass   0 – 0.5
``friction_scale``        the plant's friction, times the value                   0 – 4
``disturbance_scale``     the plant's disturbance τ_d(t), times the value         0 – 4
``noise``                 σ of q [rad], q̇ measured with σ 100/s times it          0 – 1e-3
``noise_filtered``        σ of q [rad], q̇ by a 1 ms low-pass of the difference    0 – 1e-3
``torque_noise``          σ of the applied torque, share of each joint's τ̄        0 – 0.05
``actuator_lag``          time constant of the actuators' first-order response    0 – 10 ms
``delay``                 torque applied that many control periods late           0 – 3
``control_period``        the controller's sample time, times the designed one    1 – 5
========================  =====================================================  ===============

A run is judged against the motion and the budget, not in radians or N·m: it passes when it
reaches its end (neither diverging, leaving the joint limits nor losing tracking,
:mod:`afsmc.simulation.outcome`), each joint's largest |e| over the second half of the run is
within :data:`TOLERANCE` of that joint's amplitude, and its torque stays below the ceiling
max |u_eq| + K̄ (the motion's torque plus the budget every law is given,
:mod:`afsmc.design.equal_terms`) but for at most :data:`SATURATION_SHARE` of the time. The
board repeats the judgement with both limits times each of :data:`TOLERANCE_FACTORS`.

Each point runs with several seeds (:func:`draw`): seed 0 is the protocol's own run (the
disturbance on time, every joint starting on the same side of the motion); the others run
the disturbance late by up to :data:`LATENESS` of the run, start each joint on a random side,
and draw the noise anew.

To add a perturbation, write its ``apply`` function ``(conditions, value, design, seed) ->
conditions`` and add a :class:`Perturbation` to :data:`PERTURBATIONS`; the config, the runs,
the scores and the page take it from there.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.design.sizing import Design
from afsmc.model.actuators import Actuators
from afsmc.model.digital_loop import MAX_DELAY, DigitalLoop
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.uncertainty import Friction, PaperDisturbance

#: σ of the velocity reading per unit of σ of the position [1/s] (the report's typical loop).
VELOCITY_NOISE_RATIO = 100.0
#: Largest |e| of a joint over the second half of a run for it to pass, as a share of that
#: joint's amplitude (half the range it moves over the run) [-]; the score measures how far a
#: perturbation can go before a controller that tracks stops tracking, the IAE how well it tracks.
TOLERANCE = 0.1
#: Largest share of the time the torque may spend at or above its ceiling max |u_eq| + K̄ [-].
SATURATION_SHARE = 0.1
#: Factors the board applies to both limits to show what hangs on them.
TOLERANCE_FACTORS = (0.5, 1.0, 2.0)
#: Statuses of a run that reached its end (``saturated`` is judged again against the ceiling).
FINISHED = ("ok", "saturated")
#: The disturbance of a seed k > 0 runs late by up to this share of the run [-].
LATENESS = 0.25
#: The point every controller is designed for and the tuned track is tuned on: no perturbation.
NOMINAL = "nominal"
#: w of the tuned track's objective, the same for every controller and robot (dimensionless):
#: J = mean over joints of ∫|e_j| dt/(A_j D) + w · mean of Σ|Δτ_j| T/(2 K̄_j D). The first term
#: is the mean error as a share of the amplitude A_j; the second is 1 for a torque switching
#: the whole budget K̄_j every control period T, so w = 0.01 prices that like a mean error of
#: 1 % of the amplitude.
CHATTERING_WEIGHT = 0.01
#: The run starts this many boundary layers off the surface on each joint: e(0) = n Φ/K_p ...
START_LAYERS = 2.0
#: ... but never more than this [rad].
START_OFFSET_LIMIT = 0.05
#: Share of the run, from its start, not held to the tolerance [-].
SETTLE_FRACTION = 0.5


@dataclass(frozen=True)
class Conditions:
    """What a point of the protocol runs under: the plant's conditions and the loop's.

    Attributes:
        mismatch: The plant's masses against the model's.
        friction, disturbance: The plant's unmodelled torques.
        actuators: Lag and torque noise.
        loop: Sensor and delay; ``None`` is the ideal loop.
        control_dt: The controller's sample time [s] (the runner rounds it to whole physics steps).
    """

    mismatch: ModelMismatch
    friction: Friction | None
    disturbance: PaperDisturbance | None
    actuators: Actuators
    loop: DigitalLoop | None
    control_dt: float


def nominal_conditions(plan: Design) -> Conditions:
    """The conditions the design was made for."""
    scenario = plan.scenario
    return Conditions(
        scenario.mismatch, plan.friction, plan.disturbance, scenario.actuators, None, plan.control_dt
    )


#: ``(nominal conditions, value, design, seed) -> conditions``.
Apply = Callable[[Conditions, float, Design, int], Conditions]


@dataclass(frozen=True)
class Perturbation:
    """One perturbation of the protocol.

    Attributes:
        name: Key in the config and column value in the results.
        label: Short label for tables and plots.
        unit: Unit of the values.
        low, high: The default range.
        apply: How a value changes the conditions.
        integer: True when only whole values make sense (the delay).
        minimum: Smallest admissible value.
        strict: True when ``minimum`` itself is not admissible.
        maximum: Largest admissible value.
    """

    name: str
    label: str
    unit: str
    low: float
    high: float
    apply: Apply
    integer: bool = False
    minimum: float = 0.0
    strict: bool = False
    maximum: float = float("inf")

    def check_range(self, low: float, high: float) -> None:
        """Raise unless low < high are both admissible: finite, within the bounds (whole numbers
        for an integer one)."""
        for field, value in (("low", low), ("high", high)):
            bad = not math.isfinite(value) or (value <= self.minimum if self.strict else value < self.minimum)
            if bad or value > self.maximum or (self.integer and value != round(value)):
                relation = ">" if self.strict else ">="
                what = "a whole number" if self.integer else "a number"
                upper = "" if self.maximum == float("inf") else f" and <= {self.maximum:g}"
                raise InvalidParameterError(field, value, f"{what} {relation} {self.minimum:g}{upper}")
        if high <= low:
            raise InvalidParameterError("high", high, f"greater than low = {low:g}")

    def values(self, points: int, low: float | None = None, high: float | None = None) -> Vector:
        """``points`` values evenly over [low, high] (the default range unless given); whole for integers."""
        a = self.low if low is None else low
        b = self.high if high is None else high
        values = np.linspace(a, b, points)
        return np.unique(np.round(values)) if self.integer else values


def robot_mass(robot: RobotModel) -> float:
    """Mass of all the robot's bodies, a fixed base included [kg] (what the payload axis is a share of;
    the grasp's and the uncertainty set's ``arm_mass`` count only the moving bodies)."""
    return float(sum(inertia.mass for inertia in robot.model.inertias))


def _mass(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    return replace(c, mismatch=replace(c.mismatch, mass_scale=v))


def _payload(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    return replace(c, mismatch=replace(c.mismatch, payload=v * robot_mass(plan.robot)))


def _friction(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    base = c.friction or Friction(viscous=0.0, coulomb=0.0)
    return replace(c, friction=replace(base, scale=base.scale * v))


def _disturbance(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    base = c.disturbance or PaperDisturbance(scale=0.0)
    return replace(c, disturbance=replace(base, scale=base.scale * v))


def _noise(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    return replace(c, loop=DigitalLoop(noise_q=v, noise_dq=VELOCITY_NOISE_RATIO * v, seed=seed))


def _noise_filtered(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    return replace(c, loop=DigitalLoop(noise_q=v, velocity="difference", seed=seed))


def _torque_noise(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    sigma = tuple(float(x) for x in v * np.where(np.isfinite(plan.effort), plan.effort, 0.0))
    return replace(c, actuators=replace(c.actuators, noise=sigma, seed=seed))


def _lag(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    return replace(c, actuators=replace(c.actuators, lag=v))


def _delay(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    return replace(c, loop=DigitalLoop(delay=round(v), seed=seed))


def _period(c: Conditions, v: float, plan: Design, seed: int) -> Conditions:
    return replace(c, control_dt=v * plan.control_dt)


#: The perturbations, in the order of the tables.
PERTURBATIONS: dict[str, Perturbation] = {
    p.name: p
    for p in (
        Perturbation("mass_scale", "link masses", "×", 0.5, 2.0, _mass, strict=True),
        Perturbation("payload", "payload", "× arm mass", 0.0, 0.5, _payload),
        Perturbation("friction_scale", "friction", "×", 0.0, 4.0, _friction),
        Perturbation("disturbance_scale", "disturbance", "×", 0.0, 4.0, _disturbance),
        Perturbation("noise", "noise", "rad", 0.0, 1e-3, _noise),
        Perturbation("noise_filtered", "noise, q̇ filtered", "rad", 0.0, 1e-3, _noise_filtered),
        Perturbation("torque_noise", "torque noise", "× τ̄", 0.0, 0.05, _torque_noise),
        Perturbation("actuator_lag", "actuator lag", "s", 0.0, 0.01, _lag),
        Perturbation("delay", "delay", "samples", 0.0, 3.0, _delay, integer=True, maximum=MAX_DELAY),
        Perturbation("control_period", "control period", "× T", 1.0, 5.0, _period, strict=True),
    )
}


def start_offset(plan: Design) -> Vector:
    """e(0) of each joint: :data:`START_LAYERS` boundary layers, at most :data:`START_OFFSET_LIMIT` [rad]."""
    return np.minimum(START_LAYERS * plan.boundary_layer / plan.gains.kp, START_OFFSET_LIMIT)


@dataclass(frozen=True)
class Draw:
    """What a seed changes at a point: the noise, the disturbance's timing and the start.

    Attributes:
        seed: Seed of the point's noise.
        lateness: How late the disturbance runs [s].
        sides: +1 where a joint starts ahead of the motion (e(0) < 0), −1 behind it.
    """

    seed: int
    lateness: float
    sides: Vector


def draw(seed: int, index: int, duration: float, joints: int) -> Draw:
    """The draw of seed ``index`` of a point whose noise seed is ``seed`` (index 0: the protocol's run)."""
    if index == 0:
        return Draw(seed, 0.0, -np.ones(joints))
    rng = np.random.default_rng(seed)
    return Draw(seed, float(rng.uniform(0.0, LATENESS * duration)), rng.choice([-1.0, 1.0], joints))
