"""The generated C dynamics against Pinocchio, on every arm of `afsmc robots` and on every joint type."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from afsmc import InvalidParameterError, RobotModel
from afsmc.codegen import CompiledDynamics, find_compiler, generate, shared_library
from afsmc.codegen.expressions import Code
from afsmc.codegen.spatial import BODY_PARAMETERS
from afsmc.core.exceptions import CompilerError
from afsmc.model.registry import load_robot, robot_names

DATA = Path(__file__).parent / "data" / "codegen"
#: Random states per arm (the three of the issue get 10 000).
STATES = 100
#: The arms of the issue, and their random states.
ISSUE_ARMS, ISSUE_STATES = ("planar_3dof", "ur5", "panda"), 10_000
#: Relative agreement with Pinocchio (docs/deploy.md quotes it).
TOLERANCE = 1e-12


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A cache folder of this module's libraries (a missing compiler skips the module, saying so)."""
    try:
        find_compiler()
    except CompilerError as exc:
        pytest.skip(f"no C compiler to test generated code: {exc}")
    return tmp_path_factory.mktemp("codegen")


@functools.cache
def _robot(name: str) -> RobotModel:
    return load_robot(name)


def random_states(model: pin.Model, count: int, seed: int = 0) -> list[tuple[np.ndarray, ...]]:
    """(q, v, a) with every joint angle in [−π, π], v ~ N(0, 2²), a ~ N(0, 5²)."""
    rng = np.random.default_rng(seed)
    return [
        (
            pin.integrate(model, pin.neutral(model), rng.uniform(-np.pi, np.pi, model.nv)),
            2.0 * rng.standard_normal(model.nv),
            5.0 * rng.standard_normal(model.nv),
        )
        for _ in range(count)
    ]


def worst_errors(
    robot: RobotModel, dynamics: CompiledDynamics, count: int, in_torque: bool = False
) -> tuple[float, float, float]:
    """Largest relative differences to Pinocchio: RNEA, ABA, and (``in_torque``) ABA's through B(q)."""
    model, data = robot.model, robot.data
    rnea_error = aba_error = torque_error = 0.0
    for q, v, a in random_states(model, count):
        tau = pin.rnea(model, data, q, v, a).copy()
        scale = np.max(np.abs(tau))
        rnea_error = max(rnea_error, np.max(np.abs(dynamics.rnea(q, v, a) - tau)) / scale)
        expected = pin.aba(model, data, q, v, tau).copy()
        found = dynamics.aba(q, v, tau)
        aba_error = max(aba_error, np.max(np.abs(found - expected)) / np.max(np.abs(expected)))
        if in_torque:
            inertia = robot.mass_matrix(q)
            torque_error = max(torque_error, np.max(np.abs(inertia @ (found - expected))) / scale)
    return rnea_error, aba_error, torque_error


@pytest.mark.parametrize("name", robot_names())
def test_every_arm_matches_pinocchio(name: str, cache: Path) -> None:
    """RNEA agrees with Pinocchio's to 1e-12 relative; ABA too, its difference measured in torque."""
    robot = _robot(name)
    dynamics = CompiledDynamics(generate(robot), cache)
    rnea_error, _, torque_error = worst_errors(robot, dynamics, STATES, in_torque=True)
    assert rnea_error < TOLERANCE
    assert torque_error < TOLERANCE


@pytest.mark.parametrize("name", ISSUE_ARMS)
def test_issue_arms_match_pinocchio_accelerations(name: str, cache: Path) -> None:
    """On the issue's three arms ABA's accelerations themselves agree to 1e-12 relative on 10 000 states."""
    robot = _robot(name)
    rnea_error, aba_error, _ = worst_errors(robot, CompiledDynamics(generate(robot), cache), ISSUE_STATES)
    assert rnea_error < TOLERANCE
    assert aba_error < TOLERANCE


def test_every_joint_type_matches_pinocchio(cache: Path) -> None:
    """Oblique and aligned revolute, continuous and prismatic joints, a branch, a folded body, armature."""
    robot = RobotModel.from_urdf(DATA / "mixed_joints.urdf")
    kinds = {robot.model.joints[i].shortname() for i in range(1, robot.model.njoints)}
    assert {"JointModelRUBX", "JointModelRevoluteUnboundedUnaligned", "JointModelPZ"} <= kinds
    robot.model.armature[:] = np.linspace(0.01, 0.07, robot.nv)
    rnea_error, aba_error, _ = worst_errors(robot, CompiledDynamics(generate(robot, "mixed"), cache), 1000)
    assert rnea_error < TOLERANCE
    assert aba_error < TOLERANCE


def test_joint_type_without_generator_is_refused() -> None:
    """A spherical joint is refused, naming the joint and the types that are handled."""
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    model.appendBodyToJoint(joint, pin.Inertia.Random(), pin.SE3.Identity())
    with pytest.raises(InvalidParameterError, match="joint ball must be revolute, continuous or prismatic"):
        generate(model)


def test_functions_are_plain_and_reentrant(cache: Path) -> None:
    """The header declares double-array functions only (C linkage, no restrict: C++ includes it), the
    source defines them with restrict, and keeps no state between calls."""
    generated = generate(_robot("ur5"))
    assert "void ur5_rnea(const double *q" in generated.header and "restrict" not in generated.header
    assert 'extern "C"' in generated.header
    assert "void ur5_rnea(const double *restrict q" in generated.source
    assert "#define UR5_NV 6" in generated.header
    assert "static" not in generated.source and "struct" not in generated.source
    dynamics = CompiledDynamics(generated, cache)
    q, v, a = random_states(_robot("ur5").model, 1)[0]
    assert np.array_equal(dynamics.rnea(q, v, a), dynamics.rnea(q, v, a))


