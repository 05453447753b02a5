"""The numbers in docs/ are generated (docs_blocks.py): each block is what its command prints now."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import docs_blocks  # noqa: E402

FAST = [name for name, block in docs_blocks.BLOCKS.items() if not block.slow]


def test_every_page_block_is_known_and_every_block_is_in_its_page() -> None:
    """The generated markers of the pages and the generator's blocks are the same set."""
    marked = {
        m
        for page in (ROOT / "docs").glob("*.md")
        for m in re.findall(r"<!-- generated: (\S+) -->", page.read_text())
    }
    assert marked == set(docs_blocks.BLOCKS)
    for name in docs_blocks.BLOCKS:
        assert docs_blocks.page_block(name).strip()


@pytest.mark.parametrize("name", FAST)
def test_a_block_is_what_its_command_prints(name: str) -> None:
    """Run the block's command again: the page shows its output to the digit (timings aside)."""
    fresh = docs_blocks.masked(docs_blocks.BLOCKS[name].produce())
    assert fresh == docs_blocks.masked(docs_blocks.page_block(name)), f"python docs_blocks.py {name}"


#: The robots whose matrix rows the tests compute again (the whole matrix takes minutes).
MATRIX_SAMPLE = ("planar_3dof", "double_pendulum_simple")


def test_the_matrix_rows_of_two_robots_are_what_they_give_now() -> None:
    """Two robots of the matrix, run again, give its recorded rows (the errors within 1e-9)."""
    from afsmc.experiments.robot_matrix import format_matrix, robot_matrix
    from afsmc.model.uncertainty_set import UncertaintySet

    fresh = robot_matrix(MATRIX_SAMPLE, uncertainty=UncertaintySet())
    recorded = [r for r in docs_blocks.read_matrix_rows() if r.robot in MATRIX_SAMPLE]
    assert len(fresh) == 4 * len(MATRIX_SAMPLE) and format_matrix(fresh) == format_matrix(recorded)
    for now, then in zip(fresh, recorded, strict=True):
        assert np.allclose(now.late_error, then.late_error, rtol=1e-9, atol=0)


def test_the_matrix_block_is_the_table_and_findings_of_its_recorded_rows() -> None:
    """byo_robot.md's matrix and its sentences are those of the rows in docs/data/, every robot."""
    from afsmc.experiments.robot_matrix import matrix_text

    rows = docs_blocks.read_matrix_rows()
    assert len(rows) >= 4 * 20 and {r.controller for r in rows} == {"ctc", "smc", "fsmc", "afsmc"}
    assert matrix_text(rows) == docs_blocks.page_block("matrix")


def test_the_campaign_block_is_the_summary_of_its_recorded_rows() -> None:
    """The example campaign's table and sentences are those of the rows in docs/data/."""
    table = docs_blocks.read_campaign_rows()
    assert len(table) == 600 and set(table["controller"]) == {"smc", "fsmc", "afsmc"}
    assert docs_blocks.campaign_text(table) == docs_blocks.page_block("campaign")
    assert docs_blocks.CAMPAIGN_FIGURE.stat().st_size > 10_000


def test_the_recorded_campaign_rows_are_what_the_runs_give_now() -> None:
    """Sample 0 and the samples of each controller's worst IAE run, simulated again, give the recorded
    status and indices: a change of behaviour cannot leave the campaign's numbers stale."""
    from afsmc.experiments.campaign import load_config
    from afsmc.experiments.campaign.lockstep import run_lockstep
    from afsmc.experiments.campaign.sweep import plan_campaign

    table = docs_blocks.read_campaign_rows()
    worst = {
        int(table["sample"][table["controller"] == c][np.argmax(table["iae"][table["controller"] == c])])
        for c in ("smc", "fsmc", "afsmc")
    }
    plan = plan_campaign(load_config(ROOT / "examples" / "campaign_tracking.toml"))
    specs = [spec for spec in plan.specs if spec.sample in {0, *worst}]
    recorded = {int(r["run"]): r for r in table.rows()}
    for row in run_lockstep(plan.setup, specs):
        old = recorded[int(row["run"])]
        assert row["status"] == old["status"], row["run"]
        for metric in ("iae", "itae", "chattering"):
            assert row[metric] == pytest.approx(old[metric], rel=1e-9), (row["run"], metric)


def _assert_metrics(fresh: dict[str, object], recorded: dict[str, object], where: str) -> None:
    for key in ("iae", "itae", "chattering", "status"):
        if key in fresh and key in recorded:
            assert fresh[key] == (
                recorded[key] if key == "status" else pytest.approx(recorded[key], rel=1e-9)
            ), (
                where,
                key,
            )


