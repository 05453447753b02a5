"""The command line on other robots: `afsmc robots`, --robot/--joints/--payload, and their bad inputs."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pinocchio as pin
import pytest

from afsmc.cli import main
from afsmc.model.perturbed_urdf import PAYLOAD_LINK
from afsmc.model.registry import load_robot, robot_names

UR5_JOINTS = (
    "shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint"
)
UR5_LINKS = (
    "base_link, shoulder_link, upper_arm_link, forearm_link, wrist_1_link, wrist_2_link, "
    "wrist_3_link, ee_link, base, tool0, world"
)
Json = dict[str, Any]
COMPARE_UR5 = ["compare", "--robot", "ur5", "--scenario", "tracking", "--duration", "0.2"]


def robots_table(capsys: pytest.CaptureFixture[str]) -> dict[str, list[str]]:
    """`afsmc robots` parsed into {name: [DOF, controlled, end effector]}."""
    assert main(["robots"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].split() == ["name", "DOF", "controlled", "end", "effector"]
    return {line.split()[0]: line.split()[1:] for line in lines[1:]}


def test_robots_lists_ur5_with_six_dof(capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc robots` lists ur5 with 6 DOF, all 6 controlled, end effector tool0."""
    assert robots_table(capsys)["ur5"] == ["6", "6", "tool0"]


