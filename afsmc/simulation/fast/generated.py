"""Which dynamics the fast loop calls: the robot's generated C, or Pinocchio's, with the reason.

The generated C (:mod:`afsmc.codegen`) lets the whole loop run in one compiled function
(:mod:`afsmc.simulation.fast.native`). It is generated with the bodies' inertias as
parameters (``inertias_given``): one library per robot (joints, placements, armatures,
gravity), compiled once then loaded from the cache folder, and each model's own inertial
parameters, so that plants with scaled masses or a payload, as a campaign samples them, run
on their own dynamics without compiling anything. The loop calls Pinocchio instead, saying
why, when:

* ``AFSMC_DYNAMICS=pinocchio`` is set (``generated``, the default, asks for the C);
* there is no C compiler, or the model has a joint the generator does not handle;
* a run's trajectory is given in Python (called at each sample);
* a plant grasps its payload during the run (its model changes at the grasp).
"""

from __future__ import annotations

import ctypes
import os
from collections.abc import Sequence
from dataclasses import replace
from typing import Any, NamedTuple

import numpy as np

from afsmc.codegen import CompiledDynamics, generate, inertial_parameters
from afsmc.codegen.joints import gravity, model_joints
from afsmc.core.exceptions import CompilerError, InvalidParameterError
from afsmc.core.types import Vector
from afsmc.model.robot import RobotModel
from afsmc.simulation.plants.plant import Plant

#: The values of ``AFSMC_DYNAMICS``.
CHOICES = ("generated", "pinocchio")

_LIBRARIES: dict[str, CompiledDynamics] = {}


class Addresses(NamedTuple):
    """The C functions a compiled loop calls (addresses of ``void f(double *, ×5)``) and their inertias.

    Attributes:
        rnea: The nominal model's RNEA (the controllers').
        observer: The nominal model's ABA (the observers').
        aba: Each plant's ABA, [run] (int64).
        nominal: The nominal model's inertial parameters.
        plant: Each plant's, [run, parameter].
    """

    rnea: int
    observer: int
    aba: Vector
    nominal: Vector
    plant: Vector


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
    """What the library of a model depends on: all but its inertias (and its name)."""
    joints = [replace(joint, inertia=[]) for joint in model_joints(robot.model)]
    return repr((joints, gravity(robot.model)))


def _library(robot: RobotModel) -> CompiledDynamics:
    """The library of the robot's joints, named so that every model of them has the same source."""
    key = _key(robot)
    if key not in _LIBRARIES:
        origin = "a model of the fast simulation loop (its inertias given)"
        _LIBRARIES[key] = CompiledDynamics(generate(robot, "afsmc_loop", origin, inertias_given=True))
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
        own = _library(nominal)
        libraries = [_library(plant.robot) for plant in plants]
    except InvalidParameterError as exc:
        return f"a model the generator does not handle ({exc})"
    except CompilerError as exc:
        return str(exc).splitlines()[0]
    return Addresses(
        _address(own.rnea_function),
        _address(own.aba_function),
        np.array([_address(library.aba_function) for library in libraries], dtype=np.int64),
        np.array(inertial_parameters(nominal)),
        np.array([inertial_parameters(plant.robot) for plant in plants]),
    )
