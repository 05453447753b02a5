"""Plant mismatch as a real file: a perturbed copy of a URDF written with yourdfpy.

The simulated plant of a run with a payload or scaled masses can then be opened, checked
and reused like any other robot description.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

from afsmc.core.exceptions import InvalidParameterError, ModelLoadError, UnknownNameError
from afsmc.core.files import atomic_file, written_path
from afsmc.model.meshes import find_mesh
from afsmc.model.mismatch import ModelMismatch
from afsmc.model.robot import RobotModel
from afsmc.model.urdf_checks import check_model

#: Name of the link that carries the payload in a perturbed URDF.
PAYLOAD_LINK = "afsmc_payload"


def write_perturbed_urdf(
    source: str | Path,
    mismatch: ModelMismatch,
    out: str | Path,
    payload_link: str,
    package_dirs: Sequence[Path] = (),
    text: str | None = None,
) -> Path:
    """Write ``source`` with every link's mass and inertia scaled and a payload link added.

    The payload is a point mass on a new link fixed to ``payload_link`` at its origin, so
    Pinocchio merges it into that link's body exactly like :meth:`RobotModel.perturbed`.
    The file is written through :func:`~afsmc.core.files.atomic_file`, so it is never left
    half-done and gets the permissions of the umask.

    Args:
        source: The nominal URDF.
        mismatch: Mass scale and payload [kg].
        out: File to write.
        payload_link: URDF link that carries the payload.
        package_dirs: Folders for ``package://`` URIs (mesh names are written unchanged).
        text: The URDF's text as loaded (``RobotModel.urdf_text``: tool extensions removed,
            inertias balanced); ``None`` reads ``source``.

    Raises:
        UnknownNameError: ``payload_link`` is not a link of the URDF (the links are listed).
    """
    import yourdfpy

    def handler(fname: str) -> str:
        return str(find_mesh(fname, Path(source), package_dirs).path or fname)

    try:
        urdf = yourdfpy.URDF.load(
            str(source) if text is None else io.BytesIO(text.encode("utf-8")),
            build_scene_graph=False,
            load_meshes=False,
            filename_handler=handler,
        )
    except Exception as exc:  # yourdfpy raises lxml, ValueError or its own errors
        raise ModelLoadError(str(source), f"yourdfpy cannot read it ({exc})") from exc
    robot = urdf.robot
    links = [link.name for link in robot.links]
    if mismatch.payload > 0.0 and payload_link not in links:
        raise UnknownNameError("payload link", payload_link, links)
    for link in robot.links:
        if link.inertial is not None and link.inertial.mass is not None:
            link.inertial.mass = mismatch.scaled_mass(link.name, link.inertial.mass)
            if link.inertial.inertia is not None:
                link.inertial.inertia = np.asarray(link.inertial.inertia) * mismatch.inertia_factor
    if mismatch.payload > 0.0:
        inertial = yourdfpy.Inertial(origin=np.eye(4), mass=mismatch.payload, inertia=np.zeros((3, 3)))
        robot.links.append(yourdfpy.Link(name=PAYLOAD_LINK, inertial=inertial))
        robot.joints.append(
            yourdfpy.Joint(
                name=f"{PAYLOAD_LINK}_joint",
                type="fixed",
                parent=payload_link,
                child=PAYLOAD_LINK,
                origin=np.eye(4),
            )
        )
    keep_uris = yourdfpy.filename_handler_null  # write mesh URIs as in the source
    writer = yourdfpy.URDF(
        robot=robot, build_scene_graph=False, load_meshes=False, filename_handler=keep_uris
    )
    with atomic_file(out, binary=True) as f:
        writer.write_xml().write(f, xml_declaration=True, pretty_print=True)
    return Path(out)


def check_mismatch(robot: RobotModel, mismatch: ModelMismatch) -> None:
    """Refuse a mismatch that cannot be built on ``robot``, before anything is written.

    Raises:
        UnknownNameError: The payload frame is not a link of the robot's URDF (or a frame of
            its model, for a robot without a URDF); the known ones are listed.
        InvalidParameterError: The mass scale makes a link's mass infinite.
    """
    if mismatch.payload > 0.0 and robot.urdf is not None:
        frame = robot.payload_carrier(mismatch.payload_frame)
        root = (
            ElementTree.fromstring(robot.urdf_text)
            if robot.urdf_text
            else ElementTree.parse(robot.urdf).getroot()
        )
        links = [str(link.get("name")) for link in root.findall("link")]
        if frame not in links:
            raise UnknownNameError("payload link", frame, links)
    plant = robot.perturbed(mismatch)
    try:  # the plant's mass matrix, as the plant file will be checked when it is loaded
        check_model(plant.source, plant.model, np.asarray(robot.home, dtype=float))
    except ModelLoadError as exc:
        field, value = (
            ("payload", mismatch.payload) if mismatch.payload > 0.0 else ("mass_scale", mismatch.mass_scale)
        )
        raise InvalidParameterError(
            field, value, f"a value that leaves the plant physical ({exc.reason})"
        ) from None


def perturbed_model_file(robot: RobotModel, mismatch: ModelMismatch, out: str | Path) -> RobotModel:
    """Write the perturbed URDF of ``robot`` to ``out`` and load it as the plant's model.

    The plant gets the robot's gravity, package folders and joint reduction, so it differs
    from the controller's model only by the mismatch.

    Raises:
        ModelLoadError: The robot was not loaded from a URDF.
        UnknownNameError: The payload frame is not a link of the URDF.
    """
    if robot.urdf is None:
        raise ModelLoadError(robot.source, "no URDF to perturb")
    frame = robot.payload_carrier(mismatch.payload_frame)
    path = write_perturbed_urdf(robot.urdf, mismatch, out, frame, robot.package_dirs, robot.urdf_text)
    try:  # read back before it replaces the earlier file (see afsmc.core.files.replaced_together)
        plant = RobotModel.from_urdf(written_path(path), gravity=robot.gravity)
    except ModelLoadError as exc:
        raise ModelLoadError(str(path), exc.reason) from None
    plant.package_dirs, plant.end_effector = robot.package_dirs, robot.end_effector
    if robot.reduction is not None:
        joints, locked = robot.reduction
        plant = plant.reduced(joints, locked)
    plant.home = robot.home
    return plant
