"""Cross-validation of the two plant backends: the same URDF through Pinocchio and MuJoCo.

Two checks, printed by ``afsmc validate-plant``:

1. **Dynamics terms** at seeded random states: the mass matrices B(q) (Pinocchio's CRBA,
   MuJoCo's ``mj_fullM``) and the bias forces C(q,q̇)q̇ + g(q) (``nonLinearEffects``,
   ``qfrc_bias``), as relative differences ‖X_mujoco − X_pinocchio‖ / ‖X_pinocchio‖
   (Frobenius norm for B).
2. **Closed loop**: the same controller on the paper's tracking scenario against both
   plants, friction and disturbance off, at the same physics step and with afsmc's
   integrator, as the RMS and largest difference of the joint trajectories [rad].
   Optionally also MuJoCo's own ``mj_step`` against afsmc's Euler step on Pinocchio.
3. **Free motion**: zero torque from a seeded random state, so that nothing corrects a
   modelling difference (a tracking controller rejects much of one), same step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.validation import MAX_STEPS, integer, step_count
from afsmc.design.paper import get_scenario
from afsmc.experiments.runner import run_scenario
from afsmc.model.robot import RobotModel
from afsmc.simulation.plants import MujocoPlant, PinocchioPlant
from afsmc.simulation.result import SimulationResult
from afsmc.simulation.simulator import Integrator

#: Most random states one comparison of the dynamics terms takes.
MAX_STATES = 100_000
#: Simulated time of the free-motion comparison [s].
FREE_MOTION_DURATION = 1.0


def check_agreement_inputs(
    states: int, seed: int, dt: float, duration: float | None = None, scenario: str = "tracking"
) -> None:
    """Refuse inputs that would compare nothing (zero states, fewer than 10 steps) or too much.

    Raises:
        InvalidParameterError: Naming ``states``, ``seed``, ``dt`` or ``duration``.
    """
    integer("states", states, minimum=1, maximum=MAX_STATES)
    integer("seed", seed, minimum=0)
    try:
        step_count(FREE_MOTION_DURATION, dt)
    except InvalidParameterError:  # the free motion's length is not the user's: the step is
        shortest, longest = FREE_MOTION_DURATION / MAX_STEPS, FREE_MOTION_DURATION / 10
        raise InvalidParameterError(
            "dt",
            dt,
            f"between {shortest:g} and {longest:g} s (the {FREE_MOTION_DURATION:g} s free motion "
            f"takes 10 to {MAX_STEPS:.3g} steps)",
        ) from None
    step_count(get_scenario(scenario).duration if duration is None else duration, dt)


@dataclass(frozen=True)
class DynamicsAgreement:
    """Largest relative differences of B(q) and of the bias forces over random states.

    Attributes:
        states: Number of states compared.
        seed: Seed of the states.
        mass_matrix: max over states of ‖B_mj − B_pin‖_F / ‖B_pin‖_F [-].
        bias: max over states of ‖b_mj − b_pin‖ / ‖b_pin‖ [-].
    """

    states: int
    seed: int
    mass_matrix: float
    bias: float


@dataclass(frozen=True)
class TrajectoryAgreement:
    """Difference of the joint trajectories of one controller against the two plants.

    Attributes:
        controller: Controller name.
        scenario: Scenario name.
        duration: Simulated time [s].
        dt: Physics step [s].
        integrator: Integrator of the MuJoCo run (``"native"`` is ``mj_step``).
        rms: RMS over steps and joints of q_mujoco − q_pinocchio [rad].
        max: Largest |q_mujoco − q_pinocchio| [rad].
        status: Status of the (Pinocchio, MuJoCo) runs.
    """

    controller: str
    scenario: str
    duration: float
    dt: float
    integrator: str
    rms: float
    max: float
    status: tuple[str, str]


def random_states(robot: RobotModel, count: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Seeded (q, q̇) within the joint limits (at most ±π) and ±2 rad/s (at most the limit).

    Raises:
        InvalidParameterError: The robot has continuous joints (nq != nv).
    """
    if robot.nq != robot.nv:
        raise InvalidParameterError("robot", robot.source, "a robot without continuous joints (nq == nv)")
    rng = np.random.default_rng(seed)
    lower, upper = robot.position_limits
    lower, upper = np.maximum(lower, -np.pi), np.minimum(upper, np.pi)
    speed = np.minimum(robot.velocity_limit, 2.0)
    return [(rng.uniform(lower, upper), rng.uniform(-speed, speed)) for _ in range(count)]


def compare_dynamics(robot: RobotModel, states: int = 20, seed: int = 0) -> DynamicsAgreement:
    """B(q) and C(q,q̇)q̇ + g(q) of the MuJoCo plant against Pinocchio's at random states.

    Raises:
        InvalidParameterError: ``states`` is not in [1, MAX_STATES] or ``seed`` is negative.
        ImportError: mujoco is not installed.
    """
    integer("states", states, minimum=1, maximum=MAX_STATES)
    integer("seed", seed, minimum=0)
    plant = MujocoPlant(robot, friction=None, disturbance=None)
    worst_b, worst_bias = 0.0, 0.0
    for q, dq in random_states(robot, states, seed):
        b_pin = robot.mass_matrix(q)
        bias_pin = robot.nonlinear_effects(q, dq)
        worst_b = max(worst_b, _relative(plant.mass_matrix(q), b_pin))
        worst_bias = max(worst_bias, _relative(plant.bias_forces(q, dq), bias_pin))
    return DynamicsAgreement(states, seed, worst_b, worst_bias)


