"""The numbers the how-to pages (robot.md, fuzzy.md, cli.md, campaigns.md, byo_robot.md) write by
hand are the code's: each test reads a page's claim and takes the number from the code again."""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import numpy as np
import pytest
from docs_pages import ROOT, cardinal, command, page, percent, script, unquoted

from afsmc import run_scenario as afsmc_run
from afsmc.cli import build_parser
from afsmc.experiments.campaign.toml_files import read_toml
from afsmc.model.robot import RobotModel


def test_robot_md_gravity_example_is_the_arms() -> None:
    """robot.md's g₃ = m₃ · g · c₃ is the third link's mass, gravity and centre of mass, and the
    gravity torque of joint 3 at q = 0."""
    robot = RobotModel.planar_arm()
    inertia, gravity = robot.model.inertias[3], float(np.linalg.norm(robot.gravity))
    claim = f"$g_3 = {inertia.mass:g} \\cdot {gravity:g} \\cdot {inertia.lever[0]:g}$ N·m"
    assert claim in page("robot.md")
    assert robot.gravity_torque(np.zeros(3))[2] == pytest.approx(inertia.mass * gravity * inertia.lever[0])


def test_fuzzy_md_systems_table_is_the_paper_systems() -> None:
    """fuzzy.md's table of the two paper systems: their universes and rule counts."""
    from afsmc.fuzzy.paper.systems import reaching_law, supervisor

    law, paper = reaching_law(), supervisor()
    assert {(p.low, p.high) for p in (law.x, law.y, law.output)} == {(-1.0, 1.0)}
    assert (paper.x.low, paper.x.high) == (paper.y.low, paper.y.high)
    rules = [int(np.prod(system.rules.shape)) for system in (law, paper)]
    text = page("fuzzy.md")
    assert f"$u_f \\in [-1, 1]$ (NB … PB) | Table 1, {rules[0]} |" in text
    inputs = f"$e, \\dot e \\in [{paper.x.low:g}, {paper.x.high:g}]$ (NB … PB)"
    row = f"{inputs} | $K_f \\in [{paper.output.low:g}, {paper.output.high:g}]$ N·m"
    assert row in text and f"(VVS … VVB) | Table 2, {rules[1]} |" in text
    assert (paper.x.terms[0], paper.x.terms[-1], paper.output.terms[0], paper.output.terms[-1]) == (
        "NB",
        "PB",
        "VVS",
        "VVB",
    )


def test_the_quick_leaderboard_is_what_cli_md_and_its_help_say(tmp_path: Path) -> None:
    """--quick's points, seeds, trials and run length in cli.md, leaderboard.md and the help are
    the QUICK_* constants, and it writes into the config's folder with -quick, or into --out DIR."""
    from afsmc.cli.leaderboard import _config
    from afsmc.experiments.leaderboard.config import (
        QUICK_DURATION,
        QUICK_POINTS,
        QUICK_SEEDS,
        QUICK_TRIALS,
        load_config,
    )

    said = f"at most {QUICK_POINTS} points per range, {QUICK_SEEDS} seeds and {QUICK_TRIALS} trials, "
    said += f"{QUICK_DURATION:g} s runs"
    help_text = next(a.help for a in command("leaderboard")._actions if "--quick" in a.option_strings)
    assert help_text is not None and help_text.startswith(said)
    assert f"afsmc leaderboard --quick # {said}" in page("leaderboard.md")
    default = Path(load_config(None).folder).name
    assert (
        f"| {said}; into the config's folder with `-quick` appended (`{default}-quick`), "
        "or into `--out DIR` itself |" in page("cli.md")
    )
    quick = _config(build_parser().parse_args(["leaderboard", "--quick"]))
    assert (quick.points, quick.seeds, quick.trials) == (QUICK_POINTS, QUICK_SEEDS, QUICK_TRIALS)
    assert quick.folder.endswith(f"{default}-quick")
    out = _config(build_parser().parse_args(["leaderboard", "--quick", "--out", str(tmp_path / "lb")]))
    assert out.folder == str((tmp_path / "lb").resolve())


