"""Terms of the error bound over the set: the disturbance through |g| by its shape, the start's reaching,
Δ's change with the state in the sampled loop and its rest."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from afsmc import design, get_scenario
from afsmc.design import layer_bounds
from afsmc.design.bounds import impulse_response, surface_to_error_gain
from afsmc.design.certificate import certify
from afsmc.design.error_bounds import ErrorBound, SetDynamics
from afsmc.design.grid_filters import CausalFilter
from afsmc.design.layer_bounds import fixed_point
from afsmc.design.layer_model import LayerModel, torque_corners
from afsmc.design.loop_model import LoopModel
from afsmc.design.one_shift import OneShift
from afsmc.design.state_slopes import state_slopes
from afsmc.design.worst_cases import model_worst_cases
from afsmc.experiments.campaign.settings import ExecutionSettings
from afsmc.model.digital_loop import OBSERVED_VELOCITY
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.registry import load_robot
from afsmc.model.robot import RobotModel
from afsmc.model.trajectories import sample
from afsmc.model.uncertainty import PaperDisturbance, paper_disturbance_shapes
from afsmc.verification.falsifier import falsify, plan_search
from afsmc.verification.report import broken_runs
from afsmc.verification.runs import FalsifySetup, late_error, nominal_design, simulate_trial
from afsmc.verification.trials import Trial

#: How closely the hold weights on the 5 ms grid give the exact convolution, of its largest value.
HOLD_AGREEMENT = 1e-4
#: How far off the motion the states of the Taylor test go: (position [rad], velocity [rad/s]).
STATE_SPREADS = ((0.05, 0.15), (0.3, 0.9), (0.6, 1.8))
#: How closely the sampled loop's model with J predicts a plant's late max |e| (relative).
PREDICTION_AGREEMENT = 0.05
#: How closely every bound the certificate solves for is a fixed point of its map (relative).
FIXED_POINT_AGREEMENT = 1e-9


def _setup(base: str, duration: float) -> tuple[FalsifySetup, ErrorBound]:
    """A search setup on the planar arm with AFSMC's bound, and that bound."""
    table = {"base": base, "duration": duration}
    draft = FalsifySetup(table, "planar_3dof", None, 1e-4, 1e-4, "euler", {}, "afsmc", (), 0.0)
    bound = certify(nominal_design(draft), "afsmc", only=True).bounds["afsmc"]
    assert bound.bounded, bound.reason
    setup = FalsifySetup(
        table, "planar_3dof", None, 1e-4, 1e-4, "euler", {}, "afsmc", tuple(bound.total), bound.settle_time
    )
    return setup, bound


def _afsmc_layer(
    base: str, duration: float
) -> tuple[FalsifySetup, ErrorBound, SetDynamics, np.ndarray, np.ndarray]:
    """:func:`_setup`, the set's dynamics of its design, and the middle and half the range of S/K
    that AFSMC's bound takes."""
    setup, bound = _setup(base, duration)
    dyn = SetDynamics(nominal_design(setup))
    low, high = bound.gain_range or (dyn.plan.k_f, dyn.plan.k_f)
    middle, spread = layer_bounds.layer_ratios(dyn.plan.surface_scale, low, high)
    return setup, bound, dyn, middle, spread


def test_the_disturbance_through_g_stays_within_its_swing_at_every_shift_and_below_its_peak() -> None:
    """∫|g||τ_d(t − φ − τ)|dτ over the late samples, for shifts across the set, never exceeds the
    disturbance swing, which is below the old peak · ‖g‖₁."""
    setup, _ = _setup("tracking", 1.0)
    dyn = SetDynamics(nominal_design(setup))
    layer, stated = dyn.layer, dyn.plan.uncertainty_set
    swing = dyn.disturbance_swing
    for shift in np.linspace(*stated.disturbance_shift, 7):
        signal = PaperDisturbance(stated.disturbance_scale[1], delay=shift).sample(layer.times, 3)
        through = layer.magnitude_filter(np.abs(signal * layer.basis.disturbance))[layer.late]
        assert np.all(np.max(through, axis=0) <= swing * (1.0 + 1e-9))
    gains = dyn.plan.gains
    peak = stated.disturbance_scale[1] * layer.basis.disturbance * PaperDisturbance().bound()
    assert np.all(swing < peak * surface_to_error_gain(gains.kp, gains.ki, gains.kd))


