"""Arm URDFs from published packages, copied without their meshes (tests/data/wild): each one tracks
with the defaults or is refused in one line naming the link or joint, as tests/data/wild/SOURCES.toml
expects; file names do not choose defaults."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from wild_set import TOLERANCE, WILD, Entry, entries, evaluate

from afsmc import ModelLoadError
from afsmc.cli import main
from afsmc.model.registry import load_robot

ENTRIES = entries()


def test_the_set_has_twenty_arms_from_four_packages_with_their_licences() -> None:
    """At least 20 files, from at least four packages, each with a version, a path and a licence."""
    assert len(ENTRIES) >= 20 and len({e.package for e in ENTRIES}) >= 4
    assert all(e.version and e.path and e.license and e.urdf.is_file() for e in ENTRIES)
    assert not any(WILD.rglob("*.obj")) and not any(WILD.rglob("*.stl")) and not any(WILD.rglob("*.dae"))


@pytest.mark.parametrize("entry", ENTRIES, ids=[e.file for e in ENTRIES])
def test_each_wild_urdf_does_what_its_entry_says(entry: Entry) -> None:
    """tracks: ok, max |e| after 0.5 s ≤ 0.01 rad, |τ| within the effort limits; loose: ok, above 0.01 rad;
    refused: one line with the stated reason. A run whose certificate gives a bound stays under it, and an
    `ok` certificate gives one on every joint."""
    row = evaluate(entry)
    if entry.expect == "refused":
        assert not row.loaded and entry.reason in row.reason and "\n" not in row.reason
        return
    assert row.loaded and row.status == "ok", row.reason
    assert row.bounds is None or row.within_bound, (row.late_errors, row.bounds)
    assert not row.certified or (row.bounds is not None and max(row.bounds) <= TOLERANCE), row.failures
    assert np.isnan(row.torque_ratio) or row.torque_ratio <= 1.0
    assert row.late_error <= TOLERANCE if entry.expect == "tracks" else row.late_error > TOLERANCE
    meshes = [w for w in row.warnings if w.startswith("mesh ")]
    assert len(meshes) <= 1  # a missing mesh is one line, not an error


@pytest.mark.parametrize("entry", [e for e in ENTRIES if e.balance], ids=lambda e: e.file)
def test_impossible_inertias_are_refused_naming_the_link_without_balance_inertia(entry: Entry) -> None:
    """The files that need --balance-inertia are refused without it, naming a link and the flag."""
    with pytest.raises(
        ModelLoadError, match=r"link '[^']+': inertia violates the triangle inequality"
    ) as exc:
        load_robot(entry.urdf)
    assert "--balance-inertia" in str(exc.value)


def test_a_file_named_panda_gets_defaults_from_its_contents_not_the_registry(tmp_path: Path) -> None:
    """pybullet's panda.urdf: its fingers (a mimic pair below panda_hand) are locked with a notice, and the
    end effector is the hand it has, not the registry's panda_hand_tcp; no SRDF home."""
    robot = load_robot(WILD / "pybullet" / "panda.urdf")
    assert robot.joint_names == [f"panda_joint{i}" for i in range(1, 8)]
    assert any(
        "locked the gripper joints panda_finger_joint1, panda_finger_joint2" in w for w in robot.warnings
    )
    assert robot.end_effector == "panda_hand"


def test_a_seven_joint_arm_saved_as_ur5_urdf_is_not_given_ur5s_home(tmp_path: Path) -> None:
    """Drake's iiwa14 copied to ur5.urdf loads with its own 7 joints (ur5's 6-value home would be refused)."""
    path = tmp_path / "ur5.urdf"
    shutil.copy(WILD / "drake" / "iiwa14_no_collision.urdf", path)
    robot = load_robot(path)
    assert robot.nv == 7 and robot.name == "ur5" and robot.end_effector is None


def test_a_wild_arm_without_meshes_runs_from_the_command_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`afsmc run --robot FILE`: exit 0; the undeclared drake: prefix and the missing meshes: a line each."""
    urdf = WILD / "airo_models" / "ur5e.urdf"
    argv = ["run", "--robot", str(urdf), "--duration", "0.6", "--out", str(tmp_path), "--quiet"]
    assert main(argv) == 0
    err = capsys.readouterr().err.splitlines()
    assert [line for line in err if "drake:acceleration ×6" in line]
    (missing,) = [line for line in err if "mesh " in line]
    assert "mesh 'visual/base_cable_labels.obj' not found (and 12 more of 13)" in missing


def test_the_docs_table_lists_every_file_with_the_verdict_its_entry_expects() -> None:
    """docs/byo_robot.md's generated wild block has one row per file, whose loads? and tracks? columns
    are what SOURCES.toml expects (and the tests above check), and counts that agree with them."""
    page = (WILD.parents[2] / "docs" / "byo_robot.md").read_text(encoding="utf-8")
    block = page.split("<!-- generated: wild -->")[1].split("<!-- end generated: wild -->")[0]
    rows = {
        cells[0]: cells for cells in ([c.strip() for c in line.split(" | ")] for line in block.splitlines())
    }
    for entry in ENTRIES:
        cells = rows[f"| {Path(entry.file).name}"]
        assert cells[2].startswith("no") == (entry.expect == "refused"), entry.file
        assert (cells[4] == "✓") == (entry.expect == "tracks"), entry.file
    tracks = sum(e.expect == "tracks" for e in ENTRIES)
    assert f"{sum(e.expect != 'refused' for e in ENTRIES)} of {len(ENTRIES)} files" in block
    assert f"; {tracks} track within {TOLERANCE:g} rad" in block


def test_the_docs_table_gives_the_bound_the_certificate_gives_now() -> None:
    """The "largest bound" column of docs/byo_robot.md's wild block is AFSMC's largest bound at the
    block's run length (the tracking scenario's), as the certificate computes it today: the block is
    a slow one, which `docs_blocks.py --check` does not run, and its bounds once went stale."""
    from afsmc.design.certificate import certify
    from afsmc.design.paper import get_scenario
    from afsmc.design.sizing import design

    page = (WILD.parents[2] / "docs" / "byo_robot.md").read_text(encoding="utf-8")
    block = page.split("<!-- generated: wild -->")[1].split("<!-- end generated: wild -->")[0]
    rows = {
        cells[0]: cells for cells in ([c.strip() for c in line.split(" | ")] for line in block.splitlines())
    }
    scenario = get_scenario("tracking")
    for entry in (e for e in ENTRIES if e.expect != "refused"):
        robot = load_robot(entry.urdf, balance_inertia=entry.balance)
        bound = certify(design(robot, scenario), "afsmc", only=True).bounds["afsmc"]
        shown = rows[f"| {Path(entry.file).name}"][7]
        assert shown == (f"{max(bound.total):.3g}" if bound.bounded else "none"), entry.file
