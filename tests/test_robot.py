"""Tests of afsmc.model.robot: the URDF, the dynamics terms and the model mismatch."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from afsmc import (
    PLANAR_GRAVITY,
    InvalidParameterError,
    ModelLoadError,
    ModelMismatch,
    RobotModel,
    UnknownNameError,
    bundled_urdf,
    load_robot,
)
from afsmc.model.loop_dynamics import BatchInverseDynamics, acceleration_buffer, torque_buffer

SEED = 20240531


def random_states(count: int, seed: int = SEED) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Seeded random (q, v, a) triples within the joint limits."""
    rng = np.random.default_rng(seed)
    return [
        (rng.uniform(-np.pi, np.pi, 3), rng.uniform(-3.0, 3.0, 3), rng.uniform(-10.0, 10.0, 3))
        for _ in range(count)
    ]


def test_urdf_loads_in_yourdfpy() -> None:
    """The bundled URDF parses in yourdfpy with three actuated joints and a tool frame."""
    urdf = yourdfpy.URDF.load(str(bundled_urdf()))
    assert urdf.actuated_joint_names == ["joint1", "joint2", "joint3"]
    assert "tool" in urdf.link_map


def test_tool_position_matches_yourdfpy(arm: RobotModel) -> None:
    """Pinocchio's tool position equals yourdfpy's forward kinematics at random configurations."""
    urdf = yourdfpy.URDF.load(str(bundled_urdf()))
    for q, _, _ in random_states(10):
        urdf.update_cfg(q)
        expected = urdf.get_transform(frame_to="tool")[:3, 3]
        np.testing.assert_allclose(arm.frame_position(q, "tool"), expected, atol=1e-9)


def test_tool_position_at_zero_is_total_length(arm: RobotModel) -> None:
    """At q = 0 the tool lies on the x axis at the sum of the link lengths (1.0 + 0.8 + 0.6 m)."""
    np.testing.assert_allclose(arm.frame_position(np.zeros(3), "tool"), [2.4, 0.0, 0.0], atol=1e-12)


def test_mass_matrix_symmetric_positive_definite(arm: RobotModel) -> None:
    """B(q) is symmetric and positive definite at random configurations."""
    for q, _, _ in random_states(10):
        b = arm.mass_matrix(q)
        np.testing.assert_array_equal(b, b.T)
        assert np.all(np.linalg.eigvalsh(b) > 0.0)


def test_inverse_dynamics_is_manipulator_equation(arm: RobotModel) -> None:
    """RNEA(q, v, a) equals B(q) a + C(q, v) v + g(q)."""
    for q, v, a in random_states(10):
        expected = arm.mass_matrix(q) @ a + arm.nonlinear_effects(q, v)
        np.testing.assert_allclose(arm.inverse_dynamics(q, v, a), expected, atol=1e-9)


@pytest.mark.parametrize("name", ["planar_3dof", "ur5", "panda"])
def test_the_stacked_dynamics_give_the_single_calls_bits(name: str) -> None:
    """mass_matrices and inverse_dynamics_along (what a design calls at hundreds of postures) give
    each posture's B(q) and RNEA to the bit, the sign of zeros included."""
    robot = load_robot(name)
    rng = np.random.default_rng(3)
    q = rng.uniform(-2.0, 2.0, (64, robot.nq))
    v, a = rng.normal(size=(2, 64, robot.nv))
    upper = [pin.crba(robot.model, robot.data, x) for x in q]
    single = np.array([np.triu(u) + np.triu(u, 1).T for u in upper])
    stacked = robot.mass_matrices(q)
    assert np.array_equal(stacked, single) and np.array_equal(np.signbit(stacked), np.signbit(single))
    rnea = np.array([pin.rnea(robot.model, robot.data, *x) for x in zip(q, v, a, strict=True)])
    assert np.array_equal(robot.inverse_dynamics_along(q, v, a), rnea)


def test_forward_dynamics_inverts_inverse_dynamics(arm: RobotModel) -> None:
    """ABA applied to RNEA's torque gives back the acceleration."""
    for q, v, a in random_states(10):
        tau = arm.inverse_dynamics(q, v, a)
        np.testing.assert_allclose(arm.forward_dynamics(q, v, tau), a, atol=1e-9)


def test_gravity_torque_is_nonlinear_effects_at_rest(arm: RobotModel) -> None:
    """g(q) equals C(q, 0) 0 + g(q), the nonlinear effects at zero velocity."""
    for q, _, _ in random_states(10):
        np.testing.assert_allclose(arm.gravity_torque(q), arm.nonlinear_effects(q, np.zeros(3)), atol=1e-9)