def test_cli_md_limits_are_the_validators() -> None:
    """cli.md's step and run limits, the plot's value limit and the design's quiet start and
    heartbeat are the constants the code checks and uses."""
    from afsmc.analysis.plotting import PLOT_LIMIT
    from afsmc.cli.progress import HEARTBEAT, QUIET_START
    from afsmc.core.validation import MAX_RUNS, MAX_STEPS, step_count

    text, fewest = page("cli.md"), inspect.signature(step_count).parameters["minimum"].default
    assert (
        f"every run at least {fewest} and at most {MAX_STEPS:.0e} steps of `dt`".replace("e+0", "e") in text
    )
    assert f"at most {MAX_RUNS:,} runs in all (`MAX_RUNS`".replace(",", " ") in text
    assert f"fewer than {fewest} or more than {MAX_STEPS:.0e} steps".replace("e+0", "e") in text
    assert f"Values of a diverged run beyond {PLOT_LIMIT:.0e} or non-finite".replace("e+", "e") in text
    assert (
        f"that takes longer than {QUIET_START:g} s (a robot of many joints) says on standard error, "
        f"every {HEARTBEAT:g} s" in text
    )


def test_campaigns_md_simulation_defaults_are_a_configs(tmp_path: Path) -> None:
    """campaigns.md's defaults of [campaign], [scenario], [simulation] and [execution] (and their
    limits), and the grasp a sampled grasp_mass uses, are what a file that gives only the samples
    gets."""
    from afsmc.experiments.campaign import load_config
    from afsmc.experiments.campaign.settings import MAX_TIMEOUT, MAX_WORKERS
    from afsmc.model.grasp import Grasp

    (tmp_path / "c.toml").write_text("[campaign]\nsamples = 2\n", encoding="utf-8")
    config = load_config(tmp_path / "c.toml")
    controllers = ", ".join(f'"{c}"' for c in config.controllers)
    text, simulation = page("campaigns.md"), config.simulation
    assert f"`controllers` (default `[{controllers}]`)" in text and f"`seed` (default {config.seed})" in text
    assert f"`base` (a paper scenario, default `{config.scenario.name}`)" in text
    assert f"`robot` (a name of `afsmc robots` or a URDF path, default `{simulation.robot}`)" in text
    assert f"`dt` [s] (default {simulation.dt:.0e})".replace("e-0", "e-") in text
    assert f"`integrator` (`{simulation.integrator}`, `rk4`)" in text
    execution = config.execution
    assert execution.workers is None and execution.batch_size is None and MAX_TIMEOUT == 24 * 3600
    assert f"`workers` (default: one per core; at most {MAX_WORKERS})" in text
    assert f"`timeout` [s] (default {execution.timeout:g}; at most a day)" in text
    grasp = Grasp()
    assert f"(the scenario's grasp, or one at {grasp.pick:g} s and {grasp.place:g} s)" in text


def test_byo_robot_md_design_rules_are_the_codes() -> None:
    """byo_robot.md's home margin, the tracking amplitude's cap, the bandwidth, the plant's friction
    and disturbance shares and their cap, the default set's payload and masses, and the share of
    saturated time that makes a run `saturated` are the code's."""
    from afsmc.design.targets import DEFAULT_BANDWIDTH, DesignTargets
    from afsmc.model.fitted_motion import LIMIT_MARGIN, cosine_around_home
    from afsmc.model.registry import HOME_MARGIN
    from afsmc.model.uncertainty_set import UncertaintySet
    from afsmc.simulation.outcome import TrackingCheck

    text, targets = page("byo_robot.md"), DesignTargets()
    assert (
        f"to {percent(HOME_MARGIN)} of the range from either end (`afsmc.model.registry.HOME_MARGIN`)" in text
    )
    cap = inspect.signature(cosine_around_home).parameters["amplitude"].default
    assert f"$A_j = \\min({cap:g}\\ \\mathrm{{rad}},\\ {LIMIT_MARGIN:g}\\min(r^-_j, r^+_j))$" in text
    assert f"$K_d = 1$ with $\\lambda$ = {DEFAULT_BANDWIDTH:g} rad/s" in text
    shares = f"{percent(targets.friction_fraction)} and {percent(targets.disturbance_fraction)}"
    shares += " of each effort limit"
    assert f"Friction and disturbance are {shares}" in text
    assert f"lightest inertia by {targets.disturbance_acceleration:g} rad/s²" in text
    default = UncertaintySet()
    payload, spread = percent(default.payload_share[1]), percent(default.mass_scale[1] - 1)
    assert text.count(f"(payload up to {payload} of the arm's mass, masses ±{spread}") == 2
    assert f"a run saturated more than {percent(TrackingCheck().saturation_share)} of the time" in text


