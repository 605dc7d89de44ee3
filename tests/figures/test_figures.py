"""Pictures of a trial: the legend of the trajectory panel, wall contacts, the FFS grid that fits
one screen, the animation and the per-controller layer dispatch."""

import json

import numpy as np
import pytest
from PIL import Image

from ffs_bullet.cli import main
from ffs_bullet.figures import layers
from ffs_bullet.figures.animation import animate_trial
from ffs_bullet.figures.plots import draw_trial, wall_contacts
from ffs_bullet.figures.snapshots import SCREEN_IN, grid_shape


def last_json(capsys):
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_wall_contacts_are_where_the_robot_comes_within_its_radius_of_a_wall(corridor):
    # corridor walls are 0.15 m thick on y = 0 and y = 2: the inside faces are y = 0.075 and 1.925
    y = np.array([1.0, 0.26, 0.25, 1.0, 1.0, 1.74, 1.0])  # 0.26: 0.185 m from the face; 1.74: 0.185 m
    x = np.arange(len(y), dtype=float) + 5.0
    contacts = wall_contacts(corridor, {"x": x, "y": y}, robot_radius=0.177)
    assert contacts.tolist() == [[6.0, 0.26], [10.0, 1.74]]
    assert wall_contacts(corridor, {"x": x, "y": y}, robot_radius=0.17).tolist() == [[7.0, 0.25]]  # 0.175 m
    assert wall_contacts(corridor, {"x": x, "y": y}, robot_radius=0.16).tolist() == []  # 0.175 > 0.16 + 0.01


def test_the_trajectory_legend_names_start_source_radius_materials_and_collisions():
    import matplotlib.pyplot as plt

    from ffs_bullet.world import load_world

    plan = load_world("office")
    fig, ax = plt.subplots()
    arrays = {"t": np.array([0.0, 1.0]), "x": np.array([2.0, 3.0]), "y": np.array([1.0, 1.0])}
    meta = {"spec": {"source": "B"}, "result": {"start": [2.0, 1.0], "collisions": 2}}
    labels = [h.get_label() for h in draw_trial(ax, plan, arrays, meta)]
    plt.close(fig)
    assert labels[:5] == ["trajectory", "start", "source B", "success radius 0.6096 m", "collisions: 2"]
    assert labels[5:] == [f"{m} wall" for m in sorted({w.material for w in plan.walls})]
    assert {"brick wall", "concrete wall"} <= set(labels)


@pytest.mark.parametrize("aspect, shape", [(0.6, (2, 2)), (0.07, (4, 1))])
def test_the_ffs_panels_take_the_grid_that_fits_one_screen(aspect, shape):
    rows, cols, width = grid_shape(4, aspect, (13.2, 9.5))
    assert (rows, cols) == shape
    assert width * cols <= 13.2 + 1e-9
    for c in range(1, 5):  # the chosen grid gives the largest panels
        r = -(-4 // c)
        assert min(13.2 / c, 9.0 / r / aspect - 0.8 / aspect) <= width + 1e-9


def test_plot_of_an_ffs_trial_is_a_grid_within_one_screen(capsys, tmp_path):
    assert main(["run", "--world", "steinman6", "--controller", "ffs", "--seed", "3", "--out", str(tmp_path),
                 "--plot", "--json"]) == 0
    png = last_json(capsys)["info"]["plot_file"]
    w, h = Image.open(png).size
    assert w <= SCREEN_IN[0] * 100 and h <= SCREEN_IN[1] * 100
    assert w > 1.3 * h  # four panels of the 31 x 18 m hallway in two rows and two columns, not stacked


def test_animate_writes_a_gif_with_a_frame_per_decision(capsys, tmp_path):
    assert main(["run", "--world", "corridor", "--controller", "ffs", "--out", str(tmp_path), "--animate",
                 "--json"]) == 0
    d = last_json(capsys)
    gif = Image.open(d["info"]["animation_file"])
    assert gif.format == "GIF" and d["info"]["animation_file"].endswith(".gif")
    assert gif.n_frames == d["steps"] + 1  # a frame per decision, then the end held (merged into one)
    gif.seek(gif.n_frames - 1)
    pixels = np.asarray(gif.convert("RGB")).reshape(-1, 3).astype(int)
    for colour in ("#b0b0b0", "#1f5fbf"):  # FFS's discarded cells, the trajectory
        rgb = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])
        assert (np.abs(pixels - rgb).max(axis=1) <= 12).sum() > 50, colour


def test_mp4_without_ffmpeg_is_refused_before_the_trial(capsys, tmp_path, monkeypatch):
    monkeypatch.setattr("shutil.which", lambda name: None)
    assert main(["run", "--world", "corridor", "--animate", "mp4", "--out", str(tmp_path)]) == 2
    assert "--animate: an MP4 needs ffmpeg" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


class BeliefLayer:
    """A drawer another controller could add: a heat map of a belief over cells."""

    keys = ("belief",)
    updates = []

    def __init__(self, ax):
        self.dots, = ax.plot([], [], "s", color="#ff00ff", markersize=6)

    def update(self, snapshot):
        BeliefLayer.updates.append(snapshot["step"])
        cells = np.asarray(snapshot["belief"], dtype=float).reshape(-1, 2)
        self.dots.set_data(cells[:, 0], cells[:, 1])
        return [self.dots]

    def clear(self):
        self.dots.set_data([], [])
        return [self.dots]

    @staticmethod
    def legend():
        return []

    @staticmethod
    def caption(snapshot):
        return "belief"