def test_gravity_is_in_plane(arm: RobotModel) -> None:
    """The bundled arm uses gravity (0, -9.81, 0), so the horizontal pose has non-zero gravity torque."""
    np.testing.assert_array_equal(arm.gravity, PLANAR_GRAVITY)
    assert np.all(np.abs(arm.gravity_torque(np.zeros(3))) > 1.0)


def test_gravity_torque_at_zero_equals_static_moments(arm: RobotModel) -> None:
    """At q = 0 (arm along +x) g_j = 9.81 · Σ m_i (x_com,i − x_joint,j) over the links beyond joint j."""
    masses = np.array([20.0, 15.0, 10.0])
    com_x = np.array([0.5, 1.0 + 0.4, 1.8 + 0.3])
    joint_x = np.array([0.0, 1.0, 1.8])
    expected = [9.81 * np.sum(masses[j:] * (com_x[j:] - joint_x[j])) for j in range(3)]
    np.testing.assert_allclose(arm.gravity_torque(np.zeros(3)), expected, atol=1e-9)


def test_zero_gravity_gives_zero_gravity_torque() -> None:
    """With gravity set to zero, g(q) vanishes at every configuration."""
    robot = RobotModel.from_urdf(bundled_urdf(), gravity=(0.0, 0.0, 0.0))
    for q, _, _ in random_states(5):
        np.testing.assert_allclose(robot.gravity_torque(q), np.zeros(3), atol=1e-12)


def test_default_gravity_is_normal_to_the_plane() -> None:
    """Pinocchio's default −z gravity is normal to the arm's plane, so it gives no joint torque."""
    robot = RobotModel.from_urdf(bundled_urdf())
    np.testing.assert_allclose(robot.gravity, [0.0, 0.0, -9.81])
    for q, _, _ in random_states(5):
        np.testing.assert_allclose(robot.gravity_torque(q), np.zeros(3), atol=1e-9)


def test_mass_scale_scales_mass_matrix(arm: RobotModel) -> None:
    """perturbed(mass_scale=1.2) multiplies B(q) by 1.2."""
    heavy = arm.perturbed(ModelMismatch(mass_scale=1.2))
    for q, _, _ in random_states(10):
        np.testing.assert_allclose(heavy.mass_matrix(q), 1.2 * arm.mass_matrix(q), rtol=1e-12, atol=1e-12)


def test_perturbed_leaves_nominal_model_unchanged(arm: RobotModel) -> None:
    """Building a perturbed model does not modify the nominal one."""
    q = np.array([0.3, -0.7, 1.1])
    before = arm.mass_matrix(q).copy()
    arm.perturbed(ModelMismatch(mass_scale=2.0, payload=5.0))
    np.testing.assert_array_equal(arm.mass_matrix(q), before)


def test_payload_adds_point_mass_inertia(arm: RobotModel) -> None:
    """A payload m at the tool adds m Jᵀ J to B(q), J the tool's translational Jacobian."""
    m = 7.5
    loaded = arm.perturbed(ModelMismatch(payload=m, payload_frame="tool"))
    model = pin.buildModelFromUrdf(str(bundled_urdf()))
    data = model.createData()
    fid = model.getFrameId("tool")
    for q, _, _ in random_states(10):
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
        np.testing.assert_allclose(
            loaded.mass_matrix(q) - arm.mass_matrix(q), m * jac.T @ jac, rtol=1e-10, atol=1e-9
        )


def test_payload_defaults_to_last_frame(arm: RobotModel) -> None:
    """Without payload_frame the payload sits at the last frame of the chain (the tool)."""
    q = np.array([0.2, 0.4, -0.9])
    default = arm.perturbed(ModelMismatch(payload=3.0))
    explicit = arm.perturbed(ModelMismatch(payload=3.0, payload_frame="tool"))
    np.testing.assert_allclose(default.mass_matrix(q), explicit.mass_matrix(q), atol=1e-12)


def test_missing_file_raises_model_load_error(tmp_path: Path) -> None:
    """Loading a file that does not exist raises ModelLoadError naming the path."""
    path = tmp_path / "nowhere.urdf"
    with pytest.raises(ModelLoadError, match=r"nowhere\.urdf") as info:
        RobotModel.from_urdf(path)
    assert info.value.path == str(path)


def test_unparsable_file_raises_model_load_error(tmp_path: Path) -> None:
    """Loading a file that is not a URDF raises ModelLoadError naming the path."""
    path = tmp_path / "broken.urdf"
    path.write_text("<robot name='broken'><link")
    with pytest.raises(ModelLoadError, match=r"broken\.urdf") as info:
        RobotModel.from_urdf(path)
    assert info.value.path == str(path)


