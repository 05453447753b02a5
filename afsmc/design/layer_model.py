"""The tracking error a smooth sliding law leaves on a plant of the set, predicted along the motion.

Under u_eq on the model, the plant gives B_p K_d⁻¹ ṡ = Δ − u_r exactly (Δ the uncertainty
torque of :mod:`afsmc.design.torque_set`). A law that is linear in its layer,
u_r = K s/S, is then at rest where u_r = Δ: the layer holds s* = (S/K) Δ on every joint at
once, whatever the coupling of B_p⁻¹ (which only sets how fast s gets there). The error is
s through the surface's inverse,

.. math:: e = G * s, \\qquad G(p) = \\frac{p}{K_d p^2 + K_p p + K_i},

whose zero DC gain lets a constant Δ through to no steady error: what moves e is how Δ varies
along the motion. Two estimated quantities bend the controller's s away from the true one:
an observer lags the unmodelled acceleration d = −B⁻¹Δ (its error s̃ from
:func:`afsmc.design.estimation.estimation_response`), so s = s* − s̃; and the velocity of a
sampled plant is up to half a period behind its position (a difference of encoder samples,
and the simulator's semi-implicit Euler), which biases s by up to K_d (T/2) q̈_d.

Everything is linear in the parts of Δ, so :class:`LayerModel` filters each part once and a
plant's error is their combination; the disturbance's parts (its constant, its sines, its
steps, :data:`afsmc.model.uncertainty.SHAPE_STEPS`) are filtered once too and combined for
any shift.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cached_property

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.bounds import impulse_response
from afsmc.design.estimation import estimation_response
from afsmc.design.grid_filters import CausalFilter, delayed, joint_max, read_only, sliding_extremes
from afsmc.design.sizing import Design
from afsmc.design.torque_set import TorqueBasis, inertial_weights, torque_basis
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample
from afsmc.model.uncertainty import SHAPE_CONSTANT, SHAPE_SINES, SHAPE_STEPS
from afsmc.model.uncertainty_set import PlantCase, StatedSet

#: Coarsest step of the prediction's grid [s] (a whole number of control periods, at least one).
PREDICTION_STEP = 5e-3
#: Step of a grid that rectangle sums run on, at most [s] (the prediction's was 1 ms before it
#: was derived; a rectangle sum's bias grows with the step, decisions.md "The prediction's grid").
RECTANGLE_STEP = 1e-3
#: Grid samples per radian of the fastest mode the prediction carries (the closed loop's fastest
#: pole, the disturbance's fastest sine): the step is at most 1/(this · ω) [-].
SAMPLES_PER_RADIAN = 10.0
#: Sub-intervals per grid step the kernel's hold weights are integrated on (trapezoid) [-].
KERNEL_SUBSTEPS = 16
#: Time constants of the slowest pole after which g is dropped (its tail is below rounding) [-].
MEMORY = 40.0
#: Fraction of the run after which the error is bounded (the tracking check's settling time).
SETTLE_FRACTION = 0.5
#: Samples of the motion the inertia is taken at (linear between them).
INERTIA_KNOTS = 201


def fastest_mode(plan: Design) -> float:
    """ω [rad/s]: the fastest pole of K_d p² + K_p p + K_i over the joints, or the disturbance's
    fastest sine if faster."""
    gains = plan.gains
    poles = [
        np.max(np.abs(np.roots([c, a, b]))) for a, b, c in zip(gains.kp, gains.ki, gains.kd, strict=True)
    ]
    return float(max(*poles, *(frequency for _, frequency, _ in SHAPE_SINES)))


def knot_inertias(plan: Design, robot: RobotModel, times: Vector) -> tuple[Vector, np.ndarray]:
    """The knots a model takes B linear between (:func:`knot_times` over ``times``) [s], and
    ``robot``'s B(q_d) at each [kg·m²]."""
    knots = knot_times(times)
    return knots, robot.mass_matrices(sample(plan.trajectory, knots)[0])