def test_a_start_off_the_motion_stays_within_the_bound_its_reaching_term_allows() -> None:
    """Pick-and-place from home (2 rad off), 3 s: the set's heaviest and lightest corners stay within
    the bound after the settling time, and would not without its reaching term."""
    setup, bound = _setup("pick-place", 3.0)
    assert np.all(bound.terms["transient"] > 0.0)
    heaviest = nominal_design(setup).uncertainty_set.payload[1]
    for mass, payload in ((1.1, heaviest), (0.9, 0.0)):
        trial = Trial(0, "corner", mass, 1.0, payload, 1.0, 1.0, 0.0, 1.0, 0, 0, 0.0)
        error = late_error(simulate_trial(setup, trial), setup.settle_time, len(setup.bound))
        assert np.all(error <= np.asarray(setup.bound)), (error, setup.bound)
        assert np.any(error > bound.total - bound.terms["transient"])


def test_the_layer_filter_is_the_convolution_integral_on_a_grid_five_times_coarser() -> None:
    """G * x on the 5 ms prediction grid (hold weights) matches ∫ g(τ) x(t − τ) dτ by the trapezoid on
    a 0.0625 ms grid within 1e-4 of its largest, where the rectangle sum over g's samples is 3e-3 off."""
    plan = design(load_robot("planar_3dof"), get_scenario("tracking").with_changes(duration=2.0))
    layer = LayerModel(plan)
    assert layer.step == 5e-3

    def signal(t: np.ndarray) -> np.ndarray:
        return np.outer(np.sin(3.0 * t) + 0.5 * t, np.ones(3))

    filtered = layer.filter(signal(layer.times))
    rectangle = CausalFilter(layer.impulse(layer.times), layer.step)(signal(layer.times))
    gains = plan.gains
    for k in (100, 250, 400):
        tau = np.linspace(0.0, layer.times[k], 40 * 2 * k + 1)
        g = np.column_stack(
            [
                impulse_response(1, a, b, c, tau) / c
                for a, b, c in zip(gains.kp, gains.ki, gains.kd, strict=True)
            ]
        )
        exact = np.trapezoid(g * signal(layer.times[k] - tau), tau, axis=0)
        scale = np.max(np.abs(exact))
        assert np.max(np.abs(filtered[k] - exact)) <= HOLD_AGREEMENT * scale
        assert np.max(np.abs(rectangle[k] - exact)) >= 3e-3 * scale


def test_the_state_slopes_leave_a_rest_within_their_taylor_allowance_and_a_flipped_sign_would_not() -> None:
    """Planar pick-and-place at the set's inertial corners, states up to 0.6 rad and 1.8 rad/s off the
    motion: Δ(x) − Δ(x_d) + J δ stays within (½ H δ̄ + ⅙ T δ̄ δ̄)|δ| (the model term's rest for the
    loop with J in it); with J's sign flipped the rest is many times that allowance."""
    setup, _ = _setup("pick-place", 3.0)
    plan = nominal_design(setup)
    robot, n = plan.robot, plan.robot.nv
    second, third = SetDynamics(plan).curvature
    knots = np.linspace(0.0, plan.scenario.duration, 9)  # among SetDynamics' 41 knots
    slopes = state_slopes(robot, plan.trajectory, knots)
    q, v, a = sample(plan.trajectory, knots)
    rng = np.random.default_rng(0)
    within, flipped = 0.0, 0.0
    for case in dict.fromkeys(
        (c.mass_scale, c.inertia_scale, c.payload) for c in plan.uncertainty_set.corners()
    ):
        plant = robot.perturbed(ModelMismatch(case[0], case[2], inertia_scale=case[1]))
        jacobian = slopes.of(*case)

        def delta(x: np.ndarray, y: np.ndarray, z: np.ndarray, plant: RobotModel = plant) -> np.ndarray:
            return plant.inverse_dynamics(x, y, z) - robot.inverse_dynamics(x, y, z)

        for position, velocity in STATE_SPREADS:
            box = np.r_[np.full(n, position), np.full(n, velocity)]
            allowance = 0.5 * second @ box + third @ box @ box / 6.0
            for k in range(knots.size):
                for d in rng.uniform(-1.0, 1.0, (10, 2 * n)) * box:
                    change = delta(q[k] - d[:n], v[k] - d[n:], a[k]) - delta(q[k], v[k], a[k])
                    allowed = allowance @ np.abs(d)
                    within = max(within, float(np.max(np.abs(change + jacobian[k] @ d) / allowed)))
                    flipped = max(flipped, float(np.max(np.abs(change - jacobian[k] @ d) / allowed)))
    assert within <= 1.0 < 5.0 < flipped, (within, flipped)


