"""The layer model computes what the bounds read at the late samples alone, and each once: the same
numbers as the whole grid gives (issue 28)."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc import design, get_scenario
from afsmc.design.bounds import impulse_response
from afsmc.design.certificate import certify
from afsmc.design.grid_filters import CausalFilter, joint_max
from afsmc.design.layer_model import LayerModel
from afsmc.model.digital_loop import DigitalLoop
from afsmc.model.registry import load_robot
from afsmc.model.uncertainty import SHAPE_STEPS


@pytest.fixture(scope="module")
def model() -> LayerModel:
    """The layer model of the planar arm's tracking design over 3 s."""
    plan = design(load_robot("planar_3dof"), get_scenario("tracking").with_changes(duration=3.0))
    return LayerModel(plan)


def test_joint_max_is_numpys_max_over_every_axis_but_the_joints() -> None:
    """joint_max equals np.max over all axes but the last, bit for bit, NaN and signed zeros included."""
    rng = np.random.default_rng(3)
    for shape in ((7, 3), (4, 51, 6), (2, 3, 5, 2)):
        values = rng.standard_normal(shape)
        assert np.array_equal(joint_max(values), np.max(values, axis=tuple(range(len(shape) - 1))))
    values = rng.standard_normal((40, 3))
    values[5, 1] = np.nan
    values[:, 2] = -0.0
    expected = np.max(values, axis=0)
    assert np.array_equal(joint_max(values), expected, equal_nan=True)
    assert np.signbit(joint_max(values)[2]) == np.signbit(expected[2])


def test_the_late_kernel_is_g_at_the_late_samples(model: LayerModel) -> None:
    """late_kernel is g on the whole grid restricted to the samples after the settling time."""
    assert np.array_equal(model.late_kernel, model.impulse(model.times)[model.late])
    assert model.late_kernel.shape[0] < model.times.size


def test_g_of_joints_with_the_same_gains_is_each_joints_own_to_the_bit(model: LayerModel) -> None:
    """impulse, which computes g once for joints of equal gains, gives every joint the bytes of its
    own impulse_response (the planar arm's joints share their gains)."""
    gains = model.plan.gains
    assert len(set(zip(gains.kp, gains.ki, gains.kd, strict=True))) < gains.kp.size
    g = model.impulse(model.times)
    for j, (kp, ki, kd) in enumerate(zip(gains.kp, gains.ki, gains.kd, strict=True)):
        own = impulse_response(1, kp, ki, kd, model.times) / kd
        assert np.ascontiguousarray(g[:, j]).tobytes() == own.tobytes()


def test_the_steps_at_the_late_samples_are_their_extremes_over_every_shift_of_the_grid(
    model: LayerModel,
) -> None:
    """What the steps add at each late sample is the min and max over every shift the grid holds of
    the steps' sum, each from the response at its age (nothing before it comes)."""
    low_shift, high_shift = model.plan.uncertainty_set.disturbance_shift
    h, count = model.step, model.times.size
    width = round((high_shift - low_shift) / h)
    assert width > 0  # a range of shifts, not one
    response = np.random.default_rng(5).standard_normal((count, model.plan.robot.nv))
    first = SHAPE_STEPS[0][1]
    sums = []
    for shift in range(width + 1):
        total = np.zeros_like(response)
        for height, time in SHAPE_STEPS:
            come = round((first + low_shift) / h) + shift + round((time - first) / h)
            if come < count:  # a step that comes after the run adds nothing
                total[come:] += height * response[: count - come]
        sums.append(total[model.late])
    low, high = model._step_extremes(response)
    assert np.allclose(low, np.min(sums, axis=0), rtol=1e-13, atol=1e-13)
    assert np.allclose(high, np.max(sums, axis=0), rtol=1e-13, atol=1e-13)
    assert low.shape == (np.count_nonzero(model.late), model.plan.robot.nv)


