"""The certificate's ``ok`` means the arm will track: it is refused where a run of the set fails, and
given where the old rule refused a design that tracks."""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from docs_pages import page

from afsmc.cli import build_parser, main
from afsmc.cli.run_options import request_from_arguments
from afsmc.core.files import json_text
from afsmc.design.certificate import Certificate, _verdict, certify
from afsmc.design.error_bounds import ErrorBound
from afsmc.design.loop_stability import delay_margin
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import Design, design
from afsmc.experiments.run_certificate import certificate_record, run_certificate
from afsmc.experiments.runner import run_scenario
from afsmc.model.digital_loop import OBSERVED_VELOCITY, DigitalLoop
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel

SHORT = get_scenario("tracking").with_changes(duration=1.0)
#: The noisy loop of the issue: σ_q = 1e-3 rad, σ_q̇ = 0.1 rad/s, one sample of delay.
NOISY = DigitalLoop(noise_q=1e-3, noise_dq=0.1, delay=1)


def _late(result: object, settle: float) -> np.ndarray:
    e = np.asarray(result.e)  # type: ignore[attr-defined]
    t = np.asarray(result.t)  # type: ignore[attr-defined]
    return np.asarray(np.abs(e[t >= settle]).max(axis=0))


def test_the_noisy_ur5_is_refused_with_a_reason_and_its_run_does_not_track() -> None:
    """ur5 with σ_q = 1e-3, σ_q̇ = 0.1 and a one-sample delay: ok is False, the line names a joint and a
    fix, and the run indeed leaves the 0.01 rad tolerance."""
    robot = load_robot("ur5")
    certificate = certify(design(robot, SHORT, 1e-3, NOISY), only=True)
    assert not certificate.ok
    line = certificate.failures()[0]
    assert any(name in line for name in robot.joint_names) and "observer" in line
    assert "quieter sensor" in line and "faster control rate" not in line  # its S is the noise's
    result = run_scenario(SHORT, "afsmc", robot, control_dt=1e-3, digital_loop=NOISY)
    assert np.max(_late(result, 0.5)) > certificate.tolerance
    assert certificate.settle_time is None and certificate.to_json()["settle_time"] is None  # no bound


def test_the_bounds_hold_from_the_settling_time_even_beside_a_refused_one(
    pick_place_observed: tuple[Design, Certificate],
) -> None:
    """AFSMC's bound is refused on that loop; the others' still hold from half the run, and the table
    says so (it said "after 0 s", the refused bound's time)."""
    plan = pick_place_observed[0]
    every = certify(plan)
    assert not every.bounds["afsmc"].bounded and every.bounds["fsmc"].bounded
    settle = 0.5 * plan.scenario.duration
    assert every.settle_time == pytest.approx(settle)
    assert f"error bound of each controller after {settle:g} s" in every.format()


@pytest.fixture(scope="module")
def pick_place_observed() -> tuple[Design, Certificate]:
    """Planar pick-and-place on the realistic loop (observer, 1 kHz), designed and certified for AFSMC."""
    plan = design(load_robot("planar_3dof"), get_scenario("pick-place"), 1e-3, OBSERVED_VELOCITY)
    return plan, certify(plan, only=True)


def test_a_layer_too_wide_on_the_observer_loop_names_only_the_fixes_that_apply(
    pick_place_observed: tuple[Design, Certificate],
) -> None:
    """Planar pick-and-place on the realistic loop (observer, 1 kHz) has no AFSMC bound: the line
    names a faster control rate (joint3's S is the loop gain's, ∝ T: half the period halves it), a
    narrower supervisor range (with (6500, 7500) it has one) and a narrower set; not the observer the
    loop already runs, nor a quieter encoder (joint3's S does not move with the noise). decisions.md
    quotes that S and that bound."""
    arm, scenario = load_robot("planar_3dof"), get_scenario("pick-place")
    plan, certificate = pick_place_observed
    reason = certificate.bounds["afsmc"].reason
    assert "too wide" in reason and "faster control rate" in reason and "narrower set" in reason
    assert "observer" not in reason and "quieter" not in reason and "bandwidth" not in reason
    assert "kf_range" in reason
    narrower = certify(design(arm, scenario.with_changes(kf_range=(6500.0, 7500.0)), 1e-3, OBSERVED_VELOCITY))
    assert narrower.bounds["afsmc"].bounded
    quoted = ", ".join(f"{x:.3g}" for x in narrower.bounds["afsmc"].total)
    text = " ".join(page("decisions.md").split())
    assert f"$S$ = {plan.surface_scale[2]:.3g} is the loop gain's" in text  # decisions.md's figures
    assert f"(6500, 7500): {quoted} rad" in text
    lowest = certify(design(arm, scenario.with_changes(kf_range=(6100.0, 7500.0)), 1e-3, OBSERVED_VELOCITY))
    quoted = ", ".join(f"{x:.3g}" for x in lowest.bounds["afsmc"].total)
    assert f"(6100, 7500), the bound is {quoted} rad" in text
    faster = design(arm, scenario, 5e-4, OBSERVED_VELOCITY)
    assert faster.surface_scale[2] == pytest.approx(0.5 * plan.surface_scale[2], rel=1e-6)  # joint3's
    quieter = design(arm, scenario, 1e-3, replace(OBSERVED_VELOCITY, noise_q=1e-6))
    assert quieter.surface_scale[2] == pytest.approx(plan.surface_scale[2], rel=1e-9)


