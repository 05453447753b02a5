"""What a saved result needs to rebuild its robot: the URDF (or registry name) and its joints.

:func:`robot_record` is stored in ``SimulationResult.info["robot_model"]`` by
:func:`~afsmc.experiments.runner.run_scenario`; :func:`robot_from_record` rebuilds the robot, e.g. to
replay the run in Meshcat.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from afsmc.core.exceptions import ModelLoadError
from afsmc.model.robot import RobotModel, bundled_urdf

#: Key of the record in ``SimulationResult.info``.
INFO_KEY = "robot_model"


def robot_record(robot: RobotModel) -> dict[str, Any] | None:
    """A JSON-able description of where ``robot`` came from; ``None`` for an in-memory model.

    The bundled arm is recorded by name (so a result replays on any machine), other robots
    by their URDF path and package folders, with the joints kept and, for a reduced model,
    the full configuration the other joints are locked at [rad, m]; whether inertias were
    balanced, and what loading warned about (tool extensions, meshes, joints locked, inertias).
    """
    if robot.urdf is None:
        return None
    urdf = Path(robot.urdf).resolve()
    record: dict[str, Any] = {
        "spec": "planar_3dof" if urdf == bundled_urdf().resolve() else str(urdf),
        "package_dirs": [str(d) for d in robot.package_dirs],
        "joints": robot.joint_names,
        "locked": None,
        "balance_inertia": robot.balance_inertia,
        "warnings": list(robot.warnings),
    }
    if robot.reduction is not None:
        record["locked"] = [float(x) for x in robot.reduction[1]]
    return record


def robot_from_record(record: dict[str, Any], visuals: bool = True) -> RobotModel:
    """Rebuild the robot described by :func:`robot_record`, with its visual geometry.

    Raises:
        ModelLoadError: The record is malformed or its URDF cannot be loaded.
    """
    from afsmc.model.registry import load_robot

    try:
        spec = str(record["spec"])
        joints = record.get("joints")
        locked = record.get("locked")
        # the folders still there: a result moved to another machine replays without the others' meshes
        dirs = [str(d) for d in record.get("package_dirs") or () if Path(d).is_dir()]
        balance = bool(record.get("balance_inertia", False))
    except (KeyError, TypeError, AttributeError) as exc:
        raise ModelLoadError(str(record), "not a robot record (needs 'spec')") from exc
    return load_robot(
        spec,
        joints=None if joints is None else [str(j) for j in joints],
        package_dirs=dirs,
        locked_configuration=None if locked is None else np.asarray(locked, dtype=float),
        visuals=visuals,
        balance_inertia=balance,
    )


def with_visuals(robot: RobotModel) -> RobotModel:
    """``robot`` with its visual geometry: loaded in place, or rebuilt for a reduced model.

    A reduced model's geometry must be reduced with it, so a reduced robot loaded without
    visuals is rebuilt from its record (same joints, same locked configuration).

    Raises:
        ModelLoadError: The robot has no URDF to take its geometry from.
    """
    if robot.visual_model is not None or robot.reduction is None:
        robot.load_visuals()
        return robot
    record = robot_record(robot)
    if record is None:
        raise ModelLoadError(robot.source, "no URDF to load visual geometry from")
    rebuilt = robot_from_record(record, visuals=True)
    rebuilt.end_effector = robot.end_effector
    return rebuilt
