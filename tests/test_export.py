"""The exported C controller against the Python one: its step, its closed loop, its build files.

Each (robot, controller, loop) is exported and compiled once per session (a cache folder of
this module); a missing compiler skips the module, saying so.
"""

from __future__ import annotations

import functools
import json
import re
import subprocess
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pytest
from numpy.typing import ArrayLike

from afsmc import InvalidParameterError, RobotModel, get_scenario, load_robot, run_scenario
from afsmc.analysis.metrics import compute_metrics
from afsmc.cli import main
from afsmc.codegen import compiled_dynamics, find_compiler
from afsmc.control.kernels import ControlKernel
from afsmc.core.exceptions import CompilerError
from afsmc.core.files import write_json, write_text
from afsmc.core.types import Vector
from afsmc.design import paper
from afsmc.design.scenario import Scenario
from afsmc.design.sizing import Design
from afsmc.experiments.runner import CONTROLLERS, PreparedRun, checked_design, prepare_run
from afsmc.export import MANIFEST, ControllerLibrary, export_controller, library_controller
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.fitted_motion import AroundHome
from afsmc.model.trajectories import CallableTrajectory, QuinticTrajectory, Trajectory, sample
from afsmc.simulation.simulator import simulate

ROBOTS = ("planar_3dof", "ur5", "panda")
DT, CONTROL_DT = 1e-4, 1e-3
#: Random states of the step agreement.
STATES = 10_000
#: Relative agreement of a step with Controller.step (docs/deploy.md quotes it).
TOLERANCE = 1e-12
#: Relative agreement of a closed-loop run's metrics with Python's, over runs of RUN_DURATION [s].
RUN_TOLERANCE, RUN_DURATION = 1e-9, 1.0
#: How many times as far from Python a whole run through the library may go as Python goes from
#: itself when u_eq changes by one ulp.
LAST_BIT_FACTOR = 10.0
#: The loops of the estimator tests: the model observer with a delay, and the filtered difference.
LOOPS = {
    "ideal": None,
    "observer": DigitalLoop(noise_q=1e-5, quantization=2 * np.pi / 2**16, delay=1, velocity="observer"),
    "difference": DigitalLoop(noise_q=1e-5, quantization=2 * np.pi / 2**16, delay=1, velocity="difference"),
}


def _quintic_around_home(robot: RobotModel) -> Trajectory:
    """0.3 rad on every joint from home, 0.5 s to 2.5 s (the design fits it to the actuators)."""
    n = robot.nv
    return AroundHome(robot, QuinticTrajectory(np.zeros(n), np.full(n, 0.3), duration=2.0, t0=0.5))


def _quintic(robot: RobotModel) -> Trajectory:
    """The same move as absolute configurations, not around home: the kernel's unscaled quintic."""
    return QuinticTrajectory(robot.home, robot.home + 0.3, duration=2.0, t0=0.5)


def _given(robot: RobotModel) -> Trajectory:
    """A user's function of time: neither the kernel nor the C step computes it."""
    home = np.asarray(robot.home, dtype=float)
    return CallableTrajectory(
        lambda t: (home + 0.1 * np.sin(t), 0.1 * np.cos(t) + 0 * home, 0 * home), robot.nv
    )


_TRACKING = get_scenario("tracking")
#: The scenarios exported here, by the name the tests give.
SCENARIOS: dict[str, Scenario] = {
    "tracking": _TRACKING,
    "pick-place": get_scenario("pick-place"),
    "table-2": _TRACKING.with_changes(supervisor="paper"),
    "quintic-around-home": _TRACKING.with_changes(
        name="quintic-around-home", trajectory=_quintic_around_home
    ),
    "quintic": _TRACKING.with_changes(name="quintic", trajectory=_quintic),
    "given": _TRACKING.with_changes(name="given", trajectory=_given),
}


@pytest.fixture(scope="module", autouse=True)
def cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """This module's compiled libraries in a fresh cache folder (no compiler: the module is skipped)."""
    try:
        find_compiler()
    except CompilerError as exc:
        pytest.skip(f"no C compiler to test the exported code: {exc}")
    folder = tmp_path_factory.mktemp("export-cache")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("AFSMC_CACHE_DIR", str(folder))
        yield folder


