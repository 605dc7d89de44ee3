"""``run --animate``: the trial as an animated GIF (or an MP4 when ffmpeg is installed), one frame
per decision: the plan, the trajectory so far, the robot, its laser scan, and the controller's
layers where :mod:`.layers` has a drawer for its snapshot (FFS: D, C, L, B, G and x_m). The
outcome (how the trial ended, its cost indicator) shows from the last frame on, not before.

Speed: the figure's still parts (plan, axes, legend) are drawn once; each frame restores them
and draws only the artists that move (matplotlib's blitting), then Pillow quantizes the frame
and writes the GIF (an MP4 goes through ffmpeg). matplotlib's own movie writers redraw the
whole figure two or three times a frame, about ten times slower.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from ..errors import InputError

FORMATS = ("gif", "mp4")
#: Frames per second of the movie (one frame per decision), and extra frames that hold the end.
FPS = 8
HOLD_FRAMES = 8
#: Inches added below the plan for a colour bar, when the layers have one.
COLOUR_BAR_IN = 0.8
#: Figure width (inches) and resolution.
WIDTH_IN = 9.0
DPI = 80


def check_format(fmt: str) -> None:
    """Refuse a format this machine cannot write, before any trial runs."""
    if fmt not in FORMATS:
        raise InputError(f"expected one of {', '.join(FORMATS)}, got '{fmt}'", key="--animate")
    if fmt == "mp4" and not shutil.which("ffmpeg"):
        raise InputError("an MP4 needs ffmpeg on the PATH; install it or use --animate gif", key="--animate")


def animate_trial(path: str | Path, plan, arrays: dict, meta: dict, frames: list[dict], fmt: str = "gif") -> Path:
    """Write the movie of a trial (``frames``: one per decision, from ``TrajectoryLog(keep_frames=True)``)."""
    check_format(fmt)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from .layers import add_colour_bar, drawer_for
    from .plots import draw_trial, plan_limits, robot_radius, trial_title

    drawers = {d for d in map(drawer_for, frames) if d is not None}
    bar_in = COLOUR_BAR_IN if any(hasattr(d, "scale") for d in drawers) else 0.0
    minx, miny, maxx, maxy = plan.bounds
    aspect = (maxy - miny + 1) / (maxx - minx + 1)
    height = max(2.5, WIDTH_IN * aspect + 0.9) + bar_in
    fig, ax = plt.subplots(figsize=(WIDTH_IN + 2.6, height), dpi=DPI)
    handles = draw_trial(ax, plan, arrays, meta, upto=-math.inf)  # the plan, start and source
    path_line, = ax.plot([], [], color="#1f5fbf", linewidth=1.3, zorder=4)  # grown frame by frame
    robot = plt.Circle((np.nan, np.nan), robot_radius(meta), facecolor="#1f5fbf", edgecolor="black", alpha=0.8,
                       zorder=8)
    ax.add_patch(robot)
    nose, = ax.plot([], [], color="white", linewidth=1.5, zorder=9)
    scan, = ax.plot([], [], ".", color="#e377c2", markersize=2.5, zorder=5)
    handles += [Line2D([], [], marker="o", color="#1f5fbf", linestyle="none", markersize=8, label="robot"),
                Line2D([], [], marker=".", color="#e377c2", linestyle="none", markersize=6, label="laser hits")]
    layers = {d: d(ax) for d in drawers}
    for d in drawers:
        handles += d.legend()
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    plan_limits(ax, plan)
    heading, ending = trial_title(plan, meta, outcome=False), trial_title(plan, meta)
    title = ax.set_title(f"{heading}\n", fontsize=9)
    t, x, y, yaw = arrays["t"], arrays["x"], arrays["y"], arrays["yaw"]
    if bar_in:  # below the plan: one fixed scale for every frame
        add_colour_bar(fig, drawers, ax=ax, location="bottom", fraction=0.8 * bar_in / height, pad=0.3,
                       shrink=0.5, aspect=40)
    fig.tight_layout()
    if not frames:  # a trial that ended before its first decision
        start = (meta.get("result", {}).get("start") or [np.nan] * 3)[:3]
        frames = [{"step": 0, "time": 0.0, "pose": list(start), "scan": []}]

    def draw(i: int) -> list:
        frame = frames[min(i, len(frames) - 1)]
        end = len(t) if i >= len(frames) else int(np.searchsorted(t, frame["time"], side="right"))
        path_line.set_data(x[:end], y[:end])
        k = max(end - 1, 0)
        px, py, pyaw = (x[k], y[k], yaw[k]) if len(t) else frame["pose"]
        robot.center = (px, py)
        nose.set_data([px, px + robot.radius * math.cos(pyaw)], [py, py + robot.radius * math.sin(pyaw)])
        hits = np.asarray(frame.get("scan", []), dtype=float).reshape(-1, 2)
        scan.set_data(hits[:, 0], hits[:, 1])
        artists = [path_line, robot, nose, scan]
        drawer = drawer_for(frame)
        for d, layer in layers.items():
            artists += layer.update(frame) if d is drawer else layer.clear()
        caption = drawer.caption(frame) if drawer else ""
        top, when = (ending, "end") if i >= len(frames) else (heading, f"decision {frame['step']}")
        title.set_text(f"{top}\n{when}, t = {t[k] if len(t) else frame['time']:.1f} s"
                       + (f", {caption}" if caption else ""))
        return artists + [title]

    canvas = fig.canvas
    moving = [path_line, robot, nose, scan, title, *(a for layer in layers.values() for a in layer.clear())]
    floor = min(a.get_zorder() for a in moving)  # still artists above it (start, source) are drawn again on top
    above = [a for a in (*ax.lines, *ax.patches, *ax.collections) if a not in moving and a.get_zorder() >= floor]
    for artist in moving + above:
        artist.set_animated(True)
    canvas.draw()
    still = canvas.copy_from_bbox(fig.bbox)
    images = []
    for i in range(len(frames) + HOLD_FRAMES):
        canvas.restore_region(still)
        for artist in sorted(draw(i) + above, key=lambda a: a.get_zorder()):
            fig.draw_artist(artist)
        images.append(np.asarray(canvas.buffer_rgba())[..., :3].copy())
    plt.close(fig)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    (_write_gif if fmt == "gif" else _write_mp4)(path, images)
    return path


def decision_frames(arrays: dict) -> list[dict]:
    """Frames for :func:`animate_trial` from a trajectory file's per-decision arrays alone (step,
    time in s, pose): the robot decision by decision, without laser hits or controller layers."""
    t = np.asarray(arrays.get("decision_t", []), dtype=float)
    pose = [np.asarray(arrays[f"decision_{k}"], dtype=float) for k in ("x", "y", "yaw")] if len(t) else []
    return [{"step": i, "time": float(t[i]), "pose": [float(p[i]) for p in pose], "scan": []} for i in range(len(t))]


def _write_gif(path: Path, images: list[np.ndarray]) -> None:
    from PIL import Image

    # one palette for the whole movie, from its first and last frames (the last shows the most)
    palette = Image.fromarray(np.vstack([images[0], images[-1]])).quantize(colors=128, method=Image.Quantize.MEDIANCUT)
    frames = [Image.fromarray(im).quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    durations = [round(1000 / FPS)] * len(frames)
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=durations, loop=0, disposal=1)


def _write_mp4(path: Path, images: list[np.ndarray]) -> None:
    import subprocess

    h, w = images[0].shape[:2]
    command = [shutil.which("ffmpeg"), "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
               "-s", f"{w}x{h}", "-r", str(FPS), "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
               "-pix_fmt", "yuv420p", str(path)]
    done = subprocess.run(command, input=b"".join(im.tobytes() for im in images), capture_output=True)
    if done.returncode:
        raise RuntimeError(f"ffmpeg failed: {done.stderr.decode(errors='replace').strip()[-300:]}")