def test_unknown_frame_lists_known_frames(arm: RobotModel) -> None:
    """Asking for a frame that does not exist raises UnknownNameError listing the known frames."""
    with pytest.raises(UnknownNameError, match="'gripper'") as info:
        arm.frame_position(np.zeros(3), "gripper")
    assert "tool" in info.value.known
    assert "link1" in str(info.value)


def test_joint_names_are_read(arm: RobotModel) -> None:
    """joint_names lists the URDF's revolute joints in the order of q."""
    assert arm.joint_names == ["joint1", "joint2", "joint3"]
    assert arm.nq == arm.nv == 3


def test_limits_are_read(arm: RobotModel) -> None:
    """Position, velocity and effort limits come from the URDF's <limit> tags."""
    lower, upper = arm.position_limits
    np.testing.assert_array_equal(lower, [-3.14159] * 3)
    np.testing.assert_array_equal(upper, [3.14159] * 3)
    np.testing.assert_array_equal(arm.velocity_limit, [10.0] * 3)
    np.testing.assert_array_equal(arm.effort_limit, [25000.0] * 3)


def test_the_dynamics_buffers_follow_each_call(arm: RobotModel) -> None:
    """The torque and acceleration buffers, taken once, hold the result of each later call."""
    tau_view, ddq_view = torque_buffer(arm).reshape(1, 3), acceleration_buffer(arm).reshape(1, 3)
    for k in range(3):
        q, v, a = np.full(3, 0.1 * k), np.full(3, 0.2), np.full(3, k - 1.0)
        np.testing.assert_array_equal(tau_view[0], arm.inverse_dynamics(q, v, a))
        np.testing.assert_array_equal(ddq_view[0], arm.forward_dynamics(q, v, a))


def test_a_twin_shares_the_model_and_has_data_of_its_own(arm: RobotModel) -> None:
    """A twin computes what its robot computes, into buffers of its own: a call of one leaves the
    other's results as they were (what a thread working beside the robot's needs)."""
    twin = arm.twin()
    assert twin.model is arm.model and twin.data is not arm.data and twin.name == arm.name
    q, v, a = random_states(1)[0]
    expected = arm.inverse_dynamics(q, v, a).copy()
    np.testing.assert_array_equal(twin.inverse_dynamics(q, v, a), expected)
    twin.inverse_dynamics(q, 2 * v, a)
    np.testing.assert_array_equal(torque_buffer(arm), expected)  # the robot's buffer holds its own call


@pytest.mark.parametrize("name", ["planar_3dof", "panda"])
def test_batch_inverse_dynamics_gives_the_bits_of_one_call_per_state(name: str) -> None:
    """RNEA of 16 random states in one batched call equals 16 inverse_dynamics calls bit for bit."""
    robot = RobotModel.planar_arm() if name == "planar_3dof" else load_robot(name)
    rng = np.random.default_rng(3)
    q, v, a = (rng.uniform(-1.0, 1.0, (16, robot.nv)) for _ in range(3))
    tau = np.zeros((16, robot.nv))
    BatchInverseDynamics(robot)(q, v, a, tau)
    for r in range(16):
        np.testing.assert_array_equal(tau[r], robot.inverse_dynamics(q[r], v[r], a[r]))


@pytest.mark.parametrize(
    ("call", "named"),
    [
        (lambda r: r.mass_matrix(np.zeros(2)), "q must be a vector of nq = 3 values, not 2"),
        (lambda r: r.gravity_torque(np.zeros(4)), "q must be a vector of nq = 3 values, not 4"),
        (lambda r: r.frame_position(np.zeros(2), "tool"), "q must be a vector of nq = 3 values, not 2"),
        (lambda r: r.nonlinear_effects(np.zeros(3), np.zeros(2)), "v must be a vector of nv = 3 values"),
        (lambda r: r.inverse_dynamics(np.zeros(3), np.zeros(3), np.zeros(1)), "a must be a vector of nv"),
        (lambda r: r.forward_dynamics(np.zeros(3), np.zeros(3), np.zeros(2)), "tau must be a vector of nv"),
    ],
)
def test_a_vector_of_the_wrong_size_is_named(call: Any, named: str) -> None:
    """A q, v, a or τ of the wrong length names itself and the size it must have (Pinocchio's own
    refusal named its source file and neither)."""
    with pytest.raises(InvalidParameterError, match=re.escape(named)):
        call(RobotModel.planar_arm())