def test_a_range_without_a_bound_names_the_widest_top_part_with_one(
    pick_place_observed: tuple[Design, Certificate],
) -> None:
    """The refusal names the widest top part of the supervisor's range that has a bound, and a
    design with that range (`kf_range`) has one, no larger than the line says."""
    plan, certificate = pick_place_observed
    reason = certificate.bounds["afsmc"].reason
    found = re.search(r"with kf_range \(([\d.]+), ([\d.]+)\) it has one: ([\d., ]+) rad", reason)
    assert found is not None, reason
    low, high = float(found[1]), float(found[2])
    assert plan.kf_low[0] < low < high == plan.kf_high[0]
    narrowed = design(plan.robot, plan.scenario.with_changes(kf_range=(low, high)), 1e-3, OBSERVED_VELOCITY)
    bound = certify(narrowed, only=True).bounds["afsmc"]
    assert bound.bounded
    said = np.array([float(x) for x in found[3].split(",")])
    assert np.all(bound.total <= said * (1.0 + 5e-3))  # the line's three digits
    assert found[0] in " ".join(page("verification.md").split())  # the line verification.md quotes


def test_the_advice_of_a_narrower_supervisor_range_is_followed_from_the_command_line(
    pick_place_observed: tuple[Design, Certificate], tmp_path: Path
) -> None:
    """That row's advice is a flag away: `afsmc design --kf-range 6500,7500` on the same loop writes
    a certificate whose AFSMC bound is the library's for that range."""
    loop = pick_place_observed[0].loop
    flags = ["--noise-q", repr(loop.noise_q), "--quantization", repr(loop.quantization), "--delay", "1"]
    flags += ["--velocity", "observer", "--control-dt", "1e-3", "--dt", "1e-3"]
    path = tmp_path / "certificate.json"
    assert (
        main(["design", "--scenario", "pick-place", *flags, "--kf-range", "6500,7500", "--json", str(path)])
        == 1
    )
    bound = json.loads(path.read_text())["controllers"]["afsmc"]["bound"]
    scenario = get_scenario("pick-place").with_changes(kf_range=(6500.0, 7500.0))
    library = certify(
        design(load_robot("planar_3dof"), scenario, 1e-3, OBSERVED_VELOCITY), "afsmc", only=True
    )
    np.testing.assert_allclose(bound, library.bounds["afsmc"].total, rtol=1e-12)


def test_pick_and_place_on_the_observer_loop_is_refused_and_its_heaviest_plant_leaves_the_tolerance(
    pick_place_observed: tuple[Design, Certificate],
) -> None:
    """That row's ok = False is right: on the set's heaviest plant (masses x1.1, the 4.5 kg payload,
    where the falsifier's worst runs are) the run tracks (status ok, within 0.5 rad) but leaves the
    0.01 rad tolerance the certificate promises."""
    arm = load_robot("planar_3dof")
    scenario = get_scenario("pick-place").with_changes(mismatch=ModelMismatch(mass_scale=1.1, payload=4.5))
    certificate = pick_place_observed[1]
    assert not certificate.ok
    result = run_scenario(scenario, "afsmc", arm, dt=1e-3, control_dt=1e-3, digital_loop=OBSERVED_VELOCITY)
    late = _late(result, 6.0)
    assert result.status == "ok" and np.max(late) > certificate.tolerance


def test_the_advice_names_the_observer_only_to_a_loop_that_does_not_run_it() -> None:
    """A bound over the tolerance whose largest term is the lag or the noise, and the noise torque's line,
    are told --velocity observer on a loop that reads its velocity, not on one that observes it."""
    arm, ones = RobotModel.planar_arm(), np.ones(3)
    for loop, named in ((DigitalLoop(delay=1), True), (OBSERVED_VELOCITY, False)):
        plan = design(arm, SHORT, 1e-3, loop)
        noisy = replace(plan, noise_torque=1e3 * plan.budget)
        for terms, noise in (({"lag": ones}, 0.0 * ones), ({"lag": 0.0 * ones}, ones)):
            bound = ErrorBound("afsmc", terms, noise, 3.0, 0.5)
            lines = _verdict(noisy, bound, plan.kf_low, plan.kf_high, 0.5, 0.01)
            assert len(lines) == 6 and all(("--velocity observer" in line) == named for line in lines)