class Export(NamedTuple):
    """A designed run, its design and the folder its controller was exported to."""

    run: PreparedRun
    plan: Design
    folder: Path


Exporter = Callable[..., Export]


@functools.cache
def _robot(name: str) -> RobotModel:
    return load_robot(name)


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory, cache: Path) -> Exporter:
    """``exported(robot, controller, loop="ideal", scenario="tracking", duration=1.0)``: a run, its folder."""
    root = tmp_path_factory.mktemp("exports")
    made: dict[tuple[str, ...], Export] = {}

    def export(
        robot: str, controller: str, loop: str = "ideal", scenario: str = "tracking", duration: float = 1.0
    ) -> Export:
        key = (robot, controller, loop, scenario, f"{duration:g}s")
        if key not in made:
            plans: list[Design] = []

            def designer(*arguments: Any) -> Design:
                plans.append(checked_design(*arguments))
                return plans[-1]

            run = prepare_run(
                SCENARIOS[scenario],
                controller,
                _robot(robot),
                DT,
                CONTROL_DT,
                duration,
                digital_loop=LOOPS[loop],
                designer=designer,
            )
            library = export_controller(
                run.controller, plans[0], run.digital_loop, np.asarray(run.q0, dtype=float)
            )
            folder = root / "-".join(key)
            for name, text in library.files.items():
                write_text(folder / name, text)
            write_json(folder / MANIFEST, library.manifest)
            made[key] = Export(run, plans[0], folder)
        return made[key]

    return export


def worst_difference(expected: ArrayLike, found: ArrayLike) -> float:
    """Largest relative difference of step outputs [.., output, joint], each output against its own scale."""
    expected, found = np.asarray(expected), np.asarray(found)
    if expected.ndim == 2:  # one step's outputs
        expected, found = expected[None], found[None]
    scale = np.max(np.abs(expected), axis=(0, 2))
    difference = np.max(np.abs(expected - found), axis=(0, 2))
    return float(np.max(difference / np.where(scale > 0, scale, 1.0)))


#: Spread of the random states about the motion [rad] (ten times it in rad/s), in blocks of
#: 500 steps: the reaching law and the supervisor see their inputs saturated, inside their
#: universes, and the chattering c decaying through its whole range after each noisy block.
SPREADS = (5e-2, 1e-3, 1e-4, 1e-5, 1e-6)


def step_difference(case: Export, seed: int, chattering: list[Vector] | None = None) -> tuple[float, bool]:
    """afsmc_control against Controller.step and the numba kernel over STATES random states about
    the scenario's motion, at random, sometimes repeated, times: the worst relative difference to
    Controller.step, and whether s, gain and u_r are the kernel's bit for bit (τ differs from the
    kernel's by its RNEA only). ``chattering`` collects the Python supervisor's c/C at each step."""
    python, library = case.run.controller, ControllerLibrary(case.folder)
    python.reset()
    kernel = ControlKernel([python])
    rng = np.random.default_rng(seed)
    steps = rng.uniform(0.0, 2.0 * CONTROL_DT, STATES)
    steps[::97] = 0.0  # a repeated time now and then
    times = np.cumsum(steps)
    q_d, dq_d, _ = sample(python.trajectory, times)
    spread = np.resize(np.repeat(SPREADS, 500), STATES)[:, None]
    q = q_d + spread * rng.normal(0.0, 1.0, q_d.shape)
    dq = dq_d + 10.0 * spread * rng.normal(0.0, 1.0, q_d.shape)
    expected, compiled, found = [], [], []
    for k, t in enumerate(times.tolist()):
        expected.append(python.step(t, q[k], dq[k]))
        compiled.append(kernel.step(t, q[k], dq[k]))
        found.append(library.control(t, q[k], dq[k]))
        if chattering is not None:
            supervisor = python.supervisor  # type: ignore[attr-defined]
            chattering.append(supervisor.chattering / supervisor.chattering_scale)
    found_ = np.array(found)
    return worst_difference(np.array(expected), found_), np.array_equal(
        np.array(compiled)[:, 1:], found_[:, 1:]
    )


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("robot", ROBOTS)
def test_step_agrees_with_the_python_step(exported: Exporter, robot: str, controller: str) -> None:
    """afsmc_control is Controller.step within 1e-12 on 10 000 states, the kernel's s, gain, u_r exactly."""
    case = exported(robot, controller)
    chattering: list[Vector] | None = [] if controller == "afsmc" else None
    difference, exact = step_difference(case, 3, chattering)
    assert difference <= TOLERANCE and exact
    if chattering is not None:  # the default supervisor's: c/C went through (0, 1) on every joint
        assert "#define CHATTERING 1" in (case.folder / "afsmc_design.h").read_text()
        inside = (np.array(chattering) > 0.05) & (np.array(chattering) < 0.95)
        assert np.all(inside.mean(axis=0) > 0.05)