def test_the_late_errors_are_kept_per_layer_slope_and_order_as_a_fresh_model_computes_them(
    model: LayerModel,
) -> None:
    """Asked for slope A, then B, then A again, the motion and disturbance errors are what a fresh
    model gives for each (a kept value is never another slope's), and read-only."""
    a = 0.5 / model.plan.k_f * model.plan.surface_scale
    b = 1.5 * a
    asked = [(r, order) for r in (a, b, a) for order in (0, 1, 2)]
    kept = {
        (r.tobytes(), order): (model.motion_errors(r, order), model.disturbance_errors(r, order))
        for r, order in asked
    }
    fresh = LayerModel(model.plan)
    for r, order in asked:
        motion, disturbance = kept[r.tobytes(), order]
        assert np.array_equal(motion, fresh.motion_errors(r, order))
        assert np.array_equal(disturbance, fresh.disturbance_errors(r, order))
        assert not motion.flags.writeable and not disturbance.flags.writeable
    assert model.motion_errors(a, 1) is model.motion_errors(a, 1)
    assert not np.array_equal(model.motion_errors(a), model.motion_errors(b))


def _complex_impulse(order: int, kp: float, ki: float, kd: float, t: np.ndarray) -> np.ndarray:
    """K_d g by complex exponentials: (r₁^k e^{r₁t} − r₂^k e^{r₂t})/(r₁ − r₂), or the double pole's limit."""
    r1, r2 = np.roots([kd, kp, ki]).astype(complex)
    if abs(r1 - r2) < 1e-9 * max(abs(r1), 1.0):
        r = 0.5 * (r1 + r2)
        return np.asarray(((1.0 + r * t) if order else t) * np.exp(r * t)).real
    return np.asarray((r1**order * np.exp(r1 * t) - r2**order * np.exp(r2 * t)) / (r1 - r2)).real


@pytest.mark.parametrize(
    ("kp", "ki", "kd"),
    [(15.0, 12.5, 1.0), (40.0, 400.0, 1.0), (2.0, 50.0, 1.5), (3.0, 0.5, 0.2)],
    ids=["real poles", "double pole", "complex pair", "slow real poles"],
)
def test_the_impulse_response_in_real_arithmetic_is_the_complex_exponentials(
    kp: float, ki: float, kd: float
) -> None:
    """g in real arithmetic matches the complex exponentials within 1e-14 of its peak, both numerators."""
    t = np.linspace(0.0, 30.0, 20001)
    for order in (0, 1):
        expected = _complex_impulse(order, kp, ki, kd, t)
        got = impulse_response(order, kp, ki, kd, t)
        assert np.max(np.abs(got - expected)) <= 1e-14 * np.max(np.abs(expected))


@pytest.mark.parametrize("length", [40, 300], ids=["short kernel", "kernel as long as the signal"])
def test_a_filter_from_a_start_is_the_whole_filter_there_and_nan_before(length: int) -> None:
    """CausalFilter from sample ``start`` on equals the whole signal's filter there (the shorter
    circular convolution wraps only past the signal), and is NaN before it."""
    rng = np.random.default_rng(7)
    kernel = rng.standard_normal((length, 3))
    signal = rng.standard_normal((300, 3))
    signal[:20] *= 1e3  # large early inputs: the outputs from start on that see them must keep them
    whole = CausalFilter(kernel, 0.01)(signal)
    for start in (1, 150, 280, 299):
        part = CausalFilter(kernel, 0.01)(signal, start)
        assert np.all(np.isnan(part[:start]))
        assert np.allclose(part[start:], whole[start:], rtol=0.0, atol=1e-12 * np.max(np.abs(whole)))


def test_no_bound_reads_a_sample_its_filters_left_out() -> None:
    """Every term of every bounded controller's bound is a number, ideal loop over 12 s and
    realistic over 2 s: a term that read a sample before a filter's start would be NaN."""
    realistic = DigitalLoop(noise_q=1e-5, delay=1, velocity="observer", seed=2)
    for loop, dt, duration in ((None, 1e-4, 12.0), (realistic, 1e-3, 2.0)):
        scenario = get_scenario("pick-place").with_changes(duration=duration)
        certificate = certify(design(load_robot("planar_3dof"), scenario, dt, loop))
        bounded = {name: bound for name, bound in certificate.bounds.items() if bound.bounded}
        assert {"ctc", "fsmc"} <= set(bounded)
        for name, bound in bounded.items():
            for term, values in bound.terms.items():
                assert np.all(np.isfinite(values)), (name, term, values)
