"""The environment's ``rgb_array`` frames: a top view of the floor plan like ``run --plot``'s,
with the path driven so far, the robot, its latest scan and the source's success circle.

The plan is drawn once per episode; a frame only moves the artists and redraws the canvas
(matplotlib's Agg canvas of a figure of its own, no pyplot state).
"""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from ..world import SUCCESS_RADIUS_M

#: Frame width in pixels; the height follows the plan's aspect ratio.
FRAME_WIDTH_PX = 640


class TopView:
    """Frames of one episode in one world, ``source`` marked."""

    def __init__(self, plan, source):
        from ..figures.plots import draw_plan

        minx, miny, maxx, maxy = plan.bounds
        aspect = (maxy - miny + 1.0) / max(maxx - minx + 1.0, 1e-6)
        dpi = 100
        width = FRAME_WIDTH_PX / dpi
        height = int(round(max(0.25, min(2.0, aspect)) * FRAME_WIDTH_PX)) / dpi
        self.figure = Figure(figsize=(width, height), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.figure)
        ax = self.figure.add_axes((0.0, 0.0, 1.0, 0.94))
        draw_plan(ax, plan, sources=False)
        ax.plot(*source.position, marker="*", color="crimson", markersize=11, zorder=6)
        ax.add_patch(Circle(source.position, SUCCESS_RADIUS_M, fill=False, color="crimson", linestyle="--", zorder=6))
        ax.set_xlim(minx - 0.5, maxx + 0.5)
        ax.set_ylim(miny - 0.5, maxy + 0.5)
        ax.set_axis_off()
        (self.path,) = ax.plot([], [], color="#1f5fbf", linewidth=1.3, zorder=4)
        (self.hits,) = ax.plot([], [], ".", color="#e07b00", markersize=1.5, zorder=5)
        (self.robot,) = ax.plot([], [], "o", color="#1f5fbf", markersize=6, zorder=7)
        (self.nose,) = ax.plot([], [], color="black", linewidth=1.5, zorder=8)
        self.title = self.figure.text(0.01, 0.97, "", fontsize=9, va="center")

    def frame(self, xy: np.ndarray, pose, hits: np.ndarray, caption: str) -> np.ndarray:
        """An (height, width, 3) uint8 image: path ``xy`` (n, 2; m), the robot at ``pose``
        (x, y, yaw), scan returns ``hits`` (k, 2; m) and a one-line ``caption``."""
        x, y, yaw = pose
        self.path.set_data(xy[:, 0], xy[:, 1])
        self.hits.set_data(hits[:, 0], hits[:, 1])
        self.robot.set_data([x], [y])
        self.nose.set_data([x, x + 0.4 * np.cos(yaw)], [y, y + 0.4 * np.sin(yaw)])
        self.title.set_text(caption)
        self.canvas.draw()
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()
