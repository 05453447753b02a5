"""The same controllers on manipulators nobody here wrote: ur5 and panda from example-robot-data."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from afsmc.design.certificate import certify
from afsmc.design.paper import get_scenario
from afsmc.design.sizing import design
from afsmc.experiments.runner import run_scenario
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.registry import load_robot

SCENARIO = get_scenario("tracking").with_changes(duration=1.5)


@pytest.mark.parametrize("name, dof", [("ur5", 6), ("panda", 7)])
def test_afsmc_tracks_within_its_certificate_and_the_effort_limits(name: str, dof: int) -> None:
    """With the defaults AFSMC tracks: ok, |e| after 0.5 s under 0.01 rad and its certified bound, |τ| ≤ τ̄."""
    robot = load_robot(name)
    assert robot.nv == dof
    certificate = certify(design(robot, SCENARIO), only=True)
    assert certificate.ok, certificate.failures()
    result = run_scenario(SCENARIO, "afsmc", robot)
    assert result.status == "ok", result.message
    late = np.abs(result.e[result.t >= 0.5]).max(axis=0)
    bound = np.array([j.error_bound for j in certificate.joints])
    assert np.all(late <= 0.01) and np.all(late <= bound), (late, bound)
    assert np.all(np.abs(result.tau) <= robot.effort_limit * (1 + 1e-12))


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_afsmc_still_tracks_a_payload_it_was_not_designed_for(name: str) -> None:
    """A payload of 20 % of the arm's mass, unknown to the design, leaves AFSMC tracking within 0.01 rad."""
    robot = load_robot(name)
    arm_mass = sum(inertia.mass for inertia in robot.model.inertias)
    scenario = SCENARIO.with_changes(mismatch=ModelMismatch(payload=0.2 * arm_mass))
    result = run_scenario(scenario, "afsmc", robot)
    assert result.status == "ok", result.message
    assert np.abs(result.e[result.t >= 0.5]).max() <= 0.01


def _link(name: str, mass: float, length: float) -> str:
    inertia = mass * length**2 / 12.0
    return f"""
  <link name="{name}">
    <inertial>
      <origin xyz="{length / 2} 0 0"/>
      <mass value="{mass}"/>
      <inertia ixx="1e-4" iyy="{inertia}" izz="{inertia}" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>"""


def _joint(name: str, parent: str, child: str, x: float, effort: float) -> str:
    return f"""
  <joint name="{name}" type="revolute">
    <parent link="{parent}"/><child link="{child}"/>
    <origin xyz="{x} 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" velocity="3" effort="{effort}"/>
  </joint>"""


def test_a_users_own_urdf_tracks_with_the_defaults(tmp_path: Path) -> None:
    """A 2-link arm written here (vertical plane, 40 and 15 N·m actuators) tracks with the derived
    design: certificate ok, status ok, |e| after 0.5 s within 0.01 rad and its bound, |τ| ≤ τ̄."""
    links = _link("base", 1.0, 0.1) + _link("upper", 2.0, 0.4) + _link("fore", 1.0, 0.3)
    joints = _joint("shoulder", "base", "upper", 0.0, 40.0) + _joint("elbow", "upper", "fore", 0.4, 15.0)
    urdf = tmp_path / "two_link.urdf"
    urdf.write_text(f'<robot name="two_link">{links}{joints}\n</robot>\n')
    robot = load_robot(str(urdf))
    certificate = certify(design(robot, SCENARIO), only=True)
    assert certificate.ok, certificate.failures()
    result = run_scenario(SCENARIO, "afsmc", robot)
    assert result.status == "ok", result.message
    late = np.abs(result.e[result.t >= 0.5]).max(axis=0)
    assert np.all(late <= 0.01) and np.all(late <= [j.error_bound for j in certificate.joints])
    assert np.all(np.abs(result.tau) <= robot.effort_limit * (1 + 1e-12))
