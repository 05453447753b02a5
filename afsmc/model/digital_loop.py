"""The controller board: what it measures of the state and when its torque lands.

The ideal loop hands the controller the exact state (q, q̇) and applies its torque at
once. A :class:`DigitalLoop` makes the loop look like a real controller board, each effect
switchable on its own:

- **sample and hold**: the control period is separate from the physics step
  (``control_dt`` of :func:`afsmc.simulate`, a whole multiple of ``dt``);
- **measurement noise**: seeded Gaussian noise on q and on q̇ (``noise_q``, ``noise_dq``);
- **encoder quantization**: measured positions rounded to a multiple of ``quantization``;
- **computation delay**: the torque computed from sample k is applied at sample k+d
  (``delay`` = d samples); until then the first command is applied;
- **torque saturation**: at the URDF's effort limits (``Plant(torque_limits=True)``);
- **velocity**: read with noise (``velocity="measured"``), estimated by a filtered difference
  of the measured positions (``"difference"``), or by an observer on the nominal model that
  also predicts the state at the time the delayed torque lands (``"observer"``).

:class:`afsmc.simulation.sensor.Sensor` is the stateful part that measures the state at
each control sample and holds the delayed torques; :func:`afsmc.simulate` builds one per run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import choice, integer, non_negative_float, one_or_per_joint

#: Largest computation delay [control periods].
MAX_DELAY = 100
#: Largest position noise σ and encoder step [rad]: half a turn (an encoder that cannot tell
#: half a turn apart measures nothing).
MAX_POSITION_ERROR = math.pi
#: Largest velocity noise σ [rad/s]: the speed beyond which the simulator calls a run diverged.
MAX_VELOCITY_ERROR = 1e3
#: The sensor's noise levels and encoder step with their largest values and units.
SENSOR_LIMITS = {
    "noise_q": (MAX_POSITION_ERROR, "rad"),
    "noise_dq": (MAX_VELOCITY_ERROR, "rad/s"),
    "quantization": (MAX_POSITION_ERROR, "rad"),
}
#: Finest encoder step [rad]: 2π/2^52, where a double no longer resolves a position within a turn.
FINEST_STEP = 2.0 * math.pi / 2**52


#: Where the controller's q̇ comes from.
VELOCITY_SOURCES = ("measured", "difference", "observer")


@dataclass(frozen=True)
class DigitalLoop:
    """Settings of the digital control loop; the defaults are the ideal loop.

    Attributes:
        noise_q: Standard deviation of the Gaussian noise on measured positions [rad];
            0 switches it off; at most :data:`MAX_POSITION_ERROR`.
        noise_dq: Standard deviation of the noise on measured velocities [rad/s]; 0 off; at
            most :data:`MAX_VELOCITY_ERROR`.
            Must be 0 when the velocity is estimated (there is no velocity reading then).
        quantization: Encoder resolution: measured positions are rounded to a multiple of
            it [rad] (e.g. 2π/2^16 for a 16-bit encoder); 0 off; between :data:`FINEST_STEP`
            and :data:`MAX_POSITION_ERROR`.
        delay: Computation delay in control periods: each torque is applied ``delay``
            samples after the sample it was computed from (0: at once; ``True`` means 1).
        velocity: ``"measured"``, ``"difference"`` (filtered difference of the measured
            positions) or ``"observer"`` (a state observer on the nominal model, which also
            predicts the state ``delay`` periods ahead with the torques already sent).
        velocity_filter_time: Time constant of the low-pass on the position difference
            [s], one or one per joint; 0 uses the raw difference; ``None``: the design's
            (1 ms without one).
        observer_bandwidth: Bandwidth of the observer's error dynamics [rad/s] (its three
            poles at e^{-ωT}), one or one per joint; ``None``: the design's (a fifth of 1/T
            without one).
        seed: Seed of the measurement noise.
    """

    noise_q: float = 0.0
    noise_dq: float = 0.0
    quantization: float = 0.0
    delay: int = 0
    velocity: str = "measured"
    velocity_filter_time: float | tuple[float, ...] | None = None
    observer_bandwidth: float | tuple[float, ...] | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        for name, (largest, unit) in SENSOR_LIMITS.items():
            value = non_negative_float(name, getattr(self, name))
            if value > largest:
                raise InvalidParameterError(name, getattr(self, name), f"at most {largest:.4g} {unit}")
            object.__setattr__(self, name, value)
        if 0.0 < self.quantization < FINEST_STEP:
            raise InvalidParameterError(
                "quantization", self.quantization, f"0 (off) or at least {FINEST_STEP:.3g} rad (2π/2^52)"
            )
        choice("velocity", self.velocity, VELOCITY_SOURCES)
        if self.velocity != "measured" and self.noise_dq > 0.0:
            raise InvalidParameterError(
                "noise_dq", self.noise_dq, "0 when the velocity is estimated (there is no velocity reading)"
            )
        object.__setattr__(
            self,
            "velocity_filter_time",
            one_or_per_joint("velocity_filter_time", self.velocity_filter_time, minimum=0.0),
        )
        object.__setattr__(
            self, "observer_bandwidth", one_or_per_joint("observer_bandwidth", self.observer_bandwidth)
        )
        for name, source in (("velocity_filter_time", "difference"), ("observer_bandwidth", "observer")):
            if getattr(self, name) is not None and self.velocity != source:
                raise InvalidParameterError(name, getattr(self, name), f"given with velocity {source!r}")
        integer("seed", self.seed, minimum=0)
        delay = int(self.delay) if isinstance(self.delay, bool) else self.delay
        object.__setattr__(self, "delay", integer("delay", delay, minimum=0, maximum=MAX_DELAY))

    @property
    def estimate_velocity(self) -> bool:
        """True when q̇ is estimated from the measured positions, not read."""
        return self.velocity != "measured"

    @property
    def is_ideal(self) -> bool:
        """True when the loop measures the exact state and applies the torque at once."""
        return (
            self.noise_q == 0.0
            and self.noise_dq == 0.0
            and self.quantization == 0.0
            and self.delay == 0
            and self.velocity == "measured"
        )

    def table(self) -> dict[str, object]:
        """The ``[loop]`` table that gives this loop: its fields that differ from the ideal loop's."""
        ideal = DigitalLoop()
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        return {name: value for name, value in values.items() if value != getattr(ideal, name)}

    def describe(self) -> str:
        """One-line description for reports."""
        if self.is_ideal:
            return "ideal measurement, no delay"
        parts = []
        if self.noise_q > 0.0:
            parts.append(f"noise on q σ={self.noise_q:g} rad")
        if self.noise_dq > 0.0:
            parts.append(f"noise on q̇ σ={self.noise_dq:g} rad/s")
        if self.quantization > 0.0:
            parts.append(f"encoder step {self.quantization:.3g} rad")
        if self.velocity == "difference":
            when = (
                "designed" if self.velocity_filter_time is None else f"{_text(self.velocity_filter_time)} s"
            )
            parts.append(f"q̇ by filtered difference (τ {when})")
        if self.velocity == "observer":
            when = (
                "designed" if self.observer_bandwidth is None else f"{_text(self.observer_bandwidth)} rad/s"
            )
            parts.append(f"q̇ by model observer ({when}), delay compensated")
        if self.delay:
            parts.append("one-sample delay" if self.delay == 1 else f"{self.delay}-sample delay")
        parts.append(f"seed {self.seed}")
        return ", ".join(parts)


def _text(value: float | tuple[float, ...]) -> str:
    return f"{value:.3g}" if isinstance(value, float) else "[" + ", ".join(f"{v:.3g}" for v in value) + "]"


#: The loop of the report's digital section (run at 1 kHz control): position noise σ = 1e-5 rad,
#: velocity noise σ = 1e-3 rad/s, a 16-bit encoder (2π/2^16 rad) and a one-sample delay.
TYPICAL = DigitalLoop(noise_q=1e-5, noise_dq=1e-3, quantization=2.0 * math.pi / 2**16, delay=1)
#: :data:`TYPICAL` with q̇ estimated from the encoder by a filtered difference.
ESTIMATED_VELOCITY = DigitalLoop(
    noise_q=1e-5, quantization=2.0 * math.pi / 2**16, delay=1, velocity="difference"
)
#: :data:`ESTIMATED_VELOCITY` with the model observer instead of the difference.
OBSERVED_VELOCITY = DigitalLoop(
    noise_q=1e-5, quantization=2.0 * math.pi / 2**16, delay=1, velocity="observer"
)