@pytest.mark.parametrize(
    ("robot", "controller", "scenario"),
    [
        *((robot, "afsmc", "table-2") for robot in ROBOTS),
        *((robot, controller, "quintic-around-home") for robot in ROBOTS for controller in ("afsmc", "ctc")),
        ("ur5", "smc-sta", "quintic"),
        ("panda", "afsmc", "quintic"),
    ],
)
def test_step_agrees_on_table_2_and_the_quintic(
    exported: Exporter, robot: str, controller: str, scenario: str
) -> None:
    """Table 2's supervisor, the quintic (around home or not): 1e-12, the kernel's s, gain, u_r exactly."""
    case = exported(robot, controller, scenario=scenario)
    design = (case.folder / "afsmc_design.h").read_text()
    assert f"#define CHATTERING {int(scenario != 'table-2' and controller == 'afsmc')}" in design
    assert f"#define HOMED {int(scenario != 'quintic')}" in design
    difference, exact = step_difference(case, 7)
    assert difference <= TOLERANCE and exact


def test_quintic_reference_is_the_python_one(exported: Exporter) -> None:
    """afsmc_reference gives the quintic's (q_d, q̇_d, q̈_d) before, during and after the move within 1e-12."""
    case = exported("panda", "afsmc", scenario="quintic-around-home")
    library = ControllerLibrary(case.folder)
    trajectory = case.run.controller.trajectory
    times = np.linspace(0.0, 3.0, 301)
    worst = max(worst_difference(np.array(trajectory(t)), np.array(library.reference(t))) for t in times)
    assert worst <= TOLERANCE
    assert np.ptp(np.array([library.reference(t)[0] for t in times]), axis=0).min() > 0.01  # it moves


def test_a_given_trajectory_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A user's trajectory function is refused, naming the field and its type; CLI: one line, exit 2."""
    run = prepare_run(SCENARIOS["given"], "afsmc", _robot("planar_3dof"), DT, CONTROL_DT, 0.1)
    plan = checked_design(run.controller.robot, SCENARIOS["given"], CONTROL_DT, None)
    with pytest.raises(InvalidParameterError, match="afsmc_step_reference") as refused:
        export_controller(run.controller, plan, None, np.asarray(run.q0, dtype=float))
    assert (refused.value.field, refused.value.value) == ("trajectory", "CallableTrajectory")
    out = tmp_path / "given"
    with pytest.MonkeyPatch.context() as patch:
        patch.setitem(paper.SCENARIOS, "given", SCENARIOS["given"])
        assert main(["export", "--scenario", "given", "--control-dt", "1e-3", "--out", str(out)]) == 2
    errors = capsys.readouterr().err.strip().splitlines()
    assert len(errors) == 1 and errors[0].startswith("afsmc: error: trajectory must be a motion the C step")
    assert not out.exists()


@pytest.mark.parametrize("robot", ROBOTS)
def test_pick_and_place_motion_agrees(exported: Exporter, robot: str) -> None:
    """The tanh motion of pick-and-place is the Python reference's, and so is the step on it."""
    case = exported(robot, "afsmc", scenario="pick-place")
    python, library = case.run.controller, ControllerLibrary(case.folder)
    python.reset()
    rng = np.random.default_rng(5)
    worst = 0.0
    for k in range(1000):
        t = 12.0 * k / 1000
        expected = python.trajectory(t)
        worst = max(worst, worst_difference(expected, library.reference(t)))
        q, dq = expected[0] + rng.normal(0.0, 0.05, expected[0].size), expected[1]
        worst = max(worst, worst_difference(python.step(t, q, dq), library.control(t, q, dq)))
    assert worst <= TOLERANCE


