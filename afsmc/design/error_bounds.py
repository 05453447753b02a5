"""The bound on each joint's tracking error after the settling time, per controller, over the set.

Each bound is a sum of terms, every one derived in ``docs/decisions.md`` ("Error bounds over
the uncertainty set"); all but the noise are worst cases over the set:

- ``layer``: the smooth laws' layer error of :mod:`afsmc.design.layer_model` at the set's
  corners, plus the disturbance at its worst shift and scale (for CTC, the acceleration
  error through K_d/(K_d p² + K_p p + K_i); for the relay SMC, its sampled band);
- ``gain``: what AFSMC's supervisor can add by moving its gain within the range it reaches;
- ``sampling``: the velocity of a sampled plant half a period behind its position;
- ``lag``: the applied torque behind the needed one by the hold, the uncompensated delay
  and the actuator's lag;
- ``transient``: what remains at the settling time of the start's error and the reaching;
- ``grid``: the smooth laws' |e| between the prediction grid's samples, half a step of |ė|;
- ``timing`` (≤ 0): the smooth laws' layer, gain, sampling and transient terms taken together at
  each late sample, less the sum of their separate largest (they do not all peak at once);
- ``model``: what the layer model leaves out (its own lag through the coupled B_p, the
  fuzzy law's slope in ṡ, Δ taken at the state instead of the motion, ΔB ë), each through
  ‖g‖₁ and bounded with the bound itself (a fixed point); the sampled loop's model has Δ's
  first-order change with the state in it, so only the second-order rest stays here;
- ``noise``: k σ_e of :mod:`afsmc.design.noise_error`, statistical (99.7 % over the run).

A controller without a bound (its sliding condition or its reaching fails) gets none, with the
reason.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from afsmc.core.types import Vector
from afsmc.design.grid_filters import joint_max, read_only
from afsmc.design.layer_model import SETTLE_FRACTION, LayerModel, torque_corners
from afsmc.design.noise_error import noise_sigma, run_quantile
from afsmc.design.sizing import Design
from afsmc.design.state_slopes import curvature
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample
from afsmc.model.uncertainty import SHAPE_SINES, SHAPE_STEPS, paper_disturbance_shapes

#: Controllers the certificate bounds, in the order of its table.
BOUNDED = ("ctc", "smc", "smc-bl", "fsmc", "afsmc", "smc-sta")
#: Samples of the motion the set's inertias and torque slopes are taken at.
KNOTS = 41
#: Passes of the fixed points: CTC's bound, AFSMC's gain range.
PASSES = 8
#: Grid of the supervisor's inputs over the box it can be in, per axis.
SUPERVISOR_GRID = 15


@dataclass(frozen=True)
class ErrorBound:
    """One controller's bound on |e_j| after the settling time, by term [rad].

    Attributes:
        controller: Controller name.
        terms: Each deterministic term per joint [rad].
        noise: The statistical term, k σ_e per joint [rad].
        quantile: k [-].
        settle_time: Time after which the bound holds [s].
        reason: Why the controller has no bound (``""`` when it has one).
        gain_range: The reaching gains the controller uses, per joint [N·m] (low, high).
    """

    controller: str
    terms: dict[str, Vector] = field(default_factory=dict)
    noise: Vector = field(default_factory=lambda: np.zeros(0))
    quantile: float = 0.0
    settle_time: float = 0.0
    reason: str = ""
    gain_range: tuple[Vector, Vector] | None = None

    @property
    def bounded(self) -> bool:
        """True when the controller has a bound."""
        return not self.reason

    @property
    def total(self) -> Vector:
        """The bound per joint: every term plus the noise [rad] (inf without a bound)."""
        if not self.bounded:
            return np.full(self.noise.size, np.inf)
        return np.asarray(sum(self.terms.values()) + self.noise, dtype=float)

    def largest_term(self, j: int) -> str:
        """The name of the term that contributes most to joint j's bound."""
        parts = {**{k: float(v[j]) for k, v in self.terms.items()}, "noise": float(self.noise[j])}
        return max(parts, key=parts.__getitem__)


