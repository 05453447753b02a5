"""``afsmc_design.h``: one design's numbers as C constants, the very numbers the compiled step reads.

The controller is packed as for the numba kernel (:func:`afsmc.control.kernels.pack.pack`) and
each field is written under its name in :mod:`afsmc.control.kernels.law`, so the C step reads
what the Python one reads. The estimator's numbers come from the simulator's own
:class:`~afsmc.simulation.sensor.Sensor` for the same loop and period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afsmc.control.controllers import Controller
from afsmc.control.kernels import law
from afsmc.control.kernels.pack import cell_count, pack, unsupported
from afsmc.core.exceptions import InvalidParameterError
from afsmc.core.types import Vector
from afsmc.model.digital_loop import VELOCITY_SOURCES, DigitalLoop
from afsmc.simulation.sensor import Sensor

#: Per-joint parameters of the kernel, by their C name.
JOINT_PARAMETERS = {
    name: getattr(law, name)
    for name in (
        *("KP", "KI", "KD", "GAIN", "INV_LAYER", "INV_S", "INV_RATE", "INV_E", "INV_DE", "LOW", "SPAN"),
        *("HOME", "FACTOR", "AMPLITUDE", "OFFSET", "INTEGRAL_GAIN", "BANDWIDTH", "INJECTION", "INV_C"),
    )
}
#: Per-run numbers of the kernel that are real numbers, by their C name.
RUN_PARAMETERS = {
    name: getattr(law, name)
    for name in ("RATE_FILTER", "GAIN_FILTER", "MOTION_A", "MOTION_B", "CHATTER_FILTER")
}
#: Controller kinds by their C name (the kernel's numbers).
KIND_NAMES = ("CTC", "SMC", "SMC_BL", "FSMC", "AFSMC", "STA", "DOB")
#: The motions the C step computes, by their C name (a ``GIVEN`` one is refused).
TRAJECTORY_NAMES = ("COSINE", "TANH", "QUINTIC")


@dataclass(frozen=True)
class Sensing:
    """What the library does between the measured state and the control law.

    Attributes:
        velocity: ``"measured"``, ``"difference"`` or ``"observer"``.
        delay: Control periods between a step and its torque taking effect.
        alpha: Weight of a new difference in the velocity low-pass, per joint [-].
        observer_gain: The observer's gain on (q, q̇, d, ḋ) per unit of innovation, [state, joint].
    """

    velocity: str
    delay: int
    alpha: Vector
    observer_gain: Vector

    @classmethod
    def of(cls, loop: DigitalLoop | None, controller: Controller, period: float) -> Sensing:
        """The sensing of a run's digital loop (``None``: the ideal loop) at control period ``period`` [s]."""
        loop = loop or DigitalLoop()
        sensor = Sensor(loop, controller.robot, period)
        return cls(loop.velocity, loop.delay, np.asarray(sensor.alpha, dtype=float), sensor.gain)


def number(value: float) -> str:
    """A C double constant that reads back to the same bits (``HUGE_VAL`` for an infinite one)."""
    if math.isinf(value):
        return "HUGE_VAL" if value > 0 else "(-HUGE_VAL)"
    if math.isnan(value):
        raise InvalidParameterError("design value", value, "a number (a NaN cannot be exported)")
    return repr(float(value))


def _array(name: str, values: Vector) -> str:
    return f"static const double {name}[{values.size}] = {{{', '.join(number(v) for v in values.tolist())}}};"


def _table(name: str, rows: Vector) -> str:
    body = ",\n    ".join("{" + ", ".join(number(v) for v in row) + "}" for row in rows)
    return f"static const double {name}[{rows.shape[0]}][{rows.shape[1]}] = {{\n    {body}\n}};"


def design_header(
    controller: Controller,
    sensing: Sensing,
    start: Vector,
    effort: Vector | None,
) -> str:
    """The text of ``afsmc_design.h`` for a controller with a kernel.

    Args:
        controller: The designed controller (one of the seven with a kernel).
        sensing: The velocity estimate and the delay of its loop.
        start: Where :c:func:`afsmc_reset` starts the estimators by default [rad].
        effort: Torque limits the library saturates at [N·m]; ``None``: no saturation.

    Raises:
        InvalidParameterError: A controller without a kernel (the reason is given), or one
            whose trajectory is not an analytic motion of the kernel (a ``GIVEN`` one).
    """
    if controller.robot.nq != controller.robot.nv:  # the robot's doing, not the controller's
        raise InvalidParameterError(
            "robot",
            controller.robot.name,
            "a robot without continuous joints (nq = nv): the kernels' joints are angles",
        )
    reason = unsupported(controller)
    if reason is not None:
        raise InvalidParameterError("controller", controller.name, f"a controller with a kernel ({reason})")
    n = controller.robot.nv
    joint, run = np.zeros((1, law.JOINT_FIELDS, n)), np.zeros((1, law.RUN_FIELDS))
    cells = np.zeros((1, 2, cell_count(controller), 4))
    pack(controller, 0, joint, run, cells)
    if run[0, law.TRAJECTORY] == law.GIVEN:
        raise InvalidParameterError(
            "trajectory",
            type(controller.trajectory).__name__,
            "a motion the C step computes (cosine, pick-and-place or quintic, around home or not); "
            "export the design with one and pass this one to afsmc_step_reference",
        )
    lines = [
        "/* The numbers of one design, generated by afsmc export (afsmc/export/design_data.py); the names",
        " * are the fields of afsmc/control/kernels/law.py. Included by afsmc.c only. Do not edit. */",
        "#ifndef AFSMC_DESIGN_H",
        "#define AFSMC_DESIGN_H",
        "",
        *(f"#define KIND_{name} {k}" for k, name in enumerate(KIND_NAMES)),
        f"#define KIND {int(run[0, law.KIND])}",
        *(f"#define TRAJECTORY_{name} {getattr(law, name)}" for name in TRAJECTORY_NAMES),
        f"#define TRAJECTORY {int(run[0, law.TRAJECTORY])}",
        f"#define HOMED {int(run[0, law.HOMED])}",
        f"#define CHATTERING {int(run[0, law.CHATTER_FILTER] != 0.0)}",
        *(f"#define VELOCITY_{name.upper()} {k}" for k, name in enumerate(VELOCITY_SOURCES)),
        f"#define VELOCITY {VELOCITY_SOURCES.index(sensing.velocity)}",
        f"#define DELAY {sensing.delay}",
        f"#define TORQUE_LIMITS {int(effort is not None)}",
        "#define CONTROL_DT AFSMC_CONTROL_DT",
        "",
        *(f"static const double {name} = {number(run[0, k])};" for name, k in RUN_PARAMETERS.items()),
        *(_array(name, joint[0, k]) for name, k in JOINT_PARAMETERS.items()),
        _array("REACHING_GRID", run[0, law.REACHING_GRID : law.REACHING_GRID + 6]),
        _array("SUPERVISOR_GRID", run[0, law.SUPERVISOR_GRID : law.SUPERVISOR_GRID + 6]),
        _table("REACHING_CELLS", cells[0, law.REACHING]),
        _table("SUPERVISOR_CELLS", cells[0, law.SUPERVISOR]),
        _array("START", start),
        _array("EFFORT", np.zeros(n) if effort is None else effort),
        _array("ALPHA", np.broadcast_to(sensing.alpha, (n,))),
        _table("OBSERVER_GAIN", sensing.observer_gain),
        "",
        "#endif",
        "",
    ]
    return "\n".join(lines)