def test_a_new_controllers_layers_plug_into_the_animation_by_their_keys(tmp_path, monkeypatch, corridor):
    monkeypatch.setattr(layers, "DRAWERS", [*layers.DRAWERS, BeliefLayer])
    frames = [{"step": i, "time": float(i), "pose": [2.0 + i, 1.0, 0.0], "scan": [], "belief": [[5.0 + i, 1.0]]}
              for i in range(4)]
    assert layers.drawer_for(frames[0]) is BeliefLayer and layers.drawer_for({"pose": [0, 0, 0]}) is None
    arrays = {k: np.linspace(0, 3, 31) for k in ("t", "yaw")}
    arrays.update(x=2.0 + arrays["t"], y=np.ones(31))
    meta = {"spec": {"source": "A", "controller": "mine", "seed": 0}, "result": {"reason": "success"}}
    BeliefLayer.updates.clear()
    gif = animate_trial(tmp_path / "m.gif", corridor, arrays, meta, frames)
    assert BeliefLayer.updates[:4] == [0, 1, 2, 3]
    image = Image.open(gif)
    image.seek(3)
    pixels = np.asarray(image.convert("RGB")).reshape(-1, 3).astype(int)
    assert (np.abs(pixels - [255, 0, 255]).max(axis=1) <= 12).sum() > 10  # the belief cells are drawn


def test_the_animations_frames_keep_the_outcome_back_until_the_end(tmp_path, monkeypatch, corridor):
    from ffs_bullet.figures import animation

    written = []
    monkeypatch.setattr(animation, "_write_gif", lambda path, images: written.append(images))
    frames = [{"step": i, "time": float(i), "pose": [2.0 + i, 1.0, 0.0], "scan": []} for i in range(4)]
    arrays = {k: np.linspace(0, 3, 31) for k in ("t", "yaw")}
    arrays.update(x=2.0 + arrays["t"], y=np.ones(31))
    spec = {"source": "A", "controller": "mine", "seed": 0}
    for result in ({"reason": "success", "cost_indicator": 1.23}, {"reason": "travel_budget", "cost_indicator": 45.6}):
        animate_trial(tmp_path / "m.gif", corridor, arrays, {"spec": spec, "result": result}, frames)
    won, lost = written
    assert len(won) == len(lost) == 4 + animation.HOLD_FRAMES
    for i in range(4):  # every decision's frame is the same whichever way the trial ended
        assert np.array_equal(won[i], lost[i]), i
    assert not np.array_equal(won[4], lost[4]) and not np.array_equal(won[-1], lost[-1])


def belief_snapshot(peak: float) -> dict:
    belief = np.full((4, 3), (1 - peak) / 11)
    belief[2, 1] = peak
    return {"belief": belief, "origin": [1.0, 0.2], "cell_size": 0.4, "step": 0, "time": 0.0, "pose": [2, 1, 0]}


def test_the_belief_has_one_colour_scale_on_every_frame():
    import matplotlib.pyplot as plt

    from ffs_bullet.figures.belief_plot import BELIEF_RANGE, BeliefLayers

    fig, ax = plt.subplots()
    layer = BeliefLayers(ax)
    colours = []
    for peak in (0.1, 0.9):  # the peaks differ by a factor of 9: a cell of 0.1 keeps its colour
        layer.update(belief_snapshot(peak))
        assert (layer.image.norm.vmin, layer.image.norm.vmax) == BELIEF_RANGE
        colours.append(layer.image.to_rgba(np.array([0.1])))
    plt.close(fig)
    assert np.array_equal(colours[0], colours[1])


@pytest.mark.parametrize("movie", [False, True])
def test_belief_figures_carry_a_colour_bar_of_the_fixed_scale(tmp_path, monkeypatch, corridor, movie):
    from ffs_bullet.figures import animation, snapshots
    from ffs_bullet.figures.belief_plot import BELIEF_RANGE

    bars = []
    real = layers.add_colour_bar
    monkeypatch.setattr(layers, "add_colour_bar", lambda *a, **k: bars.append(real(*a, **k)) or bars[-1])
    monkeypatch.setattr(snapshots, "add_colour_bar", layers.add_colour_bar)
    frames = [{**belief_snapshot(p), "step": i, "time": float(i)} for i, p in enumerate((0.1, 0.5, 0.9))]
    arrays = {k: np.linspace(0, 2, 21) for k in ("t", "yaw")}
    arrays.update(x=2.0 + arrays["t"], y=np.ones(21))
    meta = {"spec": {"source": "A", "controller": "bayes", "seed": 0}, "result": {"reason": "success"}}
    if movie:
        animation.animate_trial(tmp_path / "m.gif", corridor, arrays, meta, frames)
    else:
        snapshots.plot_search(tmp_path / "m.png", corridor, arrays, meta, frames)
    (bar,) = bars
    assert (bar.mappable.norm.vmin, bar.mappable.norm.vmax) == BELIEF_RANGE
    assert bar.ax.get_xlabel() == "belief: probability of a cell"