class SetDynamics:
    """What the bounds take of the set's plants along the motion, computed once per design."""

    def __init__(self, plan: Design) -> None:
        self.plan = plan
        self.layer = LayerModel(plan)
        times = np.linspace(0.0, plan.scenario.duration, KNOTS)
        self.knots = times
        self.q, self.dq, self.ddq = sample(plan.trajectory, times)
        self.configurations = [*self.q, plan.start]
        #: The sampled loop's worst |e|, |ė|, |ë| per layer slope and state feedback (each run once).
        self.loops: dict[tuple[bytes, bool], list[Vector]] = {}

    @cached_property
    def plants(self) -> list[RobotModel]:
        """The plants of the set's inertial corners (one per distinct mismatch)."""
        mismatches = dict.fromkeys(c.mismatch for c in self.plan.uncertainty_set.corners())
        return [self.plan.robot.perturbed(m) for m in mismatches]

    @cached_property
    def inertias(self) -> np.ndarray:
        """B_p of every corner at every configuration of the motion and the start, [k, i, j] [kg·m²]."""
        configurations = np.array(self.configurations)
        return np.concatenate([p.mass_matrices(configurations) for p in self.plants])

    @cached_property
    def inverses(self) -> np.ndarray:
        """B_p⁻¹ of every corner at every configuration of the motion and the start, [k, i, j]."""
        return np.asarray(np.linalg.inv(self.inertias))

    @property
    def inverse(self) -> np.ndarray:
        """max over the corners, the motion and the start of |(B_p⁻¹)_jk| [1/(kg·m²)]."""
        return np.asarray(np.max(np.abs(self.inverses), axis=0))

    @property
    def smallest_diagonal(self) -> Vector:
        """min over the corners, the motion and the start of (B_p⁻¹)_jj [1/(kg·m²)]."""
        return np.asarray(np.min(np.diagonal(self.inverses, axis1=1, axis2=2), axis=0))

    @cached_property
    def largest_diagonal(self) -> float:
        """β: the largest diagonal entry of B_p over the corners, the motion and the start [kg·m²]
        (wᵀ B_p w ≤ β ‖w‖₁², B_p being positive definite)."""
        return float(np.max(np.diagonal(self.inertias, axis1=1, axis2=2)))

    @property
    def _by_plant(self) -> np.ndarray:
        """:attr:`inertias` as [corner, configuration, i, j] (the start last)."""
        return self.inertias.reshape(len(self.plants), len(self.configurations), *self.inertias.shape[1:])

    def start_energy(self, w: Vector) -> float:
        """max over the set's inertial corners of ½ wᵀ B_p(q(0)) w [kg·m²/s²] (B_p is linear in the
        set's inertial factors, so its largest is at a corner)."""
        return float(max(0.5 * w @ b @ w for b in self._by_plant[:, -1]))

    @cached_property
    def inertia(self) -> tuple[Vector, Vector]:
        """(max |B_p|_jk, max |B_p − B|_jk) over the corners and the motion [kg·m²]."""
        plants = self._by_plant[:, :-1]
        error = plants - self.plan.robot.mass_matrices(np.asarray(self.q))
        return np.max(np.abs(plants), axis=(0, 1)), np.max(np.abs(error), axis=(0, 1))

    @cached_property
    def slopes(self) -> tuple[Vector, Vector]:
        """(P, V): how fast the inertia error of the set's plants changes with the state, max
        over the corners and the motion of |∂Δ_j/∂q_k| and |∂Δ_j/∂q̇_k| [N·m/rad, N·m·s/rad]
        (viscous friction on V's diagonal)."""
        robot, n, eps = self.plan.robot, self.plan.robot.nv, 1e-6
        position, velocity = np.zeros((n, n)), np.zeros((n, n))
        for plant in self.plants:

            def error(q: Vector, v: Vector, a: Vector, plant: object = plant) -> Vector:
                return plant.inverse_dynamics(q, v, a) - robot.inverse_dynamics(q, v, a)  # type: ignore[attr-defined]

            for q, v, a in zip(self.q, self.dq, self.ddq, strict=True):
                base = error(q, v, a)
                moved = [robot.integrate(q, eps * e) for e in np.eye(n)]
                dq = np.column_stack([(error(x, v, a) - base) / eps for x in moved])
                dv = np.column_stack([(error(q, v + eps * e, a) - base) / eps for e in np.eye(n)])
                position = np.maximum(position, np.abs(dq))
                velocity = np.maximum(velocity, np.abs(dv))
        return position, velocity + np.diag(self.viscous_slope)

    @cached_property
    def curvature(self) -> tuple[np.ndarray, np.ndarray]:
        """(H, T): the largest |∂²Δ| and |∂³Δ| over the inertial corners and the motion, with
        respect to x = (q, q̇) (:func:`afsmc.design.state_slopes.curvature`)."""
        corners = list(
            dict.fromkeys(
                (c.mass_scale, c.inertia_scale, c.payload) for c in self.plan.uncertainty_set.corners()
            )
        )
        return curvature(self.plan.robot, self.plan.trajectory, self.knots, corners)

    @cached_property
    def viscous_slope(self) -> Vector:
        """The largest ∂(viscous friction)/∂q̇ per joint over the set [N·m·s/rad]."""
        return np.asarray(self.plan.uncertainty_set.friction_scale[1] * self.layer.basis.viscous, dtype=float)

    @cached_property
    def viscous_spread(self) -> Vector:
        """How far ∂(viscous friction)/∂q̇ of the set's plants is from the one at the middle of its
        friction scales (the sampled loop's, :mod:`afsmc.design.loop_model`) [N·m·s/rad]."""
        low, high = self.plan.uncertainty_set.friction_scale
        return np.asarray(0.5 * (high - low) * self.layer.basis.viscous, dtype=float)

    @cached_property
    def noise(self) -> tuple[Vector, float]:
        """(σ_e per joint [rad], k) of the set's largest sensor noise."""
        late = self.plan.scenario.duration * (1.0 - SETTLE_FRACTION)
        return noise_sigma(self.plan), run_quantile(round(late / self.plan.control_dt))

    @property
    def noise_term(self) -> tuple[Vector, float]:
        """(k σ_e per joint [rad], k): every bound's statistical noise term, and its quantile."""
        sigma, k = self.noise
        return k * sigma, k

    @cached_property
    def rates(self) -> tuple[np.ndarray, np.ndarray]:
        """(needed, uncertain): at each of :func:`torque_corners` [corner, sample, joint], the rate
        of the torque the plant needs and of its Δ (inverse dynamics and viscous friction; the
        disturbance's sines add :meth:`disturbance_rate`) [N·m/s]."""
        basis, h = self.layer.basis, self.layer.step
        needed, uncertain = [], []
        for case in torque_corners(self.plan.uncertainty_set):
            viscous = case.friction_scale * basis.viscous * basis.speed
            needed.append(np.gradient(basis.plant_torque(case) + viscous, h, axis=0))
            uncertain.append(np.gradient(basis.inertia_torque(case) + viscous, h, axis=0))
        return np.array(needed), np.array(uncertain)

    @cached_property
    def uncertain_swing(self) -> Vector:
        """The largest rate of Δ per joint over the corners and the motion (of :attr:`rates`) [N·m/s]."""
        return joint_max(np.abs(self.rates[1]))

    @cached_property
    def disturbance_rate(self) -> Vector:
        """The largest rate of the disturbance's sines per joint [N·m/s]."""
        weight = self.plan.uncertainty_set.disturbance_scale[1] * self.layer.basis.disturbance
        return np.asarray(weight * sum(a * w for a, w, _ in SHAPE_SINES), dtype=float)

    @cached_property
    def jump(self) -> Vector:
        """The largest jump of Δ per joint: a disturbance step and a Coulomb reversal [N·m]."""
        stated, basis = self.plan.uncertainty_set, self.layer.basis
        step = max(height for height, _ in SHAPE_STEPS)
        return (
            stated.disturbance_scale[1] * basis.disturbance * step
            + 2.0 * stated.friction_scale[1] * basis.coulomb
        )

    @cached_property
    def needed_rate_error(self) -> Vector:
        """max over the corners and the late samples of |G * d/dt (what the plant needs)| [rad·N·m]."""
        needed, _ = self.rates
        layer = self.layer
        return np.max(
            [joint_max(np.abs(layer.filter(rate, layer.settled))[layer.late]) for rate in needed], axis=0
        )

    @cached_property
    def gain_swing(self) -> Vector:
        """max over the corners and the late samples of ∫|g(τ)| |Δ(t − τ)| dτ [rad·N·m per unit of s]:
        what a gain moving anywhere in its range can make of Δ (:attr:`swings`, and the
        disturbance's :attr:`disturbance_swing`)."""
        return np.asarray(joint_max(self.swings) + self.disturbance_swing, dtype=float)

    @cached_property
    def swings(self) -> np.ndarray:
        """∫|g(τ)| |Δ(t − τ)| dτ without the disturbance at each of the set's :func:`torque_corners`
        and late samples [corner, late sample, joint] (read-only) [rad·N·m per unit of s].

        At each corner, |Δ| ≤ |ID_p − ID + viscous| + Coulomb: the inertia error and the viscous
        friction with their signs (multilinear in the set's factors, so the largest of this convex
        measure over the box is at a corner), the Coulomb friction by its size.
        """
        layer, basis = self.layer, self.layer.basis
        swings = []
        for c in torque_corners(self.plan.uncertainty_set):
            signed = basis.inertia_torque(c) + c.friction_scale * basis.viscous * basis.speed
            size = np.abs(signed) + c.friction_scale * basis.coulomb
            swings.append(layer.magnitude_filter(size, layer.settled)[layer.late])
        return read_only(np.array(swings))

    @cached_property
    def disturbance_swing(self) -> Vector:
        """max over the set's shifts and the late samples of ∫|g(τ)| |τ_d(t − τ)| dτ at the largest
        scale [rad·N·m per unit of s]: the disturbance's own shape through |g|, not its peak times ‖g‖₁."""
        return joint_max(self._disturbance_swings)

    def disturbance_swing_at(self, times: Vector) -> np.ndarray:
        """:attr:`disturbance_swing`'s integral at the shape times ``times`` (on the grid's step,
        ones a late sample sees with a shift of the set) [time, joint]."""
        layer, stated = self.layer, self.plan.uncertainty_set
        first = SETTLE_FRACTION * self.plan.scenario.duration - stated.disturbance_shift[1]
        return np.asarray(
            self._disturbance_swings[np.rint((times - first) / layer.step).astype(int)], dtype=float
        )

    @cached_property
    def _disturbance_swings(self) -> np.ndarray:
        """∫|g(τ)| |τ_d(s − τ)| dτ at the largest scale for every shape time s a late sample sees
        with a shift of the set, from the earliest on the grid's step [shape sample, joint].

        A late sample t ∈ [t_s, T] with a shift φ sees the shape at t − φ and the run's whole
        history before it (the shape before its first step included: more than the run has).
        """
        layer, stated, duration = self.layer, self.plan.uncertainty_set, self.plan.scenario.duration
        h, history = layer.step, layer.times.size
        low_shift, high_shift = stated.disturbance_shift
        first = SETTLE_FRACTION * duration - high_shift  # the earliest shape time a late sample sees
        count = history + round((duration - low_shift - first) / h)
        times = first + h * (np.arange(count) - (history - 1))
        shape = np.abs(paper_disturbance_shapes(times))
        columns = np.repeat(shape[:, None], self.plan.robot.nv, axis=1)
        filtered = layer.magnitude_filter(columns, history - 1)[history - 1 :]
        weight = stated.disturbance_scale[1] * layer.basis.disturbance
        return read_only(np.asarray(weight * filtered, dtype=float))

    def lag(self) -> float:
        """The largest time the applied torque can trail the needed one [s]: the hold (half a
        period), the delay not predicted away and the actuator's time constant."""
        plan, stated = self.plan, self.plan.uncertainty_set
        compensated = plan.delay if plan.compensated else 0
        return plan.control_dt * (0.5 + stated.delay[1] - compensated) + stated.actuator_lag[1]
