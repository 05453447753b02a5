"""The time readout at the top of the view (``t = 1.23 s``), live and in exported pages.

Meshcat 0.3.2 cannot change a text once drawn, so the readout is a row of character cells
attached to the camera (it stays put when the view is orbited or zoomed). A cell holds one
text plane per character it ever shows, and exactly one of them is visible at each frame: set
live, or keyed in the run's animation (three.js boolean tracks, which hold between keys).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from afsmc.visualization.framing import CAMERA_FOV

#: Scene path of the readout: a child of Meshcat's camera.
PATH = "/Cameras/default/rotated/<object>/afsmc_time"
#: Distance of the text in front of the camera [m] (its near plane is at 0.01 m).
DEPTH = 0.1
#: Height of a character, as a share of the view's height.
CHAR_HEIGHT = 0.045
#: Vertical position of the text's middle, from -1 (bottom edge) to 1 (top edge).
ROW = 0.9
#: Font of the text planes (size [px] on the viewer's 256 px canvas, family).
FONT = (160, "sans-serif")
#: Cap height and digit width of that font, as shares of the canvas.
_CAP, _ADVANCE = 0.45, 0.36


def time_labels(t: NDArray[np.float64], step: float) -> list[str]:
    """``t = ... s`` for each time [s], to a resolution finer than ``step`` [s] (1 to 3 decimals)."""
    decimals = min(3, max(1, math.ceil(-math.log10(step)))) if step > 0 else 3
    width = max((len(f"{x:.{decimals}f}") for x in t), default=0)
    return [f"t = {x:{width}.{decimals}f} s" for x in t]


def _glyph(character: str, size: float) -> Any:
    """A square plane of side ``size`` [m] showing one black character, unlit, drawn over everything."""
    import meshcat.geometry as mg

    class PlaneGeometry(mg.Geometry):  # type: ignore[misc]  # meshcat 0.3.2 has no plane
        def lower(self, object_data: Any) -> dict[str, Any]:
            return {"uuid": self.uuid, "type": "PlaneGeometry", "width": size, "height": size}

    size_px, face = FONT
    texture = mg.GenericTexture({"type": "_text", "text": character, "font_size": size_px, "font_face": face})
    material = mg.MeshBasicMaterial(map=texture, transparent=True, depthTest=False, depthWrite=False)
    return mg.Mesh(PlaneGeometry(), material)


class TimeReadout:
    """A readout that shows ``labels[k]`` at frame ``k`` (see :func:`time_labels`).

    Args:
        viewer: The ``meshcat.Visualizer`` to draw in (the previous readout is replaced).
        labels: The text of every frame; all have the same length.
    """

    def __init__(self, viewer: Any, labels: Sequence[str]) -> None:
        self.viewer = viewer
        self.labels = list(labels)
        self.cells: list[dict[str, str]] = []
        viewer[PATH].delete()
        width = max((len(label) for label in self.labels), default=0)
        half_height = DEPTH * math.tan(math.radians(CAMERA_FOV) / 2.0)
        size = 2.0 * half_height * CHAR_HEIGHT / _CAP
        characters_at = [sorted({label[i] for label in self.labels} - {" "}) for i in range(width)]
        advance = np.array([_ADVANCE * size * (1.0 if characters else 0.5) for characters in characters_at])
        middles = np.cumsum(advance) - 0.5 * advance - 0.5 * advance.sum()
        for i, characters in enumerate(characters_at):
            cell = {}
            for character in characters:
                node = f"{PATH}/c{i}_{ord(character)}"
                self.viewer[node].set_object(_glyph(character, size))
                transform = np.eye(4)
                transform[:3, 3] = [middles[i], ROW * half_height - 0.25 * size, -DEPTH]
                self.viewer[node].set_transform(transform)
                cell[character] = node
            self.cells.append(cell)
        self.shown: list[str | None] = [None] * width
        if self.labels:
            self.show(0)  # hide the planes that frame 0 does not show (each starts visible)

    def show(self, k: int, target: Any = None) -> None:
        """Show frame ``k``'s label: live when ``target`` is ``None``, else in an animation frame.

        Live, only the characters that change are sent. In an animation frame (from
        ``Animation.at_frame``), every plane is keyed at the first and last frames, and the
        others where it changes, so that every clip lasts the whole run.
        """
        every = target is not None and k in (0, len(self.labels) - 1)
        for i, cell in enumerate(self.cells):
            before, now = self.shown[i], self.labels[k][i]
            if now == before and not every:
                continue
            for character, node in cell.items():
                if not (every or before is None or character in (now, before)):
                    continue
                if target is None:
                    self.viewer[node].set_property("visible", character == now)
                else:
                    target[node].set_property("visible", "boolean", character == now)
            self.shown[i] = now
