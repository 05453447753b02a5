"""The numbers written by hand in docs/ (outside the generated blocks of docs_blocks.py) are the
code's: each test reads a page's claim and computes it again, so neither can drift alone."""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
from docs_pages import cardinal
from docs_pages import page as _page

from afsmc.cli import main
from afsmc.core.validation import MAX_STEPS
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"


def _table_row(page: str, label: str) -> list[str]:
    """The cells after ``label`` in the Markdown table row that starts with it."""
    match = re.search(rf"\| {re.escape(label)} \|([^\n]*)\|\n", (DOCS / page).read_text(encoding="utf-8"))
    assert match, f"{page} has no table row {label!r}"
    return [cell.strip() for cell in match.group(1).split("|")]


def _error(argv: list[str]) -> str:
    """The one line ``afsmc ARGV`` prints on standard error for a user's mistake (exit 2)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = main(argv)
        except SystemExit as stop:  # argparse's own errors
            code = stop.code
    assert code == 2, argv
    return err.getvalue()


def test_robot_md_link_table_is_the_urdf() -> None:
    """robot.md's link table (lengths, masses, centres of mass, inertias about the COM and the joint,
    the slender-rod comparison, limits) is what Pinocchio reads from the bundled URDF."""
    robot = RobotModel.planar_arm()
    model = robot.model
    inertias = [model.inertias[j] for j in range(1, model.njoints)]
    tool = model.frames[robot.frame_id("tool")].placement.translation
    lengths = [*(model.jointPlacements[j].translation[0] for j in range(2, model.njoints)), tool[0]]
    mass = [i.mass for i in inertias]
    com = [i.lever[0] for i in inertias]
    izz = [i.inertia[2, 2] for i in inertias]

    def numbers(label: str) -> list[float]:
        return [float(cell) for cell in _table_row("robot.md", label)]

    assert numbers("length (joint to next joint / tool) [m]") == pytest.approx(lengths, abs=1e-12)
    assert numbers("mass [kg]") == pytest.approx(mass, abs=1e-12)
    assert numbers("centre of mass, along the link from its joint [m]") == pytest.approx(com, abs=1e-12)
    assert numbers("$i_{zz}$ about the COM (URDF `izz`) [kg·m²]") == pytest.approx(izz, abs=1e-12)
    about_joint = [z + m * c**2 for z, m, c in zip(izz, mass, com, strict=True)]
    about = numbers("$i_{zz}$ about the joint axis, $i_{zz} + m c^2$ [kg·m²]")
    assert about == pytest.approx(about_joint, abs=1e-12)
    xx_yy = [f"{i.inertia[0, 0]:g}, {i.inertia[1, 1]:g}" for i in inertias]
    assert _table_row("robot.md", "$i_{xx}$, $i_{yy}$ (URDF) [kg·m²]") == xx_yy
    rods = [m * length**2 / 12 for m, length in zip(mass, lengths, strict=True)]
    assert f"$mL^2/12$ ({', '.join(f'{r:.4g}' for r in rods)} kg·m²)" in _page("robot.md")
    assert numbers("velocity limit [rad/s]") == list(robot.velocity_limit)
    assert numbers("effort limit [N·m]") == list(robot.effort_limit)
    low, high = robot.position_limits
    limits = [f"−{-lo:g} … {hi:g}" for lo, hi in zip(low, high, strict=True)]
    assert _table_row("robot.md", "position limits [rad]") == limits
    assert np.allclose(robot.frame_position(np.zeros(3), "tool"), [2.4, 0, 0])
    assert "at $q = 0$ it is at $(2.4, 0, 0)$ m" in _page("robot.md")


def test_inverse_inertia_is_largest_at_the_stretched_arm() -> None:
    """robot.md: every diagonal entry of B⁻¹(q) of the planar arm takes its largest value at q = 0,
    on a grid over q₂, q₃ (B does not depend on q₁)."""
    robot = RobotModel.planar_arm()
    at_zero = np.diag(np.linalg.inv(robot.mass_matrix(np.zeros(3))))
    grid = np.linspace(-np.pi, np.pi, 37)
    largest = np.max(
        [np.diag(np.linalg.inv(robot.mass_matrix(np.array([0.0, a, b])))) for a in grid for b in grid], axis=0
    )
    assert np.allclose(largest, at_zero, rtol=1e-12)


def test_peak_torques_of_the_paper_scenarios() -> None:
    """robot.md's largest torque of the paper's scenarios (SMC in pick-and-place) is the one the runs
    give, below the 25 000 N·m effort limit, and results.md's smooth laws stay far from that limit."""
    from afsmc import run_scenario
    from afsmc.experiments.reproduction import paper_scenarios

    peaks = {
        (name, controller): float(np.abs(run_scenario(scenario, controller).tau).max())
        for name, scenario in paper_scenarios().items()
        for controller in ("smc", "fsmc", "afsmc")
    }
    worst = max(peaks, key=peaks.__getitem__)
    assert worst == ("pick-place", "smc")
    effort = float(RobotModel.planar_arm().effort_limit.min())
    assert f"({peaks[worst] / 1e3:.1f}·10³ N·m, SMC in pick-and-place" in _page("robot.md")
    assert peaks[worst] < effort
    assert "25 000 N·m (never reached by the smooth laws)" in _page("results.md")
    assert max(v for (_, c), v in peaks.items() if c != "smc") < effort


