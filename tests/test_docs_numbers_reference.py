"""The numbers of the reference pages (README.md, simulation.md, deploy.md, results.md,
verification.md, viewer.md) written by hand are the code's: each test reads the claim and takes
the number from the code again."""

from __future__ import annotations

import inspect
import math
import re

import pytest
from docs_pages import ROOT, cardinal, command, option_default, page, unquoted

from afsmc.experiments.campaign.toml_files import read_toml


def test_readme_numbers_are_the_projects() -> None:
    """README's least Python is pyproject's, a long run shows its progress after the quiet start, the
    MuJoCo example's board rate and delay are its options', a missing effort limit is assumed at
    twice the motion's torque (README and byo_robot.md), and notebooks/ holds the tutorials it counts."""
    from afsmc.cli.progress import QUIET_START, RunProgress
    from afsmc.design.targets import DesignTargets

    least = read_toml(ROOT / "pyproject.toml")["project"]["requires-python"]
    text = page("README.md")
    assert f"Requirements: Python ≥ {least.removeprefix('>=')} and" in text
    assert inspect.signature(RunProgress.running).parameters["start"].default == QUIET_START
    assert f"**A long `run`**: after {QUIET_START:g} s its progress shows on standard error" in text
    board = re.search(
        r"--control-dt (\S+) [^#]*--delay # MuJoCo plant, (\S+) kHz board, (\S+) ms delay", text
    )
    (delay,) = [a for a in command("run")._actions if "--delay" in a.option_strings]
    assert board and float(board.group(2)) == 1e-3 / float(board.group(1))
    assert float(board.group(3)) == 1e3 * delay.const * float(board.group(1))
    assert 1.0 / DesignTargets().motion_torque_fraction == 2.0
    assert "the design assumed one (twice the motion's torque)" in text
    assert (
        f"[notebooks/](notebooks): {cardinal(len(list((ROOT / 'notebooks').glob('*.ipynb'))))} tutorials"
        in text
    )
    assert not unquoted(
        "byo_robot.md",
        "the design assumes one of twice the motion's torque",
        "the design assumes twice the motion's torque",
    )


def test_simulation_md_gravity_and_plant_check_are_the_codes() -> None:
    """simulation.md's gravity of the bundled arm and of the others, validate-plant's states and
    acceptance thresholds, and the free motion's duration are the models', the command's and
    plant_agreement's."""
    from afsmc.cli.validation import DYNAMICS_TOLERANCE, TRAJECTORY_TOLERANCE
    from afsmc.experiments.plant_agreement import FREE_MOTION_DURATION
    from afsmc.model.registry import load_robot
    from afsmc.model.robot import RobotModel

    planar, ur5 = RobotModel.planar_arm().gravity, load_robot("ur5").gravity
    text = page("simulation.md")
    assert (
        "$({:g}, {:g}, {:g})$ for the bundled planar arm, $({:g}, {:g}, {:g})$ otherwise".format(
            *planar, *ur5
        )
        in text
    )
    assert f"over {option_default('validate-plant', '--states')} seeded random states" in text
    small, rms = (f"$10^{{{round(math.log10(x))}}}$" for x in (DYNAMICS_TOLERANCE, TRAJECTORY_TOLERANCE))
    assert f"It exits with 0 when the differences are below {small} and the RMS below {rms} rad," in text
    assert f"and free motion over {FREE_MOTION_DURATION:g} s within" in text


