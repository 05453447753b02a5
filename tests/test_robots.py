"""Tests of afsmc.model.registry: robots by name or URDF, joint subsets, meshes, home postures and limits."""

from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

from afsmc import PLANAR_GRAVITY, ModelLoadError, RobotModel, UnknownNameError
from afsmc.model.registry import (
    HOME_MARGIN,
    ROBOT_DEFAULTS,
    describe_robot,
    home_configuration,
    load_robot,
    robot_names,
)

SEED = 20240601
UR5_JOINTS = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
]
PANDA_ARM = [f"panda_joint{i}" for i in range(1, 8)]
# -- by name and by path ---------------------------------------------------------------


def test_ur5_by_name_has_its_six_joints() -> None:
    """ur5 by name has 6 degrees of freedom, named as in its URDF, and carries payloads at tool0."""
    robot = load_robot("ur5")
    assert (robot.nq, robot.nv) == (6, 6)
    assert robot.joint_names == UR5_JOINTS
    assert robot.end_effector == "tool0"


def test_panda_by_name_controls_the_arm_with_fingers_locked() -> None:
    """panda by name controls its 7 arm joints; the two finger joints are locked; the tool is the TCP."""
    robot = load_robot("panda")
    assert robot.nv == 7 and robot.joint_names == PANDA_ARM
    assert robot.reduction is not None and list(robot.reduction[0]) == PANDA_ARM
    assert robot.reduction[1].size == 9  # the full model's configuration, fingers included
    assert robot.end_effector == "panda_hand_tcp"


def test_planar_arm_by_name_has_in_plane_gravity() -> None:
    """The bundled arm by name has gravity along -y and the dynamics of RobotModel.planar_arm()."""
    robot = load_robot("planar_3dof")
    np.testing.assert_array_equal(robot.gravity, PLANAR_GRAVITY)
    q = np.array([0.3, -0.7, 1.1])
    np.testing.assert_array_equal(robot.gravity_torque(q), RobotModel.planar_arm().gravity_torque(q))
    assert np.abs(robot.gravity_torque(q)).max() > 1.0  # gravity acts in the plane of motion


def test_urdf_path_loads_the_same_dynamics_without_a_preset() -> None:
    """A URDF path loads every movable joint, at neutral home, with the same dynamics as by name."""
    path = describe_robot("ur5").urdf
    by_path, by_name = load_robot(path), load_robot("ur5")
    assert by_path.joint_names == UR5_JOINTS
    np.testing.assert_array_equal(by_path.home, np.zeros(6))
    assert by_path.end_effector is None
    q = np.array(ROBOT_DEFAULTS["ur5"].home)
    np.testing.assert_allclose(by_path.mass_matrix(q), by_name.mass_matrix(q), atol=1e-12)


def test_unknown_robot_name_lists_the_known_names() -> None:
    """An unknown robot name raises UnknownNameError on field 'robot', listing every known name."""
    with pytest.raises(UnknownNameError) as exc:
        load_robot("ur6")
    assert exc.value.field == "robot" and exc.value.value == "ur6"
    assert exc.value.known == tuple(robot_names()) and {"ur5", "panda", "planar_3dof"} <= set(exc.value.known)
    assert str(exc.value) == f"unknown robot 'ur6'; known: {', '.join(robot_names())}; did you mean 'ur5'?"


def test_missing_urdf_file_is_a_model_load_error(tmp_path: Path) -> None:
    """A URDF path that does not exist raises ModelLoadError naming the path."""
    path = tmp_path / "nothere.urdf"
    with pytest.raises(ModelLoadError) as exc:
        load_robot(path)
    assert str(exc.value) == f"cannot load robot model '{path}': no such file"


def test_urdf_without_movable_joints_is_a_model_load_error(tmp_path: Path) -> None:
    """A URDF whose joints are all fixed raises ModelLoadError saying it has no movable joints."""
    path = tmp_path / "fixed.urdf"
    path.write_text(
        '<robot name="fixed"><link name="a"/><link name="b"/>'
        '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>'
    )
    with pytest.raises(ModelLoadError) as exc:
        load_robot(path)
    assert str(exc.value) == f"cannot load robot model '{path}': the model has no movable joints"


