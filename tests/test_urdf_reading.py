"""URDFs read faithfully or refused in one line (afsmc.model.urdf_text, urdf_checks, inertial_checks,
joint_roles): tool extensions, XML errors, NaN anywhere, degenerate limits, mimic and planar joints,
inertias balanced on request. Kept apart from tests/test_bad_inputs.py's table on purpose."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from bad_input_files import ARM

from afsmc import ModelLoadError, RobotModel
from afsmc.cli import main
from afsmc.model.registry import load_robot

JOINT1_LIMIT = '<limit lower="-3.14159" upper="3.14159" velocity="10" effort="25000"/>'
LINK2_INERTIA = 'ixx="0.06" ixy="0" ixz="0" iyy="0.83" iyz="0" izz="0.83"'
# link2's principal moments 0.3, 0.3, 0.83: I1 + I2 = 0.6 < 0.83 (the triangle inequality fails)
BROKEN_INERTIA = 'ixx="0.83" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.3"'


def _arm(tmp_path: Path, *changes: tuple[str, str], name: str = "arm.urdf") -> Path:
    text = ARM
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _refusal(path: Path, **options: object) -> str:
    with pytest.raises(ModelLoadError) as exc:
        load_robot(path, **options)  # type: ignore[arg-type]
    message = str(exc.value)
    assert "\n" not in message
    return message


# -- tool extensions and XML -----------------------------------------------------------


def test_an_undeclared_drake_prefix_is_ignored_with_one_warning(tmp_path: Path) -> None:
    """`drake:` attributes and elements without xmlns:drake (as Drake's files have) load, named once;
    ROS's `<gazebo>` is removed without a word."""
    path = _arm(
        tmp_path,
        (JOINT1_LIMIT, JOINT1_LIMIT.replace("/>", ' drake:acceleration="8.5"/>')),
        ("</robot>", "<drake:collision_filter_group name='g'/><gazebo/><mujoco/></robot>"),
    )
    robot = load_robot(path)
    assert robot.nv == 3
    (line,) = [w for w in robot.warnings if "not URDF" in w]
    assert "drake:acceleration" in line and "<drake:collision_filter_group>" in line
    assert "<mujoco>" in line and "<gazebo>" not in line  # ROS's own extension: removed silently
    assert "gazebo" not in (robot.urdf_text or "")


def test_invalid_xml_names_the_line_the_column_and_what_is_wrong(tmp_path: Path) -> None:
    """A closing tag that does not match: line and column of the error, and what that means."""
    path = _arm(tmp_path, ("</link>", "</lnk>"))
    message = _refusal(path)
    assert "not valid XML at line 18, column 5" in message
    assert "a closing tag does not match the element it closes (mismatched tag)" in message


def test_an_unexpanded_xacro_is_named_before_its_missing_meshes(tmp_path: Path) -> None:
    """The xacro hint, not a mesh error, for a xacro whose meshes are not beside it either."""
    path = _arm(
        tmp_path,
        ('<mass value="20"/>', '<mass value="${m}"/>'),
        ('<box size="0.3 0.3 0.06"/>', '<mesh filename="package://nowhere/base.stl"/>'),
    )
    assert "unexpanded xacro" in _refusal(path)


def test_drakes_implicit_world_link_is_added(tmp_path: Path) -> None:
    """A joint whose parent is an undeclared `world` (Drake's convention) loads, with a warning."""
    weld = '<joint name="weld" type="fixed"><parent link="world"/><child link="base_link"/></joint>'
    robot = load_robot(_arm(tmp_path, ("</robot>", weld + "</robot>")))
    assert robot.nv == 3 and any("'world'" in w for w in robot.warnings)


# -- numbers and limits ----------------------------------------------------------------


@pytest.mark.parametrize(
    "old, new, named",
    [
        ('<origin xyz="0.5 0 0" rpy="0 0 0"/>', '<origin xyz="0.5 nan 0" rpy="0 0 0"/>', "link 'link1'"),
        (JOINT1_LIMIT, JOINT1_LIMIT.replace('effort="25000"', 'effort="inf"'), "joint 'joint1'"),
        ('<cylinder radius="0.05"', '<cylinder radius="-inf"', "link 'link1'"),
        ('<origin xyz="0 0 0" rpy="0 0 0"/>', '<origin xyz="0 0 0" rpy="0 NaN 0"/>', "joint 'joint1'"),
    ],
)
def test_a_non_finite_number_anywhere_is_refused_naming_the_element(
    tmp_path: Path, old: str, new: str, named: str
) -> None:
    """NaN or infinity in an inertial origin, a limit, a geometry or a joint origin: refused, named."""
    message = _refusal(_arm(tmp_path, (old, new)))
    assert named in message and "must be" in message and "finite" in message


def test_an_inverted_range_is_refused(tmp_path: Path) -> None:
    """lower > upper names the joint, both values and the fix."""
    message = _refusal(_arm(tmp_path, (JOINT1_LIMIT, JOINT1_LIMIT.replace('lower="-3.14159"', 'lower="4"'))))
    assert "joint 'joint1': limit lower 4 > upper 3.14159 [rad]" in message


@pytest.mark.parametrize(
    "limit, why",
    [
        ('<limit lower="1" upper="1" velocity="10" effort="25000"/>', "lower = upper = 1 rad"),
        ('<limit lower="-3" upper="3" velocity="0" effort="25000"/>', "velocity limit 0 rad/s"),
    ],
)
def test_a_joint_that_cannot_move_is_locked_where_it_is_or_refused(
    tmp_path: Path, limit: str, why: str
) -> None:
    """A one-point range or a zero velocity limit is read as it is: the joint is held (not unlimited),
    with a notice; asking to control it is one line naming it."""
    path = _arm(tmp_path, (JOINT1_LIMIT, limit))
    robot = load_robot(path)
    assert robot.joint_names == ["joint2", "joint3"] and robot.reduction is not None
    assert any("joint1" in w and why in w for w in robot.warnings)
    assert robot.reduction[1][0] == pytest.approx(1.0 if "lower" in why else 0.0)
    message = _refusal(path, joints=["joint1", "joint2", "joint3"])
    assert "joint 'joint1' cannot move" in message and why in message


def test_all_zero_limits_are_read_as_none_with_a_warning() -> None:
    """double_pendulum's `lower = upper = effort = velocity = 0` (a CAD exporter's unset): no limit, said."""
    robot = load_robot("double_pendulum")
    assert np.all(np.isinf(robot.position_limits[0])) and robot.nv == 2
    assert any("joint1, joint2" in w and "no limit set" in w for w in robot.warnings)


def test_home_is_inside_the_limits_when_the_arm_also_has_continuous_joints(tmp_path: Path) -> None:
    """joint2 limited to [0.82, 5.46] beside a continuous joint1 (nq ≠ nv): home moved inside, not refused."""
    path = _arm(
        tmp_path,
        ('<joint name="joint1" type="revolute">', '<joint name="joint1" type="continuous">'),
        (JOINT1_LIMIT, '<limit velocity="10" effort="25000"/>'),
        (JOINT1_LIMIT, '<limit lower="0.82" upper="5.46" velocity="10" effort="25000"/>'),  # joint2's
    )
    robot = load_robot(path)
    assert robot.nq == 4 and robot.nv == 3
    assert 0.82 < robot.home[2] < 5.46  # q = (cos, sin) of joint1, then joint2, joint3


# -- joints afsmc cannot control ------------------------------------------------------


def test_a_planar_joint_is_refused_in_one_line_by_run_and_design(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A planar joint (3 DOF) is named with the way out, exit 2, no zip() ValueError."""
    path = _arm(tmp_path, ('<joint name="joint1" type="revolute">', '<joint name="joint1" type="planar">'))
    for argv in (["run", "--robot", str(path), "--out", str(tmp_path)], ["design", "--robot", str(path)]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert "joint 'joint1' is planar" in err[-1] and "--joints" in err[-1]
    robot = load_robot(path, joints=["joint2", "joint3"])  # locked, it is fine
    assert robot.nv == 2


def test_mimic_joints_are_refused_when_controlled_and_load_locked(tmp_path: Path) -> None:
    """A <mimic> joint is refused when controlled, as is the one it follows without it; locked, both load."""
    path = _arm(tmp_path, ('<child link="link3"/>', '<child link="link3"/><mimic joint="joint2"/>'))
    message = _refusal(path)  # joint1 alone would be left: no arm, nothing is locked, the mimic is refused
    assert "joint 'joint3' mimics 'joint2'" in message
    assert "drives the mimic joint 'joint3'" in _refusal(path, joints=["joint1", "joint2"])
    assert load_robot(path, joints=["joint1"]).nv == 1


# -- inertias -------------------------------------------------------------------------


def test_an_impossible_inertia_is_refused_with_the_fix_and_balanced_on_request(tmp_path: Path) -> None:
    """The triangle inequality broken: refused naming the link and --balance-inertia; with it, the moments
    become their mean (trace/3) and a warning names the link and the change."""
    path = _arm(tmp_path, (LINK2_INERTIA, BROKEN_INERTIA))
    message = _refusal(path)
    assert "link 'link2'" in message and "--balance-inertia" in message
    robot = load_robot(path, balance_inertia=True)
    inertia = robot.model.inertias[robot.model.getJointId("joint2")].inertia
    np.testing.assert_allclose(np.diag(inertia), (0.83 + 0.3 + 0.3) / 3, rtol=1e-12)
    (line,) = [w for w in robot.warnings if "balanced" in w]
    assert "link 'link2'" in line and "0.4767" in line


def test_the_run_json_records_balanced_inertias(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc run --balance-inertia` warns on stderr and records the flag and the change in its JSON."""
    path = _arm(tmp_path, (LINK2_INERTIA, BROKEN_INERTIA))
    out = tmp_path / "out"
    argv = [
        "run",
        "--robot",
        str(path),
        "--balance-inertia",
        "--duration",
        "0.05",
        "--out",
        str(out),
        "--quiet",
    ]
    main(argv)
    assert "afsmc: warning: link 'link2': inertia violated" in capsys.readouterr().err
    record = json.loads((out / "arm_tracking_afsmc.json").read_text())["robot_model"]
    assert record["balance_inertia"] is True and any("link2" in w for w in record["warnings"])


def test_a_balanced_model_equals_the_file_written_with_balanced_values(tmp_path: Path) -> None:
    """Balancing in memory gives the mass matrix of a file that states the balanced tensor."""
    mean = repr((0.83 + 0.3 + 0.3) / 3)
    fixed = f'ixx="{mean}" ixy="0" ixz="0" iyy="{mean}" iyz="0" izz="{mean}"'
    balanced = RobotModel.from_urdf(_arm(tmp_path, (LINK2_INERTIA, BROKEN_INERTIA)), balance_inertia=True)
    written = RobotModel.from_urdf(_arm(tmp_path, (LINK2_INERTIA, fixed), name="fixed.urdf"))
    q = np.array([0.3, -0.7, 1.1])
    np.testing.assert_allclose(balanced.mass_matrix(q), written.mass_matrix(q), rtol=1e-12)
