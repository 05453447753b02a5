"""The uncertainty set a certificate covers: every plant, disturbance and sensor it promises to track on.

The paper states its plant as bounded uncertainties (eq. 4: ΔD, ΔE, ΔF between bounds); afsmc
states the set as ranges of what differs between the controller's model and the arm:

- the plant's inertia: a payload at the end effector [kg, or a share of the arm's mass], a
  scale on every link's mass and inertia, and a further scale on the rotational inertias
  (the error of CAD inertias, δ);
- the unmodelled torques: a scale on the design's stated friction and on its stated
  disturbance, and the time the disturbance's steps come at (its shift);
- the sensor and the actuators: the largest encoder noise σ_q, velocity noise σ_q̇ and
  encoder step, the largest computation delay (by default the loop's own) and actuator lag
  (by default none).

:class:`UncertaintySet` is the stated input (a ``[uncertainty]`` table, ``--uncertainty``
flags); :meth:`UncertaintySet.resolve` makes it concrete for one robot, run and loop as a
:class:`StatedSet`, whose :meth:`~StatedSet.corners` are the vertices the design's bounds are
taken over: the inverse dynamics is linear in the masses, the payload and the rotational
inertias, the friction and the disturbance are linear in their scales, so the uncertainty
torque along a motion is multilinear in them and its extremes over the box are at vertices.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, fields
from typing import Any

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import integer, non_negative_float, number, number_range, positive_float, replaced
from afsmc.model.digital_loop import MAX_DELAY, SENSOR_LIMITS, DigitalLoop
from afsmc.model.grasp import arm_mass
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel

Range = tuple[float, float]

#: Units of the set's entries, for the certificate's record.
UNITS = {
    "payload": "kg",
    "payload_share": "share of the arm's mass",
    "mass_scale": "factor",
    "inertia_scale": "factor",
    "friction_scale": "factor on the stated friction",
    "disturbance_scale": "factor on the stated disturbance",
    "disturbance_shift": "s",
    "noise_q": "rad",
    "noise_dq": "rad/s",
    "quantization": "rad",
    "delay": "control periods",
    "actuator_lag": "s",
}
#: Largest scale the set admits on masses and inertias [-].
MAX_SCALE = 10.0


@dataclass(frozen=True)
class UncertaintySet:
    """The ranges a certificate covers; the defaults are what a user expects of a real arm.

    Attributes:
        payload: Payload at the end effector [kg], ``(low, high)``; ``None`` takes
            ``payload_share`` of the arm's mass.
        payload_share: Payload as a share of the mass of the arm's moving links [-].
        mass_scale: Factor on every link's mass and inertia [-].
        inertia_scale: Further factor on every link's rotational inertia alone [-] (δ:
            ``(1 − δ, 1 + δ)``).
        friction_scale: Factor on the friction the design states [-].
        disturbance_scale: Factor on the disturbance the design states [-].
        disturbance_shift: How late the disturbance may come [s], ``(low, high)``; ``None``
            is any time within the run, ``(0, duration)``.
        noise_q: Largest σ of the encoder noise [rad]; ``None``: the loop's.
        noise_dq: Largest σ of the velocity reading's noise [rad/s]; ``None``: the loop's.
        quantization: Largest encoder step [rad]; ``None``: the loop's.
        delay: Largest computation delay [control periods], at least the loop's; ``None``:
            the loop's.
        actuator_lag: Largest actuator time constant [s] (0: actuators that apply the command
            at once).
    """

    payload: Range | None = None
    payload_share: Range = (0.0, 0.1)
    mass_scale: Range = (0.9, 1.1)
    inertia_scale: Range = (1.0, 1.0)
    friction_scale: Range = (0.0, 1.0)
    disturbance_scale: Range = (0.0, 1.0)
    disturbance_shift: Range | None = None
    noise_q: float | None = None
    noise_dq: float | None = None
    quantization: float | None = None
    delay: int | None = None
    actuator_lag: float = 0.0

    def __post_init__(self) -> None:
        if self.payload is not None:
            object.__setattr__(
                self, "payload", number_range("uncertainty.payload", self.payload, minimum=0.0)
            )
        limits = {
            "payload_share": (0.0, 1.0),
            "mass_scale": (0.0, MAX_SCALE),
            "inertia_scale": (0.0, MAX_SCALE),
        }
        limits |= {"friction_scale": (0.0, MAX_SCALE), "disturbance_scale": (0.0, MAX_SCALE)}
        for name, (low, high) in limits.items():
            value = number_range(f"uncertainty.{name}", getattr(self, name), minimum=low, maximum=high)
            object.__setattr__(self, name, value)
        for name in ("mass_scale", "inertia_scale"):
            if getattr(self, name)[0] <= 0.0:
                raise InvalidParameterError(
                    f"uncertainty.{name}", getattr(self, name), "[low, high] with low > 0"
                )
        if self.disturbance_shift is not None:
            shift = number_range("uncertainty.disturbance_shift", self.disturbance_shift, minimum=0.0)
            object.__setattr__(self, "disturbance_shift", shift)
        object.__setattr__(
            self, "actuator_lag", non_negative_float("uncertainty.actuator_lag", self.actuator_lag)
        )
        for name, (largest, _) in SENSOR_LIMITS.items():  # the loop's own limits
            if getattr(self, name) is not None:
                level = number(f"uncertainty.{name}", getattr(self, name), minimum=0.0, maximum=largest)
                object.__setattr__(self, name, level)
        if self.delay is not None:
            integer("uncertainty.delay", self.delay, minimum=0, maximum=MAX_DELAY)

    def with_changes(self, **changes: Any) -> UncertaintySet:
        """A copy with some entries replaced, validated again."""
        return replaced(self, "uncertainty field", changes)

    def resolve(self, robot: RobotModel, duration: float, loop: DigitalLoop | None) -> StatedSet:
        """The set in numbers for one robot, run length [s] and loop.

        Raises:
            InvalidParameterError: A delay below the loop's (the design compensates the
                loop's delay; a set cannot promise less); a payload above :data:`MAX_SCALE` times
                the arm's mass; a disturbance shift or an actuator lag longer than the run.
        """
        duration = positive_float("duration", duration)
        loop = loop or DigitalLoop()
        if self.delay is not None and self.delay < loop.delay:
            raise InvalidParameterError(
                "uncertainty.delay", self.delay, f"at least the loop's delay, {loop.delay} control periods"
            )
        arm = arm_mass(robot)
        payload = self.payload or (arm * self.payload_share[0], arm * self.payload_share[1])
        if payload[1] > MAX_SCALE * arm:
            raise InvalidParameterError(
                "uncertainty.payload",
                payload,
                f"at most {MAX_SCALE:g} times the arm's mass, {MAX_SCALE * arm:.4g} kg",
            )
        shift = self.disturbance_shift or (0.0, float(duration))
        for name, value in (("disturbance_shift", shift), ("actuator_lag", (0.0, self.actuator_lag))):
            if value[1] > duration:
                raise InvalidParameterError(
                    f"uncertainty.{name}", value[1], f"at most the run's duration, {duration:g} s"
                )
        return StatedSet(
            payload=payload,
            mass_scale=self.mass_scale,
            inertia_scale=self.inertia_scale,
            friction_scale=self.friction_scale,
            disturbance_scale=self.disturbance_scale,
            disturbance_shift=shift,
            noise_q=max(loop.noise_q, self.noise_q or 0.0),
            noise_dq=max(loop.noise_dq, self.noise_dq or 0.0),
            quantization=max(loop.quantization, self.quantization or 0.0),
            delay=(loop.delay, loop.delay if self.delay is None else self.delay),
            actuator_lag=(0.0, self.actuator_lag),
            arm_mass=arm,
        )


@dataclass(frozen=True)
class PlantCase:
    """One plant of the set: how its inertia differs and how strong its friction and disturbance are.

    Attributes:
        mass_scale, inertia_scale: Factors on the links' masses and rotational inertias [-].
        payload: Payload at the end effector [kg].
        friction_scale, disturbance_scale: Factors on the stated friction and disturbance [-].
    """

    mass_scale: float
    inertia_scale: float
    payload: float
    friction_scale: float
    disturbance_scale: float

    @property
    def mismatch(self) -> ModelMismatch:
        """The plant's inertia relative to the model."""
        return ModelMismatch(self.mass_scale, self.payload, inertia_scale=self.inertia_scale)