def test_cli_md_quotes_the_errors_the_cli_prints() -> None:
    """The error messages cli.md quotes are those the commands it names print (exit 2)."""
    page = _page("cli.md")
    cases = {
        "--k-f must be left out": ["run", "--controller", "smc", "--k-f", "1", "--duration", "0.01"],
        "kp must be at most": ["design", "--design", "derived", "--kp", "1e6"],
        "duration must be at least": ["run", "--dt", "0.5", "--duration", "0.3"],
    }
    for start, argv in cases.items():
        quoted = re.search(rf"`({re.escape(start)}[^`]*)`", page)
        assert quoted, f"cli.md no longer quotes {start!r}"
        assert quoted.group(1) in _error(argv), argv


def test_cli_md_memory_of_the_longest_run() -> None:
    """cli.md's memory of a run of MAX_STEPS steps, every step logged, on 7 joints is what a run of
    panda logs per step."""
    from afsmc import run_scenario

    result = run_scenario("tracking", "afsmc", robot=load_robot("panda"), duration=0.002)
    per_step = sum(v.nbytes for v in vars(result).values() if isinstance(v, np.ndarray)) / len(result.t)
    assert result.q.shape[1] == 7
    quoted = re.search(r"every step logged, 7 joints make ([0-9.]+) GB", _page("cli.md"))
    assert quoted, "cli.md no longer says what the longest run logs"
    assert float(quoted.group(1)) == pytest.approx(MAX_STEPS * per_step / 1e9, rel=0.05)


def test_theory_md_fuzzy_examples() -> None:
    """theory.md's examples of the two paper systems: u_f(0.1, 0.05), and K_f at three points of Table 2
    with the output centres it lists."""
    from afsmc.fuzzy.paper.systems import reaching_law, supervisor

    page = _page("theory.md")
    assert f"$u_f(0.1, 0.05) = {reaching_law().evaluate_scalar(0.1, 0.05):.2g}$ instead of $0.15$" in page
    paper = supervisor()
    for point, label in (((0, 0), "M"), ((0.01, 0), "VVB"), ((0, 0.01), "VVS")):
        value = paper.evaluate_scalar(*point)
        assert f"({point[0]:g}, {point[1]:g}) \\to$ {label} = {value:g} N·m" in page
    centres = ", ".join(f"{c:.5g}" for c in paper.output.centers)
    assert f"N·m ({centres})." in page


def test_the_supervisor_decision_quoted_in_fuzzy_md_and_notebook_03() -> None:
    """fuzzy.md's centroid and center-average at e = 0.004, ė = -0.002 and `fis eval`'s printed K_f,
    and notebook 03's count of the rules that fire there, are the supervisor's."""
    from afsmc.fuzzy.paper.systems import supervisor

    paper, point = supervisor(), (0.004, -0.002)
    page = _page("fuzzy.md")
    centroid = paper.to_mamdani("centroid").evaluate_scalar(*point)
    average = paper.evaluate_scalar(*point)
    assert f"whose value, {centroid:.0f}, lies left of the center-average's {average:.0f}" in page
    assert centroid < average
    assert f"# prints K_f = {average:.12g}" in page
    words = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}
    cells = json.loads((ROOT / "notebooks" / "03_fuzzy_design.ipynb").read_text(encoding="utf-8"))["cells"]
    text = " ".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    fired = len(paper.explain(list(point)).fired)
    assert f"ė = -0.002 rad/s {words[fired]} rules of Table 2 fire" in text


