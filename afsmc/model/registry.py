"""Robots by name: the bundled planar arm and the manipulators of example-robot-data.

A robot is named by a URDF path or a registry name. :func:`load_robot` resolves either,
loads it (meshes are looked up but only the viewer needs them: a missing one is a warning),
optionally keeps only some joints (locking the others), and returns a
:class:`~afsmc.model.robot.RobotModel`. A registry name gets its defaults (home posture,
controlled joints, end-effector frame) from :data:`ROBOT_DEFAULTS`; a URDF file, whatever it is
called, gets them from its contents (:mod:`afsmc.model.joint_roles`: the gripper locked, the
end effector the link it hangs from).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from afsmc.core.dependencies import optional_import
from afsmc.core.exceptions import InvalidParameterError, ModelLoadError, UnknownNameError
from afsmc.core.validation import text
from afsmc.model.meshes import find_mesh, mesh_uris, mesh_warnings
from afsmc.model.robot import PLANAR_GRAVITY, RobotModel, bundled_urdf

BUNDLED = "planar_3dof"


@dataclass(frozen=True)
class RobotDefaults:
    """Defaults for one robot.

    Attributes:
        joints: Joints controlled by default; ``None`` means every movable joint.
        home: Home configuration of the full model [rad, m]; ``None`` takes the SRDF's
            reference posture, or the neutral configuration when there is none.
        end_effector: Frame carrying a payload; ``None`` means the model's last frame.
        urdf: File name of the URDF in the loader's folder, where example-robot-data's own
            table loads another robot's (its ``ur3`` loads the UR5's ``ur5_robot.urdf``).
    """

    joints: tuple[str, ...] | None = None
    home: tuple[float, ...] | None = None
    end_effector: str | None = None
    urdf: str | None = None


_UR_HOME = (0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0)
_PANDA_ARM = tuple(f"panda_joint{i}" for i in range(1, 8))

#: Fixed-base manipulators of example-robot-data that afsmc lists, with their defaults.
ROBOT_DEFAULTS: dict[str, RobotDefaults] = {
    BUNDLED: RobotDefaults(end_effector="tool"),
    "ur3": RobotDefaults(home=_UR_HOME, end_effector="tool0", urdf="ur3_robot.urdf"),
    "ur3_limited": RobotDefaults(home=_UR_HOME, end_effector="tool0"),
    "ur5": RobotDefaults(home=_UR_HOME, end_effector="tool0"),
    "ur5_limited": RobotDefaults(home=_UR_HOME, end_effector="tool0"),
    "ur10": RobotDefaults(home=_UR_HOME, end_effector="tool0"),
    "ur10_limited": RobotDefaults(home=_UR_HOME, end_effector="tool0"),
    "panda": RobotDefaults(joints=_PANDA_ARM, end_effector="panda_hand_tcp"),
    # The SRDF's "arm_up" puts joint 3 at -π/2, outside its URDF range [0.33, 5.95]: same angle + 2π.
    "kinova": RobotDefaults(home=(0.0, 1.0, 2.62, 4.7124, -1.0, 0.0, 2.62, 1.0, 0.0)),
    "xarm7": RobotDefaults(),
    "z1": RobotDefaults(),
    "so100": RobotDefaults(),
    "so101": RobotDefaults(),
    "talos_arm": RobotDefaults(),
    # The SRDF's home needs 9.7 N·m of joint2's 9 N·m rating; folded, 37 % of it.
    "bravo7_no_ee": RobotDefaults(home=(1.0, 0.0, 3.0, 2.4, 0.0048, 1.0, 1.57, 0.0388, 0.9992)),
    "finger_edu": RobotDefaults(),
    "asr_twodof": RobotDefaults(),
    "double_pendulum": RobotDefaults(),
    "double_pendulum_continuous": RobotDefaults(),
    "double_pendulum_simple": RobotDefaults(),
}


@dataclass(frozen=True)
class RobotDescription:
    """Where a robot's files are.

    Attributes:
        name: Registry name, or the URDF's file name for a path.
        urdf: URDF file.
        package_dirs: Folders searched for ``package://`` URIs.
        srdf: SRDF with reference postures, if any.
        posture: Name of the SRDF posture used as home.
        gravity: Gravity to use [m/s^2]; ``None`` keeps Pinocchio's (0, 0, -9.81).
        registered: Named by a registry name (a URDF path never is, whatever its file name).
    """

    name: str
    urdf: Path
    package_dirs: tuple[Path, ...]
    srdf: Path | None = None
    posture: str | None = None
    gravity: tuple[float, float, float] | None = None
    registered: bool = True

    @property
    def defaults(self) -> RobotDefaults:
        """The registry's defaults for a registry name; none for a URDF path (its contents decide)."""
        return ROBOT_DEFAULTS[self.name] if self.registered else RobotDefaults()