def test_the_recorded_results_are_what_the_runs_give_now() -> None:
    """A sample of results.md's recorded runs, run again as `afsmc reproduce` runs them, gives the
    recorded indices: the paper's tracking comparison, the frontier supervisor with the grasp (and
    FSMC at the lowest gain and at its mean gain), and AFSMC on panda's observer loop."""
    import docs_results
    from afsmc.experiments import realistic
    from afsmc.experiments.comparison import compare
    from afsmc.experiments.frontier import SETTINGS, run_frontier
    from afsmc.experiments.reproduction import paper_scenarios, realistic_cases

    data = docs_results.load()
    scenarios = paper_scenarios()
    tracking = compare(scenarios["tracking"], dt=docs_results.DT, sample_time=docs_results.SAMPLE_TIME)
    for name, m in tracking.metrics.items():
        fresh = {**m.to_dict(), "status": tracking.results[name].status}
        _assert_metrics(fresh, data["paper"]["tracking"][name], f"tracking {name}")

    setting = next(s for s in SETTINGS if s.label == "pick-and-place with the grasp")
    frontier = run_frontier(setting, dt=docs_results.DT, points=1, supervisors=("frontier",))
    recorded = data["frontier"][setting.label]
    pairs = [(frontier.fixed[0], recorded["fixed"][0])]
    pairs += list(zip(frontier.adaptive["frontier"], recorded["adaptive"]["frontier"], strict=True))
    for point, entry in pairs:
        assert point.label == entry["label"] and point.status == entry["status"]
        for key in ("gain", "iae", "chattering"):
            assert getattr(point, key) == pytest.approx(entry[key], rel=1e-9), (point.label, key)

    label, scenario, panda = next(case for case in realistic_cases(scenarios) if case[0] == "panda, tracking")
    loop = realistic.REQUIRED_LOOP
    fresh_loops = realistic.compare_loops(
        label, scenario, panda, docs_results.DT, loops={loop: realistic.LOOPS[loop]}, controllers=("afsmc",)
    )
    entry = data["realistic"][label]
    _assert_metrics(fresh_loops.exact["afsmc"].to_dict(), entry["exact"]["afsmc"], "panda exact")
    m, status = fresh_loops.loops[loop]["afsmc"]
    _assert_metrics({**m.to_dict(), "status": status}, entry["loops"][loop]["afsmc"], "panda observer")


def test_every_recording_says_what_ran_where_and_when() -> None:
    """Each recorded output in docs/data/recorded/ names its command (the one docs_record runs), its
    date, commit, machine and time, and is shown by a block."""
    import docs_record

    shown = {name for name in docs_blocks.BLOCKS if name.startswith(tuple(docs_record.RECORDINGS))}
    for name, recording in docs_record.RECORDINGS.items():
        fields, body = docs_record.load(name)
        assert fields["command"] == recording.command, name
        assert re.fullmatch(r"\d{4}-\d\d-\d\d \d\d:\d\d UTC", fields["date"]), name
        assert re.match(r"[0-9a-f]{7}", fields["commit"]) and fields["machine"] and fields["took"], name
        assert body.strip() and any(n.startswith(name) for n in shown), name


def test_the_nominal_plant_of_the_held_out_table_is_the_reports_arm() -> None:
    """frontier_plants.py's nominal plant runs the report's scenarios on the planar arm, so its rows
    are the report's recorded frontier (results.json), which decisions.md's table shows."""
    import docs_record
    from afsmc.design.paper import get_scenario
    from afsmc.experiments.frontier import SETTINGS

    plants = docs_record._example("frontier_plants")
    robot, *scales = plants.PLANTS["nominal"]
    assert robot == "planar_3dof"
    for setting in SETTINGS:
        assert plants.perturbed(setting, *scales) == get_scenario(setting.scenario), setting.label
    recorded = docs_record.table_rows(docs_record.load("frontier-plants")[1])
    assert {row[0] for row in recorded} == {"h1", "h2", "ur5", "panda"}


def test_the_leaderboard_prose_quotes_the_recorded_scores() -> None:
    """Every score and score difference with its interval in leaderboard.md's prose on the default
    run is one the recorded page has, and every other number of its findings is on the page too."""
    import docs_record

    page = docs_record.load("leaderboard")[1]
    text = (ROOT / "docs" / "leaderboard.md").read_text(encoding="utf-8")
    prose = text[text.index("### Where AFSMC wins") : text.index("## How to add your controller")]
    prose = re.sub(r"\s+", " ", prose).replace("−", "-")
    quoted = re.findall(r"([+-]?[0-9]+\.[0-9])( %| pp)? (\[[+-]?[0-9]+, [+-]?[0-9]+\])", prose)
    assert len(quoted) > 10
    for value, unit, interval in quoted:
        assert f"{value}{unit or ' pp'} {interval}" in page, (value, interval)
    number = re.compile(r"(?<![\w.])[+-]?[0-9]+(?:\.[0-9]+)?(?:e[+-]?[0-9]+)?(?:/[0-9]+)?")
    on_page = {n.lstrip("+-") for n in number.findall(page.replace("−", "-"))}
    findings = prose[: prose.index("### What this leaderboard does not say")]
    relay = re.sub(
        r"\s+", " ", text[text.index("The consequence for the relay") : text.index("## The tuned track")]
    )
    findings += relay
    assert {n.lstrip("+-") for n in number.findall(findings)} <= on_page