def test_deploy_md_protocol_and_constants_are_the_codes() -> None:
    """deploy.md's datagram magics (the four ASCII letters in host byte order), the kinds, the
    return codes, the default priority and the snapping of placement literals are the code's."""
    from afsmc.codegen.expressions import SNAP
    from afsmc.export.robot_server import COMMAND_MAGIC, START, STATE_MAGIC, STOP, TORQUE

    text = page("deploy.md")
    for letters, magic in (("AFSC", COMMAND_MAGIC), ("AFSS", STATE_MAGIC)):
        assert int.from_bytes(letters.encode(), "little") == magic
        assert f"`uint32 '{letters}'` ({magic:#x})" in text
    assert f"`uint32 kind` ({START} start, {TORQUE} torque, {STOP} stop)" in text
    header = (ROOT / "afsmc" / "export" / "c" / "afsmc.h").read_text(encoding="utf-8")
    codes = dict(re.findall(r"#define (AFSMC_OK|AFSMC_ERROR_\w+) \(?(-?\d+)\)?", header))
    assert f"`AFSMC_OK` ({codes['AFSMC_OK']})" in text
    for name in ("AFSMC_ERROR_STATE", "AFSMC_ERROR_INPUT"):
        assert f"`{name}` ({codes[name].replace('-', '−')})" in text
    assert f"(`--priority`, default {option_default('serve-robot', '--priority')})" in text
    left = f"{math.cos(math.pi / 2):.0e}"
    assert f"within {SNAP:.0e} of 0 or ±1 is taken exactly (URDF angles such as π/2 leave {left}" in text


def test_deploy_md_a_controller_at_half_its_rate() -> None:
    """deploy.md's "exported for 1 kHz is wrong at 500 Hz": at half the design's rate one period moves s
    twice as far, and ur5's tracking design then reaches the stability limit on the lightest plant of its
    set (the loop gain over the design's postures at AFSMC's largest gain, as the certificate takes it)."""
    import numpy as np

    from afsmc import design, get_scenario, load_robot
    from afsmc.design.loop_stability import stability_limit
    from afsmc.design.normalization import inverse_inertias, spectral_loop_gain
    from afsmc.model.trajectories import sample

    scenario = get_scenario("tracking")
    plan = design(load_robot("ur5"), scenario, control_dt=1e-3)
    postures = [*sample(plan.trajectory, np.linspace(0.0, scenario.duration, 201))[0], plan.start]
    inverses = inverse_inertias(plan.robot, postures)
    designed, slow = (
        spectral_loop_gain(inverses, plan.gains.kd, plan.kf_high, plan.surface_scale, period)
        for period in (plan.control_dt, 2 * plan.control_dt)
    )
    lightest = slow / plan.uncertainty_set.lightest_inertia
    assert designed == pytest.approx(plan.loop_gain_limit) and slow == pytest.approx(2 * designed)
    assert lightest == pytest.approx(stability_limit(0))
    claim = (
        f"a controller exported for {1e-3 / plan.control_dt:g} kHz is wrong at {0.5 / plan.control_dt:g} Hz, "
        "where each period moves $s$ twice as far "
        f"(ur5's tracking design: its loop gain {designed:.2g} becomes {slow:.2g}, and {lightest:.2g}, the "
        "limit of stability, on the lightest plant of its set)"
    )
    assert claim in page("deploy.md")


def test_results_md_setup_is_the_paper_scenarios() -> None:
    """results.md's physics step and control period, the integrator and the paper's friction are
    the defaults a paper scenario runs with."""
    from afsmc import run_scenario
    from afsmc.model.uncertainty import PAPER_FRICTION

    parameters = inspect.signature(run_scenario).parameters
    step, control = parameters["dt"].default, parameters["control_dt"].default
    assert control is None  # every physics step
    text = page("results.md")
    assert f"physics step and control period {step * 1e3:g} ms, semi-implicit Euler" in text
    friction = f"{PAPER_FRICTION:g}\\dot q + {PAPER_FRICTION:g}\\,\\mathrm{{sign}}(\\dot q)$ N·m"
    assert f"friction ${friction}" in text


def test_verification_md_tolerance_and_floor_are_the_codes() -> None:
    """verification.md's tolerance, settling time (the bounds' SETTLE_FRACTION) and the floor below
    which tightness is not judged are the design's and the report's."""
    from afsmc.design.layer_model import SETTLE_FRACTION
    from afsmc.design.targets import DesignTargets
    from afsmc.verification.report import TIGHTNESS_FLOOR

    text = page("verification.md")
    assert pytest.approx(0.5) == SETTLE_FRACTION
    tolerance = DesignTargets().tolerance
    assert f"after the settling time (half the run) stays within `--tolerance` ({tolerance:g} rad)" in text
    assert f"(shown where the worst error is above {TIGHTNESS_FLOOR:.0e} rad)".replace("e-0", "e-") in text