def test_the_example_campaign_is_what_campaigns_md_says() -> None:
    """campaigns.md's example: its samples, simulated time and step are the example file's."""
    from afsmc.experiments.campaign.toml_files import read_toml

    config = read_toml(ROOT / "examples" / "campaign_tracking.toml")
    samples, duration = config["campaign"]["samples"], config["scenario"]["duration"]
    dt = config["simulation"]["dt"]
    step = f"{dt:.0e}".replace("e-0", "e-")
    claim = f"with its {samples} samples, {duration:g} s simulated per run at dt = {step} s"
    assert claim in _page("campaigns.md")
    assert f"### The example: {samples} samples of three controllers" in _page("campaigns.md")


def test_deploy_md_step_cost_claim_follows_the_recording() -> None:
    """deploy.md's "a step of the panda's AFSMC costs less than one pinocchio.rnea call" holds in the
    recorded export benchmark the page shows (it must be reworded when a recording says otherwise)."""
    recorded = (DOCS / "data" / "recorded" / "bench-export.txt").read_text(encoding="utf-8")
    ratio = re.search(r"panda's C step <= 1 pinocchio\.rnea call: ([0-9.]+)", recorded)
    assert ratio
    assert "A step of the panda's AFSMC costs less than one `pinocchio.rnea` call" in _page("deploy.md")
    assert float(ratio.group(1)) < 1


def test_deploy_md_counts_the_tested_pairs() -> None:
    """deploy.md's "seven controllers" and "21 pairs" of the export tests are the runner's controllers
    on the three robots the export tests use."""
    from afsmc.experiments.runner import CONTROLLERS

    words = {6: "six", 7: "seven", 8: "eight", 9: "nine"}
    page = _page("deploy.md")
    assert f"each of the {words[len(CONTROLLERS)]} controllers on planar_3dof, ur5 and panda" in page
    assert f"for the {3 * len(CONTROLLERS)} pairs" in page


def test_cli_md_error_lines_are_the_clis() -> None:
    """The error lines cli.md shows are those the commands that make them print."""
    page = (DOCS / "cli.md").read_text(encoding="utf-8")
    shown = page[page.index("Error lines look like:") :].split("```")[1].splitlines()[1:]
    cases = [
        ["run", "--control-dt", "0.00015", "--duration", "0.01"],
        ["run", "--robot", "/nonexist.urdf", "--duration", "0.01"],
        ["run", "--scenario", "nope"],
    ]
    assert len(shown) == len(cases)
    for line, argv in zip(shown, cases, strict=True):
        assert line in _error(argv).splitlines(), argv


def test_viewer_md_speed_error_is_the_viewers() -> None:
    """viewer.md's error for a speed too slow for a 4 s run is what the commands raise for one."""
    from afsmc.cli.viewer import check_speed_option
    from afsmc.core.exceptions import InvalidParameterError

    with pytest.raises(InvalidParameterError) as raised:
        check_speed_option(4.0, 1e-7)
    assert f"afsmc: error: {raised.value}\n" in (DOCS / "viewer.md").read_text(encoding="utf-8")


def test_results_md_ratios_below_one_are_in_its_table() -> None:
    """results.md's "Ratios below 1 in the table above are real" speaks of IAE ratios its generated
    realistic-loop table shows, and "the noise costs chattering more than error" holds on every row."""
    import sys

    sys.path.insert(0, str(ROOT))
    try:
        import docs_blocks
    finally:
        sys.path.remove(str(ROOT))
    assert "Ratios below 1 in the table above are real" in _page("results.md")
    lines = docs_blocks.page_block("realistic").splitlines()
    rows = [line.split(" | ") for line in lines if line.count("|") == 6]
    ratios = [[float(x) for x in row[2].split(", ")] for row in rows[2:]]
    assert len(ratios) > 4 and min(map(min, ratios)) < 1
    assert "The noise costs chattering more than error" in _page("results.md")
    for row, iae in zip(rows[2:], ratios, strict=True):
        assert max(float(x) for x in row[3].split(", ")) > max(iae), row


