"""The sampled loop of a smooth sliding law, linearized along the motion, driven by the set's torques.

Around the desired motion each plant of the set gives, per control period (matrices B̂ of the
model and B_p of the plant at q_d(t), Δ the uncertainty torque of
:mod:`afsmc.design.torque_set`):

.. math:: \\ddot e = B_p^{-1}\\big[\\Delta - J_q e - J_{\\dot q} \\dot e - u_r
          - \\hat B K_d^{-1}(K_p \\dot{\\hat e} + K_i \\hat e)\\big],
          \\qquad u_r = \\mathrm{diag}(K/S)\\,\\hat s

with ê, ê̇ the controller's errors: the true ones, or the observer's, which the loop runs as the
simulator does (:class:`LoopStep`): the unmodelled acceleration d it estimates is the plant's ë less
the nominal model's −K_d⁻¹(K_p ê̇ + K_i ê) − B̂⁻¹u_r under the torque applied. That keeps, beside
the layer's equilibrium s* = (S/K) Δ, its own lag through the coupled B_p, the inertia error's
feedback, Δ's first-order change with the state (J = ∂Δ/∂(q, q̇) of the corner along the motion,
signed, the viscous friction's at the middle of the set's friction scales:
:mod:`afsmc.design.state_slopes`), the delay and the observer's lag on the torque it predicts with
the model's inertia: what matters when the layer is soft (a large S, at a slow control rate or with
a noisy sensor).

:class:`LoopModel` runs it per inertial corner of the set, explicitly at the control period,
on the parts Δ is linear in (the inertia error, the friction, and the disturbance's constant,
sines and steps at a grid of times), so a plant's error is their combination.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.grid_filters import delayed, joint_max, sliding_maxima
from afsmc.design.layer_model import knot_inertias, knot_times
from afsmc.design.sizing import Design
from afsmc.design.state_slopes import state_slopes
from afsmc.design.torque_set import TorqueBasis, torque_basis
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.observer import observer_gain, observer_matrices
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample
from afsmc.model.uncertainty import SHAPE_CONSTANT, SHAPE_SINES, SHAPE_STEPS
from afsmc.model.uncertainty_set import PlantCase

#: J of each corner at the knots, and each sample's knots below and above with the weight of the
#: one above (:meth:`LoopModel._knots`): what the loop takes Δ's slopes linear between.
Slopes = tuple[np.ndarray, tuple[np.ndarray, np.ndarray, Vector]]
#: Spacing of the times the response to a disturbance step is computed at [s].
STEP_SPACING = 0.25


class LoopModel:
    """The linearized sampled loop of one law (gain per unit of s, ``slope`` = K/S) on the set.

    Args:
        plan: The design.
        slope: K/S per joint [N·m per unit of s].
        settle: Time after which the error is bounded [s].
        state: Whether Δ's first-order change with the state (J) is in the loop.
    """

    def __init__(self, plan: Design, slope: Vector, settle: float, state: bool = True) -> None:
        self.plan, self.slope, self.state = plan, np.asarray(slope, dtype=float), state
        self.period = plan.control_dt
        count = round(plan.scenario.duration / self.period) + 1
        self.times: Vector = np.arange(count, dtype=float) * self.period
        self.late = self.times >= settle - 1e-12
        self.basis: TorqueBasis = torque_basis(
            plan.robot, plan.trajectory, self.times, plan.stated_friction, plan.stated_disturbance
        )
        stated = plan.uncertainty_set
        low, high = stated.disturbance_shift
        first = SHAPE_STEPS[0][1]
        starts = np.arange(first + low, first + high + 1e-12, STEP_SPACING)
        self.step_times = starts[starts < self.times[-1]]
        plants = list(dict.fromkeys((c.mass_scale, c.inertia_scale, c.payload) for c in stated.corners()))
        self.responses = dict(zip(plants, self._run(plants), strict=True))

    def _inputs(self, case: tuple[float, float, float]) -> tuple[np.ndarray, list[str]]:
        """The torques the loop is driven with, [lane, sample, joint], and their names (per unit
        of each part: the inertia error, the friction, the disturbance's constant, sines and steps)."""
        basis = self.basis
        plant = PlantCase(case[0], case[1], case[2], 0.0, 0.0)
        weight = basis.disturbance * self.plan.uncertainty_set.disturbance_scale[1]
        lanes = {"inertia": basis.inertia_torque(plant), "friction": basis.friction}
        lanes["constant"] = np.ones_like(basis.friction) * weight
        for i, (_, frequency, _) in enumerate(SHAPE_SINES):
            lanes[f"sin{i}"] = np.sin(frequency * self.times)[:, None] * weight
            lanes[f"cos{i}"] = np.cos(frequency * self.times)[:, None] * weight
        for k, start in enumerate(self.step_times):
            lanes[f"step{k}"] = (self.times >= start - 1e-12)[:, None] * weight
        return np.array(list(lanes.values())), list(lanes)

    def _run(self, plants: list[tuple[float, float, float]]) -> list[dict[str, np.ndarray]]:
        """The loop's error for each input of each inertial corner, [sample, joint] each."""
        robot = self.plan.robot
        inputs = [self._inputs(case) for case in plants]
        names = inputs[0][1]
        torque = np.array([t for t, _ in inputs])  # [corner, lane, sample, joint]
        model, model_inverse = self._inertias([robot])
        _, inverse = self._inertias([robot.perturbed(_mismatch(case)) for case in plants])
        step = LoopStep(self.plan, self.slope)
        slopes = (self._jacobians(plants), self._knots()[1]) if self.state else None
        out = step.run(torque, model[0], model_inverse[0], inverse, slopes)
        return [dict(zip(names, out[c], strict=True)) for c in range(out.shape[0])]

    def _jacobians(self, plants: list[tuple[float, float, float]]) -> np.ndarray:
        """J of each inertial corner at the knots, [corner, knot, 1, joint, 2·joint]: its inertia
        error's, and the viscous friction's at the middle of the set's friction scales."""
        n, knots = self.plan.robot.nv, self._knots()[0]
        slopes = state_slopes(self.plan.robot, self.plan.trajectory, knots)
        jacobians = np.array([slopes.of(*case) for case in plants])[:, :, None]
        low, high = self.plan.uncertainty_set.friction_scale
        jacobians[..., n:] += np.diag(0.5 * (low + high) * self.basis.viscous)
        return jacobians

    def _knots(self) -> tuple[Vector, tuple[np.ndarray, np.ndarray, Vector]]:
        """The :data:`~afsmc.design.layer_model.INERTIA_KNOTS` times of the motion [s], and each
        sample's knots below and above it with the weight of the one above."""
        knots = knot_times(self.times)
        index = np.interp(self.times, knots, np.arange(knots.size))
        low = np.floor(index).astype(int)
        return knots, (low, np.minimum(low + 1, knots.size - 1), index - low)

    def _inertias(self, robots: list[RobotModel]) -> tuple[np.ndarray, np.ndarray]:
        """B and B⁻¹ of each robot at every sample, [robot, sample, i, j], interpolated between the
        :func:`~afsmc.design.layer_model.knot_inertias`."""
        _, (low, high, weight) = self._knots()
        w = weight[:, None, None]
        inertia, inverse = [], []
        for robot in robots:
            b = knot_inertias(self.plan, robot, self.times)[1]
            b_inv = np.linalg.inv(b)
            inertia.append((1 - w) * b[low] + w * b[high])
            inverse.append((1 - w) * b_inv[low] + w * b_inv[high])
        return np.array(inertia), np.array(inverse)

    def worst_error(self, order: int = 0) -> Vector:
        """max over the set's corners, the disturbance's shifts and the late samples of |e| (or of
        its ``order``-th derivative, steps left out of the second) [rad, ...]: the motion's part at
        each corner plus the disturbance's worst, at the set's largest scales."""
        stated = self.plan.uncertainty_set
        worst = np.zeros(self.plan.robot.nv)
        motions: dict[tuple[tuple[float, float, float], float], Vector] = {}  # per plant and friction
        disturbances: dict[tuple[float, float, float], Vector] = {}  # per inertial corner
        for case in stated.corners():
            plant = (case.mass_scale, case.inertia_scale, case.payload)
            r = self.responses[plant]
            if (plant, case.friction_scale) not in motions:
                motion = self._derivative(r["inertia"] + case.friction_scale * r["friction"], order)
                motions[plant, case.friction_scale] = joint_max(np.abs(motion[self.late]))
            if plant not in disturbances:
                disturbances[plant] = self._disturbance(r, order)
            share = (
                case.disturbance_scale / stated.disturbance_scale[1] if stated.disturbance_scale[1] else 0.0
            )
            worst = np.maximum(worst, motions[plant, case.friction_scale] + disturbances[plant] * share)
        return worst

    def _derivative(self, signal: np.ndarray, order: int) -> np.ndarray:
        for _ in range(order):
            signal = np.gradient(signal, self.period, axis=0)
        return signal

    def _disturbance(self, r: dict[str, np.ndarray], order: int) -> Vector:
        """The disturbance's worst |e| over its shifts at one corner (its sines at any phase, its
        steps at every time the shifts allow, each from the response to the nearest grid step)."""
        late = self.late
        steady = self._derivative(SHAPE_CONSTANT * r["constant"], order)[late]
        swing = np.zeros_like(steady)
        for i, (amplitude, _, _) in enumerate(SHAPE_SINES):
            both = np.hypot(self._derivative(r[f"sin{i}"], order), self._derivative(r[f"cos{i}"], order))
            swing += amplitude * both[late]
        if order >= 2 or not self.step_times.size:
            return joint_max(np.abs(steady) + swing)
        low, high = self._step_extremes(r, order)
        above = joint_max(np.abs(steady + high[late]) + swing)
        below = joint_max(np.abs(steady + low[late]) + swing)
        return np.asarray(np.maximum(above, below), dtype=float)

    def _step_extremes(self, r: dict[str, np.ndarray], order: int) -> tuple[np.ndarray, np.ndarray]:
        """(min, max) at each sample of what the shape's steps add over the set's shifts.

        The steps of a shift come together (the second ``t₁ − t₀`` after the first); the first
        one's response at a grid time stands for the shifts within half a grid spacing of it. The
        extremes over the grid times are taken first and the window's after them, once: a max of
        maxima is the same in either order, to the byte.
        """
        h, count, n = self.period, self.times.size, self.plan.robot.nv
        first = SHAPE_STEPS[0][1]
        low_shift, high_shift = self.plan.uncertainty_set.disturbance_shift
        half = 0 if high_shift == low_shift else round(0.5 * STEP_SPACING / h)
        low, high = np.zeros((count + 2 * half, n)), np.zeros((count + 2 * half, n))  # zero padded
        for k in range(self.step_times.size):
            base = self._derivative(r[f"step{k}"], order)
            pair = sum(height * delayed(base, round((time - first) / h)) for height, time in SHAPE_STEPS)
            np.fmin(low[half : half + count], pair, out=low[half : half + count])
            np.fmax(high[half : half + count], pair, out=high[half : half + count])
        width = 2 * half + 1  # a minimum is minus the maximum of the negated signal, exactly
        return -sliding_maxima(-low, width)[:count], sliding_maxima(high, width)[:count]


def _mismatch(case: tuple[float, float, float]) -> ModelMismatch:
    """The plant of an inertial corner (mass scale, inertia scale, payload)."""
    return ModelMismatch(case[0], case[2], inertia_scale=case[1])


#: Longest run [control periods] whose layer error is taken from the sampled loop's model.
LOOP_STEPS = 20_000


def runs_looped(plan: Design) -> bool:
    """True when the certificate takes the design's loop on the sampled loop's model: a run of at
    most :data:`LOOP_STEPS` control periods that reads its velocity or observes it."""
    short = round(plan.scenario.duration / plan.control_dt) <= LOOP_STEPS
    return short and plan.loop.velocity != "difference"


def layer_ratios(layer: Vector, low: Vector, high: Vector) -> tuple[Vector, Vector]:
    """The middle and half the range of S/K for a gain in [``low``, ``high``] and a layer S
    [rad per N·m]."""
    return 0.5 * layer * (1.0 / low + 1.0 / high), 0.5 * layer * (1.0 / low - 1.0 / high)


@dataclass
class LoopState:
    """The sampled loop's state: errors, surface integral, the observer's estimate of (e, ė, d, ḋ) and
    the nominal acceleration of the torque it saw applied last (none without an observer), what is
    delayed."""

    e: np.ndarray
    v: np.ndarray
    integral: np.ndarray
    estimate: np.ndarray
    applied: np.ndarray
    queue: list[np.ndarray]

    def pack(self) -> np.ndarray:
        """Every state as one vector per lane, [lane, size]."""
        parts = [self.e, self.v, self.integral, self.estimate, self.applied, *self.queue]
        lanes = self.e.shape[0]
        return np.concatenate([p.reshape(lanes, -1) for p in parts], axis=1)


class LoopStep:
    """One control period of the linearized loop (module docstring), for a law of slope K/S.

    With an observer it runs the simulator's (:class:`afsmc.simulation.sensor.Sensor`) in the error's
    coordinates: at each sample it predicts (ê, ė̂, d̂, ḋ̂) over the last period with the nominal
    acceleration of the torque applied, −(f + B̂⁻¹u) (f = K_d⁻¹(K_p ė̂ + K_i ê)), corrects it with the
    measured e, and predicts it on over the torques sent but not yet applied; the torque (f and u)
    then waits the set's delay. Without one, the controller reads (e, ė) and only u waits (where the
    delay is not predicted away).
    """

    def __init__(self, plan: Design, slope: Vector) -> None:
        n = plan.robot.nv
        self.plan, self.slope, self.n = plan, np.asarray(slope, dtype=float), n
        self.period = plan.control_dt
        self.observed = plan.loop.velocity == "observer"
        self.delay = plan.uncertainty_set.delay[1] if self.observed or not plan.compensated else 0
        self.gain = np.zeros((n, 0))
        if self.observed:
            widths = np.broadcast_to(np.asarray(plan.loop.observer_bandwidth, dtype=float), (n,))
            self.gain = np.array([observer_gain(self.period, float(w)) for w in widths])
        self.transition = observer_matrices(self.period)[0]
        self.kick = np.array([0.5 * self.period * self.period, self.period, 0.0, 0.0])

    def zero(self, shape: tuple[int, ...]) -> LoopState:
        """The state at rest on the motion, for lanes of ``shape`` (the last axis the joints)."""
        z, states = np.zeros, self.gain.shape[1]
        sent = (*shape[:-1], 2 * self.n) if self.observed else shape
        return LoopState(
            z(shape), z(shape), z(shape), z((*shape, states)), z(shape if states else (*shape[:-1], 0)),
            [z(sent) for _ in range(self.delay)],
        )  # fmt: skip

    def size(self) -> int:
        """Entries of the state of one lane."""
        return int(self.zero((1, self.n)).pack().shape[1])

    def _nominal(self, sent: np.ndarray, model_inverse: np.ndarray) -> np.ndarray:
        """The nominal model's acceleration of the error under a torque sent (f, u), −(f + B̂⁻¹u)."""
        return -(sent[..., : self.n] + sent[..., self.n :] @ model_inverse.T)

    def _predict(self, estimate: np.ndarray, acceleration: np.ndarray) -> np.ndarray:
        """The observer's estimate one period on, the nominal acceleration given (``Sensor._step``)."""
        return estimate @ self.transition.T + acceleration[..., None] * self.kick

    def advance(
        self,
        x: LoopState,
        torque: np.ndarray,
        model: np.ndarray,
        model_inverse: np.ndarray,
        inverse: np.ndarray,
        jacobian: np.ndarray | None = None,
    ) -> None:
        """One period in place: measure (the observer's estimate, predicted over the delay), control,
        and the plant of inverse inertia ``inverse`` under ``torque`` (less ``jacobian`` times the
        error and its rate, [..., joint, 2·joint], when given)."""
        gains, h, n = self.plan.gains, self.period, self.n
        e_hat, v_hat = x.e, x.v
        if self.observed:
            estimate = self._predict(x.estimate, x.applied)
            x.estimate = estimate = estimate + (x.e - estimate[..., 0])[..., None] * self.gain
            for sent in x.queue:
                estimate = self._predict(estimate, self._nominal(sent, model_inverse))
            e_hat, v_hat = estimate[..., 0], estimate[..., 1]
        x.integral = x.integral + h * e_hat
        u = self.slope * (gains.kp * e_hat + gains.ki * x.integral + gains.kd * v_hat)
        feedback = (gains.kp * v_hat + gains.ki * e_hat) / gains.kd
        if self.delay and self.observed:
            x.queue.append(np.concatenate([feedback, u], axis=-1))
            sent = x.queue.pop(0)
            feedback, u = sent[..., :n], sent[..., n:]
        elif self.delay:
            x.queue.append(u)
            u = x.queue.pop(0)
        force = torque - u - feedback @ model.T
        if jacobian is not None:
            force = force - np.einsum("...ij,...j->...i", jacobian[..., :n], x.e)
            force = force - np.einsum("...ij,...j->...i", jacobian[..., n:], x.v)
        acceleration = np.einsum("...ij,...j->...i", inverse, force)
        if self.observed:
            x.applied = -(feedback + u @ model_inverse.T)
        x.e, x.v = x.e + h * x.v + 0.5 * h * h * acceleration, x.v + h * acceleration

    def stepped(
        self,
        torque: np.ndarray,
        model: np.ndarray,
        model_inverse: np.ndarray,
        inverse: np.ndarray,
        jacobians: Slopes | None = None,
    ) -> np.ndarray:
        """:meth:`run` by :meth:`advance` at every period, in Python (where numba cannot be imported)."""
        loop, e = self.zero((*torque.shape[:2], self.n)), np.empty_like(torque)
        for k in range(torque.shape[2]):
            e[:, :, k] = loop.e
            jacobian = None
            if jacobians is not None:
                knots, (low, high, weight) = jacobians
                jacobian = (1.0 - weight[k]) * knots[:, low[k]] + weight[k] * knots[:, high[k]]
            self.advance(loop, torque[:, :, k], model[k], model_inverse[k], inverse[:, k, None], jacobian)
        return e

    def run(
        self,
        torque: np.ndarray,
        model: np.ndarray,
        model_inverse: np.ndarray,
        inverse: np.ndarray,
        jacobians: Slopes | None = None,
    ) -> np.ndarray:
        """e at every period from rest, [corner, lane, sample, joint], under ``torque`` [corner, lane,
        sample, joint], with B̂, B̂⁻¹ [sample, i, j] and each corner's B_p⁻¹ [corner, sample, i, j]:
        :meth:`advance` at every period, compiled (:func:`afsmc.design.loop_kernel.run_loop`); with
        ``jacobians``, J of each corner at knots [corner, knot, 1, joint, 2·joint] and each sample's
        knots below and above with the weight of the one above (J linear between them)."""
        try:
            from afsmc.design.loop_kernel import run_loop
        except ImportError:  # no numba (a broken install, which the simulator also allows)
            return self.stepped(torque, model, model_inverse, inverse, jacobians)
        gains = self.plan.gains
        table = np.array([self.slope, gains.kp, gains.ki, gains.kd], dtype=float)
        arrays = [np.ascontiguousarray(x, dtype=float) for x in (torque, model, model_inverse, inverse)]
        count, n = torque.shape[2], self.n
        knots, (low, high, weight) = (
            (
                np.zeros((torque.shape[0], 0, 1, n, 2 * n)),
                (np.zeros(count, int), np.zeros(count, int), np.zeros(count)),
            )
            if jacobians is None
            else jacobians
        )
        return np.asarray(
            run_loop(
                arrays[0],
                arrays[1],
                arrays[2],
                arrays[3],
                table,
                self.period,
                self.delay,
                np.ascontiguousarray(self.gain, dtype=float),
                self.transition,
                self.kick,
                np.ascontiguousarray(knots[:, :, 0], dtype=float),
                np.asarray(low, dtype=np.int64),
                np.asarray(high, dtype=np.int64),
                np.asarray(weight, dtype=float),
            )
        )

    def radius(self, model: np.ndarray, inverse: np.ndarray) -> float:
        """Spectral radius of one period's map at a frozen configuration (model B, plant B_p⁻¹)."""
        size = self.size()
        basis, state, offset = np.eye(size), self.zero((size, self.n)), 0

        def unit(part: np.ndarray) -> np.ndarray:  # the basis's columns of one part of the state
            nonlocal offset
            width = int(np.prod(part.shape[1:]))
            offset += width
            return basis[:, offset - width : offset].reshape(part.shape).copy()

        state.e, state.v, state.integral = unit(state.e), unit(state.v), unit(state.integral)
        state.estimate, state.applied = unit(state.estimate), unit(state.applied)
        state.queue = [unit(sent) for sent in state.queue]
        self.advance(state, np.zeros((size, self.n)), model, np.linalg.inv(model), inverse)
        return float(np.max(np.abs(np.linalg.eigvals(state.pack().T))))


def loop_radius(plan: Design, slope: Vector, configurations: int = 9) -> tuple[float, ModelMismatch]:
    """The largest spectral radius of the loop's one-period map over the set's inertial corners and
    ``configurations`` samples of the motion, and the plant it is reached on."""
    step = LoopStep(plan, slope)
    robot, stated = plan.robot, plan.uncertainty_set
    plants = dict.fromkeys(c.mismatch for c in stated.corners())
    q = sample(plan.trajectory, np.linspace(0.0, plan.scenario.duration, configurations))[0]
    models = [robot.mass_matrix(x) for x in q]  # B̂ at each configuration, the same for every plant
    worst, where = 0.0, ModelMismatch()
    for mismatch in plants:
        plant = robot.perturbed(mismatch)
        for x, model in zip(q, models, strict=True):
            radius = step.radius(model, np.linalg.inv(plant.mass_matrix(x)))
            if radius > worst:
                worst, where = radius, mismatch
    return worst, where
