"""What a person would see wrong in a matplotlib figure, where matplotlib can tell: texts drawn over
each other, and axes with more tick labels than can be read."""

from __future__ import annotations

from typing import Any


def _texts(fig: Any) -> list[Any]:
    """The non-empty texts that drawing ``fig`` draws (titles, labels, tick labels, legends,
    annotations): recorded as they are drawn, so that ticks an axis leaves out do not count."""
    from unittest import mock

    from matplotlib.text import Text

    drawn: dict[int, Any] = {}
    draw = Text.draw

    def record(self: Any, renderer: Any) -> Any:
        if self.get_visible() and self.get_text().strip():
            drawn[id(self)] = self
        return draw(self, renderer)

    with mock.patch.object(Text, "draw", record):
        fig.canvas.draw()
    return list(drawn.values())


def overlapping_texts(fig: Any, slack: float = 1.0) -> list[tuple[str, str]]:
    """Pairs of texts whose drawn boxes overlap by more than ``slack`` pixels each way."""
    renderer = fig.canvas.get_renderer()
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in _texts(fig)]
    pairs = []
    for i, (a, box_a) in enumerate(boxes):
        for b, box_b in boxes[i + 1 :]:
            dx = min(box_a.x1, box_b.x1) - max(box_a.x0, box_b.x0)
            dy = min(box_a.y1, box_b.y1) - max(box_a.y0, box_b.y0)
            if dx > slack and dy > slack:
                pairs.append((a, b))
    return pairs


def tick_labels(axis: Any) -> list[str]:
    """The tick labels an axis shows (inside its view, non-empty)."""
    axis.get_figure().canvas.draw()
    low, high = sorted(axis.get_view_interval())
    ticks = [t for t in axis.get_major_ticks() + axis.get_minor_ticks() if low <= t.get_loc() <= high]
    return [t.label1.get_text() for t in ticks if t.label1.get_visible() and t.label1.get_text()]