def test_cross_page_claims_agree() -> None:
    """What one page says of another's numbers: results.md's payload of byo_robot.md's Python example,
    index.md's largest centroid and center-average outputs (fuzzy.md's generated table)."""
    assert "afsmc.ModelMismatch(payload=1.0)" in _page("byo_robot.md")
    assert "(the Python example of [byo_robot.md](byo_robot.md#9-in-python) adds 1 kg to panda)" in _page(
        "results.md"
    )
    from afsmc.fuzzy.paper.systems import reaching_law

    law, axis = reaching_law(), np.linspace(-1.0, 1.0, 41)
    grid = np.array([(s, d) for s in axis for d in axis])
    centroid = float(np.max(law.to_mamdani("centroid").evaluate(grid)))
    average = float(np.max(law.evaluate(grid[:, 0], grid[:, 1])))
    assert centroid == pytest.approx(8 / 9) and average == pytest.approx(1.0)
    assert "(centroid ≤ 8/9 vs center-average 1)" in _page("index.md")


def test_robot_md_visuals_are_the_urdfs() -> None:
    """robot.md's visual row (cylinders of each link), base box and tool sphere are the bundled URDF's."""
    import xml.etree.ElementTree as ET

    import afsmc

    root = ET.parse(afsmc.bundled_urdf()).getroot()
    shapes = [
        (visual.find("material").get("name"), next(iter(visual.find("geometry"))))  # type: ignore[union-attr]
        for visual in root.iter("visual")
    ]
    cylinders = [
        f"{colour} cylinder, r = {shape.get('radius')} m, {shape.get('length')} m"
        for colour, shape in shapes
        if shape.tag == "cylinder"
    ]
    assert _table_row("robot.md", "visual") == cylinders
    (box,) = [shape.get("size", "").split() for _, shape in shapes if shape.tag == "box"]
    (sphere,) = [(c, shape.get("radius")) for c, shape in shapes if shape.tag == "sphere"]
    page = _page("robot.md")
    assert f"a fixed grey box, {' × '.join(box)} m, below joint 1" in page
    assert f"the tool is a {sphere[0]} sphere, r = {sphere[1]} m, without mass" in page


def test_theory_md_paper_gains_are_the_presets() -> None:
    """theory.md's K_r and K_f of the paper's two scenarios are the `paper` preset's."""
    from afsmc.design.paper import get_scenario

    tracking, pick = get_scenario("tracking").paper, get_scenario("pick-place").paper
    page = _page("theory.md")
    assert f"$K_r = {tracking.k_r:g}$ N·m (tracking) and ${pick.k_r:g}$ N·m (pick-and-place)" in page
    assert f"$K_f = {tracking.k_f:g}$ N·m (tracking), ${pick.k_f:g}$ N·m (pick-and-place)" in page


def test_campaigns_md_tuning_defaults_are_the_configs(tmp_path: Path) -> None:
    """campaigns.md's [tuning] defaults and a diverging trial's score are what a config without them
    gets."""
    from afsmc.experiments.campaign import load_config
    from afsmc.experiments.campaign.tuning import PENALTY

    (tmp_path / "t.toml").write_text("[campaign]\nsamples = 2\n\n[tuning]\n", encoding="utf-8")
    tuning = load_config(tmp_path / "t.toml").tuning
    assert tuning is not None
    page = _page("campaigns.md")
    assert f"the controller tuned (default `{tuning.controller}`)" in page
    assert f"number of trials (default {tuning.trials}; `--trials`)" in page
    assert f"$w$ (default {tuning.chattering_weight:.0e})".replace("e-0", "e-") in page
    assert f"M (default {tuning.worst_case_samples}: the base scenario)" in page
    assert "`<name>-<controller>-preset.toml`" in page and tuning.preset == "t-afsmc-preset.toml"
    assert f"A diverging trial scores $10^{{{round(np.log10(PENALTY))}}}$" in page and PENALTY == 1e12