# -- joint subsets ---------------------------------------------------------------------


def test_joint_subset_keeps_only_those_joints() -> None:
    """ur5 with 3 chosen joints has nv = nq = 3, those joints in order, and keeps its end effector."""
    chosen = UR5_JOINTS[:3]
    robot = load_robot("ur5", joints=chosen)
    assert (robot.nq, robot.nv) == (3, 3)
    assert robot.joint_names == chosen
    np.testing.assert_array_equal(robot.home, np.array(ROBOT_DEFAULTS["ur5"].home)[:3])
    assert robot.end_effector == "tool0"


def test_locked_joints_are_held_at_home() -> None:
    """Every frame of the reduced ur5 sits where the full ur5 puts it at home with the same free joints."""
    full = load_robot("ur5")
    reduced = load_robot("ur5", joints=UR5_JOINTS[:3])
    rng = np.random.default_rng(SEED)
    for _ in range(5):
        free = rng.uniform(-np.pi, np.pi, 3)
        q_full = full.home.copy()
        q_full[:3] = free
        for frame in reduced.frame_names:
            np.testing.assert_allclose(
                reduced.frame_position(free, frame), full.frame_position(q_full, frame), atol=1e-12
            )


def test_locked_joints_follow_a_given_locked_configuration() -> None:
    """With locked_configuration, the locked joints are held there instead of at home."""
    full = load_robot("ur5")
    locked = np.array([0.0, -1.0, 1.2, -0.4, 0.8, 0.3])
    reduced = load_robot("ur5", joints=["shoulder_pan_joint", "elbow_joint"], locked_configuration=locked)
    free = np.array([0.5, -0.9])
    q_full = locked.copy()
    q_full[[0, 2]] = free
    np.testing.assert_allclose(reduced.frame_position(free, "tool0"), full.frame_position(q_full, "tool0"))
    assert not np.allclose(reduced.frame_position(free, "tool0"), full.frame_position(full.home, "tool0"))


def test_unknown_joint_lists_the_real_ones() -> None:
    """A joint name that ur5 does not have raises UnknownNameError listing ur5's movable joints."""
    with pytest.raises(UnknownNameError) as exc:
        load_robot("ur5", joints=["shoulder_pan_joint", "elbow"])
    assert exc.value.field == "joint" and exc.value.known == tuple(UR5_JOINTS)
    assert str(exc.value) == f"unknown joint 'elbow'; known: {', '.join(UR5_JOINTS)}"


def test_reduced_limits_are_those_of_the_kept_joints() -> None:
    """panda's arm keeps its joints' effort limits from the URDF (87 N·m ×4, 12 N·m ×3)."""
    np.testing.assert_array_equal(load_robot("panda").effort_limit, [87.0] * 4 + [12.0] * 3)


# -- meshes and visuals ----------------------------------------------------------------


def test_visuals_load_one_geometry_per_visual_mesh() -> None:
    """ur5 with visuals=True has a visual model with one existing mesh file per <visual> of the URDF."""
    robot = load_robot("ur5", visuals=True)
    assert robot.visual_model is not None
    visuals = ElementTree.parse(describe_robot("ur5").urdf).getroot().findall(".//visual")
    assert robot.visual_model.ngeoms == len(visuals) == 7
    assert all(Path(g.meshPath).is_file() for g in robot.visual_model.geometryObjects)


def test_visuals_follow_the_joint_reduction() -> None:
    """panda's visuals, fingers locked, hang on joints of the reduced model."""
    robot = load_robot("panda", visuals=True)
    assert robot.visual_model is not None and robot.visual_model.ngeoms > 0
    assert all(g.parentJoint < robot.model.njoints for g in robot.visual_model.geometryObjects)


def test_visuals_are_not_loaded_by_default() -> None:
    """Without visuals=True no geometry is loaded (loading stays cheap for simulation)."""
    assert load_robot("ur5").visual_model is None