def test_decisions_design_magnitudes_are_what_the_code_gives() -> None:
    """decisions.md's coupling example (the spectral radius of B⁻¹(0) diag(1/m) on the planar arm, and
    how much (B⁻¹)_jj differs between its joints), the fuzzy law's slope κ, the certificate's grid step
    on planar_3dof and ur5 and the default grasp's masses on the three robots are those the code
    computes."""
    from afsmc.design.layer_bounds import law_slope
    from afsmc.design.layer_model import prediction_step
    from afsmc.design.loop_model import LOOP_STEPS
    from afsmc.design.normalization import inverse_inertias
    from afsmc.design.paper import get_scenario
    from afsmc.design.sizing import design
    from afsmc.model.grasp import Grasp
    from afsmc.model.registry import load_robot
    from afsmc.model.robot import RobotModel
    from afsmc.model.trajectories import sample

    text = re.sub(r"\s+", " ", (ROOT / "docs" / "decisions.md").read_text(encoding="utf-8"))
    robot, scenario = RobotModel.planar_arm(), get_scenario("tracking")
    plan = design(robot, scenario)
    postures = [*sample(plan.trajectory, np.linspace(0.0, scenario.duration, 201))[0], plan.start]
    mobility = np.max([np.diag(b) for b in inverse_inertias(robot, postures)], axis=0)
    radius = max(abs(np.linalg.eigvals(np.linalg.inv(robot.mass_matrix(np.zeros(3))) / mobility)))
    assert f"\\mathrm{{diag}}(1/\\max_q (B^{{-1}})_{{jj}})$ is {radius:.2f}." in text
    assert f"differs by a factor {mobility[2] / mobility[0]:.0f} between joints 1 and 3" in text
    assert f"(κ = {law_slope(plan):.2f} for Table 1)" in text
    ur5 = design(load_robot("ur5"), scenario)
    steps = {f"{1e3 * prediction_step(p):g} ms" for p in (plan, ur5)}
    assert len(steps) == 1 and f"Ten samples a radian: {steps.pop()} on planar_3dof and ur5" in text
    periods = f"at most {LOOP_STEPS:,} control periods".replace(",", " ")
    performance = re.sub(r"\s+", " ", (ROOT / "docs" / "performance.md").read_text(encoding="utf-8"))
    assert periods in text and periods in performance
    masses = [Grasp().payload(load_robot(name)) for name in ("planar_3dof", "ur5", "panda")]
    assert "The default share is 0.15: {:.2f} kg on the planar arm, {:.2f} kg on ur5".format(*masses) in text
    assert f"{masses[2]:.2f} kg on panda" in text


def test_the_panda_amplitudes_byo_robot_quotes_are_the_fitted_ones() -> None:
    """byo_robot.md's panda tracking amplitudes, joint 4's home and its room to the lower limit are what
    `cosine_around_home` and the URDF give, to the digits quoted."""
    from afsmc.model.fitted_motion import cosine_around_home, room_to_limits
    from afsmc.model.registry import load_robot

    text = (ROOT / "docs" / "byo_robot.md").read_text(encoding="utf-8")
    quoted = re.search(
        r"On panda the tracking amplitudes are\s+\(([^)]*)\) rad: `panda_joint4` starts at\s+"
        r"(\S+) rad, (\S+) rad above its lower",
        text,
    )
    assert quoted, "byo_robot.md no longer quotes panda's amplitudes"
    robot = load_robot("panda")
    amplitudes = cosine_around_home(robot).offsets.amplitude
    below, _ = room_to_limits(robot, robot.home)
    assert quoted.group(1).split(", ") == [format(a, ".3g") for a in amplitudes]
    assert float(quoted.group(2).replace("−", "-")) == round(float(robot.home[3]), 3)
    assert quoted.group(3) == format(below[3], ".3g")


def test_a_first_runs_preparation_is_masked_like_the_timings() -> None:
    """A block made on a cold numba cache (its summary naming the engine's preparation) compares
    equal to one made on a warm cache: the note is as volatile as the timings."""
    from afsmc.cli.simulation import preparation_note

    warm = "afsmc on ur5, tracking: ok, 0.5 s simulated in 0.07 s on the fast engine"
    assert docs_blocks.masked(warm + preparation_note(12.3)) == docs_blocks.masked(warm)