def knot_times(times: Vector) -> Vector:
    """:data:`INERTIA_KNOTS` times evenly over ``times`` (at most one a sample) [s]."""
    return np.linspace(0.0, times[-1], min(times.size, INERTIA_KNOTS))


def prediction_step(plan: Design) -> float:
    """The grid step [s]: the control period where an observer runs, else the most whole control
    periods within 1/(:data:`SAMPLES_PER_RADIAN` ω) and :data:`PREDICTION_STEP` (at least one)."""
    period = plan.control_dt
    if plan.loop.velocity == "observer":
        return period
    coarsest = min(PREDICTION_STEP, 1.0 / (SAMPLES_PER_RADIAN * fastest_mode(plan)))
    return period * max(1, int(coarsest / period + 1e-9))


def hold_weights(fine: np.ndarray) -> np.ndarray:
    """W_m / h: the weights of ∫ g(τ) x(t_k − τ) dτ = Σ_m W_m x_{k−m} for x linear between the
    grid's samples (its hat functions against g, by the trapezoid), from ``fine``: g at
    :data:`KERNEL_SUBSTEPS` sub-intervals of each grid step [fine sample, joint], m < the steps."""
    r = KERNEL_SUBSTEPS
    count = (fine.shape[0] - 1) // r
    u = np.arange(r + 1) / r  # where in a step, [0, 1]
    trapezoid = np.full(r + 1, 1.0 / r)
    trapezoid[[0, -1]] = 0.5 / r
    pieces = np.lib.stride_tricks.sliding_window_view(fine, r + 1, axis=0)[::r]  # [step, joint, sub]
    falling = pieces @ (trapezoid * (1.0 - u))  # over step m: g times the hat of sample m
    rising = pieces @ (trapezoid * u)  # times the hat of sample m + 1
    weights = np.zeros((count, fine.shape[1]))
    weights[: count - 1] += falling[: count - 1]
    weights[1:] += rising[: count - 1]
    return weights


def memory(plan: Design) -> float:
    """How long g lasts [s]: :data:`MEMORY` time constants of the slowest pole of
    K_d p² + K_p p + K_i over the joints (what is left of g, relative to ‖g‖₁, is below 1e-15)."""
    gains = plan.gains
    slowest = min(
        np.min(-np.roots([c, a, b]).real) for a, b, c in zip(gains.kp, gains.ki, gains.kd, strict=True)
    )
    return float(MEMORY / slowest)


def torque_corners(stated: StatedSet) -> list[PlantCase]:
    """The set's corners with the disturbance at its largest scale: every plant the inertia error
    and the friction differ on, once (the disturbance's scale changes neither)."""
    return [case for case in stated.corners() if case.disturbance_scale == stated.disturbance_scale[1]]


class PredictionGrid:
    """A prediction's grid and the parts of Δ on it.

    Args:
        plan: The design.
        step: The grid step [s].

    Attributes:
        times: The grid [s]; ``late`` marks the samples after the settling time.
        basis: The parts of Δ on the grid.
    """

    def __init__(self, plan: Design, step: float) -> None:
        duration = plan.scenario.duration
        self.step = step
        self.times: Vector = np.arange(round(duration / step) + 1, dtype=float) * step
        self.late = self.times >= SETTLE_FRACTION * duration - 1e-12
        #: The first late sample (the late ones are the grid's tail).
        self.settled = int(np.argmax(self.late))
        self.basis: TorqueBasis = torque_basis(
            plan.robot, plan.trajectory, self.times, plan.stated_friction, plan.stated_disturbance
        )


def rectangle_grid(plan: Design, model: PredictionGrid) -> PredictionGrid:
    """The grid of a rectangle sum (computed torque's H * ε, its kernel exact at the samples only):
    ``model``, or one of at most :data:`RECTANGLE_STEP` of whole control periods where it is coarser."""
    period = plan.control_dt
    step = period * max(1, int(RECTANGLE_STEP / period + 1e-9))
    return model if model.step <= step else PredictionGrid(plan, step)