def test_byo_robot_md_wild_set_is_its_sources() -> None:
    """byo_robot.md's wild set: the count of URDFs, the packages with their versions and the
    licences, and the run its test makes, are SOURCES.toml's and wild_set's."""
    from wild_set import DURATION

    entries = read_toml(ROOT / "tests" / "data" / "wild" / "SOURCES.toml")["urdf"]
    versions: dict[str, list[str]] = {}
    for entry in entries:
        versions.setdefault(entry["package"], [])
        if entry["version"] not in versions[entry["package"]]:
            versions[entry["package"]].append(entry["version"])
    packages = ", ".join(f"{p} {' and '.join(sorted(v))}" for p, v in versions.items())
    words = {3: "three", 4: "four", 5: "five"}
    text = page("byo_robot.md")
    assert (
        f"holds {len(entries)} arm URDFs from {words[len(versions)]} published packages ({packages})" in text
    )
    licences = {e["license"].split()[0].removesuffix("-3-Clause").removesuffix("-2-Clause") for e in entries}
    listed = re.search(r"\(all redistributable: ([^;]*);", text)
    assert listed and set(listed.group(1).split(", ")) == licences
    assert f"with the defaults (AFSMC, {DURATION:g} s)" in text


def test_robot_md_why_these_values() -> None:
    """robot.md's gravity with and without the planar default, the tool's offset, the paper's gains,
    the links' masses and lengths, the physics rate and the paper's disturbance and friction are
    the URDF's, the presets' and the code's."""
    import afsmc
    from afsmc.design.paper import get_scenario
    from afsmc.model.uncertainty import PAPER_FRICTION, PAPER_PEAK

    robot, text = RobotModel.planar_arm(), page("robot.md")
    assert "in a vertical plane with gravity $({:g}, {:g}, {:g})$ [m/s²]".format(*robot.gravity) in text
    default = RobotModel.from_urdf(afsmc.bundled_urdf()).gravity
    assert "keeps Pinocchio's default $({:g}, {:g}, {:g})$".format(*default) in text
    model = robot.model
    tool = model.frames[robot.frame_id("tool")].placement.translation[0]
    assert f"The tool frame is **`tool`**, {tool:g} m beyond joint 3" in text
    tracking, pick = get_scenario("tracking").paper, get_scenario("pick-place").paper
    low, high = tracking.kf_range
    assert pick.kf_range == tracking.kf_range
    assert f"$K_f = {low:g}$–${high:g}$ N·m and $K_r = {tracking.k_r:g}$–${pick.k_r:g}$ N·m" in text
    assert f"SMC in pick-and-place: $K_r = {pick.k_r:g}$ N·m plus $u_{{eq}}$" in text
    assert f"the paper's $K_f = {tracking.k_f:g}$ and $K_r = {tracking.k_r:g}$ N·m made the" in text
    masses = [model.inertias[j].mass for j in range(1, model.njoints)]
    lengths = [*(model.jointPlacements[j].translation[0] for j in range(2, model.njoints)), tool]
    assert f"links of {min(masses):g}–{max(masses):g} kg and {min(lengths):g}–{max(lengths):g} m" in text
    rate = 1e-3 / inspect.signature(afsmc.run_scenario).parameters["dt"].default
    assert text.count(f"{rate:g} kHz") >= 2
    friction = f"friction ({PAPER_FRICTION:g} N·m + {PAPER_FRICTION:g} N·m·s/rad)"
    assert f"The paper's disturbance (up to {PAPER_PEAK:g} N·m) and {friction}" in text


