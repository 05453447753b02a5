"""The design's certificate: each condition the design rests on, per joint, with its numbers.

Conditions (``docs/decisions.md`` derives them):

- **sliding**: the smallest reaching gain exceeds (1 + μ) times the uncertainty bound Δ̄
  (disturbance + friction + model error), so s is driven into the layer and held there;
- **torque budget**: max |u_eq| over the motion plus the largest reaching gain is within
  the effort limit, so the designed torque is never clipped;
- **loop gain**: the spectral radius of T K_d B⁻¹ diag(K/S) is at most ρ over the motion;
- **noise**: the predicted RMS of the noise-induced reaching torque is within ν b, and its
  sample-to-sample change within the chattering allowance;
- **delay margin**: the loop s_{k+1} = s_k − ρ' s_{k−d} with the reached loop gain ρ' and
  the delay d the design did not predict away is stable (ρ' < 2 sin(π/(2(2d+1)))), and
  how many more samples of delay it stays stable with;
- **error bound**: the predicted steady tracking-error bound of each controller [rad]; for
  super-twisting, the continuous-time bound on |s| after the largest jump of Δ
  (:mod:`afsmc.design.super_twisting`), through the surface's ‖g‖₁.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from afsmc.core.types import Vector
from afsmc.design.bounds import (
    sliding_error_bound,
    surface_to_error_gain,
)
from afsmc.design.sizing import Design
from afsmc.design.super_twisting import super_twisting_gains

#: Controllers whose error the certificate bounds, in the order of the table.
BOUNDED = ("ctc", "smc", "smc-bl", "fsmc", "afsmc", "smc-sta")


@dataclass(frozen=True)
class JointCertificate:
    """The conditions of one joint.

    Attributes:
        name: Joint name.
        effort_limit: τ̄ [N·m] (assumed where the URDF gives none).
        effort_stated: Whether the URDF gives τ̄.
        motion_torque: max |u_eq| over the motion and the start [N·m].
        torque_budget: τ̄ − max |u_eq| [N·m].
        reaching_gain: The largest reaching gain [N·m].
        smallest_gain: The smallest reaching gain (AFSMC's K_low) [N·m].
        uncertainty: Δ̄ [N·m].
        sliding_margin: K_low/Δ̄ − 1 [-] (must be at least μ).
        loop_gain: Spectral radius of the loop over the motion [-] (the same for every joint).
        noise_torque: Predicted RMS of the noise-induced reaching torque [N·m].
        noise_limit: The amplitude it must stay within, ν b [N·m].
        error_bound: Predicted steady tracking-error bound of AFSMC [rad].
        error_bounds: The same for each controller of :data:`BOUNDED` [rad].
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
    """Every condition of a design, and whether they all hold.

    Attributes:
        robot: Where the robot came from.
        scenario: Scenario name.
        mode: ``"paper"`` or ``"derived"``.
        required_margin: μ, the sliding margin the design asks for [-].
        loop_gain_limit: ρ [-].
        delay: Samples of delay left uncompensated [-].
        delay_margin: Further samples of delay the loop stays stable with (-1: unstable) [-].
        joints: One row per joint.
        warnings: What the design assumed.
    """

    robot: str
    scenario: str
    mode: str
    required_margin: float
    loop_gain_limit: float
    delay: int
    delay_margin: int
    joints: tuple[JointCertificate, ...]
    warnings: tuple[str, ...] = ()

    def failures(self) -> list[str]:
        """One line per condition that fails, naming the joint and by how much."""
        lines = []
        for j in self.joints:
            needed = (1.0 + self.required_margin) * j.uncertainty
            if j.smallest_gain < needed:
                lines.append(
                    f"joint {j.name}: sliding condition fails: smallest reaching gain "
                    f"{j.smallest_gain:.4g} N·m "
                    f"< {1 + self.required_margin:g} x uncertainty {j.uncertainty:.4g} N·m "
                    f"(short by {needed - j.smallest_gain:.4g} N·m)"
                )
            used = j.motion_torque + j.reaching_gain
            if j.effort_stated and used > j.effort_limit * (1.0 + 1e-9):
                lines.append(
                    f"joint {j.name}: torque budget fails: max |u_eq| + K = {used:.4g} N·m "
                    f"> effort limit {j.effort_limit:.4g} N·m (over by {used - j.effort_limit:.4g} N·m)"
                )
            if j.loop_gain > self.loop_gain_limit * (1.0 + 1e-6):
                lines.append(
                    f"joint {j.name}: loop gain {j.loop_gain:.4g} > {self.loop_gain_limit:.4g} "
                    f"(over by {j.loop_gain - self.loop_gain_limit:.4g})"
                )
            if j.noise_torque > j.noise_limit * (1.0 + 1e-6):
                lines.append(
                    f"joint {j.name}: noise-induced torque {j.noise_torque:.3g} N·m RMS "
                    f"> {j.noise_limit:.3g} N·m allowed"
                )
        if self.delay_margin < 0:
            lines.append(
                f"delay: {self.delay} uncompensated sample(s) make the loop unstable at loop gain "
                f"{self.joints[0].loop_gain:.3g} (limit {stability_limit(self.delay):.3g})"
            )
        return lines

    @property
    def ok(self) -> bool:
        """True when every condition holds on every joint."""
        return not self.failures()

    def to_json(self) -> dict[str, object]:
        """``{"robot", "ok", "joints": [{"name", "effort_limit", "torque_budget", ...}]}``."""
        return {
            "robot": self.robot,
            "scenario": self.scenario,
            "design": self.mode,
            "ok": self.ok,
            "failures": self.failures(),
            "warnings": list(self.warnings),
            "required_margin": self.required_margin,
            "loop_gain_limit": self.loop_gain_limit,
            "delay": self.delay,
            "delay_margin": self.delay_margin,
            "joints": [
                {
                    "name": j.name,
                    "effort_limit": j.effort_limit if j.effort_stated else None,
                    "torque_budget": j.torque_budget,
                    "motion_torque": j.motion_torque,
                    "reaching_gain": j.reaching_gain,
                    "uncertainty": j.uncertainty,
                    "sliding_margin": j.sliding_margin,
                    "loop_gain": j.loop_gain,
                    "noise_torque": j.noise_torque,
                    "noise_limit": j.noise_limit,
                    "error_bound": j.error_bound,
                    "error_bounds": j.error_bounds,
                }
                for j in self.joints
            ],
        }

    def format(self) -> str:
        """The certificate as a table with ✓/✗ per condition, then the failures."""
        mark = {True: "✓", False: "✗"}
        width = max(16, *(len(j.name) for j in self.joints))
        head = f"{'joint':<{width}} {'effort':>9} {'budget':>9} {'K_low':>9} {'Δ̄':>9} {'margin':>8}  "
        head += f"{'loop':>6}  {'noise':>8}  {'e bound [rad]':>13}"
        lines = [f"design of {self.scenario} on {self.robot} ({self.mode})", head]
        for j in self.joints:
            sliding = j.smallest_gain >= (1.0 + self.required_margin) * j.uncertainty
            budget = not j.effort_stated or j.motion_torque + j.reaching_gain <= j.effort_limit * (1 + 1e-9)
            loop = j.loop_gain <= self.loop_gain_limit * (1.0 + 1e-6)
            quiet = j.noise_torque <= j.noise_limit * (1.0 + 1e-6)
            effort = (
                f"{j.effort_limit:9.4g}"
                if j.effort_stated
                else f"{'(' + format(j.effort_limit, '.3g') + ')':>9}"
            )
            lines.append(
                f"{j.name:<{width}} {effort} {j.torque_budget:9.4g}{mark[budget]}{j.smallest_gain:9.4g} "
                f"{j.uncertainty:9.4g} {j.sliding_margin:7.2f}{mark[sliding]} {j.loop_gain:6.3f}{mark[loop]} "
                f"{j.noise_torque:8.2g}{mark[quiet]} {j.error_bound:13.3g}"
            )
        lines.append(
            f"loop gain limit ρ = {self.loop_gain_limit:.3g}; "
            f"sliding margin needed μ = {self.required_margin:g}"
        )
        margin = "unstable" if self.delay_margin < 0 else f"stable with {self.delay_margin} more sample(s)"
        lines.append(f"delay: {self.delay} sample(s) not predicted away; {margin}")
        lines += [f"warning: {w}" for w in self.warnings]
        failures = self.failures()
        lines.append("certificate: ok" if not failures else f"certificate: {len(failures)} condition(s) fail")
        lines += [f"  {f}" for f in failures]
        return "\n".join(lines)


def error_bounds(plan: Design) -> dict[str, Vector]:
    """Predicted steady tracking-error bound of each controller of :data:`BOUNDED` [rad]."""
    gains, delta = plan.gains, plan.uncertainty.total
    surface = surface_to_error_gain(gains.kp, gains.ki, gains.kd)
    coupling = plan.inverse_bound
    relay_band = plan.control_dt * gains.kd * (coupling @ (plan.k_r + delta)) * (1 + plan.delay)
    return {
        "ctc": surface * gains.kd * (coupling @ delta) / plan.ctc.rate,
        "smc": surface * relay_band,
        "smc-bl": sliding_error_bound(surface, plan.boundary_layer, delta, plan.k_r),
        "fsmc": sliding_error_bound(surface, plan.surface_scale, delta, plan.k_f),
        "afsmc": sliding_error_bound(surface, plan.surface_scale, delta, plan.kf_low),
        "smc-sta": surface * super_twisting_gains(plan).peak_surface,
    }


def stability_limit(delay: int) -> float:
    """2 sin(π/(2(2d+1))): the largest ρ for which s_{k+1} = s_k − ρ s_{k−d} is stable."""
    return 2.0 * math.sin(math.pi / (2.0 * (2 * delay + 1)))


def delay_margin(loop_gain: float, delay: int) -> int:
    """How many more samples of delay the loop stays stable with (-1 if it is not stable now)."""
    margin = -1
    while loop_gain < stability_limit(delay + margin + 1) and margin < 1000:
        margin += 1
    return margin


def certify(plan: Design) -> Certificate:
    """The certificate of a design (see the module docstring)."""
    bounds = error_bounds(plan)
    uncompensated = 0 if plan.compensated else plan.delay
    delta = plan.uncertainty.total
    rows = tuple(
        JointCertificate(
            name=name,
            effort_limit=float(plan.effort[j]),
            effort_stated=bool(plan.effort_stated[j]),
            motion_torque=float(plan.motion_torque[j]),
            torque_budget=float(plan.budget[j]),
            reaching_gain=float(max(plan.kf_high[j], plan.k_f[j], plan.k_r[j])),
            smallest_gain=float(plan.kf_low[j]),
            uncertainty=float(delta[j]),
            sliding_margin=float(plan.kf_low[j] / delta[j] - 1.0) if delta[j] > 0 else float("inf"),
            loop_gain=plan.loop_gain,
            noise_torque=float(plan.noise_torque[j]),
            noise_limit=float(plan.scenario.targets.noise_fraction * max(plan.budget[j], 0.0)),
            error_bound=float(bounds["afsmc"][j]),
            error_bounds={c: float(b[j]) for c, b in bounds.items()},
        )
        for j, name in enumerate(plan.robot.joint_names)
    )
    return Certificate(
        robot=plan.robot.name,
        scenario=plan.scenario.name,
        mode=plan.mode,
        required_margin=plan.scenario.targets.sliding_margin,
        loop_gain_limit=plan.loop_gain_limit,
        delay=uncompensated,
        delay_margin=delay_margin(plan.loop_gain, uncompensated),
        joints=rows,
        warnings=plan.warnings,
    )
