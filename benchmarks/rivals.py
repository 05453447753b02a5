"""afsmc beside the tools a user would pick instead: one computed-torque tracking job in each, one process.

Run with ``python benchmarks/rivals.py`` (``--quick`` for a smoke test). MuJoCo (in the
``dev`` extra) and Drake (``pip install drake``, about 230 MB, kept out of the extras) are
optional: a tool that is not installed is skipped with a message.

The job, the same for each tool: the robot (planar arm, ur5) starts 0.01 rad off the motion
q_d = home + 0.2 cos(π t) rad and is driven by computed torque, τ = M(q)(q̈_d + 2λ ė + λ² e)
+ C(q, q̇)q̇ + g(q) with λ = 20 rad/s, at every physics step of dt = 1e-4 s, with
semi-implicit Euler, no friction, no disturbance, no saturation, exact state; every step's
state is kept. Each tool runs it as its users would:

- afsmc: ``simulate`` of a ``ComputedTorque`` on a ``PinocchioPlant`` (the fast engine);
- MuJoCo: a Python loop of ``mj_inverse`` (the torque) and ``mj_step`` on the robot's
  MuJoCo model (afsmc's URDF import: same inertias, Euler, no constraints), the reference in numpy;
- Drake: a ``MultibodyPlant`` (discrete, time step dt) fed by an ``InverseDynamicsController``
  (kp = λ², kd = 2λ, ki = 0), its references from ``TrajectorySource`` systems (a cubic Hermite
  of q_d, q̇_d through every step's values, q̈_d held linear between them), state logged
  every step, run by ``Simulator.AdvanceTo``: C++ from end to end.

Figures are CPU time of this process, marginal: (long run − short run) / (long − short
simulated seconds), so that model loading and building do not count; the tools alternate
in each round (order rotated) and a ratio is the median of the per-round ratios. Each row
also prints max |e| over the last half of the long run: the three integrate the same arm
and should agree to the digits shown.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from xml.etree import ElementTree

import numpy as np
from numpy.typing import NDArray
from timing import QUICK, median_ratio, rnea_block, settings_from_command_line

import afsmc
from afsmc.model.registry import load_robot

DT = 1e-4  # physics and control step [s]
BANDWIDTH = 20.0  # λ of the error dynamics ë + 2λė + λ²e = 0 [rad/s]
AMPLITUDE, OMEGA, OFFSET = 0.2, math.pi, 0.01  # of q_d [rad], [rad/s], and of q(0) [rad]
ROBOTS = ("planar_3dof", "ur5")

Vector = NDArray[np.float64]
#: A tool's run of the job: duration [s] -> (CPU seconds of the simulation, max |e| late [rad]).
Job = Callable[[float], tuple[float, float]]


def reference(robot: afsmc.RobotModel, times: Vector) -> tuple[Vector, Vector, Vector]:
    """q_d, q̇_d and q̈_d of the job at each time, [time, joint]."""
    ones = np.ones(robot.nv)
    c, s = np.cos(OMEGA * times)[:, None] * ones, np.sin(OMEGA * times)[:, None] * ones
    return robot.home + AMPLITUDE * c, -AMPLITUDE * OMEGA * s, -AMPLITUDE * OMEGA**2 * c


def late_error(times: Vector, q: Vector, q_d: Vector) -> float:
    """max |q_d − q| over the last half of the run [rad]."""
    late = times >= 0.5 * times[-1]
    return float(np.max(np.abs(q_d[late] - q[late])))


def afsmc_job(robot: afsmc.RobotModel) -> Job:
    """The job in afsmc: ``ComputedTorque`` on an ideal ``PinocchioPlant``, fast engine."""
    motion = afsmc.AroundHome(robot, afsmc.CosineTrajectory(robot.nv, AMPLITUDE, OMEGA))
    gains = afsmc.SurfaceGains.create(2 * BANDWIDTH, BANDWIDTH**2, 1.0, robot.nv)

    def run(duration: float) -> tuple[float, float]:
        controller = afsmc.ComputedTorque(afsmc.Tracking(robot, motion, gains))
        plant = afsmc.PinocchioPlant(robot, friction=None, disturbance=None)
        start = time.process_time()
        result = afsmc.simulate(controller, plant, robot.home + AMPLITUDE + OFFSET, duration, dt=DT)
        elapsed = time.process_time() - start
        if result.info["engine"] != "fast":
            raise RuntimeError(f"afsmc ran on the {result.info['engine']} engine")
        return elapsed, late_error(result.t, result.q, result.q_d)

    return run


def mujoco_job(robot: afsmc.RobotModel) -> Job:
    """The job as a MuJoCo Python loop: the reference in numpy, ``mj_inverse`` then ``mj_step``."""
    import mujoco

    from afsmc.simulation.plants.mujoco_model import mujoco_model

    model = mujoco_model(robot)
    names = [model.joint(i).name for i in range(model.njnt)]
    if names != list(robot.joint_names):
        raise RuntimeError(f"MuJoCo's joints {names} are not in afsmc's order")
    model.opt.timestep = DT
    kv, kp = 2 * BANDWIDTH, BANDWIDTH**2
    home = robot.home

    def run(duration: float) -> tuple[float, float]:
        data = mujoco.MjData(model)
        data.qpos[:] = home + AMPLITUDE + OFFSET
        steps = round(duration / DT)
        q = np.empty((steps + 1, robot.nv))
        start = time.process_time()
        for k in range(steps + 1):
            t = k * DT
            c = math.cos(OMEGA * t)
            q_d = home + AMPLITUDE * c
            dq_d = -AMPLITUDE * OMEGA * math.sin(OMEGA * t)
            q[k] = data.qpos
            data.qacc[:] = -AMPLITUDE * OMEGA**2 * c + kv * (dq_d - data.qvel) + kp * (q_d - data.qpos)
            mujoco.mj_inverse(model, data)
            data.qfrc_applied[:] = data.qfrc_inverse
            mujoco.mj_step(model, data)
        elapsed = time.process_time() - start
        times = np.arange(steps + 1) * DT
        return elapsed, late_error(times, q, reference(robot, times)[0])

    return run


def _geometry_free(urdf: str) -> str:
    """The URDF's text without visual and collision elements (no meshes to find)."""
    root = ElementTree.parse(urdf).getroot()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    return ElementTree.tostring(root, encoding="unicode")


