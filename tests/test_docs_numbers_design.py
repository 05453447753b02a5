"""The design constants decisions.md quotes by hand (the arm, friction, the estimator, the caps and
floors, the magnitude limits, the default uncertainty set, the bound's grids and passes) are the
code's: each test reads the page's number and takes it from the constant or computes it."""

from __future__ import annotations

import math
import re
from fractions import Fraction

import numpy as np
import pytest
from docs_pages import DOCS, option_default, page, percent, unquoted

from afsmc.model.robot import RobotModel


def test_decisions_md_arm_gravity_and_friction() -> None:
    """The bundled arm's link masses and lengths, its gravity and Pinocchio's default, and the
    paper's friction coefficients are the URDF's and the code's."""
    import afsmc
    from afsmc.model.uncertainty import PAPER_FRICTION

    robot, text = RobotModel.planar_arm(), page("decisions.md")
    model = robot.model
    tool = model.frames[robot.frame_id("tool")].placement.translation[0]
    lengths = [*(model.jointPlacements[j].translation[0] for j in range(2, model.njoints)), tool]
    masses = ", ".join(f"{model.inertias[j].mass:g}" for j in range(1, model.njoints))
    assert f"(links of {masses} kg and {', '.join(f'{x:.1f}' for x in lengths)} m)" in text
    assert "`PLANAR_GRAVITY` $= ({:g}, {:g}, {:g})$ [m/s²]".format(*afsmc.PLANAR_GRAVITY) in text
    default = RobotModel.from_urdf(afsmc.bundled_urdf()).gravity
    assert "Pinocchio's default $({:g}, {:g}, {:g})$ would be perpendicular".format(*default) in text
    assert f"$f_d = {PAPER_FRICTION:g}$ [N·m·s/rad], $f_s = {PAPER_FRICTION:g}$ [N·m]" in text


def test_decisions_md_rate_filter_and_bandwidth_caps() -> None:
    """The rate filter's default periods (and what they are at 10 kHz and 1 kHz, and the share of a
    jump it passes at once), the time-scale separation, the bandwidth floor, the largest K_p on the
    bundled arm and the longest filter time that keeps the floor are the design's."""
    from afsmc.design.conditions import SLOWEST_BANDWIDTH, TIME_SCALE_SEPARATION
    from afsmc.design.paper import get_scenario
    from afsmc.design.sizing import RATE_FILTER_SAMPLES, design

    text = page("decisions.md")
    n = RATE_FILTER_SAMPLES
    assert f"`rate_filter_time`, by default {n} control periods ({n * 1e-4 * 1e3:g} ms at 10 kHz" in text
    assert f"{n * 1e-3 * 1e3:g} ms at 1 kHz)" in text and f"$h/(\\tau_f + h) = 1/{n + 1}$" in text
    separation = f"{TIME_SCALE_SEPARATION:g}"
    assert f"$\\lambda \\le {separation}\\,\\omega_j$ on every joint" in text
    assert f"first against ${separation}\\,\\rho/T$" in text and f"against ${separation}\\,\\omega_j$" in text
    floor = f"$10^{{{round(math.log10(SLOWEST_BANDWIDTH))}}}$ rad/s"
    assert f"lies between {floor} (the floor of the" in text
    plan = design(RobotModel.planar_arm(), get_scenario("tracking"))
    cap = TIME_SCALE_SEPARATION * plan.loop_gain / plan.control_dt
    assert f"(at most $2 K_d \\cdot {cap:.0f}$ = {2 * cap:.0f})" in text
    longest = TIME_SCALE_SEPARATION / (4 * SLOWEST_BANDWIDTH)
    assert f"so $\\tau \\le {longest:g}$ s keeps the floor of {floor}" in text