def _frozen(signals: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """``signals`` with every array no longer writable (a cache that callers read)."""
    for values in signals.values():
        read_only(values)
    return signals


class LayerModel:
    """The parts of the error of a smooth sliding law, filtered once for a design.

    Args:
        plan: The design.

    Attributes:
        times: The grid [s]; ``late`` marks the samples after the settling time.
        basis: The parts of Δ on the grid.
        late_kernel: g, the impulse response of G per joint, at the late samples (all the
            bounds read of it: what is left there of the start's error).
        filter: G * signal per joint [sample, joint].
    """

    def __init__(self, plan: Design) -> None:
        self.plan = plan
        #: The grid and the parts of Δ on it.
        self.grid = grid = PredictionGrid(plan, prediction_step(plan))
        self.step, self.times, self.late, self.basis = grid.step, grid.times, grid.late, grid.basis
        #: The first sample the bounds read of a signal filtered here: the first late one, less the
        #: two the central differences of its ė and ë take (the filters start there).
        self.settled, self.read = grid.settled, max(0, grid.settled - 2)
        h = self.step
        self.late_kernel = self.impulse(self.times[self.late])
        steps = min(self.times.size, int(np.ceil(memory(plan) / h)) + 1)
        fine = self.impulse(h * np.arange(steps * KERNEL_SUBSTEPS + 1) / KERNEL_SUBSTEPS)
        self.filter = CausalFilter(hold_weights(fine), h)
        #: |g| * signal per joint [sample, joint]: what bounds a signal known only by its size.
        self.magnitude_filter = CausalFilter(hold_weights(np.abs(fine)), h)
        #: The last derivatives :meth:`_derived` computed, per name: (ratio, order, signals).
        self._kept: dict[str, tuple[bytes, int, dict[str, np.ndarray]]] = {}
        #: The errors at the late samples :meth:`_late_errors` computed, per name: (ratio, by order).
        self._late: dict[str, tuple[bytes, dict[int, np.ndarray]]] = {}
        self._observer = self._estimation_kernels() if plan.loop.velocity == "observer" else None
        inertia = self._inertia()
        self._inverse = np.linalg.inv(inertia) if self._observer is not None else None
        parts = {
            "inverse_dynamics": self.basis.inverse_dynamics,
            "rotational": self.basis.rotational,
            "payload": self.basis.payload,
            "viscous": self.basis.viscous * self.basis.speed,
            "coulomb": self.basis.friction - self.basis.viscous * self.basis.speed,
        }
        # a part no corner weighs (the rotational one while the set's inertia_scale is 1) adds 0·part,
        # ±0, to each corner's sum, which leaves it as it is to the bit: it is not filtered
        corners = torque_corners(plan.uncertainty_set)
        weighed = {k for case in corners for k, w in self.weights(case).items() if w}
        parts = {k: v for k, v in parts.items() if k in weighed}
        #: G * part, and the observer's G * s̃[part], per part of Δ that a corner of the set weighs.
        self.layer = {k: self.filter(v, self.read) for k, v in parts.items()}
        self.estimation = {k: self.estimate(v, self.read) for k, v in parts.items()}
        #: G * (B_jk ∂part_k/∂t / K_d,k), [sample, j, k]: the layer's lag behind s* (module docstring).
        self.lag = {k: self._lag(inertia, v) for k, v in parts.items() if k != "coulomb"}

    # -- filters ---------------------------------------------------------------------

    def impulse(self, times: Vector) -> np.ndarray:
        """g at ``times`` per joint [time, joint] (computed once for joints of the same gains)."""
        gains = self.plan.gains
        joints = list(zip(gains.kp, gains.ki, gains.kd, strict=True))
        columns = {joint: impulse_response(1, *joint, times) / joint[2] for joint in dict.fromkeys(joints)}
        return np.column_stack([columns[joint] for joint in joints])

    def estimate(self, torque: np.ndarray, start: int = 0) -> np.ndarray:
        """G * s̃: the error the observer's lag on d = −B⁻¹ torque adds (0 without an observer),
        from sample ``start`` on (:class:`CausalFilter`)."""
        if self._observer is None or self._inverse is None:
            return np.zeros_like(torque)
        d = -np.einsum("kij,kj->ki", self._inverse, torque)
        change = np.diff(d, axis=0, prepend=d[:1])
        lag = np.column_stack(
            [np.convolve(change[:, j], self._observer[:, j])[: d.shape[0]] for j in range(d.shape[1])]
        )
        return self.filter(lag, start)

    def _estimation_kernels(self) -> np.ndarray:
        """K_p ε_q + K_d ε_v per unit step of d, per joint (the observer's s̃ kernel)."""
        plan, gains = self.plan, self.plan.gains
        bandwidth = np.broadcast_to(np.asarray(plan.loop.observer_bandwidth, dtype=float), (plan.robot.nv,))
        steps = min(self.times.size, int(40.0 / (float(np.min(bandwidth)) * self.step) + 10))
        columns = []
        for j, w in enumerate(bandwidth):
            response = estimation_response(self.step, float(w), plan.delay, steps)
            columns.append(gains.kp[j] * response[:, 0] + gains.kd[j] * response[:, 1])
        return np.column_stack(columns)

    def _inertia(self) -> np.ndarray:
        """B of the model at each grid sample, linear between the :func:`knot_inertias` (held, its
        jumps made pulses of ë through the lag's rate, growing like 1/h)."""
        knots, inertias = knot_inertias(self.plan, self.plan.robot, self.times)
        flat = inertias.reshape(knots.size, -1)
        columns = [np.interp(self.times, knots, flat[:, i]) for i in range(flat.shape[1])]
        n = self.plan.robot.nv
        return np.column_stack(columns).reshape(self.times.size, n, n)

    def _lag(self, inertia: np.ndarray, part: np.ndarray) -> np.ndarray:
        """G * (B_jk ∂part_k/∂t / K_d,k) for every j, k [sample, j, k]."""
        rate = np.gradient(part, self.step, axis=0) / self.plan.gains.kd
        n = part.shape[1]
        out = np.empty((part.shape[0], n, n))
        for k in range(n):
            out[:, :, k] = self.filter(inertia[:, :, k] * rate[:, k : k + 1], self.read)
        return out

    # -- the error of a plant ------------------------------------------------------------

    def part_errors(self, ratio: Vector, order: int = 0) -> dict[str, np.ndarray]:
        """The error of each part of Δ per unit of its weight (its ``order``-th derivative), for a
        layer S/K of ``ratio`` [sample, joint]."""

        def errors() -> dict[str, np.ndarray]:
            parts = {}
            for k, layer in self.layer.items():
                lag = np.einsum("sjk,k->sj", self.lag[k], ratio) if k in self.lag else 0.0
                parts[k] = ratio * (layer - lag) - self.estimation[k]
            return parts

        return self._derived("motion", ratio, order, errors)

    def _derived(
        self, name: str, ratio: Vector, order: int, signals: Callable[[], dict[str, np.ndarray]]
    ) -> dict[str, np.ndarray]:
        """The ``order``-th derivatives of ``signals()`` (:meth:`derivative`), each order taken from
        the last one kept under ``name`` for the same ``ratio`` (the bounds ask for orders 0, 1, 2)."""
        key = ratio.tobytes()
        kept = self._kept.get(name)
        if kept is None or kept[0] != key or kept[1] > order:
            kept = (key, 0, _frozen(signals()))
        while kept[1] < order:
            kept = (key, kept[1] + 1, _frozen({k: self.derivative(v, 1) for k, v in kept[2].items()}))
        self._kept[name] = kept
        return kept[2]

    @staticmethod
    def weights(case: PlantCase, jumps: bool = True) -> dict[str, float]:
        """The weight of each part of Δ in one plant's (without the Coulomb jumps unless ``jumps``)."""
        model, rotational, payload = inertial_weights(case.mass_scale, case.inertia_scale, case.payload)
        return {
            "inverse_dynamics": model,
            "rotational": rotational,
            "payload": payload,
            "viscous": case.friction_scale,
            "coulomb": case.friction_scale if jumps else 0.0,
        }

    def worst_motion_error(self, ratio: Vector, order: int = 0) -> Vector:
        """max over the set's corners and the late samples of |e| (or of its ``order``-th time
        derivative; the second leaves out the friction's brief pulses at reversals) without the
        disturbance [rad, rad/s, rad/s²]."""
        return joint_max(self.motion_errors(ratio, order))

    def motion_errors(self, ratio: Vector, order: int = 0) -> np.ndarray:
        """|e| (or its ``order``-th derivative) without the disturbance at each of the set's
        :func:`torque_corners` and late samples [corner, late sample, joint]."""
        return self._late_errors(
            "motion", ratio, order, lambda: np.abs(self.signed_motion_errors(ratio, order))
        )

    def signed_motion_errors(self, ratio: Vector, order: int = 0) -> np.ndarray:
        """:meth:`motion_errors` with their signs (what a disturbance adds to or takes from)."""

        def errors() -> np.ndarray:
            parts = {k: v[self.late] for k, v in self.part_errors(ratio, order).items()}
            zero = np.zeros((self.times.size - self.settled, self.plan.robot.nv))  # as sum()'s 0 adds
            corners = [
                sum((w * parts[k] for k, w in self.weights(case, order < 2).items() if k in parts), zero)
                for case in torque_corners(self.plan.uncertainty_set)
            ]
            return np.asarray(corners, dtype=float)

        return self._late_errors("signed motion", ratio, order, errors)

    def _late_errors(
        self, name: str, ratio: Vector, order: int, errors: Callable[[], np.ndarray]
    ) -> np.ndarray:
        """``errors()`` (read-only), computed once per ``name``, ``ratio`` and ``order``: a bound
        asks for the same ones several times (its terms, its fixed point's derivatives, its
        timing); only the last ``ratio``'s are kept."""
        key = ratio.tobytes()
        kept = self._late.get(name)
        if kept is None or kept[0] != key:
            kept = self._late[name] = (key, {})
        if order not in kept[1]:
            kept[1][order] = read_only(errors())
        return kept[1][order]

    def derivative(self, signal: np.ndarray, order: int) -> np.ndarray:
        """The ``order``-th time derivative of a signal on the grid, by central differences."""
        for _ in range(order):
            signal = np.gradient(signal, self.step, axis=0)
        return signal

    def worst_disturbance_error(self, ratio: Vector, order: int = 0) -> Vector:
        """max over the disturbance's shifts and scales and the late samples of its |e| (or of
        its ``order``-th derivative; the second leaves out the steps' brief pulse) [rad, ...]."""
        return joint_max(self.disturbance_errors(ratio, order))

    def disturbance_errors(self, ratio: Vector, order: int = 0) -> np.ndarray:
        """max over the disturbance's shifts and scales of its |e| (or of its ``order``-th
        derivative) at each late sample [late sample, joint].

        The response is that of its constant and sines (exact for any shift: a sine shifted by
        φ is a combination of sin ωt and cos ωt) plus its steps, each the response to a step at
        the time it comes, taken at every delay the set's shifts allow.
        """
        return self._late_errors("disturbance", ratio, order, lambda: self._disturbance_errors(ratio, order))

    def _disturbance_errors(self, ratio: Vector, order: int) -> np.ndarray:
        """:meth:`disturbance_errors`, computed."""
        late = self.late
        shapes = self._disturbance_shapes(ratio, order)
        swing = np.zeros((int(np.count_nonzero(late)), self.plan.robot.nv))
        for i, (amplitude, _, _) in enumerate(SHAPE_SINES):
            swing += amplitude * np.hypot(shapes[f"sin{i}"][late], shapes[f"cos{i}"][late])
        steady = shapes["steady"][late]
        if order >= 2:
            return np.asarray(np.abs(steady) + swing, dtype=float)
        low, high = self._step_extremes(self._step_response(ratio, order))
        return np.asarray(np.maximum(np.abs(steady + high), np.abs(steady + low)) + swing, dtype=float)

    def _disturbance_shapes(self, ratio: Vector, order: int) -> dict[str, np.ndarray]:
        """The error of the disturbance's constant and of sin ωt, cos ωt of each sine (or their
        ``order``-th derivatives) at the set's largest scale [sample, joint]."""
        parts = self._disturbance_parts

        def responses() -> dict[str, np.ndarray]:
            out = {"steady": SHAPE_CONSTANT * self._part(parts["step"], ratio)}
            for i in range(len(SHAPE_SINES)):
                out[f"sin{i}"] = self._part(parts[f"sin{i}"], ratio)
                out[f"cos{i}"] = self._part(parts[f"cos{i}"], ratio)
            return out

        return self._derived("disturbance", ratio, order, responses)

    @cached_property
    def shifts(self) -> Vector:
        """The set's disturbance shifts on the grid's step, from its smallest [s]."""
        low, high = self.plan.uncertainty_set.disturbance_shift
        return np.asarray(low + self.step * np.arange(round((high - low) / self.step) + 1), dtype=float)

    @cached_property
    def shape_times(self) -> Vector:
        """The shape times t − φ the late samples see with the set's :attr:`shifts`, from the
        earliest on the grid's step: late sample i with shift p sees entry i + W − p, W the
        number of shifts less one [s]."""
        shifts, count = self.shifts, int(np.count_nonzero(self.late))
        start = self.times[self.settled] - shifts[-1]
        return np.asarray(start + self.step * np.arange(count + shifts.size - 1), dtype=float)

    def disturbance_by_shape_time(self, ratio: Vector) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The disturbance's e at the set's largest scale split by what its shift moves: at late
        sample i with the shift p, e = steady[i] + moving[i + W − p] + ρ with |ρ| ≤ owed[i]
        (:attr:`shape_times`) [sample, joint] [rad].

        ``steady`` is the constant's response (no shift moves it); ``moving`` the sines'
        steady response and the steps' train at the shape time t − φ (a sine shifted by φ is
        M sin(ω(t − τ − φ) + θ) once its start has died out, M and θ of the grid's last sample);
        ``owed`` what the sines' response at each late sample still differs from that.
        """
        shapes, late, h = self._disturbance_shapes(ratio, 0), self.late, self.step
        shape_times, times, end = self.shape_times, self.times[late], self.times[-1]
        moving = np.zeros((shape_times.size, self.plan.robot.nv))
        owed = np.zeros((times.size, self.plan.robot.nv))
        for i, (amplitude, frequency, time) in enumerate(SHAPE_SINES):
            sine, cosine = shapes[f"sin{i}"], shapes[f"cos{i}"]
            size, phase = np.hypot(sine[-1], cosine[-1]), np.arctan2(sine[-1], cosine[-1]) - frequency * end
            moving += amplitude * size * np.sin(frequency * (shape_times[:, None] - time) + phase)
            angle = frequency * times[:, None] + phase
            owed += amplitude * np.hypot(
                sine[late] - size * np.sin(angle), cosine[late] - size * np.cos(angle)
            )
        train = self._step_train(self._step_response(ratio, 0))
        first = round((SHAPE_STEPS[0][1] + self.shifts[0]) / h)  # the first step's age at entry k
        ages = self.settled - (self.shifts.size - 1) - first + np.arange(shape_times.size)
        moving += np.where(ages[:, None] >= 0, train[np.clip(ages, 0, None)], 0.0)
        return np.asarray(shapes["steady"][late]), moving, owed

    def _step_response(self, ratio: Vector, order: int) -> np.ndarray:
        """The error of a unit step of the disturbance at the set's largest scale from sample 0 (or its
        ``order``-th derivative) [sample, joint]."""
        parts = self._disturbance_parts
        return self._derived("steps", ratio, order, lambda: {"step": self._part(parts["step"], ratio)})[
            "step"
        ]

    def _step_train(self, response: np.ndarray) -> np.ndarray:
        """What all of the shape's steps add, by the age of the first one [sample, ...]."""
        first, h = SHAPE_STEPS[0][1], self.step
        combined = np.zeros_like(response)
        for height, time in SHAPE_STEPS:
            combined += height * delayed(response, round((time - first) / h))
        return combined

    @cached_property
    def _disturbance_parts(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """(G * x, G * s̃[x]) of the disturbance's parts x at the set's largest scale: a unit step
        from 0 and sin ωt, cos ωt of each sine."""
        weight = self.basis.disturbance * self.plan.uncertainty_set.disturbance_scale[1]
        on = np.ones((self.times.size, self.plan.robot.nv))
        shapes = {"step": on}
        for i, (_, frequency, _) in enumerate(SHAPE_SINES):
            shapes[f"sin{i}"] = np.sin(frequency * self.times)[:, None] * on
            shapes[f"cos{i}"] = np.cos(frequency * self.times)[:, None] * on
        # the step's response is read at every age the shifts give it (_step_extremes): all of it
        start = {k: 0 if k == "step" else self.read for k in shapes}
        return {
            k: (self.filter(v * weight, start[k]), self.estimate(v * weight, start[k]))
            for k, v in shapes.items()
        }

    @staticmethod
    def _part(filtered: tuple[np.ndarray, np.ndarray], ratio: Vector) -> np.ndarray:
        """The error of a disturbance part for a layer S/K of ``ratio``."""
        return np.asarray(ratio * filtered[0] - filtered[1], dtype=float)

    def _step_extremes(self, response: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(min, max) at each late sample of what the shape's steps add, over the set's shifts.

        A step that came u seconds ago adds its height times ``response`` at u; with a shift φ
        the first step comes at t₀ + φ, so at time t its age is t − t₀ − φ for φ in the set's
        range (a negative age is a step not yet come: it adds nothing).
        """
        low_shift, high_shift = self.plan.uncertainty_set.disturbance_shift
        h, count = self.step, self.times.size
        first = SHAPE_STEPS[0][1]
        combined = self._step_train(response)
        width = round((high_shift - low_shift) / h)
        padded = np.vstack([np.zeros((width, response.shape[1])), combined])  # ages below 0: no step
        offset = round((first + low_shift) / h)  # a sample k sees the windows that start at k − offset
        ages = np.arange(count)[self.late] - offset
        valid = ages >= 0
        index = np.clip(ages, 0, count - 1)
        start = int(index.min())  # the windows the late samples see, alone (a min and a max are exact)
        lowest, highest = sliding_extremes(padded[start : int(index.max()) + width + 1], width + 1)
        low = np.where(valid[:, None], lowest[index - start], 0.0)
        high = np.where(valid[:, None], highest[index - start], 0.0)
        return low, high

    def worst_smooth_acceleration(self, ratio: Vector) -> Vector:
        """The layer error's largest |ë| off the jumps of Δ (the motion's and the disturbance's) [rad/s²]."""
        return self.worst_motion_error(ratio, 2) + self.worst_disturbance_error(ratio, 2)

    def between_samples(self, ratio: Vector, acceleration: Vector, jump: Vector) -> Vector:
        """How far |e| can exceed its larger value at the two grid samples around a time, with
        |ë| ≤ ``acceleration`` but where Δ jumps by up to ``jump`` [N·m], which makes ė jump by
        g(0) ``ratio`` ``jump`` (``ratio``: the S/K it passes through): h²/8 |ë| + h/4 |ė's jump| [rad]."""
        h, gains = self.step, self.plan.gains
        return np.asarray(h * h / 8.0 * acceleration + h / 4.0 * ratio * jump / gains.kd, dtype=float)

    def worst_sampling_error(self) -> Vector:
        """max over the late samples of |G * K_d (T/2) q̈_d|: the half-period velocity lag [rad]."""
        return joint_max(self.sampling_errors)

    @cached_property
    def sampling_errors(self) -> np.ndarray:
        """|G * K_d (T/2) q̈_d| at each late sample [late sample, joint] (read-only) [rad]."""
        bias = self.plan.gains.kd * 0.5 * self.plan.control_dt * self.basis.acceleration
        return read_only(np.abs(self.filter(bias, self.settled))[self.late])