# -- home and limits -------------------------------------------------------------------


def test_home_comes_from_the_srdf_default_posture() -> None:
    """panda's home is its SRDF's 'default' state (read independently), moved off any limit it sits on."""
    desc = describe_robot("panda")
    assert desc.srdf is not None and desc.posture == "default"
    state = next(
        s for s in ElementTree.parse(desc.srdf).getroot().iter("group_state") if s.get("name") == "default"
    )
    values = {str(j.get("name")): float(str(j.get("value"))) for j in state.iter("joint")}
    full = RobotModel.from_urdf(desc.urdf)  # the fingers too (load_robot refuses to control the mimic one)
    low, high = full.position_limits
    margin = HOME_MARGIN * (high - low)
    expected = np.clip([values.get(name, 0.0) for name in full.joint_names], low + margin, high - margin)
    np.testing.assert_array_equal(home_configuration(full, desc), expected)
    assert np.any(expected != [values.get(name, 0.0) for name in full.joint_names])  # the fingers sit at 0
    np.testing.assert_array_equal(load_robot("panda").home, [values[name] for name in PANDA_ARM])


def test_home_comes_from_the_preset() -> None:
    """ur5's home is its preset (shoulder lifted, elbow bent), not the SRDF's or neutral."""
    np.testing.assert_array_equal(load_robot("ur5").home, [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0])


def test_limits_are_read_from_the_urdf() -> None:
    """ur5's position, velocity and effort limits (150/28 N·m) are those of its URDF's <limit> tags."""
    robot = load_robot("ur5")
    root = ElementTree.parse(describe_robot("ur5").urdf).getroot()
    limits = {
        str(j.get("name")): limit.attrib
        for j in root.findall("joint")
        if (limit := j.find("limit")) is not None
    }

    def column(attribute: str) -> list[float]:
        return [float(limits[name][attribute]) for name in UR5_JOINTS]

    np.testing.assert_array_equal(robot.effort_limit, [150.0, 150.0, 150.0, 28.0, 28.0, 28.0])
    np.testing.assert_array_equal(robot.effort_limit, column("effort"))
    np.testing.assert_array_equal(robot.velocity_limit, column("velocity"))
    np.testing.assert_array_equal(robot.position_limits[0], column("lower"))
    np.testing.assert_array_equal(robot.position_limits[1], column("upper"))


def test_every_registry_robot_loads_with_its_meshes() -> None:
    """Each name of robot_names() loads, every mesh found, with at least one degree of freedom."""
    for name in robot_names():
        assert load_robot(name).nv >= 1, name


def test_a_folder_named_like_a_robot_does_not_hide_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """load_robot("ur5") still loads ur5 when the working directory has a folder called ur5."""
    (tmp_path / "ur5").mkdir()  # e.g. left by `afsmc compare --robot ur5 --json ur5/compare.json`
    monkeypatch.chdir(tmp_path)
    assert load_robot("ur5").joint_names == UR5_JOINTS


def test_every_name_loads_a_urdf_that_bears_its_name() -> None:
    """Each registry name loads a URDF whose file name contains a word of it (ur3 loads ur3_robot.urdf)."""
    for name in robot_names():
        words = [w for w in name.lower().split("_") if len(w) >= 2 and w not in ("no", "ee")]
        file_name = describe_robot(name).urdf.name.lower()
        assert any(w in file_name for w in words), (name, file_name)
    assert describe_robot("ur3").urdf.name == "ur3_robot.urdf"
    ur3, ur5 = load_robot("ur3"), load_robot("ur5")
    assert sum(i.mass for i in ur3.model.inertias) < 0.6 * sum(i.mass for i in ur5.model.inertias)


def test_a_named_robots_paths_are_plain() -> None:
    """A named robot's URDF and package folders have no '..' (example-robot-data's path had
    '../../..', printed as it was by validate-plant and animate) and exist."""
    for name in ("ur5", "panda"):
        desc = describe_robot(name)
        for path in (desc.urdf, *desc.package_dirs):
            assert ".." not in path.parts and path.exists(), path