def test_library_is_compiled_once(cache: Path) -> None:
    """A second build of the same sources finds the first one's library instead of compiling again."""
    generated = generate(_robot("planar_3dof"), "once")
    first = shared_library("once_dynamics", generated.files, cache)
    stamp = first.stat().st_mtime_ns
    assert shared_library("once_dynamics", generated.files, cache) == first
    assert first.stat().st_mtime_ns == stamp


def test_compiler_errors_are_reported(cache: Path) -> None:
    """Code the compiler refuses (here only a warning, under -Werror) raises with its output."""
    with pytest.raises(CompilerError, match="unused variable"):
        shared_library("broken", {"broken.c": "void f(void) { int unused; }\n"}, cache)


def test_missing_compiler_is_reported(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """Without a compiler the build says so and how to give one."""
    monkeypatch.setenv("CC", "no-such-compiler-afsmc")
    with pytest.raises(CompilerError, match="no C compiler: 'no-such-compiler-afsmc' is not on the PATH"):
        shared_library("none", {"none.c": "void f(void) {}\n"}, tmp_path)


@pytest.mark.parametrize(
    ("name", "cxx"),
    [
        *[("g++", True), ("/usr/bin/clang++", True), ("x86_64-linux-gnu-g++-12", True), ("cxx", True)],
        *[("g++-mp-13", True), ("x86_64-w64-mingw32-g++-posix", True), ("icpx", True), ("CC", True)],
        *[("gcc", False), ("cc", False), ("clang-17", False), ("/opt/cross/bin/arm-none-eabi-gcc", False)],
        *[("x86_64-w64-mingw32-gcc-posix", False), ("icx", False), ("tcc", False), ("musl-gcc", False)],
    ],
)
def test_a_cxx_compiler_as_cc_is_named(monkeypatch: pytest.MonkeyPatch, name: str, cxx: bool) -> None:
    """CC naming a C++ driver is refused with the reason (it rejects -std=c99); a C compiler is taken."""
    monkeypatch.setenv("CC", name)
    monkeypatch.setattr("shutil.which", lambda command: f"/usr/bin/{Path(command).name}")
    if cxx:
        with pytest.raises(CompilerError, match="is a C\\+\\+ compiler; the generated code is C99"):
            find_compiler()
    else:
        assert find_compiler() == f"/usr/bin/{Path(name).name}"


def test_wrong_sizes_are_refused(cache: Path) -> None:
    """A state of the wrong size is refused before the C code reads past its end."""
    dynamics = CompiledDynamics(generate(_robot("planar_3dof")), cache)
    with pytest.raises(InvalidParameterError, match="q must be a vector of 3 numbers"):
        dynamics.rnea(np.zeros(2), np.zeros(3), np.zeros(3))


def test_code_folds_numbers() -> None:
    """Zero terms vanish, unit factors disappear and numbers fold, leaving one line for a real sum."""
    code = Code()
    assert code.dot([(1.0, "x", 0.0), (1.0, 2.0, 3.0)]) == 6.0
    assert code.mul("x", 1.0) == "x"
    name = code.dot([(1.0, "x", 2.0), (-1.0, "y", "z")])
    assert code.lines == [f"const double {name} = x * 2.0 - y * z;"]
    code.assign("out[0]", name)
    code.let("unused_value")
    assert code.used_lines() == code.lines[:2]


def test_given_inertias_give_the_folded_codes_results(cache: Path) -> None:
    """With the inertias as parameters, ur5's library gives the folded code's bits on its own model,
    and on a model with scaled masses and a payload (its parameters, the same library) Pinocchio's
    results to 1e-12; parameters of the wrong size or missing are refused."""
    from afsmc import ModelMismatch
    from afsmc.codegen import inertial_parameters

    robot = _robot("ur5")
    given = CompiledDynamics(generate(robot, inertias_given=True), cache)
    folded = CompiledDynamics(generate(robot), cache)
    p = np.array(inertial_parameters(robot))
    assert given.generated.parameters == p.size == BODY_PARAMETERS * robot.nv
    for q, v, a in random_states(robot.model, 200):
        np.testing.assert_array_equal(given.rnea(q, v, a, p), folded.rnea(q, v, a))
        np.testing.assert_array_equal(given.aba(q, v, a, p), folded.aba(q, v, a))
    heavier = robot.perturbed(ModelMismatch(mass_scale=1.4, payload=2.0))
    p = np.array(inertial_parameters(heavier))
    model, data = heavier.model, heavier.data
    for q, v, a in random_states(model, 200, seed=1):
        tau = pin.rnea(model, data, q, v, a).copy()
        assert np.max(np.abs(given.rnea(q, v, a, p) - tau)) < TOLERANCE * np.max(np.abs(tau))
        inertia = heavier.mass_matrix(q)
        error = inertia @ (given.aba(q, v, tau, p) - pin.aba(model, data, q, v, tau))
        assert np.max(np.abs(error)) < TOLERANCE * np.max(np.abs(tau))
    with pytest.raises(InvalidParameterError, match="parameters"):
        given.rnea(q, v, a)
    with pytest.raises(InvalidParameterError, match="parameters"):
        given.rnea(q, v, a, p[:-1])
    with pytest.raises(InvalidParameterError, match="parameters"):
        folded.rnea(q, v, a, p)
