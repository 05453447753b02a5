"""Meshcat visualization of runs: live in a browser, or as one self-contained HTML file.

Nothing here imports meshcat or Pinocchio's viewer until a viewer is made, so
``import afsmc`` pulls in no viewer.
"""

from afsmc.visualization.framing import View, frame_view, plane_normal
from afsmc.visualization.live import LiveViewer
from afsmc.visualization.playback import (
    FPS,
    MAX_FRAMES,
    build_scene,
    check_result,
    frame_samples,
    play,
    record_animation,
    render_static,
    result_robot,
    show_result,
    static_html,
    write_html,
)
from afsmc.visualization.scene import ArmScene, camera_position, end_effector_path, view_center
from afsmc.visualization.server import MeshcatServer

__all__ = [
    "FPS",
    "MAX_FRAMES",
    "ArmScene",
    "LiveViewer",
    "MeshcatServer",
    "View",
    "build_scene",
    "camera_position",
    "check_result",
    "end_effector_path",
    "frame_samples",
    "frame_view",
    "plane_normal",
    "play",
    "record_animation",
    "render_static",
    "result_robot",
    "show_result",
    "static_html",
    "view_center",
    "write_html",
]