def test_robots_lists_panda_with_nine_and_seven(capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc robots` lists panda with 9 DOF of which 7 (the arm) are controlled by default."""
    assert robots_table(capsys)["panda"] == ["9", "7", "panda_hand_tcp"]


def test_robots_lists_every_registry_name(capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc robots` has one row per name that --robot accepts, in the registry's order."""
    assert list(robots_table(capsys)) == robot_names()


def test_robots_of_one_robot_lists_its_controlled_joints_in_order_with_their_limits(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """`afsmc robots ur5` gives its six joints in the model's order with the URDF's limits (the
    order of every per-joint array); panda's seven (its fingers locked); a joint without limits
    shows `-`; docs/cli.md shows the ur5 table as printed."""
    assert main(["robots", "ur5"]) == 0
    printed = capsys.readouterr().out
    lines = printed.strip().splitlines()
    robot = load_robot("ur5")
    assert lines[0] == "ur5: 6 controlled joints, end effector tool0"
    assert [line.split()[0] for line in lines[2:]] == robot.joint_names
    assert lines[2].split()[1:] == ["rad", "-6.283", "6.283", "3.15", "rad/s", "150", "N·m"]
    text = (Path(__file__).parents[1] / "docs" / "cli.md").read_text(encoding="utf-8")
    assert "$ afsmc robots ur5\n" + printed in text
    assert main(["robots", "panda"]) == 0
    assert len(capsys.readouterr().out.strip().splitlines()) == 2 + 7
    assert main(["robots", "double_pendulum_continuous"]) == 0
    assert capsys.readouterr().out.strip().splitlines()[-1].split() == ["joint2", "rad", "-", "-", "-", "-"]


def test_robots_of_one_robot_loads_it_as_the_other_commands_do(capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc robots FILE` refuses an unbalanced inertia and names --balance-inertia, which it takes
    (it refused the flag it named); --joints gives the subset; the list of every robot takes none."""
    xarm = str(Path(__file__).parent / "data" / "wild" / "pybullet" / "xarm6_robot.urdf")
    assert main(["robots", xarm]) == 2
    assert "pass --balance-inertia" in capsys.readouterr().err
    assert main(["robots", xarm, "--balance-inertia"]) == 0
    captured = capsys.readouterr()
    assert "balanced to" in captured.err and captured.out.startswith("xarm6_robot: 6 controlled joints")
    assert main(["robots", "ur5", "--joints", "elbow_joint"]) == 0
    assert [line.split()[0] for line in capsys.readouterr().out.splitlines()[2:]] == ["elbow_joint"]
    assert main(["robots", "--balance-inertia"]) == 2
    assert "--balance-inertia must be given with a robot" in capsys.readouterr().err


def fixed_urdf(folder: Path) -> Path:
    """A URDF with two links and only a fixed joint."""
    path = folder / "fixed.urdf"
    path.write_text(
        '<robot name="fixed"><link name="a"/><link name="b"/>'
        '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>'
    )
    return path


@pytest.mark.parametrize(
    "extra, message",
    [
        (
            ["--robot", "ur6"],
            f"unknown robot 'ur6'; known: {', '.join(robot_names())}; did you mean 'ur5'?",
        ),
        (
            ["--robot", "{tmp}/fixed.urdf"],
            "cannot load robot model '{tmp}/fixed.urdf': the model has no movable joints",
        ),
        (
            ["--robot", "ur5", "--joints", "shoulder_pan_joint,elbow"],
            f"unknown joint 'elbow'; known: {UR5_JOINTS}",
        ),
        (
            ["--robot", "ur5", "--joints", "shoulder_pan_joint,elbow_joint", "--kp", "1,2,3"],
            "--kp must be a scalar or 2 values (one per joint); got (1.0, 2.0, 3.0)",
        ),
        (
            ["--robot", "ur5", "--kd", "1,2"],
            "--kd must be a scalar or 6 values (one per joint); got (1.0, 2.0)",
        ),
        (
            ["--robot", "ur5", "--payload", "1", "--payload-frame", "hand"],
            f"unknown payload link 'hand'; known: {UR5_LINKS}",
        ),
    ],
    ids=["unknown-robot", "no-movable-joints", "unknown-joint", "kp-length", "kd-length", "payload-frame"],
)
@pytest.mark.parametrize("command", ["run", "compare"])
def test_bad_robot_input_is_one_line_and_exit_2(
    command: str, extra: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Each bad input of issue 4 prints exactly one line, `afsmc: error: <message>`, and exits 2."""
    fixed_urdf(tmp_path)
    out = ["--out", str(tmp_path / "out")] if command == "run" else ["--json", str(tmp_path / "c.json")]
    argv = [command, *[a.replace("{tmp}", str(tmp_path)) for a in extra], "--duration", "0.1", *out]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.err.splitlines() == [f"afsmc: error: {message.replace('{tmp}', str(tmp_path))}"]
    assert captured.out == ""


def test_unused_gain_of_the_wrong_length_is_rejected(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`run --controller afsmc --k-r 1,2` on ur5 (6 joints): a gain afsmc does not use is refused as
    such (issue 29); for smc, which uses it, its length is: one line, exit 2 each."""
    argv = ["run", "--robot", "ur5", "--k-r", "1,2", "--duration", "0.1", "--out", str(tmp_path)]
    assert main([*argv, "--controller", "afsmc"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "afsmc: error: --k-r must be left out with controller afsmc: it sets the switching gain K_r, "
        "which only smc, smc-bl, smc-dob use; got (1.0, 2.0)"
    ]
    assert main([*argv, "--controller", "smc"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "afsmc: error: --k-r must be a scalar or 6 values (one per joint); got (1.0, 2.0)"
    ]


@pytest.fixture(scope="module")
def compare_json(tmp_path_factory: pytest.TempPathFactory) -> tuple[Json, Json]:
    """`compare --json` on ur5 and on the planar arm, 0.2 s of tracking each."""
    folder = tmp_path_factory.mktemp("compare")
    assert main([*COMPARE_UR5, "--json", str(folder / "ur5.json")]) == 0
    assert (
        main(["compare", "--scenario", "tracking", "--duration", "0.2", "--json", str(folder / "p.json")])
        == 0
    )
    return json.loads((folder / "ur5.json").read_text()), json.loads((folder / "p.json").read_text())


def test_compare_ur5_json_has_six_values_per_index(compare_json: tuple[Json, Json]) -> None:
    """`compare --robot ur5 --json` holds one value per ur5 joint (6) for each controller and index."""
    ur5, _ = compare_json
    assert set(ur5["controllers"]) == {"smc", "fsmc", "afsmc"}
    for entry in ur5["controllers"].values():
        assert entry["status"] == "ok"
        for key, value in entry.items():
            if isinstance(value, list):
                assert len(value) == 6, key


def test_compare_ur5_json_has_the_planar_arm_shape(compare_json: tuple[Json, Json]) -> None:
    """The ur5 JSON has the same keys, at every level, as the planar arm's; only list lengths differ."""
    ur5, planar = compare_json
    assert ur5.keys() == planar.keys()
    assert {k: v for k, v in ur5.items() if k not in ("controllers", "certificates")} == {
        k: v for k, v in planar.items() if k not in ("controllers", "certificates")
    }
    assert ur5["certificates"].keys() == planar["certificates"].keys()
    assert ur5["controllers"].keys() == planar["controllers"].keys()
    for name, entry in ur5["controllers"].items():
        assert entry.keys() == planar["controllers"][name].keys()
        for key, value in entry.items():
            assert type(value) is type(planar["controllers"][name][key]), key
            if isinstance(value, list):
                assert len(planar["controllers"][name][key]) == 3, key


def test_compare_with_payload_writes_the_plant_beside_the_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """With --payload, compare writes plant.urdf beside the JSON: ur5 with the payload on tool0."""
    out = tmp_path / "ur5.json"
    assert main([*COMPARE_UR5, "--payload", "2.5", "--json", str(out)]) == 0
    plant = tmp_path / "plant.urdf"
    assert out.is_file() and plant.is_file()
    assert f"plant: {plant}" in capsys.readouterr().err
    nominal, written = load_robot("ur5").model, pin.buildModelFromUrdf(str(plant))
    assert written.existFrame(PAYLOAD_LINK)
    assert written.frames[written.getFrameId(PAYLOAD_LINK)].parentJoint == written.getJointId("wrist_3_joint")
    mass = sum(inertia.mass for inertia in written.inertias)
    assert mass == pytest.approx(sum(inertia.mass for inertia in nominal.inertias) + 2.5, rel=1e-12)


def test_compare_without_payload_writes_no_plant(tmp_path: Path) -> None:
    """Without a mismatch, compare writes only the JSON (the plant is the nominal URDF)."""
    assert main([*COMPARE_UR5, "--duration", "0.1", "--json", str(tmp_path / "c.json")]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.json"]


def test_run_panda_with_a_joint_subset_writes_one_value_per_chosen_joint(tmp_path: Path) -> None:
    """`run --robot panda --joints a,b` controls those two joints: the metrics hold 2 values."""
    argv = ["run", "--robot", "panda", "--joints", "panda_joint2,panda_joint4", "--duration", "0.1"]
    assert main([*argv, "--out", str(tmp_path)]) == 0
    metrics = json.loads((tmp_path / "panda_tracking_afsmc.json").read_text())
    assert metrics["status"] == "ok" and len(metrics["iae"]) == 2


def test_package_dir_finds_the_meshes_of_a_user_package(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A URDF whose meshes are in a user package runs with one warning line naming the first missing
    mesh and where it looked (meshes are for the viewer only); with --package-dir, no warning."""
    from afsmc.model.registry import describe_robot

    ur5 = describe_robot("ur5")
    (tmp_path / "workspace").mkdir()
    (tmp_path / "workspace" / "my_arm").symlink_to(ur5.package_dirs[-1] / "example-robot-data")
    text = ur5.urdf.read_text().replace("package://example-robot-data/", "package://my_arm/")
    urdf = tmp_path / "my_ur5.urdf"
    urdf.write_text(text)
    run = ["run", "--robot", str(urdf), "--duration", "0.01", "--out", str(tmp_path / "out")]
    assert main(run) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert (
        len(err) == 1
        and err[0].startswith("afsmc: warning: mesh 'package://my_arm/")
        and "searched" in err[0]
    )
    assert main([*run, "--package-dir", str(tmp_path / "workspace")]) == 0
    assert "mesh" not in capsys.readouterr().err


def test_matrix_writes_a_row_per_robot_and_controller(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`afsmc matrix` runs each controller on each robot with the defaults and writes the Markdown table."""
    out = tmp_path / "matrix.md"
    argv = [
        "matrix",
        "--robots",
        "ur5,UR3",
        "--controllers",
        "ctc,afsmc",
        "--duration",
        "0.6",
        "--markdown",
        str(out),
    ]
    assert main([*argv, "--quiet"]) == 0
    rows = [line for line in out.read_text().splitlines() if line.startswith("| ur")]
    assert [r.split(" | ")[:2] for r in rows] == [
        ["| ur5", "ctc"],
        ["| ur5", "afsmc"],
        ["| ur3", "ctc"],
        ["| ur3", "afsmc"],
    ]
    assert all(r.endswith("| ✓ | ✓ | ✓ |") for r in rows if "afsmc" in r)
    printed = capsys.readouterr().out
    assert printed.startswith("| robot | controller | status |")
    assert "\n- AFSMC tracks on all 2 robots (" in printed  # FSMC, not run, is not named


def test_matrix_takes_every_controller_and_says_which_get_no_bound(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Any controller of afsmc has a row (smc-sta and smc-dob were 'unknown'); one without a
    certificate (smc-dob) has no bound, said as such, not a number."""
    out = tmp_path / "matrix.md"
    argv = ["matrix", "--robots", "ur5", "--controllers", "smc-sta,smc-dob", "--duration", "0.6"]
    main([*argv, "--markdown", str(out), "--quiet"])
    rows = {r.split(" | ")[1]: r for r in out.read_text().splitlines() if r.startswith("| ur5")}
    assert set(rows) == {"smc-sta", "smc-dob"}
    bound = {name: row.split(" | ")[7] for name, row in rows.items()}
    assert bound["smc-dob"] == "none" and float(bound["smc-sta"]) > 0
    assert "certificate of smc-dob fails: no certificate for this controller" in capsys.readouterr().err


def test_output_piped_into_a_reader_that_leaves_is_not_an_error() -> None:
    """`afsmc robots | head -1`: the closed pipe ends afsmc quietly, exit 0 and nothing on stderr."""
    import subprocess
    import sys
    from pathlib import Path

    script = Path(sys.executable).parent / "afsmc"  # the installed command
    proc = subprocess.run(
        f"'{script}' robots | head -1",
        shell=True,
        capture_output=True,
        text=True,
        executable="/bin/bash",
        timeout=120,
    )
    assert proc.stdout.startswith("name") and proc.stderr == ""


def test_a_matrix_of_one_robot_speaks_of_the_robot(capsys: pytest.CaptureFixture[str]) -> None:
    """`afsmc matrix --robots ur5` says "on the robot" and gives its one error, where it said "on all
    1 robots" and "from 0.31 mrad on ur5 to 0.31 mrad on ur5"."""
    main(["matrix", "--robots", "ur5", "--duration", "0.8"])
    findings = [line for line in capsys.readouterr().out.splitlines() if line.startswith("- ")]
    assert findings and findings[0].startswith("- FSMC and AFSMC both track on the robot (largest error")
    assert " mrad on ur5 to " not in findings[0]
    assert all(" 1 robots" not in line for line in findings)
