"""Meshcat visualization of runs: live in a browser, or as one self-contained HTML file.

Nothing here imports meshcat or Pinocchio's viewer until a viewer is made, so
``import afsmc`` pulls in no viewer.
"""

from afsmc.visualization.live import LiveViewer
from afsmc.visualization.playback import (
    FPS,
    build_scene,
    frame_samples,
    play,
    record_animation,
    render_static,
    result_robot,
    static_html,
    write_html,
)
from afsmc.visualization.scene import ArmScene, camera_position, end_effector_path, plane_normal, view_center
from afsmc.visualization.server import MeshcatServer

__all__ = [
    "FPS",
    "ArmScene",
    "LiveViewer",
    "MeshcatServer",
    "build_scene",
    "camera_position",
    "end_effector_path",
    "frame_samples",
    "plane_normal",
    "play",
    "record_animation",
    "render_static",
    "result_robot",
    "static_html",
    "view_center",
    "write_html",
]