def test_viewer_md_address_is_the_servers() -> None:
    """viewer.md's address the server listens on is the loopback server's."""
    from afsmc.visualization.loopback_server import LOOPBACK

    text = page("viewer.md")
    assert f"The server listens on {LOOPBACK} only" in text
    assert f"binds its web port to {LOOPBACK}" in text


def test_results_md_and_simulation_md_loop_settings() -> None:
    """results.md's realistic loops (rate, delay) are the report's, and simulation.md's --delay
    alone means one period, as the parser's constant says."""
    from afsmc.experiments.realistic import CONTROL_DT
    from afsmc.model.digital_loop import TYPICAL

    words = {1: "one", 2: "two"}
    loop = f"{1e-3 / CONTROL_DT:g} kHz, noisy encoder, {words[TYPICAL.delay]}-sample delay"
    heading = f"## Realistic control loops ({loop})"
    raw = (ROOT / "docs" / "results.md").read_text(encoding="utf-8")
    assert heading in raw.splitlines()
    (delay,) = [a for a in command("run")._actions if "--delay" in a.option_strings]
    assert f"| `--delay [N]` (alone: {delay.const}) |" in page("simulation.md")


def test_viewer_md_floor_cells_are_the_framings() -> None:
    """viewer.md's floor cells, "1, 2 or 5 × 10ⁿ m, about an eighth of the grid", are framing's."""
    from afsmc.visualization.framing import CELL_MULTIPLES, FLOOR_CELLS, _nice

    *some, last = (f"{m:g}" for m in CELL_MULTIPLES)
    fractions = {8.0: "an eighth", 10.0: "a tenth"}
    claim = f"Cells are {', '.join(some)} or {last} × 10ⁿ m, about {fractions[FLOOR_CELLS]} of the grid"
    assert claim in page("viewer.md")
    assert {_nice(x) for x in (0.011, 0.19, 0.4, 3.3)} == {0.01, 0.2, 0.5, 5.0}


def test_viewer_md_readout_is_the_playbacks() -> None:
    """viewer.md's readout example is what time_labels writes for that time in a playback at speed 1
    (one frame every 1/FPS s: two decimals)."""
    import numpy as np

    from afsmc.visualization.playback import FPS
    from afsmc.visualization.readout import time_labels

    (label,) = time_labels(np.array([1.23]), 1.0 / FPS)
    assert f"the simulated time at the top of the view (`{label}`)" in page("viewer.md")


def test_deploy_md_loopback_run_is_the_recorded_ones() -> None:
    """deploy.md's "10 s loopback run", its "10 s runs" and the "0.1 %" target of missed deadlines
    are those of the export benchmark's recorded loop (its heading and its deadline line)."""
    recorded = (ROOT / "docs" / "data" / "recorded" / "bench-export.txt").read_text(encoding="utf-8")
    run = re.search(r"The exported ur5 loop, ([0-9.]+) s at 1 kHz", recorded)
    target = re.search(r"(\d+) cycles, \d+ deadline misses \([0-9.]+ %, target <= ([0-9.]+) %\)", recorded)
    assert run and target and int(target.group(1)) == round(float(run.group(1)) * 1e3)
    seconds, share = f"{float(run.group(1)):g}", target.group(2)
    text = page("deploy.md")
    assert f"and the {seconds} s loopback run of the ur5 loop" in text
    assert f"{seconds} s runs of the same setup at similar loads have missed more than {share} %" in text
    assert f"target of at most {share} % missed is met on some runs and not on others" in text


def test_deploy_md_whole_run_is_the_tracking_scenario() -> None:
    """deploy.md's "the whole 4 s tracking scenario" is the scenario's duration."""
    from afsmc.design.paper import get_scenario

    duration = get_scenario("tracking").duration
    assert f"Over the whole {duration:g} s tracking scenario" in page("deploy.md")