def compare_trajectories(
    robot: RobotModel,
    controller: str = "afsmc",
    scenario: str = "tracking",
    dt: float = 1e-4,
    duration: float | None = None,
    integrator: Integrator = "euler",
) -> TrajectoryAgreement:
    """One controller on the scenario (friction and disturbance off) against both plants.

    Args:
        robot: The robot (nominal model of both the controller and the plants).
        controller: ``ctc``, ``smc``, ``fsmc`` or ``afsmc``.
        scenario: A paper scenario.
        dt: Physics step of both runs, also the control period [s].
        duration: Simulated time [s]; ``None`` keeps the scenario's.
        integrator: Of both runs; ``"native"`` runs MuJoCo's ``mj_step`` against afsmc's
            ``"euler"`` on Pinocchio.
    """
    base = get_scenario(scenario).with_changes(friction=None, disturbance=None)
    step_count(base.duration if duration is None else duration, dt)
    runs: dict[str, SimulationResult] = {}
    for backend in ("pinocchio", "mujoco"):
        step: Integrator = "euler" if backend == "pinocchio" and integrator == "native" else integrator
        runs[backend] = run_scenario(
            base, controller, robot, dt=dt, duration=duration, integrator=step, plant_backend=backend
        )
    a, b = runs["pinocchio"], runs["mujoco"]
    steps = min(len(a.t), len(b.t))
    diff = b.q[:steps] - a.q[:steps]
    return TrajectoryAgreement(
        controller,
        scenario,
        float(a.t[steps - 1]),
        dt,
        integrator,
        float(np.sqrt(np.mean(diff**2))),
        float(np.max(np.abs(diff))),
        (a.status, b.status),
    )


def compare_free_motion(
    robot: RobotModel, duration: float = FREE_MOTION_DURATION, dt: float = 1e-4, seed: int = 0
) -> TrajectoryAgreement:
    """Both plants falling freely (τ = 0, no friction) from one random state, semi-implicit Euler."""
    steps = step_count(duration, dt)
    q0, dq0 = random_states(robot, 1, integer("seed", seed, minimum=0))[0]
    plants = {
        "pinocchio": PinocchioPlant(robot, friction=None, disturbance=None),
        "mujoco": MujocoPlant(robot, friction=None, disturbance=None),
    }
    tau = np.zeros(robot.nv)
    paths = {}
    for name, plant in plants.items():
        q, dq = q0.copy(), dq0.copy()
        path = np.empty((steps + 1, robot.nv))
        path[0] = q
        for k in range(steps):
            dq = dq + dt * plant.acceleration(k * dt, q, dq, tau)
            q = q + dt * dq
            path[k + 1] = q
        paths[name] = path
    diff = paths["mujoco"] - paths["pinocchio"]
    ok = "ok" if np.all(np.isfinite(diff)) else "diverged"
    return TrajectoryAgreement(
        "none (τ = 0)",
        "free motion",
        steps * dt,
        dt,
        "euler",
        float(np.sqrt(np.mean(diff**2))),
        float(np.max(np.abs(diff))),
        (ok, ok),
    )


def format_validation(
    robot: RobotModel, dynamics: DynamicsAgreement, trajectories: list[TrajectoryAgreement]
) -> str:
    """The report printed by ``afsmc validate-plant``."""
    lines = [
        f"robot: {robot.source} ({robot.nv} joints)",
        f"dynamics at {dynamics.states} random states (seed {dynamics.seed}), "
        "relative difference MuJoCo vs Pinocchio:",
        f"  mass matrix B(q)        {dynamics.mass_matrix:.3e}",
        f"  bias C(q,q̇)q̇ + g(q)     {dynamics.bias:.3e}",
    ]
    for t in trajectories:
        native = t.integrator == "native"
        engine = "MuJoCo mj_step vs Pinocchio euler" if native else f"{t.integrator} on both"
        status = "" if t.status == ("ok", "ok") else f"  (status {t.status[0]}/{t.status[1]})"
        free = t.scenario == "free motion"
        what = "free motion (τ = 0) from a random state" if free else f"{t.controller} on {t.scenario}"
        lines.append(
            f"{what}, {t.duration:g} s at dt {t.dt:g} s, no friction/disturbance, "
            f"{engine}: RMS Δq {t.rms:.3e} rad, max |Δq| {t.max:.3e} rad{status}"
        )
    return "\n".join(lines)


def _relative(value: np.ndarray, reference: np.ndarray) -> float:
    scale = float(np.linalg.norm(reference))
    return float(np.linalg.norm(value - reference)) / (scale if scale > 0.0 else 1.0)