def drake_job(robot: afsmc.RobotModel) -> Job:
    """The job as a Drake diagram: MultibodyPlant, InverseDynamicsController, trajectory sources."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.controllers import InverseDynamicsController
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    text = _geometry_free(str(robot.urdf))
    tree = ElementTree.fromstring(text)
    children = {joint.find("child").get("link") for joint in tree.findall("joint")}  # type: ignore[union-attr]
    root = next(link.get("name") for link in tree.findall("link") if link.get("name") not in children)

    def arm(time_step: float) -> MultibodyPlant:
        plant = MultibodyPlant(time_step)
        Parser(plant).AddModelsFromString(text, "urdf")
        if root != "world":  # Drake takes a link named "world" for its world
            plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(root))
        plant.mutable_gravity_field().set_gravity_vector(robot.gravity)
        driven = {plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices()}
        for name in set(robot.joint_names) - driven:  # a motor where the URDF has no transmission
            plant.AddJointActuator(name, plant.GetJointByName(name))
        plant.Finalize()
        starts = [plant.GetJointByName(name).position_start() for name in robot.joint_names]
        if starts != list(range(robot.nv)):
            raise RuntimeError(f"Drake's joints are in another order ({starts})")
        return plant

    def run(duration: float) -> tuple[float, float]:
        builder = DiagramBuilder()
        plant = builder.AddSystem(arm(DT))
        n = robot.nv
        gains = (np.full(n, BANDWIDTH**2), np.zeros(n), np.full(n, 2 * BANDWIDTH))
        controller = builder.AddSystem(InverseDynamicsController(arm(0.0), *gains, True))
        times = np.arange(round(duration / DT) + 2) * DT
        q_d, dq_d, ddq_d = reference(robot, times)
        state = builder.AddSystem(TrajectorySource(PiecewisePolynomial.CubicHermite(times, q_d.T, dq_d.T), 1))
        acceleration = builder.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(times, ddq_d.T)))
        builder.Connect(plant.get_state_output_port(), controller.get_input_port_estimated_state())
        builder.Connect(state.get_output_port(), controller.get_input_port_desired_state())
        builder.Connect(acceleration.get_output_port(), controller.get_input_port_desired_acceleration())
        builder.Connect(controller.get_output_port_control(), plant.get_actuation_input_port())
        logger = LogVectorOutput(plant.get_state_output_port(), builder, DT)
        diagram = builder.Build()
        simulator = Simulator(diagram)
        context = simulator.get_mutable_context()
        plant.SetPositions(plant.GetMyMutableContextFromRoot(context), robot.home + AMPLITUDE + OFFSET)
        simulator.Initialize()
        start = time.process_time()
        simulator.AdvanceTo(duration)
        elapsed = time.process_time() - start
        log = logger.FindLog(context)
        logged = log.sample_times()
        return elapsed, late_error(logged, log.data()[:n].T, reference(robot, logged)[0])

    return run


def available(tool: str) -> str | None:
    """Why ``tool`` cannot run here (``None`` when it can)."""
    module = {"mujoco": "mujoco", "drake": "pydrake"}.get(tool)
    if module is None:
        return None
    try:
        __import__(module)
    except ImportError:
        hint = "it is in the dev extra" if tool == "mujoco" else "pip install drake"
        return f"{tool} is not installed ({hint})"
    return None


def measure(
    robot: afsmc.RobotModel, rounds: int, short: float, long: float
) -> dict[str, list[tuple[float, float]]]:
    """Per tool, per round: (marginal CPU seconds per simulated second, max |e| of the long run)."""
    jobs = {"afsmc": afsmc_job(robot)}
    for tool, build in (("mujoco", mujoco_job), ("drake", drake_job)):
        reason = available(tool)
        if reason is None:
            jobs[tool] = build(robot)
        else:
            print(f"   skipped {tool}: {reason}")
    for job in jobs.values():
        job(short)  # warm-up: numba's cache, first calls
    figures: dict[str, list[tuple[float, float]]] = {tool: [] for tool in jobs}
    tools = list(jobs)
    for round_ in range(rounds):
        shift = round_ % len(tools)
        for tool in tools[shift:] + tools[:shift]:
            short_cpu, _ = jobs[tool](short)
            long_cpu, error = jobs[tool](long)
            figures[tool].append(((long_cpu - short_cpu) / (long - short), error))
    return figures


def rnea_microseconds(blocks: int, calls: int) -> float:
    """µs of one ``pinocchio.rnea`` call on the planar arm, now (the machine's speed)."""
    arm = afsmc.RobotModel.planar_arm()
    q = arm.home + 0.1
    run = rnea_block(arm, q, np.ones(arm.nv), np.ones(arm.nv))
    run(calls)
    return statistics.median(run(calls) for _ in range(blocks)) / calls / 1e3


def main(argv: list[str] | None = None) -> None:
    """Measure each robot and print the table."""
    settings = settings_from_command_line(
        "afsmc beside MuJoCo and Drake on one computed-torque job (benchmarks/README.md).",
        "one round of short runs (smoke test)",
        argv,
    )
    short, long = (0.1, 0.6) if settings is QUICK else (0.5, 10.5)
    rounds = settings.rounds
    rnea = rnea_microseconds(settings.blocks, settings.calls)
    print(
        f"\nComputed-torque tracking at dt = {DT:g} s, every step controlled and logged; CPU time, "
        f"marginal over {long - short:g} s simulated, median of {rounds} rounds; "
        f"pinocchio.rnea (planar) = {rnea:.2f} µs"
    )
    header = f"{'RTF':>7} {'RTF@0.59':>9} {'afsmc is':>9} {'max |e| late [rad]':>19}"
    print(f"   {'robot':<12} {'tool':<7} {header}")
    for name in ROBOTS:
        robot = load_robot(name)
        figures = measure(robot, rounds, short, long)
        ours = [cost for cost, _ in figures["afsmc"]]
        for tool, rows in figures.items():
            costs = [cost for cost, _ in rows]
            rtf = 1.0 / statistics.median(costs)
            ratio = "" if tool == "afsmc" else f"{median_ratio(costs, ours):.2f}x"
            normalized, error = rtf * rnea / 0.59, rows[-1][1]
            print(f"   {name:<12} {tool:<7} {rtf:>6.1f}x {normalized:>8.1f}x {ratio:>9} {error:>19.6g}")
    print("   (RTF@0.59: the real-time factor scaled to a machine where that rnea call takes 0.59 µs)")


if __name__ == "__main__":
    main()
