"""Which dynamics the fast loop calls: the robot's generated C, or Pinocchio's, with the reason.

The generated C (:mod:`afsmc.codegen`) lets the whole loop run in one compiled function
(:mod:`afsmc.simulation.fast.native`). Each model gets its own library, with its inertias
folded in: a plant whose masses are scaled or that carries a payload is generated for its
own model (compiled once, then loaded from the cache folder). The loop calls Pinocchio
instead, saying why, when:

* ``AFSMC_DYNAMICS=pinocchio`` is set (``generated``, the default, asks for the C);
* there is no C compiler, or the model has a joint the generator does not handle;
* a run's trajectory is given in Python (called at each sample);
* a plant grasps its payload during the run (its model changes at the grasp);
* a lockstep batch would compile a library for every one of its plants: with sampled
  masses or payloads, building them costs more than the runs (about 0.1 s for the planar
  arm, 0.6 s for ur5, against the 2-3 ms per simulated second the library saves at 10 kHz).
"""

from __future__ import annotations

import ctypes
import os
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np

from afsmc.codegen import CompiledDynamics, compiled_dynamics
from afsmc.codegen.joints import gravity, model_joints
from afsmc.core.exceptions import CompilerError, InvalidParameterError
from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel
from afsmc.simulation.plants.plant import Plant

#: The values of ``AFSMC_DYNAMICS``.
CHOICES = ("generated", "pinocchio")

_LIBRARIES: dict[str, CompiledDynamics] = {}


class Addresses(NamedTuple):
    """The C functions a compiled loop calls (addresses of ``void f(double *, ×4)``).

    Attributes:
        rnea: The nominal model's RNEA (the controllers').
        observer: The nominal model's ABA (the observers').
        aba: Each plant's ABA, [run] (int64).
    """

    rnea: int
    observer: int
    aba: Vector


def requested() -> str:
    """``$AFSMC_DYNAMICS``, ``generated`` when unset.

    Raises:
        InvalidParameterError: Another value.
    """
    value = os.environ.get("AFSMC_DYNAMICS") or "generated"
    if value not in CHOICES:
        raise InvalidParameterError("AFSMC_DYNAMICS", value, " or ".join(CHOICES))
    return value


def _key(robot: RobotModel) -> str:
    """What the generated code of a model depends on (cheaper to compute than the code)."""
    return repr((robot.name, model_joints(robot.model), gravity(robot.model)))


def _library(robot: RobotModel) -> CompiledDynamics:
    key = _key(robot)
    if key not in _LIBRARIES:
        _LIBRARIES[key] = compiled_dynamics(robot)
    return _LIBRARIES[key]


def _address(function: Any) -> int:
    return int(ctypes.cast(function, ctypes.c_void_p).value or 0)


def addresses(nominal: RobotModel, plants: Sequence[Plant], given: bool) -> Addresses | str:
    """The generated functions of the runs, or why the loop calls Pinocchio (a phrase for ``info``).

    Args:
        nominal: The controllers' model (also the observers').
        plants: One per run.
        given: Whether a run's trajectory is evaluated in Python.
    """
    if requested() == "pinocchio":
        return "AFSMC_DYNAMICS=pinocchio"
    if given:
        return "a trajectory evaluated in Python at each sample"
    if any(plant.carrying is not None for plant in plants):
        return "a grasp (the plant's model changes during the run)"
    try:
        models = {_key(nominal): nominal, **{_key(p.robot): p.robot for p in plants}}
    except InvalidParameterError as exc:
        return f"a model the generator does not handle ({exc})"
    new = [key for key in models if key not in _LIBRARIES]
    if len(plants) > 1 and len(new) >= len(plants):
        return (
            f"one model per run ({len(plants)} plants with their own masses:"
            " compiling each costs more than it saves)"
        )
    try:
        libraries = {key: _library(robot) for key, robot in models.items()}
    except CompilerError as exc:
        return str(exc).splitlines()[0]
    own = libraries[_key(nominal)]
    plant_aba = [_address(libraries[_key(p.robot)].aba_function) for p in plants]
    return Addresses(
        _address(own.rnea_function), _address(own.aba_function), np.array(plant_aba, dtype=np.int64)
    )