#: The entries of a plant case that the corners span, in order.
CORNER_ENTRIES = tuple(f.name for f in fields(PlantCase))


@dataclass(frozen=True)
class StatedSet:
    """The uncertainty set in numbers for one robot, run and loop (see :meth:`UncertaintySet.resolve`).

    Attributes:
        payload: Payload range [kg].
        mass_scale, inertia_scale, friction_scale, disturbance_scale: Ranges of the factors [-].
        disturbance_shift: Range of the disturbance's delay [s].
        noise_q, noise_dq, quantization: Largest sensor noise [rad, rad/s] and encoder step [rad].
        delay: Range of the computation delay [control periods].
        actuator_lag: Range of the actuators' time constant [s].
        arm_mass: Mass of the arm's moving links [kg].
    """

    payload: Range
    mass_scale: Range
    inertia_scale: Range
    friction_scale: Range
    disturbance_scale: Range
    disturbance_shift: Range
    noise_q: float
    noise_dq: float
    quantization: float
    delay: tuple[int, int]
    actuator_lag: Range
    arm_mass: float

    def corners(self) -> list[PlantCase]:
        """Every vertex of the plant's box (repeated ones once), the nominal-most first."""
        ranges = [sorted(set(getattr(self, name))) for name in CORNER_ENTRIES]
        return [PlantCase(*values) for values in itertools.product(*ranges)]

    @property
    def lightest_inertia(self) -> float:
        """The smallest factor of the plant's inertia on the model's, over the set [-].

        A payload only adds inertia; masses and rotational inertias scale together by
        mass_scale and the rotational part again by inertia_scale.
        """
        return self.mass_scale[0] * min(1.0, self.inertia_scale[0])

    def outside(self, case: PlantCase, shift: float = 0.0) -> list[str]:
        """The entries of a plant (and a disturbance shift) that leave the set, as ``name value``."""
        values = {name: getattr(case, name) for name in CORNER_ENTRIES} | {"disturbance_shift": shift}
        ranges = self._ranges() | {"disturbance_shift": self.disturbance_shift}
        return [
            f"{name} {values[name]:.4g} {UNITS[name]} (set: {low:.4g} to {high:.4g})"
            for name, (low, high) in ranges.items()
            if not low - 1e-12 <= values[name] <= high + 1e-12
        ]

    def _ranges(self) -> dict[str, Range]:
        return {name: getattr(self, name) for name in CORNER_ENTRIES}

    def record(self) -> dict[str, Any]:
        """The set as plain data with its units, for the certificate's JSON."""
        share = [p / self.arm_mass if self.arm_mass > 0 else 0.0 for p in self.payload]
        entries: dict[str, Any] = {
            "payload": list(self.payload),
            "payload_share": share,
            **{name: list(getattr(self, name)) for name in CORNER_ENTRIES if name != "payload"},
            "disturbance_shift": list(self.disturbance_shift),
            "noise_q": self.noise_q,
            "noise_dq": self.noise_dq,
            "quantization": self.quantization,
            "delay": list(self.delay),
            "actuator_lag": list(self.actuator_lag),
            "arm_mass": self.arm_mass,
        }
        return {**entries, "units": {**UNITS, "arm_mass": "kg"}}

    def describe(self) -> str:
        """One line for the certificate."""
        low, high = self.payload
        parts = [
            f"payload {low:.3g}-{high:.3g} kg",
            f"masses x{self.mass_scale[0]:g}-{self.mass_scale[1]:g}",
        ]
        if self.inertia_scale != (1.0, 1.0):
            parts.append(f"inertias x{self.inertia_scale[0]:g}-{self.inertia_scale[1]:g} more")
        parts += [
            f"friction x{self.friction_scale[0]:g}-{self.friction_scale[1]:g}",
            f"disturbance x{self.disturbance_scale[0]:g}-{self.disturbance_scale[1]:g}"
            f" at {self.disturbance_shift[0]:g}-{self.disturbance_shift[1]:g} s late",
        ]
        if self.delay[1] > self.delay[0]:
            parts.append(f"delay {self.delay[0]}-{self.delay[1]} samples")
        if self.actuator_lag[1] > 0.0:
            parts.append(f"actuator lag up to {self.actuator_lag[1]:g} s")
        return ", ".join(parts)


def plant_case(mismatch: ModelMismatch, friction_scale: float, disturbance_scale: float) -> PlantCase:
    """The plant case of a run's mismatch and the scales of its friction and disturbance."""
    return PlantCase(
        mismatch.mass_scale, mismatch.inertia_scale, mismatch.payload, friction_scale, disturbance_scale
    )