def test_a_supervisor_range_the_old_rule_refused_is_certified_because_it_tracks() -> None:
    """Planar arm, Table 2's supervisor, range (100, 7500): the old sliding rule took K_low = 100 <
    1.25 Δ̄; the supervisor never goes there while the error stays within the bound, so the certificate
    (to 0.02 rad) holds, and the run tracks within the bound. (The frontier supervisor goes there
    whenever the torque chatters, so its certificate keeps refusing that range.)"""
    arm = RobotModel.planar_arm()
    scenario = SHORT.with_changes(kf_range=(100.0, 7500.0), supervisor="paper")
    frontier = certify(design(arm, SHORT.with_changes(kf_range=(100.0, 7500.0))), tolerance=0.02, only=True)
    assert not frontier.ok and any("sliding fails" in line for line in frontier.failures())
    plan = design(arm, scenario)
    certificate = certify(plan, tolerance=0.02, only=True)
    assert plan.kf_low[0] < 1.25 * plan.uncertainty.total[0]
    assert certificate.ok, certificate.failures()
    assert np.all(certificate.bounds["afsmc"].gain_range[0] > 1.25 * plan.uncertainty.total)
    late = _late(run_scenario(scenario, "afsmc", arm), 0.5)
    assert np.all(late <= certificate.bounds["afsmc"].total)


def test_a_loop_gain_the_old_delay_rule_refused_is_certified_because_it_tracks() -> None:
    """ur5, loop gain 0.7 with two samples of delay: the old rule (at the largest gain, nominal plant)
    said unstable; FSMC's own gain on the set's lightest plant is stable, and its run tracks."""
    robot = load_robot("ur5")
    scenario = SHORT.with_changes(loop_gain=0.7)
    loop = DigitalLoop(delay=2)
    plan = design(robot, scenario, 1e-4, loop)
    assert delay_margin(plan.loop_gain, plan.delay) == -1
    certificate = certify(plan, "fsmc", only=True)
    assert certificate.ok, certificate.failures()
    late = _late(run_scenario(scenario, "fsmc", robot, digital_loop=loop), 0.5)
    assert np.all(late <= certificate.bounds["fsmc"].total)


def test_every_controller_named_has_a_bound_or_a_reason(tmp_path: Path) -> None:
    """The JSON never puts a controller's ok beside a missing bound: each has a bound, or a reason
    and ok false; every failure line names a joint or the loop."""
    out = tmp_path / "cert.json"
    main(["design", "--robot", "ur5", "--duration", "0.6", "--json", str(out)])
    data = json.loads(out.read_text())
    assert data["uncertainty"]["units"]["payload"] == "kg"
    for name, entry in data["controllers"].items():
        assert ("bound" in entry) != ("reason" in entry), name
        if "reason" in entry:
            assert entry["ok"] is False
        else:
            assert all(np.isfinite(entry["bound"]))
        for line in entry["failures"]:
            assert line.startswith(("joint ", "loop ", "no error bound")), line


def test_a_run_prints_the_failed_certificate_and_records_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`afsmc run` on a design that fails its certificate prints one warning line naming the joint and
    the condition, and the run's JSON carries the verdict, the bound and the set."""
    argv = ["run", "--duration", "0.3", "--out", str(tmp_path), "--quiet"]
    argv += ["--uncertainty", "payload_share=0,1"]
    main(argv)
    err = capsys.readouterr().err
    warnings = [line for line in err.splitlines() if "certificate of afsmc fails" in line]
    assert len(warnings) == 1 and "joint" in warnings[0]
    record = json.loads((tmp_path / "planar_3dof_tracking_afsmc.json").read_text())["certificate"]
    assert record["ok"] is False and record["uncertainty"]["payload_share"] == [0.0, 1.0]
    assert record["failures"] and "settle_time" in record