def test_caller_reference_variants_match_the_scenario_steps(exported: Exporter) -> None:
    """The caller-reference variants given the scenario's reference are the scenario steps (law and loop)."""
    case = exported("ur5", "afsmc", "observer")
    scenario, caller = ControllerLibrary(case.folder), ControllerLibrary(case.folder)
    scenario.reset()
    caller.reset()
    rng = np.random.default_rng(11)
    worst = 0.0
    for k in range(500):
        t = k * CONTROL_DT
        q_d, dq_d, _ = case.run.controller.trajectory(t)
        q = q_d + rng.normal(0.0, 0.01, q_d.size)
        lead = caller.lead()
        found = caller.step_reference(t, q, dq_d, *scenario.reference(t + lead))
        worst = max(worst, worst_difference(scenario.step(t, q, dq_d), found))
        found = caller.control_reference(t, q, dq_d, *scenario.reference(t))
        worst = max(worst, worst_difference(scenario.control(t, q, dq_d), found))
    assert worst <= TOLERANCE
    assert caller.lead() == CONTROL_DT  # the observer predicts the one-sample delay away


def _metrics_difference(expected: Mapping[str, Any], found: Mapping[str, Any]) -> float:
    worst = 0.0
    for key, value in expected.items():
        a, b = np.asarray(value, dtype=float), np.asarray(found[key], dtype=float)
        scale = np.abs(a)
        worst = max(worst, float(np.max(np.abs(a - b) / np.where(scale > 0, scale, 1.0), initial=0.0)))
    return worst


@pytest.mark.parametrize(
    ("robot", "controller", "scenario"),
    [
        *((robot, controller, "tracking") for robot in ROBOTS for controller in CONTROLLERS),
        ("ur5", "afsmc", "table-2"),
        ("panda", "afsmc", "quintic-around-home"),
        ("ur5", "smc-sta", "quintic"),
    ],
)
def test_closed_loop_through_the_library_reproduces_the_python_run(
    exported: Exporter, robot: str, controller: str, scenario: str
) -> None:
    """run_scenario(controller_library=...) reproduces the Python run's metrics within 1e-9 relative."""
    case = exported(robot, controller, scenario=scenario)
    arguments: dict[str, Any] = {
        "robot": _robot(robot),
        "dt": DT,
        "control_dt": CONTROL_DT,
        "duration": RUN_DURATION,
    }
    python = run_scenario(SCENARIOS[scenario], controller, **arguments)
    library = run_scenario(SCENARIOS[scenario], controller, **arguments, controller_library=case.folder)
    assert library.status == python.status
    assert library.info["controller_library"] == str(case.folder)
    expected, found = compute_metrics(python).to_dict(), compute_metrics(library).to_dict()
    assert _metrics_difference(expected, found) <= RUN_TOLERANCE


def test_a_whole_run_departs_no_further_than_a_last_bit_change_in_python(exported: Exporter) -> None:
    """Over the whole 4 s of planar smc at 1 kHz (a relay that loses tracking), the library's metrics are
    no further from Python's than Python's own are when u_eq changes by one ulp, which is beyond 1e-9."""
    case = exported("planar_3dof", "smc", duration=4.0)
    run = case.run
    settings: dict[str, Any] = {"dt": DT, "control_dt": CONTROL_DT, "on_divergence": "return"}

    def simulated(controller: Any) -> Any:
        return simulate(controller, run.plant, run.q0, 4.0, engine="reference", **settings)

    nominal = run.controller.robot
    exact = nominal.inverse_dynamics
    python = simulated(run.controller)
    nominal.inverse_dynamics = lambda q, v, a: np.nextafter(exact(q, v, a), np.inf)  # type: ignore[method-assign]
    try:
        bumped = simulated(run.controller)
    finally:
        nominal.inverse_dynamics = exact  # type: ignore[method-assign]
    library, _ = library_controller(
        case.folder, run.controller, run.q0, None, CONTROL_DT, run.plant.torque_limit
    )
    expected, by_a_bit, by_c = (compute_metrics(r).to_dict() for r in (python, bumped, simulated(library)))
    last_bit = _metrics_difference(expected, by_a_bit)
    assert last_bit > RUN_TOLERANCE, (
        "this run no longer amplifies a last bit past the tolerance: test it there"
    )
    assert _metrics_difference(expected, by_c) <= LAST_BIT_FACTOR * last_bit


