"""Terms of the error bound over the set: the disturbance through |g| by its shape, the start's reaching."""

from __future__ import annotations

import numpy as np

from afsmc import design, get_scenario
from afsmc.design.bounds import impulse_response, surface_to_error_gain
from afsmc.design.certificate import certify
from afsmc.design.error_bounds import ErrorBound, SetDynamics
from afsmc.design.layer_model import CausalFilter, LayerModel
from afsmc.model.registry import load_robot
from afsmc.model.uncertainty import PaperDisturbance
from afsmc.verification.runs import FalsifySetup, late_error, nominal_design, simulate_trial
from afsmc.verification.trials import Trial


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
    rectangle = CausalFilter(layer.kernel, layer.step)(signal(layer.times))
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
        assert np.max(np.abs(filtered[k] - exact)) <= 1e-4 * scale
        assert np.max(np.abs(rectangle[k] - exact)) >= 3e-3 * scale
