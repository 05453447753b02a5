"""Bad inputs through the library: a specific afsmc exception that names the field and the value,
never a NaN result, a wrong field or an error of numpy, pathlib or Python from deep inside."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import afsmc
from afsmc.core.exceptions import AfsmcError, InvalidParameterError, UnknownNameError
from afsmc.model.uncertainty_set import UncertaintySet

NAN = float("nan")
ARM = afsmc.RobotModel.planar_arm()
SHORT = afsmc.get_scenario("tracking").with_changes(duration=0.2)
GAINS = afsmc.SurfaceGains.create(300.0, 250.0, 20.0, 3)
ZERO = np.zeros(3)


def _plan() -> afsmc.Design:
    return afsmc.design(ARM, SHORT, 1e-3)


def _tracking(trajectory: Callable[[float], tuple[Any, Any, Any]]) -> afsmc.Tracking:
    return afsmc.Tracking(ARM, afsmc.CallableTrajectory(trajectory, 3), GAINS)


def _run(tracking: afsmc.Tracking) -> afsmc.SimulationResult:
    law = afsmc.SlidingModeControl(tracking, 100.0)
    return afsmc.simulate(law, afsmc.PinocchioPlant(ARM), ZERO, 0.2)


def _no_samples() -> None:
    result = afsmc.run_scenario(SHORT, "ctc", dt=1e-3)
    names = ("q", "dq", "q_d", "dq_d", "e", "s", "tau", "gain", "u_r")
    afsmc.compute_metrics(
        afsmc.SimulationResult(t=result.t[:0], **{k: getattr(result, k)[:0] for k in names})
    )


def _later_shape(t: float) -> tuple[Any, Any, Any]:
    return (ZERO if t == 0.0 else ZERO[:2]), ZERO, ZERO


def _later_nan(t: float) -> tuple[Any, Any, Any]:
    return ZERO + (NAN if t > 0.05 else 0.0), ZERO, ZERO


# (id, call, exception, words the message must hold: the field and the value)
CASES: list[tuple[str, Callable[[], object], type[AfsmcError], tuple[str, ...]]] = [
    (
        "certify nan tolerance",
        lambda: afsmc.certify(_plan(), tolerance=NAN),
        InvalidParameterError,
        ("tolerance", "nan"),
    ),
    (
        "certify huge tolerance",
        lambda: afsmc.certify(_plan(), tolerance=1e9),
        InvalidParameterError,
        ("tolerance", "1000000000.0"),
    ),
    (
        "certify text tolerance",
        lambda: afsmc.certify(_plan(), tolerance="0.01"),
        InvalidParameterError,
        ("tolerance", "'0.01'"),
    ),
    (
        "certify unknown controller",
        lambda: afsmc.certify(_plan(), "afsmcc"),
        UnknownNameError,
        ("controller", "afsmcc"),
    ),
    (
        "gains negative",
        lambda: afsmc.SurfaceGains(np.array([-1.0] * 3), np.ones(3), np.ones(3)),
        InvalidParameterError,
        ("kp", "-1."),
    ),
    (
        "gains of two lengths",
        lambda: afsmc.SurfaceGains(np.ones(3), np.ones(3), np.ones(2)),
        InvalidParameterError,
        ("kd", "3 values"),
    ),
    (
        "quintic nan start",
        lambda: afsmc.QuinticTrajectory(ZERO, ZERO + 1, 1.0, t0=NAN),
        InvalidParameterError,
        ("t0", "nan"),
    ),
    (
        "callable not a function",
        lambda: afsmc.CallableTrajectory(5, 3),
        InvalidParameterError,
        ("function", "5"),
    ),
    (
        "callable text size",
        lambda: afsmc.CallableTrajectory(lambda t: (ZERO, ZERO, ZERO), "3"),
        InvalidParameterError,
        ("n", "'3'"),
    ),
    (
        "callable later shape",
        lambda: _run(_tracking(_later_shape)),
        InvalidParameterError,
        ("trajectory q_d", "at t = 0.0001 s", "0., 0."),
    ),
    (
        "callable later nan",
        lambda: _run(_tracking(_later_nan)),
        InvalidParameterError,
        ("trajectory q_d", "at t = 0.0501 s", "nan"),
    ),
    (
        "tracking of two joints",
        lambda: afsmc.Tracking(ARM, afsmc.CosineTrajectory(2, 0.1), GAINS),
        InvalidParameterError,
        ("trajectory q_d", "(2,)"),
    ),
    (
        "offsets of two joints",
        lambda: afsmc.AroundHome(ARM, afsmc.CosineTrajectory(2)),
        InvalidParameterError,
        ("trajectory q_d", "(2,)"),
    ),
    (
        "design factory of no motion",
        lambda: afsmc.design(ARM, SHORT.with_changes(trajectory=lambda r: 5)),
        InvalidParameterError,
        ("trajectory", "5"),
    ),
    (
        "design scenario name",
        lambda: afsmc.design(ARM, "tracking"),
        InvalidParameterError,
        ("scenario", "'tracking'"),
    ),
    (
        "design progress",
        lambda: afsmc.design(ARM, SHORT, 1e-3, progress=5),
        InvalidParameterError,
        ("progress", "5"),
    ),
    (
        "run dt too long",
        lambda: afsmc.run_scenario("tracking", "afsmc", duration=0.2, dt=1.0),
        InvalidParameterError,
        ("dt = 1 s", "0.2"),
    ),
    (
        "run scenario none",
        lambda: afsmc.run_scenario(None, "afsmc"),
        InvalidParameterError,
        ("scenario", "None"),
    ),
    (
        "run robot name",
        lambda: afsmc.run_scenario(SHORT, "afsmc", robot="ur5"),
        InvalidParameterError,
        ("robot", "'ur5'"),
    ),
    (
        "run loop dict",
        lambda: afsmc.run_scenario(SHORT, "afsmc", digital_loop={"delay": 1}),
        InvalidParameterError,
        ("digital_loop", "'delay'"),
    ),
    (
        "run q0 true",
        lambda: afsmc.run_scenario(SHORT, "afsmc", q0=True),
        InvalidParameterError,
        ("q0", "True"),
    ),
    (
        "run q0 not unit pairs",
        lambda: afsmc.run_scenario(
            SHORT, "afsmc", robot=afsmc.load_robot("double_pendulum_continuous"), q0=[5, 5, 5, 5]
        ),
        InvalidParameterError,
        ("q0", "5.0"),
    ),
    (
        "supervisor range of three",
        lambda: afsmc.GainSupervisor(1, 1, (1, 2, 3), 3),
        InvalidParameterError,
        ("gain_range", "(1, 2, 3)"),
    ),
    (
        "supervisor range scalar",
        lambda: afsmc.GainSupervisor(1, 1, 5.0, 3),
        InvalidParameterError,
        ("gain_range", "5.0"),
    ),
    ("metrics of no samples", _no_samples, InvalidParameterError, ("result", "0 samples")),
    (
        "set nan duration",
        lambda: UncertaintySet().resolve(ARM, NAN, None),
        InvalidParameterError,
        ("duration", "nan"),
    ),
    (
        "set negative duration",
        lambda: UncertaintySet().resolve(ARM, -1.0, None),
        InvalidParameterError,
        ("duration", "-1.0"),
    ),
    (
        "set unknown field",
        lambda: UncertaintySet().with_changes(foo=1),
        UnknownNameError,
        ("uncertainty field", "foo"),
    ),
    (
        "robot no joints",
        lambda: afsmc.load_robot("planar_3dof", joints=[]),
        InvalidParameterError,
        ("joints", "[]"),
    ),
    (
        "robot folder text",
        lambda: afsmc.load_robot("planar_3dof", package_dirs="/tmp"),
        InvalidParameterError,
        ("package_dirs", "/tmp"),
    ),
    (
        "robot missing folder",
        lambda: afsmc.load_robot("planar_3dof", package_dirs=["/nope/x"]),
        InvalidParameterError,
        ("package_dirs", "/nope/x"),
    ),
    (
        "limits no samples",
        lambda: afsmc.check_within_limits(afsmc.CosineTrajectory(3, 0.1), ARM, 1.0, samples=0),
        InvalidParameterError,
        ("samples", "0"),
    ),
]


@pytest.mark.parametrize(("call", "kind", "words"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_a_bad_input_raises_the_afsmc_error_that_names_it(
    call: Callable[[], object], kind: type[AfsmcError], words: tuple[str, ...]
) -> None:
    """Each call raises ``kind`` (an afsmc error, a ValueError or KeyError too) with the field and value."""
    with pytest.raises(kind) as raised:
        call()
    assert all(w in str(raised.value) for w in words), str(raised.value)
