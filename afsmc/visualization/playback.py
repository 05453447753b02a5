"""Replay a :class:`~afsmc.simulation.result.SimulationResult` in Meshcat: live, or as one HTML file.

Playback runs at ``speed`` times real time (1 is real time, 0.25 four times slower): frame
``k`` of a ``fps`` animation shows the sample nearest to ``t[0] + k * speed / fps``. A run is
shown in at most :data:`MAX_FRAMES` frames.

The animation is stored at a scene node of its own, :data:`ANIMATION_PATH`, which a page gets
after every object, transform and property of the scene. Meshcat stores it at the scene's root by
default, so an exported page (and a browser that connects later) played it before the rest of the
scene arrived; three.js's mixer then writes a property only when its track's value changes, so a
glyph's visibility applied a few frames late stuck (the readout's overlapping digits).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from afsmc.core.exceptions import InvalidParameterError, ViewerError
from afsmc.core.files import check_output_path, write_text
from afsmc.core.validation import positive_float
from afsmc.model.provenance import INFO_KEY, robot_from_record, robot_record
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult, first_bad_time
from afsmc.visualization.payload import payload_view
from afsmc.visualization.readout import time_labels
from afsmc.visualization.scene import ROOT, ArmScene, end_effector_path
from afsmc.visualization.server import MeshcatServer

#: Frames per second of live playback and of recorded animations.
FPS = 30
#: Most frames a run is shown in (10 minutes at 30 frames per second).
MAX_FRAMES = 18_000
#: Scene node that holds the recorded animation: a top-level node made after the scene's own, so
#: Meshcat's server (which sends its tree depth first, in the order nodes were made) sends it last.
ANIMATION_PATH = "/afsmc_animation"


def check_speed(span: float, speed: float, fps: float = FPS) -> float:
    """``speed``, once checked for playing a run of ``span`` [s] at ``fps``: a command checks it
    before the run, so that a speed too slow is refused before any server starts.

    Raises:
        InvalidParameterError: ``fps`` or ``speed`` is not a positive number, or the run would take
            more than :data:`MAX_FRAMES` frames (the message gives the slowest speed).
    """
    fps = positive_float("fps", fps)
    speed = positive_float("speed", speed)
    if not span * fps / speed < MAX_FRAMES:
        slowest = f"{span * fps / (MAX_FRAMES - 1):.3g}"
        expected = f"at least {slowest} for this {span:g} s run (at most {MAX_FRAMES} frames at {fps:g} fps)"
        raise InvalidParameterError("speed", speed, expected)
    return speed


def frame_samples(t: NDArray[np.float64], fps: float = FPS, speed: float = 1.0) -> NDArray[np.intp]:
    """Index of the sample shown at each frame, for playback at ``speed`` x real time.

    Raises:
        InvalidParameterError: ``fps`` or ``speed`` is not a positive number, or the run would
            take more than :data:`MAX_FRAMES` frames (the message gives the slowest speed).
    """
    if t.size == 0:
        positive_float("fps", fps), positive_float("speed", speed)
        return np.zeros(0, dtype=np.intp)
    span = float(t[-1] - t[0])
    count = span * fps / check_speed(span, speed, fps)
    times = t[0] + np.arange(int(np.floor(count + 1e-9)) + 1) * speed / fps
    index = np.clip(np.searchsorted(t, times), 0, t.size - 1)
    left = np.clip(index - 1, 0, t.size - 1)
    return np.where(np.abs(t[left] - times) <= np.abs(t[index] - times), left, index)


def result_robot(result: SimulationResult) -> RobotModel:
    """The robot a result was computed with, rebuilt with its visual geometry.

    Raises:
        ViewerError: The result does not say which robot it was (pass the robot instead).
    """
    record = result.info.get(INFO_KEY)
    if not isinstance(record, dict):
        raise ViewerError("the result does not record its robot; pass the robot (CLI: --robot)")
    return robot_from_record(record)


def other_robot(robot: RobotModel, result: SimulationResult) -> str:
    """What tells that ``result`` is not a run of ``robot``: the URDF file's stem or the joints it
    records are others ("" when they are the same, or when the result or the robot records none).
    Stems, not paths: a result made on another machine names its own copy of the URDF."""
    recorded, shown = result.info.get(INFO_KEY), robot_record(robot)
    if not isinstance(recorded, dict) or shown is None:
        return ""
    joints = [str(j) for j in recorded.get("joints") or ()]
    run, on = Path(str(recorded.get("spec"))).stem, Path(shown["spec"]).stem  # the bundled arm's is its name
    if run != on:
        return f"the result is a run of {run}, shown on {on}"
    if joints != shown["joints"]:
        return f"the result is a run of joints {', '.join(joints)}, shown on {', '.join(shown['joints'])}"
    return ""


def check_result(robot: RobotModel, result: SimulationResult) -> None:
    """Raise unless ``result`` can be shown on ``robot``: samples, nq columns, finite t, q, q_d.

    Raises:
        ViewerError: No samples, or ``q``/``q_d`` without one row per sample and nq columns.
        InvalidParameterError: A non-finite or decreasing ``t``, or a non-finite ``q``/``q_d``
            (the field, the first bad value and its sample in the message).
    """
    if result.t.ndim != 1 or result.t.size == 0:
        raise ViewerError("the result has no samples to show")
    for name in ("q", "q_d"):
        values = getattr(result, name)
        if values.ndim != 2 or values.shape[0] != result.t.size:
            raise ViewerError(f"the result's {name} has {values.shape[0]} rows; t has {result.t.size}")
        if values.shape[1] != robot.nq:
            columns = values.shape[1]
            raise ViewerError(f"the result's {name} has {columns} columns; {robot.source} has {robot.nq}")
    for name in ("t", "q", "q_d"):
        values = getattr(result, name)
        bad = np.flatnonzero(~np.isfinite(values).reshape(result.t.size, -1).all(axis=1))
        if bad.size:
            row = np.atleast_1d(values[bad[0]])
            value = float(row[~np.isfinite(row)][0])
            raise InvalidParameterError(name, value, f"finite at every sample (sample {bad[0]} is not)")
    k = first_bad_time(result.t)  # finite by now: a time that goes back
    if k is not None:
        raise InvalidParameterError("t", float(result.t[k]), f"non-decreasing (sample {k} goes back)")


def show_result(scene: ArmScene, result: SimulationResult) -> ArmScene:
    """Frame ``scene`` on ``result``'s whole motion, show its first sample and its desired path
    (and the payload of its grasp, if it has one).

    The scene keeps its geometry, so a live viewer shows one run after another without
    sending the meshes again.
    """
    check_result(scene.robot, result)
    desired = end_effector_path(scene.robot, result.q_d)
    shown = result.q if scene.ghost is None else np.concatenate([result.q, result.q_d])
    scene.frame(shown, paths=(desired, end_effector_path(scene.robot, result.q)))
    scene.display(result.q[0], result.q_d[0])
    scene.payload = payload_view(scene.viewer, ROOT, scene.robot, result)
    if scene.payload is not None:
        scene.payload.show(0)
    scene.set_path(desired, desired=True)
    scene.set_path(result.q[:1])  # clears the traced path of an earlier run
    return scene


def build_scene(viewer: Any, result: SimulationResult, robot: RobotModel, ghost: bool = True) -> ArmScene:
    """A new scene of ``robot`` in ``viewer`` showing ``result`` (see :func:`show_result`)."""
    check_result(robot, result)  # before any geometry is sent
    return show_result(ArmScene(robot, viewer, ghost=ghost), result)


def record_animation(
    scene: ArmScene, result: SimulationResult, speed: float = 1.0, fps: float = FPS, loop: bool = True
) -> Any:
    """Record the run as a Meshcat animation, load it into the viewer (playing) and return it.

    The traced end-effector path is drawn whole: an animation moves nodes, it cannot grow a line.
    """
    from meshcat.animation import Animation

    frames = frame_samples(result.t, fps, speed)
    readout = scene.set_readout(time_labels(result.t[frames], speed / fps))
    animation = Animation(default_framerate=fps)
    for k, i in enumerate(frames):
        with animation.at_frame(scene.viewer, k) as frame:
            scene.display(result.q[i], result.q_d[i], target=frame)
            if scene.payload is not None:
                scene.payload.show(int(i), target=frame)
            readout.show(k, target=frame)
    scene.set_path(end_effector_path(scene.robot, result.q))
    send_animation(scene.viewer, animation, repetitions=10**6 if loop else 1)
    return animation


def send_animation(viewer: Any, animation: Any, repetitions: int) -> None:
    """Load ``animation`` into ``viewer``, playing, stored at :data:`ANIMATION_PATH`.

    ``Visualizer.set_animation`` stores it at the root of Meshcat's scene tree, which an exported
    page and a browser that connects later get first, before the scene it animates.
    """
    from meshcat.commands import SetAnimation

    class LastAnimation(SetAnimation):  # type: ignore[misc]  # untyped
        def lower(self) -> dict[str, Any]:
            return {**super().lower(), "path": ANIMATION_PATH}

    viewer.window.send(LastAnimation(animation, play=True, repetitions=repetitions))


def play(
    scene: ArmScene,
    result: SimulationResult,
    speed: float = 1.0,
    fps: float = FPS,
    sleep: Callable[[float], None] = time.sleep,
) -> int:
    """Move the live scene through the run at ``speed`` x real time, tracing the path; frames shown."""
    frames = frame_samples(result.t, fps, speed)
    path = end_effector_path(scene.robot, result.q[frames])
    readout = scene.set_readout(time_labels(result.t[frames], speed / fps))
    start = time.monotonic()
    for k, i in enumerate(frames):
        scene.display(result.q[i], result.q_d[i])
        if scene.payload is not None:
            scene.payload.show(int(i))
        readout.show(k)
        if k % max(1, round(fps / 10)) == 0 or k == frames.size - 1:
            scene.set_path(path[: k + 1])
        delay = start + (k + 1) / fps - time.monotonic()
        if delay > 0:
            sleep(delay)
    return int(frames.size)


def static_html(
    result: SimulationResult,
    robot: RobotModel | None = None,
    speed: float = 1.0,
    fps: float = FPS,
    ghost: bool = True,
    loop: bool = True,
) -> str:
    """One self-contained HTML page (viewer JavaScript inlined) that plays the run offline.

    Starts a private Meshcat server for the export and stops it (by pid) before returning.
    """
    robot = robot or result_robot(result)
    with MeshcatServer() as server:
        viewer = server.visualizer()
        scene = build_scene(viewer, result, robot, ghost=ghost)
        record_animation(scene, result, speed, fps, loop=loop)
        return str(viewer.static_html())


def render_static(
    result: SimulationResult, robot: RobotModel | None = None, speed: float = 1.0, height: int = 420
) -> Any:
    """The animated run as an IPython HTML object (an iframe of :func:`static_html`).

    It needs no live kernel and no server, so it survives in a saved or rendered notebook.
    """
    from html import escape

    import IPython.display

    html: Any = IPython.display.HTML  # untyped
    page = escape(static_html(result, robot, speed), quote=True)
    frame = f'<iframe srcdoc="{page}" style="width: 100%; height: {height}px; border: none"></iframe>'
    return html(f'<div style="width: 100%">{frame}</div>')


def write_html(
    result: SimulationResult,
    path: str | Path,
    robot: RobotModel | None = None,
    speed: float = 1.0,
    fps: float = FPS,
    ghost: bool = True,
) -> Path:
    """Write :func:`static_html` to ``path`` and return it.

    Written by :func:`~afsmc.core.files.write_text` (a temporary file beside ``path``, renamed
    into place), so a failed export leaves an existing ``path`` as it was.

    Raises:
        InvalidParameterError: ``path`` is empty or an existing folder (checked before the export).
    """
    path = check_output_path(path)
    return write_text(path, static_html(result, robot, speed, fps, ghost))