@pytest.mark.parametrize(
    ("robot", "controller", "loop"), [("panda", "smc-dob", "observer"), ("ur5", "afsmc", "difference")]
)
def test_estimators_and_delay_are_the_simulator_sensor(
    exported: Exporter, robot: str, controller: str, loop: str
) -> None:
    """With the generated dynamics on both sides, the library's closed loop (its velocity estimate,
    its delay prediction, its saturation) is the Python run's, bit for bit, under noise and quantization."""
    case = exported(robot, controller, loop)
    run = case.run
    nominal = run.controller.robot
    dynamics = compiled_dynamics(nominal)
    saved = nominal.forward_dynamics, nominal.inverse_dynamics
    nominal.forward_dynamics, nominal.inverse_dynamics = dynamics.aba, dynamics.rnea  # type: ignore[method-assign]
    try:
        settings: dict[str, Any] = {"dt": DT, "control_dt": CONTROL_DT, "on_divergence": "return"}
        python = simulate(
            run.controller,
            run.plant,
            run.q0,
            0.5,
            digital_loop=run.digital_loop,
            engine="reference",
            **settings,
        )
        controller_, loop_ = library_controller(
            case.folder, run.controller, run.q0, run.digital_loop, CONTROL_DT, run.plant.torque_limit
        )
        library = simulate(controller_, run.plant, run.q0, 0.5, digital_loop=loop_, **settings)
    finally:
        nominal.forward_dynamics, nominal.inverse_dynamics = saved  # type: ignore[method-assign]
    assert python.status == "ok"
    np.testing.assert_array_equal(library.q, python.q)
    np.testing.assert_array_equal(library.tau, python.tau)


def test_library_of_another_design_is_refused(exported: Exporter) -> None:
    """A library exported for other gains is not run as this run's controller."""
    case = exported("planar_3dof", "smc")
    with pytest.raises(InvalidParameterError, match=r"afsmc_design\.h differs"):
        run_scenario(
            "tracking", "smc", dt=DT, control_dt=2 * CONTROL_DT, duration=0.1, controller_library=case.folder
        )
    with pytest.raises(InvalidParameterError, match="exported for this run, not smc on planar_3dof"):
        run_scenario(
            "tracking", "fsmc", dt=DT, control_dt=CONTROL_DT, duration=0.1, controller_library=case.folder
        )


def test_step_is_real_time_safe(exported: Exporter) -> None:
    """The library's C calls no allocator, no I/O, no lock, and keeps no state outside the caller's struct."""
    case = exported("ur5", "afsmc")
    for name in ("afsmc.c", "afsmc_dynamics.c"):
        text = (case.folder / name).read_text()
        code = re.sub(r"/\*.*?\*/", "", text, flags=re.DOTALL)
        for forbidden in (
            "malloc",
            "calloc",
            "realloc",
            "free(",
            "printf",
            "fopen",
            "pthread",
            "mutex",
            "<stdio.h>",
        ):
            assert forbidden not in code, f"{name} uses {forbidden}"
        mutable = re.findall(r"^static (?!const )[^(]*?[=;\[]", code, flags=re.MULTILINE)
        assert not mutable, f"{name} keeps state of its own: {mutable}"


