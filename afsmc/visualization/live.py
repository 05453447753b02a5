"""A live Meshcat viewer: a server on loopback, its URL, and a scene to play results in."""

from __future__ import annotations

from types import TracebackType
from typing import Any

from afsmc.model.robot import RobotModel
from afsmc.simulation.result import SimulationResult
from afsmc.visualization.playback import FPS, play, record_animation, show_result
from afsmc.visualization.scene import ArmScene
from afsmc.visualization.server import MeshcatServer


class LiveViewer:
    """A Meshcat server of its own showing one robot; open :attr:`url` in a browser.

    Args:
        robot: The robot to show (its visual geometry is loaded if needed).
        zmq_url: ZeroMQ address for the server; ``None`` picks a free port.
        ghost: Show the translucent arm on the desired trajectory.

    Raises:
        ImportError: meshcat is not installed.
        ViewerError: The server could not start.
    """

    def __init__(self, robot: RobotModel, zmq_url: str | None = None, ghost: bool = True) -> None:
        self.server = MeshcatServer(zmq_url)
        try:
            self.viewer: Any = self.server.visualizer()
            self.scene: ArmScene = ArmScene(robot, self.viewer, ghost=ghost)
        except BaseException:
            self.server.stop()
            raise
        self.robot = self.scene.robot

    @property
    def url(self) -> str:
        """Address of the viewer page (http://127.0.0.1:PORT/static/)."""
        return str(self.server.web_url)

    def play(self, result: SimulationResult, speed: float = 1.0, fps: float = FPS) -> int:
        """Play ``result`` at ``speed`` x real time, then load it as an animation; frames shown.

        A browser that connects after playback can replay it from the Animations panel.
        """
        show_result(self.scene, result)
        shown = play(self.scene, result, speed, fps)
        record_animation(self.scene, result, speed, fps, loop=False)
        return shown

    def load(self, result: SimulationResult, speed: float = 1.0, fps: float = FPS) -> None:
        """Show ``result`` as an animation that connected browsers play (returns at once)."""
        show_result(self.scene, result)
        record_animation(self.scene, result, speed, fps)

    def static_html(self) -> str:
        """The current scene as one self-contained HTML page."""
        return str(self.viewer.static_html())

    def render_static(self, height: int = 400) -> Any:
        """The scene as an IPython HTML object that works without a live kernel or server."""
        return self.viewer.render_static(height=height)

    def close(self) -> None:
        """Stop the server (by its process id)."""
        self.server.stop()

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
