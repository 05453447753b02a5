"""The design's certificate: the conditions it rests on, per joint and controller, over the set.

``ok`` means the controller will track: every condition holds on every joint *and* every
joint's error bound after the settling time (:mod:`afsmc.design.tracking_bounds`, over the
design's uncertainty set) is within the tolerance (``targets.tolerance``, 0.01 rad). The
conditions (``docs/decisions.md`` derives them):

- **sliding**: the smallest gain the controller uses (for AFSMC, the smallest its supervisor
  reaches while the error stays in the bound) exceeds (1 + μ) times the uncertainty bound Δ̄;
- **torque budget**: max |u_eq| over the motion plus the largest gain it uses is within the
  effort limit, so the designed torque is never clipped;
- **loop**: the sampled loop at the largest gain it uses, on the lightest plant of the set,
  with the delay not predicted away and the actuator lag, is stable
  (:mod:`afsmc.design.loop_stability`);
- **noise**: the predicted RMS of the noise-induced reaching torque is within ν b;
- **error bound**: every joint's bound exists and is within the tolerance.

A failed line names the joint, the condition, the amount and what would fix it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.core.validation import choice
from afsmc.design import targets
from afsmc.design.applicability import CONTROLLERS
from afsmc.design.error_bounds import BOUNDED, ErrorBound
from afsmc.design.loop_stability import delay_margin, is_stable, lag_fraction
from afsmc.design.normalization import inverse_inertias, spectral_loop_gain
from afsmc.design.sizing import MOTION_SAMPLES, Design
from afsmc.design.tracking_bounds import error_bounds
from afsmc.model.trajectories import sample
from afsmc.model.uncertainty_set import StatedSet

#: The controller ``ok`` speaks for unless another is named: the paper's.
CERTIFIED = "afsmc"
#: Controllers whose gain is a linear layer the sampled loop condition applies to.
LAYERED = ("smc-bl", "fsmc", "afsmc")
#: What would fix a bound, by its largest term.
BOUND_FIXES = {
    "layer": "narrow the set or give the reaching law more torque (a stronger actuator, a slower motion)",
    "gain": "narrow the supervisor's range (kf_range)",
    "sampling": "a faster control rate",
    "lag": "a faster control rate or a faster actuator",
    "transient": "start on the trajectory, or a longer run",
    "model": "a lower bandwidth or a narrower set",
    "grid": "a lower bandwidth or a narrower set",
    "noise": "a quieter encoder or a lower bandwidth",
}
#: The terms the observer also fixes on a loop that does not run it (it predicts the delay away and
#: reads no noisy q̇): their advice names it only there.
OBSERVER_FIXES = ("lag", "noise")


@dataclass(frozen=True)
class JointCertificate:
    """The conditions of one joint, for the certified controller.

    Attributes:
        name: Joint name.
        effort_limit: τ̄ [N·m] (assumed where the URDF gives none).
        effort_stated: Whether the URDF gives τ̄.
        motion_torque: max |u_eq| over the motion and the start [N·m].
        torque_budget: τ̄ − max |u_eq| [N·m].
        reaching_gain: The largest reaching gain the controller uses [N·m].
        smallest_gain: The smallest [N·m].
        uncertainty: Δ̄ over the set [N·m].
        sliding_margin: smallest gain/Δ̄ − 1 [-] (must be at least μ).
        loop_gain: The sampled loop's gain at the largest gain, on the lightest plant [-].
        noise_torque: Predicted RMS of the noise-induced reaching torque [N·m].
        noise_limit: The amplitude it must stay within, ν b [N·m].
        error_bound: The controller's bound after the settling time [rad] (inf: none).
        error_bounds: Every bounded controller's bound [rad] (controllers without one absent).
    """

    name: str
    effort_limit: float
    effort_stated: bool
    motion_torque: float
    torque_budget: float
    reaching_gain: float
    smallest_gain: float
    uncertainty: float
    sliding_margin: float
    loop_gain: float
    noise_torque: float
    noise_limit: float
    error_bound: float
    error_bounds: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Certificate:
    """Every condition of a design over its uncertainty set, and whether the controller will track.

    Attributes:
        robot: Where the robot came from.
        scenario: Scenario name.
        mode: ``"paper"`` or ``"derived"``.
        controller: The controller ``ok`` and the joint rows speak for.
        tolerance: The tracking ``ok`` promises [rad].
        required_margin: μ [-].
        loop_gain_limit: ρ, the design's loop-gain rule [-].
        delay: Samples of delay not predicted away (the set's largest) [-].
        delay_margin: Further samples of delay the controller's loop stays stable with (-1: unstable).
        joints: One row per joint.
        uncertainty: The set the certificate covers.
        bounds: Each bounded controller's error bound.
        verdicts: Each controller's failed lines (empty: it will track).
        warnings: What the design assumed.
    """

    robot: str
    scenario: str
    mode: str
    controller: str
    tolerance: float
    required_margin: float
    loop_gain_limit: float
    delay: int
    delay_margin: int
    joints: tuple[JointCertificate, ...]
    uncertainty: StatedSet
    bounds: dict[str, ErrorBound]
    verdicts: dict[str, tuple[str, ...]]
    warnings: tuple[str, ...] = ()

    def failures(self, controller: str | None = None) -> list[str]:
        """One line per condition that fails for ``controller`` (the certified one by default)."""
        return list(self.verdicts.get(controller or self.controller, ("no certificate for this controller",)))

    @property
    def ok(self) -> bool:
        """True when the certified controller will track: every condition and bound holds."""
        return not self.failures()

    @property
    def settle_time(self) -> float | None:
        """When the bounds hold from [s]: the settling time of those there are (``None`` without any;
        a refused bound holds from no time)."""
        times = [bound.settle_time for bound in self.bounds.values() if bound.bounded]
        return max(times) if times else None

    def verdict(self, controller: str) -> bool:
        """True when ``controller`` will track on every plant of the set."""
        return controller in self.verdicts and not self.verdicts[controller]

    def to_json(self) -> dict[str, object]:
        """The certificate as plain data: the set with its units, every controller's verdict and bound."""
        controllers = {}
        for name, bound in self.bounds.items():
            entry: dict[str, object] = {"ok": self.verdict(name), "failures": list(self.verdicts[name])}
            if bound.bounded:
                entry["bound"] = bound.total.tolist()
                entry["terms"] = {k: v.tolist() for k, v in bound.terms.items()} | {
                    "noise": bound.noise.tolist()
                }
            else:
                entry["reason"] = bound.reason
            controllers[name] = entry
        return {
            "robot": self.robot,
            "scenario": self.scenario,
            "design": self.mode,
            "controller": self.controller,
            "ok": self.ok,
            "failures": self.failures(),
            "tolerance": self.tolerance,
            "settle_time": self.settle_time,
            "noise_quantile": self.bounds[self.controller].quantile
            if self.controller in self.bounds
            else None,
            "uncertainty": self.uncertainty.record(),
            "warnings": list(self.warnings),
            "required_margin": self.required_margin,
            "loop_gain_limit": self.loop_gain_limit,
            "delay": self.delay,
            "delay_margin": self.delay_margin,
            "controllers": controllers,
            "joints": [
                {
                    "name": j.name,
                    "effort_limit": j.effort_limit if j.effort_stated else None,
                    "torque_budget": j.torque_budget,
                    "motion_torque": j.motion_torque,
                    "reaching_gain": j.reaching_gain,
                    "smallest_gain": j.smallest_gain,
                    "uncertainty": j.uncertainty,
                    "sliding_margin": j.sliding_margin,
                    "loop_gain": j.loop_gain,
                    "noise_torque": j.noise_torque,
                    "noise_limit": j.noise_limit,
                    "error_bounds": j.error_bounds,
                }
                for j in self.joints
            ],
        }

    def format(self) -> str:
        """The certificate as a table with ✓/✗ per condition, the bounds of every controller, then
        the verdict with each failure."""
        from afsmc.design.certificate_text import format_certificate

        return format_certificate(self)


def _loop_gain(plan: Design, inverses: np.ndarray, gain: Vector) -> float:
    """The sampled loop's gain at ``gain`` on the lightest plant of the set [-]."""
    reached = spectral_loop_gain(inverses, plan.gains.kd, gain, plan.surface_scale, plan.control_dt)
    return reached / plan.uncertainty_set.lightest_inertia


def _verdict(
    plan: Design, bound: ErrorBound, low: Vector, high: Vector, loop: float, tolerance: float
) -> list[str]:
    """The failed lines of one controller."""
    lines, names = [], plan.robot.joint_names
    name, delta, mu = bound.controller, plan.uncertainty.total, plan.scenario.targets.sliding_margin
    for j, joint in enumerate(names):
        needed = (1.0 + mu) * delta[j]
        if name != "ctc" and low[j] < needed:
            lines.append(
                f"joint {joint}: sliding fails for {name}: smallest gain {low[j]:.4g} N·m < {1 + mu:g} x "
                f"uncertainty {delta[j]:.4g} N·m (short by {needed - low[j]:.4g} N·m): raise the smallest "
                "gain, narrow the set (payload, masses, disturbance) or use a stronger actuator"
            )
        used = plan.motion_torque[j] + high[j]
        if plan.effort_stated[j] and used > plan.effort[j] * (1.0 + 1e-9):
            lines.append(
                f"joint {joint}: torque budget fails for {name}: max |u_eq| + K = {used:.4g} N·m > effort "
                f"limit {plan.effort[j]:.4g} N·m (over by {used - plan.effort[j]:.4g} N·m): a stronger "
                "actuator, a slower or smaller motion, or a smaller gain"
            )
        noise_limit = plan.scenario.targets.noise_fraction * max(plan.budget[j], 0.0)
        if plan.noise_torque[j] > noise_limit * (1.0 + 1e-6):
            lines.append(
                f"joint {joint}: noise-induced torque {plan.noise_torque[j]:.3g} N·m RMS > {noise_limit:.3g} "
                f"N·m allowed: {_with_observer(plan, 'a quieter encoder')}"
            )
    stated = plan.uncertainty_set
    delay = _uncompensated(plan)
    alpha = lag_fraction(plan.control_dt, stated.actuator_lag[1])
    if name in LAYERED and not is_stable(loop, delay, alpha):
        lines.append(
            f"loop unstable for {name}: loop gain {loop:.3g} with {delay} sample(s) of delay not predicted "
            f"away and an actuator lag of {stated.actuator_lag[1]:g} s: "
            + _with_observer(plan, "a lower loop gain (loop_gain) or a slower surface (--bandwidth)")
        )
    if not bound.bounded:
        lines.append(f"no error bound for {name}: {bound.reason}")
        return lines
    total = bound.total
    for j, joint in enumerate(names):
        if total[j] > tolerance:
            term = bound.largest_term(j)
            amount = bound.noise[j] if term == "noise" else bound.terms[term][j]
            fix = _with_observer(plan, BOUND_FIXES[term]) if term in OBSERVER_FIXES else BOUND_FIXES[term]
            lines.append(
                f"joint {joint}: error bound {total[j]:.3g} rad > tolerance {tolerance:g} rad for {name} "
                f"(largest term: {term} {amount:.3g} rad): {fix}"
            )
    return lines


def _with_observer(plan: Design, fixes: str) -> str:
    """``fixes``, and --velocity observer where the loop does not run it yet."""
    return fixes if plan.loop.velocity == "observer" else f"{fixes}, or --velocity observer"


def _uncompensated(plan: Design) -> int:
    """Samples of delay the set allows that the design does not predict away."""
    return plan.uncertainty_set.delay[1] - (plan.delay if plan.compensated else 0)


def _gains(plan: Design, name: str, bound: ErrorBound) -> tuple[Vector, Vector]:
    """(smallest, largest) reaching gain a controller uses, per joint [N·m]."""
    if bound.gain_range is not None:
        return bound.gain_range
    zero = np.zeros(plan.robot.nv)
    fixed = {"ctc": (zero, zero), "fsmc": (plan.k_f, plan.k_f)}
    return fixed.get(name, (plan.k_r, plan.k_r))


def certify(
    plan: Design, controller: str = CERTIFIED, tolerance: float | None = None, *, only: bool = False
) -> Certificate:
    """The certificate of a design for ``controller`` (see the module docstring).

    Args:
        plan: The design.
        controller: The controller ``ok`` speaks for.
        tolerance: The tracking ``ok`` promises [rad]; ``None``: the scenario's ``targets.tolerance``.
        only: Bound ``controller`` alone (a run's certificate); else every bounded controller.

    Raises:
        UnknownNameError: ``controller`` is none of :data:`~afsmc.design.applicability.CONTROLLERS`.
        InvalidParameterError: ``plan`` is not a design, or ``tolerance`` is not in (0, π] rad.
    """
    if not isinstance(plan, Design):
        raise InvalidParameterError("plan", type(plan).__name__, "a Design: afsmc.design(robot, scenario)")
    choice("controller", controller, CONTROLLERS)
    tolerance = (
        plan.scenario.targets.tolerance if tolerance is None else targets.tolerance("tolerance", tolerance)
    )
    bounds = error_bounds(plan, (controller,) if only else BOUNDED)
    times = np.linspace(0.0, plan.scenario.duration, MOTION_SAMPLES)
    inverses = inverse_inertias(plan.robot, [*sample(plan.trajectory, times)[0], plan.start])
    verdicts, ranges, loops = {}, {}, {}
    for name, bound in bounds.items():
        ranges[name] = _gains(plan, name, bound)
        loops[name] = _loop_gain(plan, inverses, ranges[name][1]) if name in LAYERED else 0.0
        verdicts[name] = tuple(_verdict(plan, bound, *ranges[name], loops[name], tolerance))
    low, high = ranges.get(controller, (plan.kf_low, plan.kf_high))
    delta = plan.uncertainty.total
    own = bounds[controller].total if controller in bounds else np.full(plan.robot.nv, np.inf)
    rows = tuple(
        JointCertificate(
            name=name,
            effort_limit=float(plan.effort[j]),
            effort_stated=bool(plan.effort_stated[j]),
            motion_torque=float(plan.motion_torque[j]),
            torque_budget=float(plan.budget[j]),
            reaching_gain=float(high[j]),
            smallest_gain=float(low[j]),
            uncertainty=float(delta[j]),
            sliding_margin=float(low[j] / delta[j] - 1.0) if delta[j] > 0 else float("inf"),
            loop_gain=loops.get(controller, 0.0),
            noise_torque=float(plan.noise_torque[j]),
            noise_limit=float(plan.scenario.targets.noise_fraction * max(plan.budget[j], 0.0)),
            error_bound=float(own[j]),
            error_bounds={c: float(b.total[j]) for c, b in bounds.items() if b.bounded},
        )
        for j, name in enumerate(plan.robot.joint_names)
    )
    stated = plan.uncertainty_set
    return Certificate(
        robot=plan.robot.name,
        scenario=plan.scenario.name,
        mode=plan.mode,
        controller=controller,
        tolerance=tolerance,
        required_margin=plan.scenario.targets.sliding_margin,
        loop_gain_limit=plan.loop_gain_limit,
        delay=_uncompensated(plan),
        delay_margin=delay_margin(
            loops.get(controller, 0.0),
            _uncompensated(plan),
            lag_fraction(plan.control_dt, stated.actuator_lag[1]),
        ),
        joints=rows,
        uncertainty=stated,
        bounds=bounds,
        verdicts=verdicts,
        warnings=plan.warnings,
    )


__all__ = ["BOUNDED", "CERTIFIED", "Certificate", "JointCertificate", "certify"]