def robot_names() -> list[str]:
    """Names :func:`load_robot` accepts besides URDF paths."""
    return list(ROBOT_DEFAULTS)


def describe_robot(spec: str | Path, package_dirs: Sequence[str | Path] = ()) -> RobotDescription:
    """Locate the files of a robot given by registry name (in any case: ``UR5`` is ``ur5``) or URDF path.

    Raises:
        InvalidParameterError: ``spec`` is empty.
        UnknownNameError: ``spec`` is neither an existing file nor a known name (the
            closest name is suggested).
    """
    extra = tuple(Path(p) for p in package_dirs)
    text("robot", str(spec))
    name = _registry_name(str(spec))
    if name == BUNDLED:
        return RobotDescription(BUNDLED, bundled_urdf(), extra, gravity=PLANAR_GRAVITY)
    if name is not None:
        return _erd_description(name, extra)
    path = Path(spec)
    if path.suffix.lower() in (".urdf", ".xacro") or path.is_file() or "/" in str(spec):
        if not path.is_file():
            raise ModelLoadError(
                str(path), "no such file" if not path.is_dir() else "a folder, not a URDF file"
            )
        return RobotDescription(
            path.stem, path, (*extra, path.parent, *_erd_package_dirs()), registered=False
        )
    raise UnknownNameError("robot", str(spec), robot_names(), suggest=True)


def _registry_name(spec: str) -> str | None:
    """The registry name ``spec`` is, compared without case; ``None`` for a file or an unknown name."""
    if spec in ROBOT_DEFAULTS:
        return spec
    if Path(spec).is_file():
        return None
    return next((name for name in ROBOT_DEFAULTS if name.lower() == spec.lower()), None)


def load_robot(
    spec: str | Path,
    joints: Sequence[str] | None = None,
    package_dirs: Sequence[str | Path] = (),
    locked_configuration: ArrayLike | None = None,
    gravity: ArrayLike | None = None,
    visuals: bool = False,
    balance_inertia: bool = False,
) -> RobotModel:
    """Load a robot by name or URDF path, optionally keeping only some of its joints.

    Args:
        spec: A registry name (see :func:`robot_names`) or a URDF file.
        joints: Joints to control; the others are locked at ``locked_configuration``.
            ``None`` uses the registry's defaults for a registry name, and for a URDF file every
            movable joint but the gripper's and those that cannot move (each locking is a
            line of ``robot.warnings``).
        package_dirs: Extra folders to search for meshes (searched first).
        locked_configuration: Full-model configuration where locked joints are held;
            ``None`` uses the home posture.
        gravity: Gravity vector [m/s^2]; ``None`` uses the robot's (in-plane for the
            bundled arm, -z otherwise).
        visuals: Also load the visual geometry (for Meshcat), with stand-ins for missing meshes.
        balance_inertia: Repair inertias that violate the triangle inequality instead of
            refusing them (see :mod:`afsmc.model.inertial_checks`).

    Raises:
        UnknownNameError: An unknown robot name or joint name (the known ones are listed).
        ModelLoadError: The URDF is missing, does not parse, is not physical, has no movable
            joints, or a joint to control cannot be controlled (planar, mimic, immobile).
        InvalidParameterError: A joint is repeated, or a package folder does not exist.
    """
    if joints is not None:
        if isinstance(joints, str) or len(joints) == 0 or not all(isinstance(j, str) and j for j in joints):
            raise InvalidParameterError("joints", joints, "a list of joint names (at least one)")
        if len(set(joints)) != len(joints):
            raise InvalidParameterError("joints", list(joints), "joint names without repeats")
    if isinstance(package_dirs, str | Path):
        raise InvalidParameterError("package_dirs", str(package_dirs), "a list of folders")
    for folder in package_dirs:
        if not Path(folder).is_dir():
            raise InvalidParameterError("package_dirs", str(folder), "an existing folder")
    desc = describe_robot(spec, package_dirs)
    robot = RobotModel.from_urdf(desc.urdf, desc.gravity if gravity is None else gravity, balance_inertia)
    robot.name = desc.name
    robot.package_dirs = desc.package_dirs
    if visuals:
        robot.load_visuals()
    else:
        lookups = [find_mesh(uri, desc.urdf, desc.package_dirs) for uri in mesh_uris(robot.urdf_root())]
        robot.warnings += mesh_warnings(lookups, [desc.urdf.parent, *desc.package_dirs])
    home = home_configuration(robot, desc)
    robot.home = home
    chosen = list(joints) if joints is not None else _default_joints(robot, desc)
    robot.roles.check_controlled(str(desc.urdf), chosen)
    if chosen != robot.joint_names:
        held = (
            home
            if locked_configuration is None
            else robot.check_configuration("locked_configuration", locked_configuration)
        )
        robot = robot.reduced(chosen, held)
    robot.check_one_dof()
    end_effector = desc.defaults.end_effector if desc.registered else robot.roles.hand
    if end_effector is not None and robot.model.existFrame(end_effector):
        robot.end_effector = end_effector
    return robot