def test_viewer_md_design_rules_are_the_viewers_constants() -> None:
    """viewer.md's framing and playback limits are the constants the viewer uses."""
    from afsmc.cli.viewer import MAX_HOLD
    from afsmc.visualization.framing import FILL, MAX_FRAMED, SPATIAL_VIEW
    from afsmc.visualization.playback import FPS, MAX_FRAMES

    page = _page("viewer.md")
    assert f"(up to {MAX_FRAMED} evenly spaced ones," in page
    assert "({:g}° from −y toward +x, {:g}° up)".format(*SPATIAL_VIEW) in page
    assert f"lies in the middle {FILL:.0%} of the frame".replace("%", " %") in page
    assert f"more than {MAX_FRAMES} frames ({MAX_FRAMES / FPS / 60:g} minutes at {FPS} frames per" in page
    assert f"`--hold` outside 0 to {MAX_HOLD:g} s" in page and f"at most {MAX_HOLD:g} s" in page


def test_verification_md_defaults_are_the_sets_and_the_searchs() -> None:
    """verification.md's default uncertainty set (payload share, masses), the falsifier's share of
    model cases and random points and its model cases per joint (also cli.md's) are the code's."""
    from afsmc.model.uncertainty_set import UncertaintySet
    from afsmc.verification.falsifier import MODEL_CASES
    from afsmc.verification.trials import RANDOM_SHARE

    default = UncertaintySet()
    low, high = default.mass_scale
    page = _page("verification.md")
    assert default.payload_share == (0.0, pytest.approx(0.1)) and low == pytest.approx(2 - high)
    share, spread, random = (
        f"{x:.0%}".replace("%", " %") for x in (default.payload_share[1], high - 1, RANDOM_SHARE)
    )
    assert f"a payload up to {share} of the arm's moving mass, link masses within ±{spread}" in page
    assert f"then {random} on the bound's own worst cases and random points" in page
    assert f"for each joint, the {cardinal(MODEL_CASES)} plants, disturbance scales and shifts" in page
    assert f"the bound's own worst cases ({cardinal(MODEL_CASES)} per joint" in _page("cli.md")


def test_cli_md_matrix_times_are_the_matrixs() -> None:
    """cli.md's `afsmc matrix` duration (the CLI's default) and the time after which the error is
    measured are robot_matrix's."""
    import argparse

    from afsmc.cli import build_parser
    from afsmc.experiments.robot_matrix import DURATION, SETTLE

    commands = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert commands.choices["matrix"].get_default("duration") == DURATION
    page = _page("cli.md")
    assert f"`--duration` {DURATION:g} s, which must exceed the {SETTLE:g} s after which the error" in page
    assert f"the largest $|e|$ after {SETTLE:g} s" in page


def test_cli_md_option_defaults_resolved_in_the_library() -> None:
    """The defaults cli.md's option tables state that the library resolves (not argparse): the
    bandwidth, the grasp of pick-place-grasp, panda's controlled joints, the scenarios' durations,
    the physics step."""
    import inspect

    from afsmc import run_scenario
    from afsmc.design.paper import get_scenario
    from afsmc.design.targets import DEFAULT_BANDWIDTH

    page = (DOCS / "cli.md").read_text(encoding="utf-8")
    grasp = get_scenario("pick-place-grasp").grasp
    assert grasp is not None and get_scenario("pick-place").grasp is None
    assert f"| `--bandwidth W` | {DEFAULT_BANDWIDTH:g}, lowered where" in page
    assert f"| the scenario's ({grasp.share:g} for `pick-place-grasp`, none otherwise) |" in page
    assert f"at {grasp.pick:g} s and puts it down at {grasp.place:g} s" in page
    assert f"(panda: its {load_robot('panda').nv} arm joints)" in page
    tracking, pick = (get_scenario(name).duration for name in ("tracking", "pick-place"))
    assert f"| `--duration T` | the scenario's ({tracking:g} or {pick:g}) |" in page
    assert f"t)$, {tracking:g} s, starts on the trajectory)" in page
    assert f"t)))$, {pick:g} s, starts at" in page
    step = inspect.signature(run_scenario).parameters["dt"].default
    assert f"| `--dt DT` | `{step:.0e}`".replace("e-0", "e-") in page