def test_decisions_md_magnitude_limits() -> None:
    """The largest magnitude a user may give, the encoder's largest noise and step and its finest
    step, and the velocity noise's limit are afsmc.core.validation's and DigitalLoop's."""
    import inspect

    from afsmc.core.validation import MAX_MAGNITUDE
    from afsmc.model.digital_loop import FINEST_STEP, MAX_POSITION_ERROR, MAX_VELOCITY_ERROR
    from afsmc.simulation.simulator import simulate

    text = page("decisions.md")
    assert f"is at most $10^{{{round(math.log10(MAX_MAGNITUDE))}}}$ (`MAX_MAGNITUDE`)" in text
    assert math.pi == MAX_POSITION_ERROR and "noise and step are at most $\\pi$ rad" in text
    bits = round(math.log2(2 * math.pi / FINEST_STEP))
    assert f"least $2\\pi/2^{{{bits}}}$ (finer, a double" in text and bits == 52
    speed = inspect.signature(simulate).parameters["max_speed"].default
    assert speed == MAX_VELOCITY_ERROR
    assert (
        f"noise is at most {MAX_VELOCITY_ERROR:g} rad/s, the speed at which a run counts as diverged" in text
    )


def test_decisions_md_default_set_table_is_the_sets() -> None:
    """decisions.md's table of the default uncertainty set gives each range of UncertaintySet(), the
    friction's speed margin, and the lightest plant's factor that the loop-gain rule uses."""
    from afsmc.design.torque_set import FRICTION_SPEED_MARGIN
    from afsmc.model.uncertainty_set import UncertaintySet

    default, raw = UncertaintySet(), (DOCS / "decisions.md").read_text(encoding="utf-8")
    rows = dict(re.findall(r"^\| `(\w+)`[^|]* \| ([0-9.]+(?: – [0-9.]+)?) \|", raw, flags=re.M))
    assert {"payload_share", "mass_scale", "inertia_scale", "friction_scale", "actuator_lag"} <= set(rows)
    for name, text in rows.items():
        value = getattr(default, name)
        expected = f"{value:g}" if isinstance(value, float) else " – ".join(f"{v:g}" for v in value)
        assert text == expected, name
    text = page("decisions.md")
    assert f"friction at its largest scale and {FRICTION_SPEED_MARGIN:g} times the top speed" in text
    lightest = default.mass_scale[0] * min(1.0, default.inertia_scale[0])
    assert f"$a_{{\\min}}\\min(1, b_{{\\min}})$ ({lightest:g} by default, as before)" in text


def test_decisions_md_loop_gain_and_estimator_grid() -> None:
    """The loop gain d^d/(d+1)^(d+1) whose slowest mode does not oscillate, at 0, 1 and 2 samples of
    delay, the filter times and the observer's bandwidth steps the design tries are the formula's and
    the design's."""
    from afsmc.design.noise import FILTER_PERIODS, OBSERVER_STEP

    gains = [Fraction(d**d, (d + 1) ** (d + 1)) for d in range(3)]
    text = page("decisions.md")
    assert (
        f"$d^d/(d+1)^{{d+1}}$: {gains[0]} without delay, {gains[1]} with one sample, {gains[2]} with two"
        in text
    )
    doubling = [0.0, *(2.0**k for k in range(9))]
    assert list(FILTER_PERIODS) == doubling
    assert f"(filter time over 0, 1, 2, 4, …, {FILTER_PERIODS[-1]:g} control periods" in text
    assert pytest.approx(2**0.25) == OBSERVER_STEP and "in steps of $2^{1/4}$" in text