def test_robot_md_loop_gain_limit_and_the_lighter_arm() -> None:
    """robot.md's "below 2" is the stability limit of the loop without delay, its "ten times
    lighter" arm is the generated block's: B⁻¹, so the loop gain and the relay's speed step, grow by
    the inverse of its mass scale at every posture of the motion; and the paper's reaching gains are
    of the order of ten times joint 1's gravity torque at q = 0 (each rounds to 10¹)."""
    from afsmc import ModelMismatch
    from afsmc.design.loop_stability import is_stable, stability_limit
    from afsmc.design.normalization import inverse_inertias
    from afsmc.design.paper import get_scenario
    from afsmc.model.trajectories import sample

    limit = stability_limit(0)
    assert is_stable(0.99 * limit, 0) and not is_stable(limit, 0)
    scale = script("docs_reference.py").LIGHTER
    times = round(1 / scale)
    robot, scenario = RobotModel.planar_arm(), get_scenario("tracking")
    postures = sample(scenario.trajectory(robot), np.linspace(0.0, scenario.duration, 201))[0]
    lighter = inverse_inertias(robot.perturbed(ModelMismatch(mass_scale=scale)), postures)
    np.testing.assert_allclose(lighter, times * inverse_inertias(robot, postures), rtol=1e-12, atol=0)
    words = f"{cardinal(times)} times"
    paper = scenario.paper
    ratios = np.array([*paper.kf_range, paper.k_r]) / robot.gravity_torque(np.zeros(3))[0]
    assert np.all(np.round(np.log10(ratios)) == 1)
    assert not unquoted(
        "robot.md",
        "while the reaching gains are of the order of ten times the gravity torque of joint 1 rather than "
        "hundreds of times",
        f"this loop gain $\\mu$ must stay below {limit:g}: $s_{{k+1}} = (1-\\mu)\\,s_k$ shrinks only for "
        f"$0 < \\mu < {limit:g}$",
        f"With links {words} lighter, $(B^{{-1}})_{{jj}}$ is {words} larger than here",
        f"a {words} lighter arm would have a loop gain {words} larger",
        f"every period, {words} more on a {words} lighter arm",
    )


def test_byo_robot_md_robots_and_joint_roles() -> None:
    """byo_robot.md's gravity of a loaded robot, ur5's and panda's effort limits, what the paper's
    gains and disturbance are on them, the gripper rules, and the settings of its compare and
    matrix runs are the models', joint_roles' and the commands'."""
    import sys

    from afsmc.design.paper import get_scenario
    from afsmc.experiments.robot_matrix import DT, DURATION, SETTLE, TOLERANCE
    from afsmc.model.joint_roles import ARM_JOINTS, FINGER_JOINTS, FINGER_STROKE
    from afsmc.model.registry import load_robot
    from afsmc.model.uncertainty import PAPER_PEAK

    text, ur5, panda = page("byo_robot.md"), load_robot("ur5"), load_robot("panda")
    assert "and gravity is Pinocchio's $({:g}, {:g}, {:g})$ m/s²".format(*ur5.gravity) in text
    big, wrist = sorted(set(ur5.effort_limit), reverse=True)
    assert list(ur5.effort_limit) == [big] * 3 + [wrist] * 3
    strong, weak = max(panda.effort_limit), min(panda.effort_limit)
    limits = f"(ur5: {big:g} N·m on the first three joints, {wrist:g} N·m on the wrists; "
    limits += f"panda's arm: {strong:g} and {weak:g} N·m)"
    assert limits in text
    tracking = get_scenario("tracking")
    assert tracking.paper.k_f / weak > 100 and wrist < PAPER_PEAK
    assert f"$K_f = {tracking.paper.k_f:g}$ N·m is hundreds of times what panda's wrist can give" in text
    assert f"its {PAPER_PEAK:g} N·m disturbance would alone saturate ur5's wrists" in text
    assert f"(at most {FINGER_JOINTS} moving joints each: fingers)" in text
    assert (
        f"prismatic joints of at most {FINGER_STROKE:g} m stroke at the end of the chain "
        f"(an arm keeps at least {ARM_JOINTS}" in text
    )
    sys.path.insert(0, str(ROOT))
    try:
        import docs_blocks
    finally:
        sys.path.remove(str(ROOT))
    assert "--payload 2 " in inspect.getsource(docs_blocks.compare_ur5)
    rate = f"{1e-3 / inspect.signature(afsmc_run).parameters['dt'].default:g} kHz"
    assert (
        f"`afsmc compare` on ur5 with a 2 kg payload ({tracking.duration:g} s, {rate}, derived design" in text
    )
    matrix = f"tracking, {DURATION:g} s, {1e-3 / DT:g} kHz, the derived design, effort limits on"
    assert matrix in text and f"$|e|$ after {SETTLE:g} s of at most {TOLERANCE:g} rad" in text
    assert f"runs them for the scenario's own {tracking.duration:g} s" in text