def _shape(line: str) -> str:
    """A progress line with its numbers and its bar masked: what a run's own values cannot change."""
    return re.sub(r"\d+(?:\.\d+)?", "N", re.sub(r"\[[#-]+\]", "[bar]", line))


def test_cli_md_progress_lines_are_the_progress_writers() -> None:
    """cli.md's example progress lines of run and compare are what RunProgress writes, with a
    fallback reason the simulator gives, and a run's certificate and preparation lines (numbers
    and bar aside)."""
    import time

    import afsmc
    from afsmc.cli.progress import RunProgress, stages
    from afsmc.cli.simulation import preparation_note
    from afsmc.simulation.fast.loop import PREPARING
    from afsmc.simulation.watch import RunWatch

    page = _page("cli.md")
    robot = load_robot("planar_3dof")
    mujoco = afsmc.run_scenario("tracking", "afsmc", robot, duration=0.01, plant_backend="mujoco")
    watch = RunWatch()
    watch.start(3.0, "reference", str(mujoco.info["engine_fallback"]))
    watch.time, watch.started = 2.38, time.perf_counter() - 2.38 / 1.34  # 1.34 s/s, as on the page
    run_line = RunProgress("run", 1, stream=None, every_run=False, watch=watch).line()
    stream = io.StringIO()
    smc = afsmc.run_scenario("tracking", "smc", robot, duration=0.01)
    RunProgress("compare", 3, stream).finished("smc", smc)
    compare_line = stream.getvalue().strip()
    watch.preparing(PREPARING)
    preparing_line = RunProgress("run", 1, stream=None, every_run=False, watch=watch).line()
    certifying = io.StringIO()
    with stages("run", certifying, start=0.0, every=0.02) as doing:
        doing("certifying the design")
        time.sleep(0.1)
    certifying_line = certifying.getvalue().splitlines()[-1]
    for start, line in (
        ("run: ", run_line),
        ("compare [", compare_line),
        ("run: preparing", preparing_line),
        ("run: certifying", certifying_line),
    ):
        documented = re.search(rf"`({re.escape(start)}[^`]*)`", page)
        assert documented, f"cli.md shows no progress line starting {start!r}"
        assert _shape(documented.group(1)) == _shape(line), (documented.group(1), line)
    assert f"on the fast engine{preparation_note(17.1)}`" in page


def test_cli_md_design_progress_line_is_the_designs() -> None:
    """cli.md's example design progress line is what ``stages`` writes for a stage the design
    names (numbers aside)."""
    import time

    from afsmc.cli.progress import stages
    from afsmc.design.paper import get_scenario
    from afsmc.design.sizing import design

    named: list[str] = []
    design(load_robot("planar_3dof"), get_scenario("tracking"), progress=named.append)
    documented = re.search(r"`(design: [^`]*)`", _page("cli.md"))
    assert documented, "cli.md shows no design progress line"
    stage = next(n for n in named if _shape(n) in _shape(documented.group(1)))
    stream = io.StringIO()
    with stages("design", stream, start=0.0, every=0.02) as doing:
        doing(stage)
        time.sleep(0.1)
    assert _shape(documented.group(1)) == _shape(stream.getvalue().splitlines()[-1])


def test_simulation_md_typical_boards_are_the_models() -> None:
    """simulation.md's three typical boards are afsmc.model.digital_loop's."""
    import math

    from afsmc.model.digital_loop import ESTIMATED_VELOCITY, OBSERVED_VELOCITY, TYPICAL

    bits = math.log2(2 * math.pi / TYPICAL.quantization)
    assert bits == pytest.approx(round(bits)) and TYPICAL.delay == 1 and TYPICAL.velocity == "measured"
    claim = (
        f"`TYPICAL` (σ_q {TYPICAL.noise_q:.0e} rad, a read $\\dot q$ with σ {TYPICAL.noise_dq:.0e} rad/s, "
        f"a {round(bits)}-bit encoder, one-sample delay)"
    ).replace("e-0", "e-")
    assert claim in _page("simulation.md")
    for loop, velocity in ((ESTIMATED_VELOCITY, "difference"), (OBSERVED_VELOCITY, "observer")):
        assert loop.velocity == velocity and loop.noise_q == TYPICAL.noise_q and loop.delay == TYPICAL.delay
