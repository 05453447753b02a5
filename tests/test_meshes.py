"""Meshes are for the viewer only (afsmc.model.meshes): looked up in the package folders, a missing or
unreadable one is one warning, and the viewer draws the link from its collision geometry or inertia."""

from __future__ import annotations

import shutil
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

from afsmc.cli import main
from afsmc.model.meshes import find_mesh
from afsmc.model.registry import describe_robot, load_robot

#: The first mesh of ur5's URDF (the base's visual), and the shoulder's visual and collision meshes.
UR5_BASE_MESH = "package://example-robot-data/robots/ur_description/meshes/ur5/visual/base.dae"
UR5_SHOULDER = "package://example-robot-data/robots/ur_description/meshes/ur5/visual/shoulder.dae"
UR5_SHOULDER_COLLISION = (
    "package://example-robot-data/robots/ur_description/meshes/ur5/collision/shoulder.stl"
)


def ur5_copy(tmp_path: Path, replace: dict[str, str], name: str = "ur5_copy.urdf") -> Path:
    """ur5's URDF copied into ``tmp_path`` with some mesh URIs replaced."""
    text = describe_robot("ur5").urdf.read_text(encoding="utf-8")
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _erd_file(uri: str) -> Path:
    path = find_mesh(uri, describe_robot("ur5").urdf, describe_robot("ur5").package_dirs).path
    assert path is not None
    return path


def test_every_ur5_mesh_is_found_under_example_robot_datas_folder() -> None:
    """Each package:// mesh of ur5 is DIR/pkg/rel in example-robot-data's share folder, with no note."""
    desc = describe_robot("ur5")
    uris = [str(m.get("filename")) for m in ElementTree.parse(desc.urdf).getroot().iter("mesh")]
    assert uris and all(uri.startswith("package://") for uri in uris)
    for uri in uris:
        found = find_mesh(uri, desc.urdf, desc.package_dirs)
        assert found.path == desc.package_dirs[-1] / uri[len("package://") :] and not found.note


def test_a_missing_mesh_is_one_warning_and_loading_goes_on(tmp_path: Path) -> None:
    """A package:// mesh found nowhere: the robot loads; one line names it and the folders, in order."""
    path = ur5_copy(tmp_path, {UR5_BASE_MESH: "package://nowhere/base.dae"})
    extra = tmp_path / "extra"
    extra.mkdir()
    erd = describe_robot("ur5").package_dirs[-1]
    robot = load_robot(path, package_dirs=[extra])
    assert robot.nv == 6
    (line,) = [w for w in robot.warnings if w.startswith("mesh ")]
    assert line.startswith(
        f"mesh 'package://nowhere/base.dae' not found; searched: {tmp_path}, {extra}, {erd}"
    )


def test_package_dirs_resolve_relative_paths_and_another_case(tmp_path: Path) -> None:
    """A relative mesh in a --package-dir folder, and a .DAE named .dae, are used (the second with a note)."""
    (tmp_path / "pkg" / "meshes").mkdir(parents=True)
    shutil.copy(_erd_file(UR5_BASE_MESH), tmp_path / "pkg" / "meshes" / "base.dae")
    shutil.copy(_erd_file(UR5_SHOULDER), tmp_path / "pkg" / "meshes" / "SHOULDER.DAE")
    urdf = ur5_copy(tmp_path, {UR5_BASE_MESH: "meshes/base.dae", UR5_SHOULDER: "meshes/shoulder.dae"})
    assert (
        find_mesh("meshes/base.dae", urdf, [tmp_path / "pkg"]).path
        == tmp_path / "pkg" / "meshes" / "base.dae"
    )
    other = find_mesh("meshes/shoulder.dae", urdf, [tmp_path / "pkg"])
    assert other.path == tmp_path / "pkg" / "meshes" / "SHOULDER.DAE" and "another case" in other.note
    robot = load_robot(urdf, package_dirs=[tmp_path / "pkg"], visuals=True)
    paths = [str(g.meshPath) for g in robot.visual_model.geometryObjects]  # type: ignore[union-attr]
    assert str(tmp_path / "pkg" / "meshes" / "SHOULDER.DAE") in paths
    assert any("another case" in w for w in robot.warnings)