@pytest.mark.parametrize("command", ["run", "compare"])
def test_a_plant_outside_the_set_is_said_once(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A payload beyond the set's 10 % of the arm's mass gets one line naming it and the set, on `run`
    and on `compare` (which said it once per controller); a payload inside the set gets none."""
    files = ["--out", str(tmp_path), "--no-plot"] if command == "run" else []  # compare writes none
    for payload, lines in (("20", 1), ("1", 0)):
        main([command, "--duration", "0.2", "--payload", payload, "--quiet", *files])
        err = capsys.readouterr().err
        said = [line for line in err.splitlines() if "lies outside the certified set" in line]
        assert len(said) == lines, err
        if lines:
            assert said[0].startswith("afsmc: warning: ") and "payload 20 kg (set: 0 to 4.5)" in said[0]


def test_a_grasped_payload_beyond_the_set_is_said_when_it_is_picked_in_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A cube of half the arm's mass (22.5 kg) picked at 3 s is outside the set's 0-4.5 kg in a 4 s run
    (it went unsaid, where --payload 22.5 was said); in a 2 s run it is never picked: nothing to say."""
    for duration, lines in (("4", 1), ("2", 0)):
        main(
            ["run", "--grasp", "0.5", "--duration", duration, "--out", str(tmp_path), "--quiet", "--no-plot"]
        )
        said = [line for line in capsys.readouterr().err.splitlines() if "outside the certified set" in line]
        assert len(said) == lines
        if lines:
            assert "payload 22.5 kg (set: 0 to 4.5)" in said[0]


@pytest.mark.parametrize("loop", [(), ("--control-dt", "1e-3", "--dt", "1e-3", "--velocity", "observer")])
def test_a_run_records_the_certificate_of_its_design_computed_beside_it(
    tmp_path: Path, loop: tuple[str, ...]
) -> None:
    """`afsmc run` certifies its design in a thread while it runs, on Pinocchio data of its own: the
    JSON's certificate is the one computed alone, to the digit (ideal loop, and the sampled loop whose
    model is most of the command's time)."""
    argv = ["run", "--duration", "0.6", "--out", str(tmp_path), "--quiet", "--no-plot", *loop]
    assert main(argv) == 0
    record = json.loads((tmp_path / "planar_3dof_tracking_afsmc.json").read_text())["certificate"]
    request = request_from_arguments(build_parser().parse_args(argv))
    alone = run_certificate(
        request.scenario, "afsmc", request.robot, request.control_dt or request.dt, request.digital_loop
    )
    assert alone is not None and record == json.loads(json_text(certificate_record(alone[0])))


def test_a_payload_that_destabilises_a_slow_observer_loop_is_refused_and_the_design_avoids_it() -> None:
    """User arm, realistic loop (observer, one-sample delay): with an observer of 26.3 rad/s the
    default set's payload makes the sampled loop unstable (the observer predicts the torque's effect
    with the model's inertia); the certificate says so, naming the plant and a faster observer, and
    that plant's run leaves the tolerance. The design left to choose takes an observer whose loop is
    stable, and gets a bound."""
    from afsmc.experiments.runner import run_scenario as run
    from afsmc.model.mismatch import ModelMismatch

    robot = load_robot(str(Path(__file__).parent / "data" / "user_arm.urdf"))
    scenario = SHORT.with_changes(duration=2.0)
    slow = replace(OBSERVED_VELOCITY, observer_bandwidth=26.278012976678596)
    certificate = certify(design(robot, scenario, 1e-3, slow), only=True)
    assert not certificate.ok
    line = certificate.failures()[-1]
    assert "unstable on the plant with" in line and "payload" in line
    heavy = scenario.with_changes(mismatch=ModelMismatch(0.9, 0.75), disturbance=None)
    result = run(heavy, "afsmc", robot, dt=1e-3, control_dt=1e-3, digital_loop=slow)
    assert np.max(_late(result, 1.0)) > certificate.tolerance
    advised = re.search(r"--observer-bandwidth (\S+) keeps it stable", line)
    assert advised is not None, line
    chosen = design(robot, scenario, 1e-3, OBSERVED_VELOCITY)
    assert chosen.loop.observer_bandwidth == pytest.approx(float(advised[1]), rel=1e-5)
    bound = certify(chosen, only=True).bounds["afsmc"]
    assert bound.bounded, f"the design's own observer gives the loop no bound: {bound.reason}"


@pytest.mark.parametrize("robot", ["planar_3dof", "ur5"])
def test_computed_torque_has_a_bound_its_run_stays_within(robot: str) -> None:
    """CTC with its s-loop (ṡ = −ω s on the model) gets a finite bound over the set, and its run on the
    nominal plant stays within it."""
    arm = load_robot(robot)
    certificate = certify(design(arm, SHORT), "ctc", only=True)
    bound = certificate.bounds["ctc"]
    assert bound.bounded, bound.reason
    late = _late(run_scenario(SHORT, "ctc", arm), bound.settle_time)
    assert np.all(late <= bound.total)


def test_certify_of_what_is_not_a_design_names_the_argument() -> None:
    """certify(robot), the design step left out: one InvalidParameterError naming ``plan`` and how to
    make one (an AttributeError on ``scenario`` before)."""
    from afsmc import InvalidParameterError, RobotModel

    with pytest.raises(
        InvalidParameterError, match=r"plan must be a Design: afsmc.design\(robot, scenario\)"
    ):
        certify(RobotModel.planar_arm())  # type: ignore[arg-type]