def test_header_carries_design_certificate_and_version(exported: Exporter) -> None:
    """afsmc.h names the afsmc version, the state layout, the design's gains and its certificate's verdict."""
    case = exported("panda", "afsmc")
    header = (case.folder / "afsmc.h").read_text()
    assert '#define AFSMC_VERSION "' in header and "#define AFSMC_STATE_VERSION 3u" in header
    tags = [
        re.findall(r"#define AFSMC_LIBRARY (\d+)u", (exported("panda", c).folder / "afsmc.h").read_text())
        for c in ("afsmc", "fsmc")
    ]
    assert len(tags[0]) == len(tags[1]) == 1 and tags[0] != tags[1]  # each design its own tag
    manifest = json.loads((case.folder / MANIFEST).read_text())
    assert manifest["nv"] == 7 and "K_p 40" in header
    # At 1 kHz panda's bounds over the default set exceed the 0.01 rad tolerance: the header says so.
    assert manifest["certificate"]["ok"] is False
    assert (
        "certificate: ok" not in header
        and "condition(s) fail" in header
        and "#define AFSMC_CERTIFIED 0" in header
    )


def test_make_and_cmake_build_static_and_shared_libraries_and_the_loop(
    exported: Exporter, tmp_path: Path
) -> None:
    """The generated Makefile and CMakeLists.txt build both libraries and the loop with -Werror."""
    case = exported("planar_3dof", "afsmc")
    folder = tmp_path / "lib"
    subprocess.run(["cp", "-r", str(case.folder), str(folder)], check=True)
    subprocess.run(["make", "-s", "-C", str(folder)], check=True, capture_output=True)
    for name in ("libafsmc.a", "libafsmc.so", "afsmc_loop"):
        assert (folder / name).is_file()
    bench = subprocess.run(
        [str(folder / "afsmc_loop"), "--bench", "1000"], check=True, capture_output=True, text=True
    )
    assert json.loads(bench.stdout)["bench_steps"] == 1000
    cmake = subprocess.run(["which", "cmake"], capture_output=True, text=True).stdout.strip()
    if cmake:
        build = tmp_path / "build"
        subprocess.run([cmake, "-S", str(folder), "-B", str(build)], check=True, capture_output=True)
        subprocess.run([cmake, "--build", str(build)], check=True, capture_output=True)
        assert {p.name for p in build.iterdir()} >= {"libafsmc.a", "libafsmc.so", "afsmc_loop"}


#: Bad options of the loop and the words of its one line about each.
LOOP_REFUSALS = [
    (["--bogus", "3"], "unknown option --bogus"),
    (["--port"], "--port needs a value"),
    (["--port", "5oo5"], "--port must be a port in 1-65535; got 5oo5"),
    (["--port", "70000"], "--port must be a port in 1-65535; got 70000"),
    (["--duration", "-1"], "--duration must be a positive number of seconds; got -1"),
    (["--wait", "1"], "--wait must be a share of the period in [0, 1); got 1"),
    (["--priority", "0.5"], "--priority must be a whole number in 0-99"),
    (["--host", "localhost"], "--host must be an IPv4 address"),
]


def test_the_loop_refuses_a_bad_option_naming_it(exported: Exporter, tmp_path: Path) -> None:
    """afsmc_loop exits 2 with one line naming the flag and the value (``--port 5oo5`` was port 5)."""
    case = exported("planar_3dof", "afsmc")
    folder = tmp_path / "lib"
    subprocess.run(["cp", "-r", str(case.folder), str(folder)], check=True)
    subprocess.run(["make", "-s", "-C", str(folder), "afsmc_loop"], check=True, capture_output=True)
    for argv, words in LOOP_REFUSALS:
        done = subprocess.run([str(folder / "afsmc_loop"), *argv], capture_output=True, text=True, timeout=10)
        assert done.returncode == 2 and done.stdout == "", (argv, done)
        assert done.stderr.splitlines() == [done.stderr.strip()] and words in done.stderr, done.stderr