def test_a_urdf_and_package_folder_given_relative_to_the_working_folder_show_their_meshes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """`--robot arm/ur5.urdf --package-dir pkgs` from the folder above them: every mesh is found and
    the viewer's geometry builds (Pinocchio read the relative paths from its own folders: 'could not
    be found', exit 2, for an arm whose meshes were all there)."""
    (tmp_path / "pkgs" / "my_ur").mkdir(parents=True)
    (tmp_path / "arm").mkdir()
    shutil.copy(_erd_file(UR5_BASE_MESH), tmp_path / "pkgs" / "my_ur" / "base.dae")
    ur5_copy(tmp_path / "arm", {UR5_BASE_MESH: "package://my_ur/base.dae"}, "ur5.urdf")
    monkeypatch.chdir(tmp_path)
    robot = load_robot("arm/ur5.urdf", package_dirs=["pkgs"], visuals=True)
    paths = [Path(str(g.meshPath)) for g in robot.visual_model.geometryObjects]  # type: ignore[union-attr]
    assert tmp_path / "pkgs" / "my_ur" / "base.dae" in paths and all(p.is_absolute() for p in paths)
    assert not [w for w in robot.warnings if w.startswith("mesh ")]


def test_a_package_folder_given_itself_is_searched(tmp_path: Path) -> None:
    """--package-dir naming the package itself (…/ur_description) finds package://ur_description/rel."""
    folder = tmp_path / "ur_description" / "meshes"
    folder.mkdir(parents=True)
    shutil.copy(_erd_file(UR5_BASE_MESH), folder / "base.dae")
    found = find_mesh(
        "package://ur_description/meshes/base.dae", tmp_path / "a.urdf", [tmp_path / "ur_description"]
    )
    assert found.path == folder / "base.dae"


def test_a_package_path_that_climbs_out_of_its_package_is_not_followed(tmp_path: Path) -> None:
    """package://pkg/../../x leaves the package: it is not looked up (the viewer draws a stand-in)."""
    (tmp_path / "secret.stl").write_text("solid s\nendsolid s\n")
    uri = "package://pkg/../../secret.stl"
    found = find_mesh(uri, tmp_path / "a.urdf", [tmp_path / "share"])
    assert found.path is None and "climbs out of its package 'pkg'" in found.note


def test_missing_meshes_are_drawn_from_collision_geometry_or_as_the_inertia_box(tmp_path: Path) -> None:
    """The shoulder (visual mesh missing, collision mesh there) is drawn with its collision mesh; the base
    (both missing) as a box whose inertia, for the link's mass, is the link's inertia tensor."""
    missing = {UR5_SHOULDER: "package://nowhere/s.dae", UR5_BASE_MESH: "package://nowhere/b.dae"}
    base_collision = "package://example-robot-data/robots/ur_description/meshes/ur5/collision/base.stl"
    urdf = ur5_copy(tmp_path, {**missing, base_collision: "package://nowhere/b.stl"})
    robot = load_robot(urdf, visuals=True)
    geometry = robot.visual_model
    assert geometry is not None
    by_link = {robot.model.frames[g.parentFrame].name: g for g in geometry.geometryObjects}
    assert str(by_link["shoulder_link"].meshPath) == str(_erd_file(UR5_SHOULDER_COLLISION))
    box = by_link["base_link"].geometry
    assert type(box).__name__ == "Box"
    sides = 2.0 * np.asarray(box.halfSide)
    mass = 4.0  # ur5's base_link: mass 4, inertia diag(0.00443333156, 0.00443333156, 0.0072)
    box_inertia = (
        mass
        / 12.0
        * np.array(
            [sides[1] ** 2 + sides[2] ** 2, sides[0] ** 2 + sides[2] ** 2, sides[0] ** 2 + sides[1] ** 2]
        )
    )
    rotation = by_link["base_link"].placement.rotation
    tensor = rotation @ np.diag(box_inertia) @ rotation.T
    np.testing.assert_allclose(tensor, np.diag([0.00443333156, 0.00443333156, 0.0072]), atol=1e-12)


def test_a_corrupt_mesh_is_a_warning_and_animate_writes_its_page(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A mesh file that is not a mesh: `afsmc animate` warns, draws a stand-in and exits 0 (no traceback)."""
    (tmp_path / "broken.stl").write_text("solid x\nfacet garbage\n")
    urdf = ur5_copy(tmp_path, {UR5_BASE_MESH: "broken.stl"})
    out = tmp_path / "out"
    assert main(["run", "--robot", str(urdf), "--duration", "0.05", "--out", str(out), "--quiet"]) == 0
    html = tmp_path / "run.html"
    assert main(["animate", str(out / "ur5_copy_tracking_afsmc.npz"), "--html", str(html)]) == 0
    err = capsys.readouterr().err
    assert "mesh 'broken.stl' cannot be read" in err and "Traceback" not in err
    assert html.is_file() and html.stat().st_size > 0
