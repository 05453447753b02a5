"""AFSMC's bound: the range its supervisor's gain stays in while the error stays in the bound,
found as a fixed point from the supervisor's reach (:func:`adaptive_bound`), and where the whole
range has none, the widest top part of it that has one (:func:`_narrower_range`)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.error_bounds import PASSES, SUPERVISOR_GRID, ErrorBound, SetDynamics
from afsmc.design.layer_bounds import SUPERVISOR_SLACK, law_slope, layer_bound
from afsmc.design.sizing import Design

#: Steps of the bisection that looks for the widest top part of a supervisor's range with a bound,
#: where the whole has none: 3 tell the top 1/8, 2/8, ..., 7/8 apart (about a second each on the
#: planar arm's realistic loop) [-].
NARROWING_STEPS = 3


def _supervisor_range(plan: Design, error: Vector, rate: Vector) -> tuple[Vector, Vector]:
    """The smallest and largest gain the supervisor gives for |e| ≤ ``error`` and |ė| ≤ ``rate``.

    A supervisor that reads the reaching torque's chattering (the frontier one) is taken at every
    chattering its second universe holds, calm to beyond its allowance: nothing here bounds what
    the loop's noise and the disturbance's steps make of it.
    """
    supervisor = plan.supervisor()
    grid = np.linspace(-1.0, 1.0, SUPERVISOR_GRID)
    first = np.multiply.outer(grid, error / supervisor.error_scale)
    if supervisor.chattering_scale is None:
        second = np.multiply.outer(grid, rate / supervisor.error_rate_scale)
    else:  # c/C in steps of 1/15 over [-1, 1]: the frontier's nodes 0, 1/3, 2/3, 1 among them
        second = np.multiply.outer(np.linspace(-1.0, 1.0, 2 * SUPERVISOR_GRID + 1), np.ones(plan.robot.nv))
    low, high = np.full(plan.robot.nv, np.inf), np.full(plan.robot.nv, -np.inf)
    span = supervisor.gain_high - supervisor.gain_low
    for x in first:
        for y in second:
            gain = supervisor.gain_low + span * supervisor.system.evaluate_each(x, y)
            low, high = np.minimum(low, gain), np.maximum(high, gain)
    return low, high


def adaptive_bound(dyn: SetDynamics) -> ErrorBound:
    """AFSMC's bound: its gain stays within what the supervisor gives for errors within the bound.

    From the gain at zero error (with the sensor's noise), the range grows to what the
    supervisor gives for errors up to :data:`SUPERVISOR_SLACK` times the bound, until the bound
    computed with that range stays within the box it came from (then the error stays in the
    box, so the gain in the range: a fixed point); if that does not happen within
    :data:`PASSES` steps, the supervisor's whole range.
    """
    plan = dyn.plan
    slope = law_slope(plan)
    noise, _ = dyn.noise_term
    low, high = _supervisor_range(plan, noise, noise * plan.gains.kp / plan.gains.kd)
    bound, rate = layer_bound(dyn, "afsmc", plan.surface_scale, low, high, slope, True)
    for _ in range(PASSES):
        if not bound.bounded:
            break
        box, box_rate = SUPERVISOR_SLACK * bound.total, SUPERVISOR_SLACK * rate
        reached = _supervisor_range(plan, box, box_rate)
        wider = np.minimum(low, reached[0]), np.maximum(high, reached[1])
        if not (np.array_equal(wider[0], low) and np.array_equal(wider[1], high)):  # else the same bound
            low, high = wider
            bound, rate = layer_bound(dyn, "afsmc", plan.surface_scale, low, high, slope, True)
        if bound.bounded and np.all(bound.total <= box) and np.all(rate <= box_rate):
            return bound
    whole = layer_bound(dyn, "afsmc", plan.surface_scale, plan.kf_low, plan.kf_high, slope, True)[0]
    if whole.bounded or not np.any(plan.kf_low < plan.kf_high):
        return whole
    return replace(whole, reason=whole.reason + _narrower_range(dyn, slope))


def _narrower_range(dyn: SetDynamics, slope: float) -> str:
    """Where the supervisor's whole range has no bound: the widest top part of it that has one, of
    those a bisection of :data:`NARROWING_STEPS` steps tries (the top half, then the top quarter
    or three quarters, ...), as the words that name it and its bound, or that say none has.

    The design with that range (``kf_range``) has S and the rest of its certificate as before: its
    bound is this one, or below where the supervisor's reach narrows it further.
    """
    plan = dyn.plan
    low, high = plan.kf_low, plan.kf_high
    found, share, step = None, 0.5, 0.25
    for _ in range(NARROWING_STEPS):
        raised = high - share * (high - low)
        bound = layer_bound(dyn, "afsmc", plan.surface_scale, raised, high, slope, True)[0]
        if bound.bounded:
            found = raised, bound.total
        share += step if bound.bounded else -step
        step /= 2
    if found is None:
        return f"; the supervisor's range cut to its top 1/{2**NARROWING_STEPS} has none either"
    raised, total = found
    raised = _four_digits_up(raised)  # the range named is never wider than the one bounded
    errors = ", ".join(f"{x:.3g}" for x in total)
    if np.all(raised == raised[0]) and np.all(high == high[0]):
        return f"; with kf_range ({raised[0]:.6g}, {high[0]:.6g}) it has one: {errors} rad"
    lows = ", ".join(f"{x:.6g}" for x in raised)
    return f"; with K_low raised to {lows} N·m it has one: {errors} rad"


def _four_digits_up(values: Vector) -> Vector:
    """Each positive value rounded up to four significant digits."""
    unit = 10.0 ** (np.floor(np.log10(values)) - 3.0)
    return np.asarray(np.ceil(values / unit - 1e-9) * unit, dtype=float)