REALISTIC = OBSERVED_VELOCITY.table()


def _realistic(controller: str, duration: float) -> FalsifySetup:
    """Planar tracking on the realistic loop (1 kHz, noisy 16-bit encoder, one-sample delay, observer)
    with ``controller``'s bound."""
    draft = FalsifySetup(
        {"base": "tracking", "duration": duration}, "planar_3dof", None, 1e-3, 1e-3, "euler", REALISTIC,
        controller, (), 0.0,
    )  # fmt: skip
    bound = certify(nominal_design(draft), controller, only=True).bounds[controller]
    assert bound.bounded, bound.reason
    return replace(draft, bound=tuple(bound.total), settle_time=bound.settle_time)


def test_the_loop_with_the_state_in_it_predicts_a_plant_of_the_set_and_without_it_does_not() -> None:
    """FSMC (a fixed gain), planar tracking, realistic loop, no disturbance nor noise: at three inertial
    corners the sampled loop's model with J in it gives each joint's late max |e| of the simulated
    plant within 5 %; without J it is more than 5 % off on some joint (J's sign and place matter)."""
    setup = _realistic("fsmc", 2.0)
    plan = nominal_design(setup)
    with_state = LoopModel(plan, plan.k_f / plan.surface_scale, setup.settle_time)
    without = LoopModel(plan, plan.k_f / plan.surface_scale, setup.settle_time, state=False)
    heaviest = plan.uncertainty_set.payload[1]
    off = []
    for mass, payload in ((1.1, heaviest), (0.9, 0.0), (1.1, 0.0)):
        trial = Trial(0, "corner", mass, 1.0, payload, 1.0, 0.0, 0.0, 0.0, 0, 1, 0.0)
        simulated = late_error(simulate_trial(setup, trial), setup.settle_time, len(setup.bound))
        for model in (with_state, without):
            r = model.responses[mass, 1.0, payload]
            predicted = np.max(np.abs(r["inertia"] + r["friction"])[model.late], axis=0)
            off.append(float(np.max(np.abs(predicted / simulated - 1.0))))
    assert max(off[0::2]) <= PREDICTION_AGREEMENT < max(off[1::2]), off


def test_the_realistic_loop_whose_model_has_the_state_in_it_is_not_broken_by_a_small_search(
    tmp_path: Path,
) -> None:
    """AFSMC, planar tracking, realistic loop: the bound from the loop with J in it and the rest of
    Taylor's expansion holds on the set's corners, random points and the optimizer's proposals."""
    setup = _realistic("afsmc", 1.0)
    search = plan_search(setup, 8)
    outcome = falsify(search, tmp_path, execution=ExecutionSettings(workers=1, batch_size=2), progress=None)
    assert len(outcome.table) == 8 and broken_runs(outcome.table) == [], outcome.table["worst_ratio"]


def test_the_bound_is_a_fixed_point_of_its_rest_where_the_rest_share_is_clamped_at_zero() -> None:
    """A rest growing with max(B − c, 0), as the rest's share of the bound does: the bound returned
    satisfies B = base + rest(B) exactly, for bounds below and above 1 rad (the chord from B = 0 by
    steps of 1 rad was above the map below 1 rad and below it above)."""
    slope = np.array([[0.3, 0.1], [0.05, 0.4]])
    for base in (np.array([0.004, 0.02]), np.array([1.5, 3.0])):
        clamp = 0.6 * base

        def rest(b: np.ndarray, clamp: np.ndarray = clamp, base: np.ndarray = base) -> np.ndarray:
            return 0.1 * base + slope @ np.maximum(b - clamp, 0.0)

        bound = fixed_point(base, rest)
        assert not isinstance(bound, int)
        assert np.allclose(bound, base + rest(bound), rtol=1e-12, atol=0.0), (bound, base + rest(bound))