def test_byo_robot_md_kinova_posture_is_outside_its_range() -> None:
    """byo_robot.md's example of an SRDF posture outside the URDF's range: kinova's `arm_up` value of
    j2s6s200_joint_3 and that joint's limits, from example-robot-data's files."""
    import xml.etree.ElementTree as ET

    from afsmc.model.registry import load_robot

    robot = load_robot("kinova")
    srdf = Path(str(robot.urdf)).parent.parent / "srdf" / "kinova.srdf"
    (state,) = [s for s in ET.parse(srdf).getroot().iter("group_state") if s.get("name") == "arm_up"]
    value = float(
        next(j for j in state.iter("joint") if j.get("name") == "j2s6s200_joint_3").get("value", "")
    )
    index = robot.model.joints[robot.model.getJointId("j2s6s200_joint_3")].idx_q
    low, high = (float(limit[index]) for limit in robot.position_limits)
    assert not low <= value <= high
    at = f"{value:g}".replace("-", "−")
    claim = (
        f"`arm_up` puts `j2s6s200_joint_3` at {at} rad, outside its URDF range [{low:.4f}, {high:.4f}] rad"
    )
    assert claim in page("byo_robot.md")


def test_campaigns_md_default_search_space() -> None:
    """campaigns.md's default search range of a tuned field, [value/2, 2·value] on a log scale, is
    default_space's."""
    from afsmc.experiments.campaign.tuning_space import DEFAULT_SPACE, default_space

    fields = DEFAULT_SPACE["afsmc"]
    space = default_space(dict.fromkeys(fields, 8.0), "afsmc")
    assert {(r.low, r.high, r.log) for r in space.values()} == {(4.0, 16.0, True)} and set(space) == set(
        fields
    )
    assert "each field the controller uses is searched over [value/2, 2·value] on a log scale" in page(
        "campaigns.md"
    )


def test_performance_md_what_a_run_writes_is_the_codes() -> None:
    """performance.md's lockstep task size and log budget, the default log rate, the compression
    rule, the sampled loop's run length and the overview figure's axes are the code's."""
    from afsmc.analysis.plotting import MAX_JOINT_PANELS, SIGNALS, plot_overview, pyplot
    from afsmc.design.loop_model import LOOP_STEPS
    from afsmc.experiments.campaign.execution import batch_size
    from afsmc.simulation.fast.lockstep import LOG_BUDGET
    from afsmc.simulation.result import COMPRESSION_LEVEL, DEFLATED_SHARE, SAMPLE_BYTES

    largest = inspect.signature(batch_size).parameters["largest"].default
    rate = float(str(command("run").get_default("log_rate")))
    figure = plot_overview(afsmc_run("tracking", "afsmc", RobotModel.planar_arm(), duration=0.05))
    rows = len(figure.axes) // 3
    pyplot().close(figure)
    assert rows <= len(SIGNALS)
    missing = [
        claim
        for claim in (
            f"**Lockstep tasks of up to {largest} runs.**",
            f"a task's log stays under {LOG_BUDGET // 2**20} MB",
            f"the `.npz` is logged at {rate / 1e3:g} kHz by default",
            f"deflated (zlib level {COMPRESSION_LEVEL})",
            f"(by less than {percent(1 - DEFLATED_SHARE)} on a {SAMPLE_BYTES // 2**10} KB sample)",
            f"for a run of at most {LOOP_STEPS:,} control periods".replace(",", " "),
            f"its {3 * rows} to {MAX_JOINT_PANELS * rows} axes laid out by fixed margins",
        )
        if claim not in page("performance.md")
    ]
    assert not missing


def test_performance_md_fast_engine_is_the_codes() -> None:
    """performance.md's parameters a body are the generator's, and the pick-and-place over which relay
    SMC amplified a rounding is the paper scenario's length."""
    from afsmc.codegen.spatial import BODY_PARAMETERS
    from afsmc.design.paper import get_scenario

    words = cardinal(BODY_PARAMETERS)
    assert not unquoted(
        "performance.md",
        f"given as {words} parameters a body (`inertias_given`)",
        f"m, m·c and the joint-frame inertia, {words} numbers a body",
        f"difference over the {get_scenario('pick-place').duration:g} s pick-and-place above the tolerance",
    )


def test_campaigns_md_summary_percentile_is_the_summarys() -> None:
    """campaigns.md names the percentile that a sweep's summary computes."""
    from afsmc.experiments.campaign.summary import PERCENTILE

    assert f"{PERCENTILE}th percentile and worst value over the runs" in " ".join(
        page("campaigns.md").split()
    )