def _default_joints(robot: RobotModel, desc: RobotDescription) -> list[str]:
    """The registry's joints for a registry name; for a file, those its contents leave (with notices)."""
    if desc.registered:
        return list(desc.defaults.joints or robot.joint_names)
    kept, notices = robot.roles.default_joints(robot.joint_names)
    robot.warnings += notices
    return kept


#: Share of a joint's range a home taken from the SRDF or the neutral posture keeps from its limits.
HOME_MARGIN = 0.05


def home_configuration(robot: RobotModel, desc: RobotDescription) -> np.ndarray:
    """Home posture of the full model: the registry's, else the SRDF's, else neutral.

    A home not set by the registry is moved off any limit it sits on, to
    :data:`HOME_MARGIN` of the joint's range inside it, so that a motion around it has room
    (every joint with a range: revolute and prismatic; continuous joints have none).
    """
    if desc.defaults.home is not None:
        return robot.check_configuration("home", desc.defaults.home)
    home = robot.neutral()
    if desc.srdf is not None and desc.posture is not None:
        postures = robot.reference_configurations(desc.srdf)
        home = postures.get(desc.posture, home)
    low, high = robot.position_limits
    ranged = np.array([name is not None for name in robot.coordinate_joints()])
    bounded = ranged & np.isfinite(low) & np.isfinite(high) & (high >= low)
    margin = HOME_MARGIN * np.where(bounded, high - low, 0.0)
    return np.where(bounded, np.clip(home, low + margin, high - margin), home)


@cache
def _erd_loaders() -> dict[str, Any]:
    loader = optional_import(
        "example_robot_data.robots_loader", "robots by name", "example-robot-data-loaders"
    )
    return dict(loader.ROBOTS)


def _erd_package_dirs() -> tuple[Path, ...]:
    """The folder that holds example-robot-data's packages (its ``package://`` root)."""
    from example_robot_data import robots_loader

    return (Path(robots_loader.getModelPath("ur_description")).resolve().parent.parent,)


def _erd_description(name: str, extra: tuple[Path, ...]) -> RobotDescription:
    from example_robot_data import robots_loader

    loader = _erd_loaders()[name]
    filename = ROBOT_DEFAULTS[name].urdf or loader.urdf_filename
    relative = Path(loader.path) / loader.urdf_subpath / filename
    root = Path(robots_loader.getModelPath(str(relative))).resolve()  # its path holds "../../.."
    srdf = root / loader.path / loader.srdf_subpath / loader.srdf_filename if loader.srdf_filename else None
    return RobotDescription(
        name=name,
        urdf=root / relative,
        package_dirs=(*extra, root.parent.parent),
        srdf=srdf,
        posture=loader.ref_posture,
    )
