"""The bound of a law linear in its layer (FSMC, boundary-layer SMC, and AFSMC with its gain in a
range): the layer's error on the sampled loop's or the quasi-static model, what that model
leaves out as a fixed point (:class:`_ModelRest`), the start, and how the terms peak together.
:func:`layer_bound` is the entry point; :mod:`afsmc.design.adaptive_bound` finds AFSMC's range.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.bounds import surface_to_error_gain
from afsmc.design.error_bounds import PASSES, ErrorBound, SetDynamics
from afsmc.design.grid_filters import joint_max, read_only
from afsmc.design.layer_model import SETTLE_FRACTION
from afsmc.design.loop_model import LoopModel, layer_ratios, loop_radius, runs_looped
from afsmc.design.normalization import surface_limits
from afsmc.design.one_shift import OneShift
from afsmc.design.sizing import Design
from afsmc.design.stable_observer import stable_observer

#: Largest spectral radius of the remainder's slope a bound is taken with [-].
FIXED_POINT_LIMIT = 0.9
#: Factor on the bound the supervisor's range (and the box of the second-order rest) is taken at,
#: so that the fixed point is reached in a few passes rather than approached [-].
SUPERVISOR_SLACK = 1.05


def law_slope(plan: Design) -> float:
    """κ: the largest |u_f(s, ṡ) − u_f(s, 0)| / |ṡ| of the fuzzy law over its layer (ṡ normalized)."""
    law = plan.reaching_law().system
    s = np.repeat(np.linspace(-0.95, 0.95, 39), 6)
    rate = np.tile([1e-3, -1e-3, 1e-2, -1e-2, 5e-2, -5e-2], 39)
    return float(np.max(np.abs(law.evaluate_each(s, rate) - law.evaluate_each(s, 0.0 * rate)) / np.abs(rate)))


def start_errors(dyn: SetDynamics, layer: Vector, low: Vector, high: Vector) -> tuple[np.ndarray, str]:
    """What the start leaves at each late sample [late sample, joint]: the error's own decay from
    e(0), and the reaching of s from s(0) to the layer, bounded by its duration and the surface's
    memory.

    Outside the layer, w = K_d⁻¹ s obeys B_p ẇ = Δ − u_r, so V = ½ wᵀ B_p w falls at least as
    fast as Σ_j |w_j| (K_j − Δ̄_j) ≥ m ‖w‖₁ (the inertia's own rate left out, as the classical
    argument does), and V ≤ ½ β ‖w‖₁² (β the largest diagonal entry of B_p): √V falls at
    m/√(2β) or faster, and reaching takes at most t_r = √(2 V₀ β)/m, V₀ at the start's
    configuration on the set's heaviest corner. Meanwhile s_j is taken to fall from s_j(0)
    without overshooting the layer (|s_j| ≤ |s_j(0)|), and when every joint starts outside it,
    |s_j| ≤ K_d,j √(2 V (B_p⁻¹)_jj) too, with √V falling as above: the smaller of the two. Its
    difference from the layer's prediction, up to that plus S_j until t_r, reaches the settled
    error through |g|: that convolution at each late sample.
    """
    plan, n = dyn.plan, dyn.plan.robot.nv
    gains, t = plan.gains, dyn.layer.times
    q_d, dq_d, _ = plan.trajectory(0.0)
    e0 = q_d - plan.start if plan.robot.nq == plan.robot.nv else plan.robot.difference(plan.start, q_d)
    s0 = gains.kp * e0 + gains.kd * dq_d
    late = dyn.layer.late
    decay = np.abs(e0) * np.abs(dyn.layer.late_kernel * gains.kd)
    outside = np.abs(s0) > layer
    if not np.any(outside):
        return decay, ""
    margin = float(np.min(low - plan.uncertainty.total))
    if margin <= 0.0:
        return decay, "reaching from the start is not proven: a gain at or below Δ̄"
    w0 = np.where(outside, s0, 0.0) / gains.kd
    reach = np.sqrt(2.0 * dyn.start_energy(w0) * dyn.largest_diagonal) / margin
    settle = SETTLE_FRACTION * plan.scenario.duration
    if reach >= settle:
        return decay, f"reaching from the start may take {reach:.3g} s, past the settling time {settle:g} s"
    size = np.broadcast_to(np.abs(s0), (t.size, n))
    if np.all(outside):
        start = np.sqrt(dyn.start_energy(w0))
        falling = np.maximum(start - margin / np.sqrt(2.0 * dyn.largest_diagonal) * t, 0.0)
        envelope = np.outer(falling, gains.kd * np.sqrt(2.0 * np.diag(dyn.inverse)))
        size = np.minimum(size, envelope)
    deviation = np.where((t <= reach)[:, None], size + layer, 0.0)
    return decay + dyn.layer.magnitude_filter(deviation, dyn.layer.settled)[late], ""


def _model_terms(
    dyn: SetDynamics,
    ratio: Vector,
    bound: Vector,
    motion: tuple[Vector, Vector],
    slope: float,
    looped: bool,
    box: tuple[Vector, Vector] | None,
) -> Vector:
    """What the layer's model leaves out, through ‖g‖₁, with |e| ≤ ``bound`` and |ė|, |ë| within
    ``motion`` [rad, rad/s, rad/s²] (module docstring of :mod:`afsmc.design.error_bounds`).

    The loop's lag and the inertia error's feedback only when the model is not the sampled
    loop's (``looped``), which has them. Δ's change with the state: all of it (the largest
    |∂Δ/∂q|, |∂Δ/∂q̇| times |e|, |ė|) unless the loop has its first order in it (``box`` given):
    then the rest, (½ H δ̄ + ⅙ T δ̄ δ̄)_ja |δ_a| for δ = (e, ė) within the box δ̄
    (:mod:`afsmc.design.state_slopes`), and the viscous friction's spread about the loop's.
    """
    plan, gains = dyn.plan, dyn.plan.gains
    l1 = surface_to_error_gain(gains.kp, gains.ki, gains.kd)
    rate, acceleration = motion
    plant, error = dyn.inertia
    swing = dyn.uncertain_swing
    if box is None:
        position, velocity = dyn.slopes
        terms = l1 * ratio * (position @ bound + velocity @ rate)
    else:
        second, third = dyn.curvature
        edge = np.concatenate(box)
        change = 0.5 * second @ edge + third @ edge @ edge / 6.0  # [joint, 2·joint]: J's change in the box
        terms = l1 * ratio * (change @ np.concatenate([bound, rate]) + dyn.viscous_spread * rate)
    fuzzy = slope * plan.surface_scale / plan.rate_scale * ratio
    terms += fuzzy * (l1 * (swing + dyn.disturbance_rate) + dyn.jump / gains.kd)
    if not looped:
        terms += ratio * l1 * (plant @ (ratio * dyn.disturbance_rate / gains.kd))
        terms += ratio * (plant @ (ratio * dyn.jump / gains.kd)) / gains.kd
        terms += l1 * ratio * (error @ acceleration)
    return np.asarray(terms, dtype=float)


def _layer_error(
    dyn: SetDynamics, middle: Vector, high: Vector, state: bool = True
) -> tuple[Callable[[int], Vector], bool, str]:
    """The worst layer error (or its derivatives) of a layer S/K of ``middle`` (the sampled loop's
    with Δ's first-order change with the state in it when ``state``); whether it is the
    sampled loop's model (:func:`~afsmc.design.loop_model.runs_looped`) or the quasi-static one of
    :class:`~afsmc.design.layer_model.LayerModel`; and why there is none (the sampled loop is
    unstable on a plant of the set, at the layer's slope or at the largest gain ``high``)."""
    plan = dyn.plan
    if runs_looped(plan):
        slopes = (1.0 / middle, high / plan.surface_scale)
        for slope in slopes:
            radius, plant = loop_radius(plan, slope)
            if radius >= 1.0:
                why = (
                    "the observer predicts the torque's effect with the model's inertia; "
                    f"{_faster_observer(plan, slopes)}narrow the set's payload and masses, or slow the "
                    "reaching law"
                    if plan.loop.velocity == "observer"
                    else "the reaching law's gain with the delay; --velocity observer, a lower loop gain "
                    "(loop_gain) or a narrower supervisor range"
                )
                reason = (
                    f"the sampled loop is unstable on the plant with {plant.describe()} (spectral radius "
                    f"{radius:.5g} per period): {why}"
                )
                return (lambda order: np.full(plan.robot.nv, np.inf)), True, reason
        key = (np.asarray(middle, dtype=float).tobytes(), state)
        if key not in dyn.loops:  # its worst |e|, |ė|, |ë| (the model's responses are large: not kept)
            loop = LoopModel(plan, 1.0 / middle, SETTLE_FRACTION * plan.scenario.duration, state)
            dyn.loops[key] = [read_only(loop.worst_error(order)) for order in range(3)]
        return dyn.loops[key].__getitem__, True, ""
    model = dyn.layer

    def worst(order: int) -> Vector:
        return model.worst_motion_error(middle, order) + model.worst_disturbance_error(middle, order)

    return worst, False, ""


def _faster_observer(plan: Design, slopes: tuple[Vector, ...]) -> str:
    """``a faster observer (--observer-bandwidth W ...), `` for the slowest bandwidth W that keeps this
    loop stable at ``slopes`` with its layer (:func:`~afsmc.design.stable_observer.stable_observer`);
    empty when none does."""
    faster = stable_observer(plan, slopes=slopes)
    if faster is None:
        return ""
    width = float(np.max(np.asarray(faster.loop.observer_bandwidth, dtype=float)))
    return f"a faster observer (--observer-bandwidth {width:.6g} keeps it stable on this layer), "


def fixed_point(base: Vector, remainder: Callable[[Vector], Vector]) -> Vector | int:
    """The least B with B = base + remainder(B) for a ``remainder`` that is non-negative,
    non-decreasing and affine where B ≥ base (there the rest's share of the bound,
    :meth:`_ModelRest._rest_share`, is past its clamp at zero); when it grows as fast as B (no finite
    bound), the joint whose row of its slope is the largest.

    The map is taken at ``base`` and its slope by steps of ``base`` itself, inside that region:
    from B = 0 and steps of 1 rad it was the chord of the clamp, above the map where B < 1 rad
    and below it beyond.
    """
    n = base.size
    at_base = remainder(base)
    steps, unit = np.maximum(base, 1e-12), np.eye(n)
    slope = np.column_stack([(remainder(base + steps[j] * unit[j]) - at_base) / steps[j] for j in range(n)])
    if float(np.max(np.abs(np.linalg.eigvals(slope)))) >= FIXED_POINT_LIMIT:
        return int(np.argmax(slope.sum(axis=1)))
    return np.asarray(base + np.linalg.solve(np.eye(n) - slope, at_base), dtype=float)


class _ModelRest:
    """The bound with what the layer's model leaves out (:func:`_model_terms`), as a fixed point."""

    def __init__(
        self,
        dyn: SetDynamics,
        ratio: Vector,
        slope: float,
        noise: Vector,
        looped: bool,
        spread: Vector,
        middle: Vector,
    ) -> None:
        self.dyn, self.ratio, self.slope, self.noise, self.looped = dyn, ratio, slope, noise, looped
        self.spread, self.middle = spread, middle  # half the range of S/K, and its middle
        self.terms: dict[str, Vector] = {}
        self.derivatives: list[Vector] = []
        self.smooth: Vector | None = None  # the layer model's ë off the jumps, when the loop's is used

    def grid(self, bound: Vector) -> Vector:
        """|e| between the grid's samples beyond the larger of the two around (h²/8 |ë| + h/4 |ė's
        jump|); with the sampled loop's model (the run's own samples) only the rest's: at the layer
        model's ë off the jumps, its ė jumping with Δ through the gain term alone."""
        rest = self._rest_share(bound)
        if self.smooth is not None:
            return self.dyn.layer.between_samples(self.spread, self.smooth * rest, self.dyn.jump)
        return self.dyn.layer.between_samples(self.ratio, self.derivatives[1] * (1.0 + rest), self.dyn.jump)

    def motion(self, bound: Vector) -> tuple[Vector, Vector]:
        """|ė|, |ë| within the bound: the predicted ones, and the rest moving as fast as they do."""
        rest = self._rest_share(bound)
        return self.derivatives[0] * (1.0 + rest), self.derivatives[1] * (1.0 + rest)

    def _rest_share(self, bound: Vector) -> Vector:
        """What of the bound is not the layer's prediction (nor the noise), per unit of the
        prediction: the other terms at their largest (the timing's credit not taken)."""
        layer = self.terms["layer"]
        rest = bound - layer - self.terms["timing"] - self.noise
        return np.maximum(rest, 0.0) / np.maximum(layer, 1e-300)

    def _rest(self, bound: Vector, box: tuple[Vector, Vector] | None) -> Vector:
        motion = self.motion(bound)
        return _model_terms(self.dyn, self.ratio, bound, motion, self.slope, self.looped, box) + self.grid(
            bound
        )

    def bound(
        self, worst: Callable[[int], Vector], others: dict[str, Vector], state: bool
    ) -> tuple[Vector | int, dict[str, Vector]]:
        """The bound and its terms (all but ``model``) for the layer error ``worst`` (the sampled
        loop's with J in it when ``state``); the joint whose row of the slope is the largest when
        there is none.

        With J in the loop the second-order rest is affine only within a box of (|e|, |ė|): the
        box grows from :data:`SUPERVISOR_SLACK` times the bound without that rest until the bound
        stays within it (then the error stays in the box, so the rest within its slope there), at
        most :data:`PASSES` times.
        """
        self.terms = {"layer": worst(0), **others}
        self.derivatives = [worst(1), worst(2)]
        self.smooth = self.dyn.layer.worst_smooth_acceleration(self.middle) if state else None
        base = sum(self.terms.values()) + self.noise
        if not state:
            return fixed_point(base, lambda b: self._rest(b, None)), self.terms
        zero = (0.0 * base, 0.0 * base)
        bound = fixed_point(base, lambda b: self._rest(b, zero))
        for _ in range(PASSES):
            if isinstance(bound, int):
                return bound, self.terms
            box = (SUPERVISOR_SLACK * bound, SUPERVISOR_SLACK * self.motion(bound)[0])
            bound = fixed_point(base, lambda b, box=box: self._rest(b, box))  # type: ignore[misc]
            if (
                not isinstance(bound, int)
                and np.all(bound <= box[0])
                and np.all(self.motion(bound)[0] <= box[1])
            ):
                return bound, self.terms
        if isinstance(bound, int):
            return bound, self.terms
        return int(np.argmax(bound / base)), self.terms


def _lag(dyn: SetDynamics, ratio: Vector) -> Vector:
    """L r (|G * d/dt (what the plant needs)| + the sines' rate through ‖g‖₁): the applied torque
    late by up to L [rad]."""
    gains = dyn.plan.gains
    sines = dyn.disturbance_rate * surface_to_error_gain(gains.kp, gains.ki, gains.kd)
    return np.asarray(dyn.lag() * ratio * (dyn.needed_rate_error + sines), dtype=float)


def _timing(
    dyn: SetDynamics, middle: Vector, spread: Vector, swings: np.ndarray, transient: np.ndarray, looped: bool
) -> Vector:
    """How much less than the sum of the largest layer, gain, sampling and transient terms their
    largest sum over the late samples is [rad] (≤ 0: the four do not all peak at the same time).

    Each term is a bound at every late sample, so their sum there is one too. At each corner of
    :func:`~afsmc.design.layer_model.torque_corners` the layer's motion part and the gain's are
    convex in the set's factors (|·| of multilinear ones), so their sum is largest at a corner;
    the disturbance enters both at one shift (:class:`~afsmc.design.one_shift.OneShift`), and the sampling
    lag and the transient are added at each sample. With the sampled loop's model (``looped``)
    the layer is its own largest (on the loop's samples) and only the gain's motion part, the
    sampling and the transient are taken together. ``swings``: the gain's motion part at each
    corner and late sample [corner, late sample, joint]; ``spread``: σ, half the range of S/K [rad].
    """
    layer = dyn.layer
    sampling = layer.sampling_errors
    if looped:
        together = joint_max(np.max(swings, axis=0) + sampling + transient)
        apart = sum(joint_max(x) for x in (swings, sampling, transient))
        return np.asarray(np.minimum(together - apart, 0.0), dtype=float)
    motion, disturbance = layer.motion_errors(middle), layer.disturbance_errors(middle)
    together = joint_max(OneShift(dyn, middle, spread, swings).terms() + sampling + transient)
    gained = spread * dyn.disturbance_swing  # the gain's disturbance part, at its worst shift
    apart = sum(joint_max(x) for x in (motion, swings, disturbance, sampling, transient)) + gained
    return np.asarray(np.minimum(together - apart, 0.0), dtype=float)


def gain_swings(dyn: SetDynamics, spread: Vector, adaptive: bool) -> np.ndarray:
    """σΓ, the gain term's motion part at each corner and late sample [corner, late sample, joint]
    [rad]: a fixed gain does not swing (zeros, not |g| convolutions times 0)."""
    if adaptive:
        return np.asarray(spread * dyn.swings, dtype=float)
    return np.zeros((1, *dyn.layer.sampling_errors.shape))


def layer_bound(
    dyn: SetDynamics, name: str, layer: Vector, low: Vector, high: Vector, slope: float, adaptive: bool
) -> tuple[ErrorBound, Vector]:
    """The bound of a law linear in a layer of width ``layer`` whose gain stays in [``low``,
    ``high``] (equal for a fixed gain), and the bound on |ė| that goes with it [rad, rad/s]."""
    plan = dyn.plan
    noise, k = dyn.noise_term
    failed = ErrorBound(name, noise=noise, quantile=k, gain_range=(low, high))
    if np.any(low <= plan.uncertainty.total):
        j = int(np.argmax(plan.uncertainty.total - low))
        joint, delta = plan.robot.joint_names[j], plan.uncertainty.total[j]
        reason = f"sliding fails on joint {joint}: gain {low[j]:.4g} N·m ≤ Δ̄ {delta:.4g} N·m"
        return replace(failed, reason=reason), np.full(plan.robot.nv, np.inf)
    middle, spread = layer_ratios(layer, low, high)
    transient, reason = start_errors(dyn, layer, low, high)
    if reason:
        return replace(failed, reason=reason), np.full(plan.robot.nv, np.inf)
    worst, looped, unstable = _layer_error(dyn, middle, high)
    if unstable:
        return replace(failed, reason=unstable), np.full(plan.robot.nv, np.inf)
    swings = gain_swings(dyn, spread, adaptive)
    others = {
        "gain": spread * dyn.gain_swing if adaptive else 0.0 * low,
        "sampling": dyn.layer.worst_sampling_error(),
        "lag": _lag(dyn, layer / low),
        "transient": joint_max(transient),
        "timing": _timing(dyn, middle, spread, swings, transient, looped),
    }
    model = _ModelRest(dyn, layer / low, slope, noise, looped, spread, middle)
    bound, terms = model.bound(worst, others, looped)
    if isinstance(bound, int) and looped:  # no box holds the second-order rest: the loop without J
        bound, terms = model.bound(_layer_error(dyn, middle, high, False)[0], others, False)
    if isinstance(bound, int):
        joint = plan.robot.joint_names[bound]
        reason = (
            f"the layer of joint {joint} is too wide for the bound (S = {layer[bound]:.3g}: the error it "
            "lets through changes the torque faster than the layer takes it back): "
            + _layer_fixes(plan, bound, bool(np.any(low < high)))
        )
        return replace(failed, reason=reason), np.full(plan.robot.nv, np.inf)
    terms["grid"] = model.grid(bound)
    terms["model"] = bound - (sum(terms.values()) + noise)
    settle = SETTLE_FRACTION * plan.scenario.duration
    return ErrorBound(name, terms, noise, k, settle, gain_range=(low, high)), model.motion(bound)[0]


def _layer_fixes(plan: Design, j: int, adaptive: bool) -> str:
    """What would give joint j a bound on this loop, and nothing else: by what set its S
    (:func:`surface_limits`), a faster control rate (S ∝ T) or a quieter sensor; the observer where
    the loop reads or differences q̇; a narrower supervisor range where the gain moves (the rest is
    taken at the smallest gain, S/K_low); and a narrower set (the rest's slope is Δ's change with
    the state, which the set's spread of payload, masses and friction makes)."""
    limit = surface_limits(plan.loop_bandwidth, plan.loop, plan.loop_gain_limit, plan.control_dt)[j]
    fixes = {"rate": ["a faster control rate"], "noise": ["a quieter sensor"], "lag": []}[limit]
    if plan.loop.velocity != "observer":
        fixes.append("--velocity observer")
    if adaptive:
        fixes.append("a narrower supervisor range (kf_range)")
    return ", ".join(fixes) + " or a narrower set (payload, masses, friction)"


def smooth_bound(dyn: SetDynamics, name: str, layer: Vector, gain: Vector, fuzzy: bool) -> ErrorBound:
    """The bound of a fixed-gain law linear in its layer (FSMC, boundary-layer SMC)."""
    slope = law_slope(dyn.plan) if fuzzy else 0.0
    return layer_bound(dyn, name, layer, gain, gain, slope, False)[0]
