"""Replay a :class:`~afsmc.simulation.result.SimulationResult` in Meshcat: live, or as one HTML file.

Playback runs at ``speed`` times real time (1 is real time, 0.25 four times slower): frame
``k`` of a ``fps`` animation shows the sample nearest to ``t[0] + k * speed / fps``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from afsmc.core.exceptions import ViewerError
from afsmc.core.validation import positive_float
from afsmc.model.provenance import INFO_KEY, robot_from_record
from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult
from afsmc.visualization.scene import ArmScene, end_effector_path
from afsmc.visualization.server import MeshcatServer

#: Frames per second of live playback and of recorded animations.
FPS = 30


def frame_samples(t: NDArray[np.float64], fps: float = FPS, speed: float = 1.0) -> NDArray[np.intp]:
    """Index of the sample shown at each frame, for playback at ``speed`` x real time.

    Raises:
        InvalidParameterError: ``fps`` or ``speed`` is not a positive number.
    """
    fps = positive_float("fps", fps)
    speed = positive_float("speed", speed)
    if t.size == 0:
        return np.zeros(0, dtype=np.intp)
    span = float(t[-1] - t[0])
    times = t[0] + np.arange(int(np.floor(span * fps / speed + 1e-9)) + 1) * speed / fps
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


def check_robot(robot: RobotModel, result: SimulationResult) -> None:
    """Raise :class:`ViewerError` when ``result.q`` does not have the robot's nq columns."""
    if result.q.ndim != 2 or result.q.shape[1] != robot.nq:
        columns = result.q.shape[-1]
        raise ViewerError(f"the result has {columns} configuration columns; {robot.source} has {robot.nq}")


def build_scene(viewer: Any, result: SimulationResult, robot: RobotModel, ghost: bool = True) -> ArmScene:
    """A scene showing ``result``'s first sample, with the desired end-effector path drawn."""
    check_robot(robot, result)
    scene = ArmScene(robot, viewer, ghost=ghost)
    if result.t.size:
        scene.display(result.q[0], result.q_d[0] if ghost else None)
        scene.set_path(end_effector_path(robot, result.q_d), desired=True)
    return scene


def record_animation(
    scene: ArmScene, result: SimulationResult, speed: float = 1.0, fps: float = FPS, loop: bool = True
) -> Any:
    """Record the run as a Meshcat animation, load it into the viewer (playing) and return it.

    The traced end-effector path is drawn whole: an animation moves nodes, it cannot grow a line.
    """
    from meshcat.animation import Animation

    frames = frame_samples(result.t, fps, speed)
    animation = Animation(default_framerate=fps)
    for k, i in enumerate(frames):
        with animation.at_frame(scene.viewer, k) as frame:
            scene.display(result.q[i], result.q_d[i], target=frame)
    scene.set_path(end_effector_path(scene.robot, result.q))
    scene.viewer.set_animation(animation, play=True, repetitions=10**6 if loop else 1)
    return animation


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
    start = time.monotonic()
    for k, i in enumerate(frames):
        scene.display(result.q[i], result.q_d[i])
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
    """Write :func:`static_html` to ``path`` and return it."""
    path = Path(path)
    path.write_text(static_html(result, robot, speed, fps, ghost), encoding="utf-8")
    return path
