"""URDF checks made before and after Pinocchio loads a file (afsmc.model.urdf_checks)."""

from __future__ import annotations

import re
import threading
from pathlib import Path

import pytest
from bad_input_files import ARM

from afsmc import ModelLoadError, RobotModel
from afsmc.model.registry import describe_robot, load_robot, robot_names


def _urdf(tmp_path: Path, old: str, new: str) -> Path:
    path = tmp_path / "arm.urdf"
    path.write_text(ARM.replace(old, new, 1), encoding="utf-8")
    return path


@pytest.mark.parametrize("name", robot_names())
def test_every_registry_robot_passes_the_checks(name: str) -> None:
    """The physical checks accept every robot of the registry (rods, point masses, virtual links)."""
    robot = RobotModel.from_urdf(describe_robot(name).urdf)
    assert robot.nv >= 1


def test_a_parser_failure_is_one_message_without_the_parsers_own_lines(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    """urdfdom's lines on file descriptor 2 are kept out; the message quotes its first error."""
    path = _urdf(tmp_path, '<limit lower="-3.14159" upper="3.14159" velocity="10" effort="25000"/>', "")
    with pytest.raises(ModelLoadError, match="URDF does not parse") as exc:
        RobotModel.from_urdf(path)
    captured = capfd.readouterr()
    assert captured.err == "" and captured.out == ""
    assert "\n" not in str(exc.value)


def test_a_point_mass_on_a_moving_link_is_accepted(tmp_path: Path) -> None:
    """A link with mass and zero inertia (a point mass) is physical and accepted."""
    path = _urdf(
        tmp_path,
        'ixx="0.03" ixy="0" ixz="0" iyy="0.315" iyz="0" izz="0.315"',
        'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"',
    )
    assert RobotModel.from_urdf(path).nv == 3


def test_a_massless_intermediate_link_is_accepted_when_its_children_move_mass(tmp_path: Path) -> None:
    """A joint whose own link is massless still moves mass through its children: B(q) stays invertible."""
    path = _urdf(tmp_path, '<mass value="15"/>', '<mass value="0"/>')
    path.write_text(
        path.read_text().replace(
            'ixx="0.06" ixy="0" ixz="0" iyy="0.83" iyz="0" izz="0.83"',
            'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"',
        )
    )
    assert RobotModel.from_urdf(path).nv == 3


@pytest.mark.parametrize("spec", ["UR5", "Ur5", "PLANAR_3DOF", "Panda"])
def test_robot_names_are_accepted_in_any_case(spec: str) -> None:
    """A registry name typed in another case names the same robot."""
    assert describe_robot(spec).name == spec.lower()


def test_an_unknown_robot_name_suggests_the_closest() -> None:
    """A near miss of a registry name is answered with the name meant."""
    with pytest.raises(Exception, match="did you mean 'panda'"):
        load_robot("pandaa")


@pytest.mark.parametrize("first", ["A", "B"])
def test_a_closed_loop_is_refused_whether_or_not_it_passes_through_the_first_link(
    tmp_path: Path, first: str
) -> None:
    """B and C are each other's parent; A hangs below the loop. Walking up from A once never ended."""
    joints = {"j1": ("B", "A"), "j2": ("C", "B"), "j3": ("B", "C")}
    order = ["j1", "j2", "j3"] if first == "A" else ["j2", "j3", "j1"]
    body = "".join(
        f'<joint name="{j}" type="revolute"><parent link="{joints[j][0]}"/><child link="{joints[j][1]}"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for j in order
    )
    path = tmp_path / "loop.urdf"
    path.write_text(f'<robot name="loop"><link name="A"/><link name="B"/><link name="C"/>{body}</robot>')
    outcome: list[BaseException] = []
    worker = threading.Thread(target=lambda: _record(outcome, path), daemon=True)
    worker.start()
    worker.join(timeout=30.0)
    assert outcome and isinstance(outcome[0], ModelLoadError), outcome
    assert re.search(r"joints j[23] -> j[23] form a closed loop", str(outcome[0])), outcome[0]


def _record(outcome: list[BaseException], path: Path) -> None:
    try:
        RobotModel.from_urdf(path)
    except BaseException as error:  # handed to the test's thread
        outcome.append(error)