def test_every_bound_the_certificate_solves_for_is_a_fixed_point_of_the_map_it_solves(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Planar tracking, realistic loop (the sampled loop's model and its box) and pick-and-place from
    home (the quasi-static model): at every bound the fixed points return, base + rest(B) = B."""
    solved: list[tuple[np.ndarray, np.ndarray]] = []

    def recorded(base: np.ndarray, rest: Callable[[np.ndarray], np.ndarray]) -> np.ndarray | int:
        bound = fixed_point(base, rest)
        if not isinstance(bound, int):
            solved.append((bound, base + rest(bound)))
        return bound

    monkeypatch.setattr(layer_bounds, "fixed_point", recorded)
    _realistic("afsmc", 1.0)
    _setup("pick-place", 3.0)
    assert len(solved) >= 4
    for bound, mapped in solved:
        assert np.allclose(mapped, bound, rtol=FIXED_POINT_AGREEMENT, atol=0.0), (bound, mapped)


def test_the_terms_taken_together_bound_a_plant_at_every_late_sample_and_their_peaks_apart_are_credited() -> (
    None
):
    """Pick-and-place from home, 3 s, the heaviest and the lightest corner: at every late grid sample
    |e| stays within that sample's layer, gain, sampling and transient terms plus the others (their
    sum at each sample, the disturbance at one shift in the layer and the gain terms, is a bound, the
    timing term's premise, and the same sums reversed in time are not); the transient peaks at the settling
    time and the motion later, so the timing term takes a credit on every joint."""
    setup, bound, dyn, middle, spread = _afsmc_layer("pick-place", 3.0)
    plan, layer = dyn.plan, dyn.plan.surface_scale
    low, high = bound.gain_range or (plan.k_f, plan.k_f)
    transient = layer_bounds.start_errors(dyn, layer, low, high)[0]
    model = dyn.layer
    terms = OneShift(dyn, middle, spread, spread * dyn.swings).terms()
    per_sample = terms + model.sampling_errors + transient
    constant = bound.total - np.max(per_sample, axis=0)  # lag, grid, model, noise
    assert np.all(bound.terms["timing"] < 0.0)
    others = sum(bound.terms[k] for k in ("lag", "grid", "model")) + bound.noise
    assert np.allclose(constant, others, rtol=1e-9)  # the timing term is max Σ − Σ max exactly
    times = model.times[model.late]
    heaviest = plan.uncertainty_set.payload[1]
    reversed_ratio = 0.0  # the same sums taken backwards in time: no bound
    for mass, payload in ((1.1, heaviest), (0.9, 0.0)):
        trial = Trial(0, "corner", mass, 1.0, payload, 1.0, 1.0, 0.0, 1.0, 0, 0, 0.0)
        result = simulate_trial(setup, trial)
        error = np.column_stack(
            [np.interp(times, result.t, np.abs(result.e[:, j])) for j in range(plan.robot.nv)]
        )
        assert np.all(error <= per_sample + constant), np.max(error / (per_sample + constant), axis=0)
        reversed_ratio = max(reversed_ratio, float(np.max(error / (per_sample[::-1] + constant))))
    assert reversed_ratio > 1.0, reversed_ratio


def test_the_terms_at_one_shift_are_the_largest_over_the_shifts_of_the_disturbance_filtered_at_each() -> None:
    """Pick-and-place from home, 3 s: at each late sample, the layer and gain terms with the
    disturbance at one shift (one_shift's sliding maximum over shape times) are at least those
    with the disturbance shifted and filtered afresh at every shift of the grid, by no more than
    twice what the sines owe to the start (once in the sliding maximum, once added) and half a
    step of |ḋ|, and below the terms with the
    disturbance apart (what the coupling buys)."""
    _, _, dyn, middle, spread = _afsmc_layer("pick-place", 3.0)
    model = dyn.layer
    signed = model.signed_motion_errors(middle)
    swings = spread * dyn.swings
    apart = (
        np.max(np.abs(signed) + swings, axis=0)
        + model.disturbance_errors(middle)
        + spread * dyn.disturbance_swing
    )
    terms = OneShift(dyn, middle, spread, swings).terms()
    upper, lower = np.max(signed + swings, axis=0), np.max(swings - signed, axis=0)
    fresh = np.full(terms.shape, -np.inf)
    for shift in model.shifts:
        d = _filtered_afresh(dyn, middle, shift)
        swing = spread * dyn.disturbance_swing_at(model.times[model.late] - shift)
        fresh = np.maximum(fresh, np.maximum(upper + d, lower - d) + swing)  # the largest scale
    fresh = np.maximum(fresh, np.maximum(upper, lower))  # no disturbance (the set's scale from 0)
    fresh = np.minimum(fresh, apart)
    _, _, owed = model.disturbance_by_shape_time(middle)
    slack = 0.5 * model.step * model.worst_disturbance_error(middle, 1)
    assert np.all(terms >= fresh - 1e-12 * np.max(np.abs(fresh))), np.min(terms - fresh)
    assert np.all(terms <= fresh + 2.0 * owed + slack + 1e-9 * np.max(fresh)), np.max(
        terms - fresh - 2.0 * owed - slack
    )
    assert np.max(apart - terms) > 0.02 * np.max(apart)  # 4.6 % here; 0 without the coupling


def _filtered_afresh(dyn: SetDynamics, middle: np.ndarray, shift: float) -> np.ndarray:
    """The disturbance's e at the set's largest scale and ``shift``, its shape shifted and filtered
    through the layer model's G (and observer) as a whole [late sample, joint] [rad]."""
    model = dyn.layer
    weight = dyn.plan.uncertainty_set.disturbance_scale[1] * model.basis.disturbance
    shape = weight * paper_disturbance_shapes(model.times - shift + 1e-9)[:, None]  # steps on the sample
    return np.asarray((middle * model.filter(shape, 0) - model.estimate(shape, 0))[model.late])


def test_the_model_worst_cases_are_plants_of_the_set_where_the_bounds_terms_are_largest() -> None:
    """Pick-and-place from home, 3 s: each joint's first model worst case carries the largest of
    the bound's per-sample terms (with the constant ones, the bound itself); the plant, scale and
    shift it names give that value when the disturbance is filtered afresh there (so it is where
    the terms peak, not only when); the cases of a joint are a half period of the fastest sine
    apart; and the search runs them after the corners."""
    setup, bound, dyn, middle, spread = _afsmc_layer("pick-place", 3.0)
    plan, layer = dyn.plan, dyn.plan.surface_scale
    cases = model_worst_cases(plan, "afsmc", bound, 3)
    assert [c.joint for c in cases] == [0, 0, 0, 1, 1, 1, 2, 2, 2]
    low, high = bound.gain_range or (plan.k_f, plan.k_f)
    model = dyn.layer
    constant = sum(bound.terms[k] for k in ("lag", "grid", "model")) + bound.noise
    transient = layer_bounds.start_errors(dyn, layer, low, high)[0]
    corners = torque_corners(plan.uncertainty_set)
    _, _, owed = model.disturbance_by_shape_time(middle)
    slack = 0.5 * model.step * model.worst_disturbance_error(middle, 1)
    for joint in range(3):
        mine = [c for c in cases if c.joint == joint]
        assert np.isclose(mine[0].value + constant[joint], bound.total[joint], rtol=1e-9)
        assert all(abs(a.shift - b.shift) >= np.pi / 20.0 for a in mine for b in mine if a is not b)
        for case in mine:
            sample = int(np.argmin(np.abs(model.times[model.late] - case.time)))
            corner = corners.index(
                replace(case.plant, disturbance_scale=plan.uncertainty_set.disturbance_scale[1])
            )
            scale = case.plant.disturbance_scale / plan.uncertainty_set.disturbance_scale[1]
            motion = model.signed_motion_errors(middle)[corner, sample, joint]
            d = scale * _filtered_afresh(dyn, middle, case.shift)[sample, joint]
            swing = spread[joint] * dyn.swings[corner, sample, joint]
            swing += (
                scale * spread[joint] * dyn.disturbance_swing_at(np.array([case.time - case.shift]))[0, joint]
            )
            there = abs(motion + d) + swing + model.sampling_errors[sample, joint] + transient[sample, joint]
            assert abs(there - case.value) <= 2.0 * owed[sample, joint] + slack[joint] + 1e-9 * case.value
    search = plan_search(setup, 40, bound)
    first = len(plan.uncertainty_set.corners())
    assert {t.phase for t in search.trials[:first]} == {"corner"}
    model_runs = search.trials[first : first + len(cases)]
    assert [(t.phase, t.plant, t.disturbance_shift) for t in model_runs] == [
        ("model", c.plant, c.shift) for c in cases
    ]