#: A program of the header's users, valid C99 and C++: a NaN position, a NULL velocity that the
#: design reads and another library's state are refused, and leave the state and output as they
#: were; the law's NULL reference is refused, a step's NULL q_d takes the scenario's.
GUARDS = r"""
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "afsmc.h"

int main(void)
{
    static afsmc_state state, copy, other;
    afsmc_output out, before;
    double q[AFSMC_NV], dq[AFSMC_NV], ddq[AFSMC_NV];
    int refused, unread, foreign, kept, unset, scenario;
    afsmc_init(&state);
    afsmc_init(&other);
    other.library ^= 1u;
    afsmc_reference(0.0, q, dq, ddq);
    afsmc_reset(&state, q, dq);
    afsmc_step(&state, 0.0, q, dq, &out);
    memcpy(&copy, &state, sizeof state);
    memcpy(&before, &out, sizeof out);
    q[0] = NAN;
    refused = afsmc_step(&state, 1e-3, q, dq, &out);
    q[0] = 0.0;
    unread = afsmc_step(&state, 1e-3, q, NULL, &out);
    foreign = afsmc_step(&other, 1e-3, q, dq, &out);
    kept = memcmp(&state, &copy, sizeof state) == 0 && memcmp(&out, &before, sizeof out) == 0;
    unset = afsmc_control_reference(&state, 1e-3, q, dq, NULL, NULL, NULL, &out);
    scenario = afsmc_step_reference(&state, 1e-3, q, dq, NULL, dq, ddq, &out);
    printf("%d %d %d %d %d %d\n", refused, unread, foreign, kept, unset, scenario);
    return 0;
}
"""


def test_c_and_cxx_programs_include_the_header_and_bad_inputs_change_nothing(
    exported: Exporter, tmp_path: Path
) -> None:
    """The same program builds as C99 and as C++ (the headers' C linkage, no restrict in their
    prototypes) and sees AFSMC_ERROR_INPUT for a NaN q or a NULL dq the design reads and
    AFSMC_ERROR_STATE for another library's state, with its state and output unchanged, and a
    NULL reference where the law reads it; the Python binding raises on the NaN."""
    case = exported("planar_3dof", "afsmc")
    folder = tmp_path / "lib"
    subprocess.run(["cp", "-r", str(case.folder), str(folder)], check=True)
    subprocess.run(["make", "-s", "-C", str(folder), "libafsmc.a"], check=True, capture_output=True)
    (tmp_path / "guards.c").write_text(GUARDS)
    compilers = [("cc", "-std=c99")] + ([("c++", "-std=c++11")] if _found("c++") else [])
    for compiler, standard in compilers:
        program = tmp_path / f"guards_{compiler.replace('+', 'x')}"
        language = ["-x", "c++"] if compiler == "c++" else []
        source, archive = str(tmp_path / "guards.c"), str(folder / "libafsmc.a")
        flags = [standard, "-Wall", "-Wextra", "-Werror", *language, f"-I{folder}"]
        built = subprocess.run(
            [compiler, *flags, source, "-x", "none", archive, "-lm", "-o", str(program)],
            capture_output=True,
            text=True,
        )
        assert built.returncode == 0, built.stderr
        printed = subprocess.run([str(program)], check=True, capture_output=True, text=True).stdout
        assert printed.split() == ["-2", "-2", "-1", "1", "-2", "0"], (compiler, printed)
    library = ControllerLibrary(case.folder)
    q_d, dq_d, _ = sample(case.run.controller.trajectory, [0.0])
    with pytest.raises(InvalidParameterError, match="afsmc_step refused them"):
        library.step(0.0, np.where(np.arange(q_d.shape[1]) == 0, np.nan, q_d[0]), dq_d[0])


def _found(program: str) -> bool:
    return bool(subprocess.run(["which", program], capture_output=True, text=True).stdout.strip())