def test_decisions_md_bound_grids_and_passes() -> None:
    """The prediction step and its samples per radian, the disturbance's fastest sine, the kernel's
    substeps and memory, the rectangle grid, the supervisor's slack, passes and grid are the
    bound's constants."""
    from afsmc.design.error_bounds import PASSES, SUPERVISOR_GRID
    from afsmc.design.layer_bounds import SUPERVISOR_SLACK
    from afsmc.design.layer_model import (
        KERNEL_SUBSTEPS,
        MEMORY,
        PREDICTION_STEP,
        RECTANGLE_STEP,
        SAMPLES_PER_RADIAN,
    )
    from afsmc.design.sliding_dynamics import DISTURBANCE_RATE_PER_PEAK
    from afsmc.model.uncertainty import PAPER_PEAK, SHAPE_SINES

    text = page("decisions.md")
    step = f"{PREDICTION_STEP * 1e3:g}"
    assert (
        f"$h = \\lfloor\\min({step}\\text{{ ms}},\\ 1/({SAMPLES_PER_RADIAN:g}\\,\\omega))/T\\rfloor\\,T$"
        in text
    )
    fastest = max(frequency for _, frequency, _ in SHAPE_SINES)
    assert f"or the disturbance's fastest sine ({fastest:g} rad/s)" in text
    assert f"(by the trapezoid on {KERNEL_SUBSTEPS}" in text
    assert f"$g$ is dropped after {MEMORY:g} time constants of its slowest pole" in text
    assert f"it stays on a grid of at most {RECTANGLE_STEP * 1e3:g} ms (`rectangle_grid`)" in text
    slack = f"{SUPERVISOR_SLACK:g}"
    assert f"for errors up to {slack} times the bound (and error rates up to {slack} times theirs)" in text
    assert f"If it does not settle in {PASSES} passes" in text
    assert (
        f"$|e| \\le {slack}$ times the bound and every $c/C$ of its universe (steps of 1/{SUPERVISOR_GRID}"
        in text
    )
    rate = sum(amplitude * frequency for amplitude, frequency, _ in SHAPE_SINES)
    assert pytest.approx(rate / PAPER_PEAK) == DISTURBANCE_RATE_PER_PEAK


def test_decisions_md_certificate_and_outcome_settings() -> None:
    """The fixed point's radius limit, the knots of the set's slopes, the noise bound's confidence,
    the certificate's tolerance, what `ok` asks of a run and the matrix's tighter column are the
    code's."""
    from afsmc.design.error_bounds import KNOTS, PASSES
    from afsmc.design.layer_bounds import FIXED_POINT_LIMIT, SUPERVISOR_SLACK
    from afsmc.design.layer_model import INERTIA_KNOTS
    from afsmc.design.noise_error import EXCEEDANCE
    from afsmc.design.targets import DesignTargets
    from afsmc.experiments.robot_matrix import TOLERANCE
    from afsmc.simulation.outcome import TrackingCheck

    check = TrackingCheck()
    confidence = f"{100 * (1 - EXCEEDANCE):g} % confidence for the whole run"
    assert not unquoted(
        "decisions.md",
        f"When $M$'s spectral radius reaches {FIXED_POINT_LIMIT:g} there is no",
        f"($J$ at {INERTIA_KNOTS} knots, interpolated;",
        f"along the motion ({KNOTS}",
        f"the box starts at {SUPERVISOR_SLACK:g} times the bound without $R$ and grows to",
        f"until the bound stays within the box (then the error stays in the box, so $R$ within its "
        f"slope there), at most {PASSES} times",
        f"quantile of ${100 * EXCEEDANCE:g}\\,\\%/N$: {confidence}",
        f"within `targets.tolerance`, {DesignTargets().tolerance:g} rad, `--tolerance`",
        f"(`settle_fraction` {check.settle_fraction:g}, the reaching phase",
        f"most `tolerance` {check.tolerance:g} rad, no joint left its position limits",
        f"more than `saturation_share` {percent(check.saturation_share)} of the time",
        f"`afsmc matrix` applies a tighter {TOLERANCE:g} rad tracking column",
    )