def test_prefix_renames_symbols_and_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--prefix left_arm gives left_arm.h and left_arm_step, and no afsmc_ symbol."""
    out = tmp_path / "left"
    assert (
        main(
            [
                "export",
                "--robot",
                "planar_3dof",
                "--control-dt",
                "1e-3",
                "--prefix",
                "left_arm",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert "compiles warning-free" in capsys.readouterr().out
    assert {"left_arm.h", "left_arm.c", "left_arm_design.h", "left_arm_dynamics.c"} <= {
        p.name for p in out.iterdir()
    }
    library = ControllerLibrary(out)
    symbols = subprocess.run(
        ["nm", "-D", "--defined-only", str(library.path)], capture_output=True, text=True
    ).stdout
    assert "left_arm_step" in symbols and "afsmc" not in symbols
    if _found("cmake"):  # its libraries are named by the prefix too
        build = tmp_path / "build"
        subprocess.run(["cmake", "-S", str(out), "-B", str(build)], check=True, capture_output=True)
        subprocess.run(["cmake", "--build", str(build)], check=True, capture_output=True)
        assert {p.name for p in build.iterdir()} >= {"libleft_arm.a", "libleft_arm.so", "left_arm_loop"}


def test_export_refuses_plant_options_and_controllers_without_kernel(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A plant-only option, or a robot the kernels cannot run, is one line and exit 2, nothing written."""
    out = tmp_path / "none"
    assert main(["export", "--payload", "1", "--out", str(out)]) == 2
    assert "--payload must be left out of export" in capsys.readouterr().err
    assert main(["export", "--robot", "double_pendulum_continuous", "--out", str(out)]) == 2
    errors = [line for line in capsys.readouterr().err.splitlines() if line.startswith("afsmc: error:")]
    assert len(errors) == 1 and "continuous joints" in errors[0]  # after the robot's loading warnings
    assert not out.exists()


def test_a_compiler_that_refuses_says_so_and_where_the_sources_are_and_a_cxx_compiler_is_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A compiler that fails (``false``: no output) is exit 2 saying so and where the sources are
    written (for the target's own toolchain); a C++ compiler as CC is named as such: the sources
    are written, not compiled here."""
    out = tmp_path / "export"
    monkeypatch.setenv("CC", "false")
    assert main(["export", "--out", str(out)]) == 2
    said = capsys.readouterr().err
    assert "it printed nothing; exit status 1" in said and f"the sources are written in {out}" in said
    assert (out / "afsmc.c").is_file()
    monkeypatch.setenv("CC", "g++")
    assert main(["export", "--out", str(out)]) == 0
    said = capsys.readouterr().out
    assert "not compiled here (CC='g++' is a C++ compiler; the generated code is C99" in said
    assert (out / "afsmc.c").is_file() and (out / MANIFEST).is_file()


def test_run_with_controller_library_writes_the_libraries_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """run --controller-library DIR simulates the library and writes its result beside the Python run's."""
    out = tmp_path / "lib"
    flags = ["--robot", "planar_3dof", "--controller", "smc-bl", "--control-dt", "1e-3", "--duration", "0.5"]
    assert main(["export", *flags, "--out", str(out)]) == 0
    runs = tmp_path / "runs"
    assert main(["run", *flags, "--out", str(runs), "--quiet"]) == 0
    assert main(["run", *flags, "--controller-library", str(out), "--out", str(runs), "--quiet"]) == 0
    python = json.loads((runs / "planar_3dof_tracking_smc-bl.json").read_text())
    library = json.loads((runs / "planar_3dof_tracking_smc-bl_library.json").read_text())
    assert library["controller_library"] == str(out)
    assert library["iae"] == pytest.approx(python["iae"], rel=1e-9)
    capsys.readouterr()
    assert main(["run", "--controller-library", str(tmp_path), "--out", str(runs)]) == 2
    assert f"no {MANIFEST}" in capsys.readouterr().err
    longer = [*flags[:-1], "0.6"]  # another run length: another design (its supervisor's scales)
    assert main(["run", *longer, "--controller-library", str(out), "--out", str(runs), "--quiet"]) == 2
    said = capsys.readouterr().err
    assert "afsmc_design.h differs first at " in said
    exported = "--control-dt 0.001 --controller smc-bl --duration 0.5 --robot planar_3dof"
    assert (
        f"it was exported with {exported} and every other option at its default: run with just those" in said
    )
    shorter = [
        "--robot",
        "planar_3dof",
        "--controller",
        "smc-bl",
        "--control-dt",
        "1e-3",
        "--duration",
        "0.4",
    ]
    default = tmp_path / "default"
    assert main(["export", *shorter[:-2], "--out", str(default)]) == 0  # the scenario's own 4 s
    capsys.readouterr()
    assert main(["run", *shorter, "--controller-library", str(default), "--out", str(runs), "--quiet"]) == 2
    assert "every other option at its default, --duration included: run with" in capsys.readouterr().err