def test_decisions_md_starts_spectrum_and_limits() -> None:
    """The paper scenarios' starts on the planar arm, the spectrum's example length and its taper,
    the log rate against the physics rate, and the arm's stated limits are what the trajectories,
    the metrics, the CLI and the URDF give."""
    import inspect

    from afsmc import run_scenario
    from afsmc.analysis.metrics import CUTOFF
    from afsmc.analysis.spectrum import TAPER_CYCLES
    from afsmc.design.paper import get_scenario
    from afsmc.model.trajectories import sample

    robot, text = RobotModel.planar_arm(), page("decisions.md")
    q, dq, ddq = sample(get_scenario("tracking").trajectory(robot), np.zeros(1))
    assert np.allclose(q, 1.0) and np.allclose(dq, 0.0) and np.allclose(ddq, -(np.pi**2))
    assert "$q(0) = q_d(0) = 1$ rad on each joint" in text and "$\\ddot q_d(0) = -\\pi^2$ rad/s²" in text
    (pick,) = sample(get_scenario("pick-place").trajectory(robot), np.zeros(1))[0]
    assert np.allclose(pick, 1 + np.tanh(10)) and round(float(pick[0])) == 2
    assert "$q_d(0) = 1 + \\tanh(10) \\approx 2$ rad: a 2 rad initial error" in text
    step = inspect.signature(run_scenario).parameters["dt"].default
    samples = round(32 / step) + 1
    assert samples == 3 * 11 * 9697 and f"({samples:,} = 3 · 11 · 9697 for 32 s at".replace(",", " ") in text
    ramp = f"$n_c$ = `TAPER_CYCLES` = {TAPER_CYCLES} periods of the cutoff $f_c$, {TAPER_CYCLES / CUTOFF:g} s"
    assert ramp in text and f"`cutoff` = {CUTOFF:g} Hz" in text
    log_rate = float(str(option_default("run", "--log-rate")))
    assert f"`.npz` at {log_rate / 1e3:g} kHz (`--log-rate`)" in text and log_rate * step == pytest.approx(
        0.1
    )
    assert f"a tenth of the bytes at the default {1e-3 / step:g} kHz physics" in text
    (high,), (speed,), (effort,) = (
        set(np.abs(x)) for x in (robot.position_limits[1], robot.velocity_limit, robot.effort_limit)
    )
    assert high == pytest.approx(np.pi) and f"states ±π rad, {speed:g} rad/s and {effort:g} N·m" in text


def test_decisions_md_tapered_shares_are_the_record() -> None:
    """The tapered high-frequency shares of the paper's AFSMC runs that decisions.md quotes are
    those of docs/data/results.json, to the three digits quoted."""
    import json

    text = page("decisions.md")
    paper = json.loads((DOCS / "data" / "results.json").read_text(encoding="utf-8"))["paper"]
    tracking, pick = (paper[name]["afsmc"]["high_frequency_fraction"] for name in ("tracking", "pick-place"))
    quoted = re.search(r"tapered they are (.+?) and (.+?)\. ", text)
    assert quoted is not None
    for values, words in zip((tracking, pick), quoted.groups(), strict=True):
        numbers = [
            float(m[0]) * 10 ** int(m[1]) if m[1] else float(m[0])
            for m in re.findall(r"([\d.]+)(?:\\cdot10\^\{(-?\d+)\})?", words)
        ]
        np.testing.assert_allclose(numbers, values, rtol=5e-3)


def test_decisions_md_envelope_columns_are_the_run_figures() -> None:
    """The "about 500 envelope columns per axes" of `afsmc run`'s figure are COLUMNS_PER_PIXEL times
    its axes' width in pixels (3 and 7 joints alike), and a log at the default rate has more samples
    than that over the shortest paper scenario (so the figure is the full-rate one)."""
    import matplotlib

    matplotlib.use("Agg")
    from test_result import synthetic

    from afsmc.analysis.plotting import COLUMNS_PER_PIXEL, plot_overview, pyplot
    from afsmc.design.paper import get_scenario

    columns = set()
    for joints in (3, 7):
        figure = plot_overview(synthetic(joints=joints))
        columns |= {round(COLUMNS_PER_PIXEL * axes.bbox.width, -2) for axes in figure.axes}
        pyplot().close(figure)
    (about,) = columns
    assert f"enough for the figure (about {about:.0f} envelope columns per axes)" in page("decisions.md")
    log_rate = float(str(option_default("run", "--log-rate")))
    shortest = min(get_scenario(name).duration for name in ("tracking", "pick-place"))
    assert log_rate * shortest > about


def test_decisions_md_timing_credit_on_the_planar_pick_and_place() -> None:
    """decisions.md's timing term on the planar arm's pick-and-place from home (negative: a credit,
    the transient and the motion peaking apart) is AFSMC's certificate's."""
    from afsmc.design.certificate import certify
    from afsmc.design.paper import get_scenario
    from afsmc.design.sizing import design

    plan = design(RobotModel.planar_arm(), get_scenario("pick-place"))
    assert plan.scenario.start == "home"
    timing = certify(plan, "afsmc", only=True).bounds["afsmc"].terms["timing"]
    assert np.all(timing < 0.0)
    values = ", ".join(f"${x:.4f}$" for x in timing)
    assert f"(planar pick-and-place from home: {values} rad)" in page("decisions.md")


def test_the_papers_gains_the_pages_quote_are_the_presets() -> None:
    """The paper's K_f = 5000 N·m and K_r = 15000 N·m (tracking) and 5500 N·m (pick-and-place) the
    pages quote are the paper presets' values."""
    from afsmc.design.paper import get_scenario

    tracking, pick = (get_scenario(name).paper for name in ("tracking", "pick-place"))
    assert tracking is not None and pick is not None
    k_f, k_r = f"{tracking.k_f:g}", f"{tracking.k_r:g}"
    assert f"The paper's gains: $K_f = {k_f}$ N·m (tracking), ${pick.k_f:g}$ N·m" in page("theory.md")
    assert f"the paper's gains ($K_f = {k_f}$, $K_r = {k_r}$ N·m)" in page("decisions.md")
    assert f"the paper's $K_f = {k_f}$ and $K_r = {k_r}$ N·m made the 10 kHz loop unstable" in page(
        "robot.md"
    )
    assert f"(`design()` is unchanged: K_r = {k_r}, K_f = {k_f} on the paper's arm)" in page("leaderboard.md")
    assert f"The paper's numbers were hand-set for one arm: $K_f = {k_f}$ N·m" in page("byo_robot.md")


def test_the_disturbance_peak_supervisor_universes_and_super_twisting_range_are_the_codes() -> None:
    """decisions.md's largest value of the paper's disturbance after 1 s (89.1 N·m, 3 % below the sum
    of its amplitudes, the "peak"), theory.md's derived supervisor universes E on the paper's
    tracking design, and leaderboard.md's super-twisting b_min of joint 3 (on the set's plants,
    on the nominal model, and with the inertia error alone) are what the code computes."""
    from afsmc import get_scenario
    from afsmc.design.sizing import design
    from afsmc.design.sliding_dynamics import sliding_dynamics
    from afsmc.model.uncertainty import PAPER_PEAK, PaperDisturbance

    disturbance = PaperDisturbance()
    largest = max(float(disturbance.value(t)) for t in np.arange(1.0, 40.0, 1e-4))
    decisions = re.sub(r"\s+", " ", page("decisions.md"))
    assert (
        f"the signal itself reaches {largest:.1f} N·m" in decisions
        and f"{PAPER_PEAK:g} being the sum" in decisions
    )
    assert f"is {100 * (1.0 - largest / PAPER_PEAK):.0f} % on the safe side" in decisions
    plan = design(RobotModel.planar_arm(), get_scenario("tracking"), 1e-4)
    universes = ", ".join(f"{e:.2g}" for e in plan.error_scale)
    assert f"$E$ = {universes} rad" in re.sub(r"\s+", " ", page("theory.md"))
    low = sliding_dynamics(plan).coefficient_low[2]
    nominal = float(plan.gains.kd[2] * np.min(plan.inverse_diagonal[:, 2]))
    widened = nominal / (1.0 + 0.1)  # the default set's masses, ±10 %
    board = re.sub(r"\s+", " ", page("leaderboard.md"))
    assert (
        f"joint 3's b_min is {low:.1f}, against {nominal:.1f} on the nominal model and {widened:.1f}" in board
    )
