"""Tracing a map with Sionna RT: the scene from a floor plan, and the received power on a grid.

The transmitter is the source (position, height, power) with a vertically polarised half-wave
dipole (2.15 dBi, omnidirectional in the horizontal plane), as the image model assumes at both
ends. ``RadioMapSolver`` measures power for an isotropic receiver, so the receiving dipole's gain
(``antenna_gain_dbi`` of the radio settings) is added; ``PathSolver`` receivers carry the dipole
themselves. The measurement plane is at the radio settings' ``rx_height_m``.
"""

from __future__ import annotations

import sys

import numpy as np
import shapely

from ..mapfield import MapGrid
from ..survey import wall_counter
from .config import SionnaConfig
from .runtime import import_sionna
from .scene import scene_sheets

TINY = 1e-30
FILL_CANDIDATES = 8  # reached cells a cell without a ray may take its power from


def build_scene(plan, source, radio_cfg, cfg: SionnaConfig):
    """The Sionna scene of ``plan`` (:mod:`.scene`) with ``source`` as its one transmitter."""
    rt = import_sionna()
    import mitsuba as mi

    objects, materials = [], {}
    for sheet in scene_sheets(plan, cfg.ceiling_m, cfg.slab_m):
        vertices, faces = sheet.triangles()
        mesh = mi.Mesh(sheet.name, vertex_count=len(vertices), face_count=len(faces), has_vertex_normals=False,
                       has_vertex_texcoords=False)
        params = mi.traverse(mesh)
        params["vertex_positions"] = mi.Float(vertices.astype(np.float32).ravel())
        params["faces"] = mi.UInt32(faces.astype(np.uint32).ravel())
        params.update()
        name = sheet.material_name
        if name not in materials:
            materials[name] = rt.ITURadioMaterial(name, sheet.itu_type, thickness=sheet.thickness)
        objects.append(rt.SceneObject(mi_mesh=mesh, name=sheet.name, radio_material=materials[name]))
    scene = rt.load_scene()
    scene.edit(add=objects)
    scene.frequency = radio_cfg.frequency_hz
    scene.tx_array = rt.PlanarArray(num_rows=1, num_cols=1, pattern="hw_dipole", polarization="V")
    scene.rx_array = rt.PlanarArray(num_rows=1, num_cols=1, pattern="hw_dipole", polarization="V")
    x, y = source.position
    scene.add(rt.Transmitter("source", position=[float(x), float(y), float(source.height)],
                             power_dbm=float(source.power_dbm)))
    return scene


def trace_map(plan, source, radio_cfg, cfg: SionnaConfig, progress: bool = True) -> tuple[MapGrid, np.ndarray]:
    """The grid of ``cfg.cell_m`` cells over ``plan`` and its received power (dBm, (ny, nx))."""
    grid = MapGrid.of_plan(plan, cfg.cell_m)
    scene = build_scene(plan, source, radio_cfg, cfg)
    solve = _radio_map if cfg.solver == "map" else _paths_map
    return grid, solve(scene, plan, source, grid, radio_cfg, cfg, progress)


def _bar(total: int, what: str, plan, source, progress: bool):
    from tqdm import tqdm

    return tqdm(total=total, unit=what, desc=f"tracing {plan.name} {source.name}", file=sys.stderr,
                disable=not progress, leave=False)


def _radio_map(scene, plan, source, grid: MapGrid, radio_cfg, cfg: SionnaConfig, progress: bool) -> np.ndarray:
    """``RadioMapSolver``: the mean path gain of ``cfg.passes`` independent runs, as power (dBm);
    a cell no ray reached (a few far corners of a building at the defaults) takes the power of
    the nearest cell one did on its side of the walls (:func:`_fill_nearest`)."""
    rt = import_sionna()
    solver = rt.RadioMapSolver()
    (cx, cy), (sx, sy) = grid.centre, grid.size
    gain = np.zeros((grid.ny, grid.nx))
    per_pass = max(1, cfg.samples // cfg.passes)
    with _bar(cfg.passes, "pass", plan, source, progress) as bar:
        for k in range(cfg.passes):
            radio_map = solver(scene, center=[cx, cy, radio_cfg.rx_height_m], orientation=[0.0, 0.0, 0.0],
                               size=[sx, sy], cell_size=[grid.cell, grid.cell], samples_per_tx=per_pass,
                               max_depth=cfg.max_depth, refraction=cfg.refraction, diffraction=cfg.diffraction,
                               seed=cfg.seed + k)
            gain += np.asarray(radio_map.path_gain.numpy(), dtype=float)[0]
            bar.update()
    gain /= cfg.passes
    with np.errstate(divide="ignore"):
        dbm = np.where(gain > 0, source.power_dbm + radio_cfg.antenna_gain_dbi + 10.0 * np.log10(gain), np.nan)
    return _fill_nearest(plan, grid, dbm)


def _paths_map(scene, plan, source, grid: MapGrid, radio_cfg, cfg: SionnaConfig, progress: bool) -> np.ndarray:
    """``PathSolver`` with a receiver at each free-space cell centre, ``receivers_per_call`` at a
    time: |sum of the paths' amplitudes|^2 averaged over ``n_frequencies`` across the channel's
    ``bandwidth_hz`` (as the image model averages), as power (dBm); cells outside the free space
    take the nearest traced cell's power."""
    rt = import_sionna()
    solver = rt.PathSolver()
    gx, gy = np.meshgrid(grid.x, grid.y)
    inside = shapely.contains_xy(plan.free_space, gx, gy)
    points = np.column_stack([gx[inside], gy[inside]])
    offsets = ((np.arange(radio_cfg.n_frequencies) + 0.5) / radio_cfg.n_frequencies - 0.5) * radio_cfg.bandwidth_hz
    power = np.empty(len(points))
    batch = cfg.receivers_per_call
    with _bar(len(points), "cell", plan, source, progress) as bar:
        for lo in range(0, len(points), batch):
            chunk = points[lo:lo + batch]
            names = [f"rx{i}" for i in range(len(chunk))]
            for name, (x, y) in zip(names, chunk):
                scene.add(rt.Receiver(name, position=[float(x), float(y), radio_cfg.rx_height_m]))
            paths = solver(scene, max_depth=cfg.max_depth, max_num_paths_per_src=cfg.max_paths,
                           samples_per_src=cfg.samples, refraction=cfg.refraction, diffraction=cfg.diffraction,
                           seed=cfg.seed)
            re, im = (np.asarray(part.numpy(), dtype=float) for part in paths.a)
            amp = (re + 1j * im).reshape(len(chunk), -1)  # one receiver antenna, one transmitter: (rx, paths)
            tau = np.asarray(paths.tau.numpy(), dtype=float).reshape(len(chunk), -1)
            valid = np.asarray(paths.valid.numpy(), dtype=bool).reshape(len(chunk), -1)
            amp = np.where(valid, amp, 0.0)
            phase = np.exp(-2j * np.pi * offsets[None, None, :] * np.where(valid, tau, 0.0)[:, :, None])
            gain = np.mean(np.abs(np.sum(amp[:, :, None] * phase, axis=1)) ** 2, axis=1)
            power[lo:lo + len(chunk)] = 10.0 * np.log10(gain + TINY)
            for name in names:
                scene.remove(name)
            bar.update(len(chunk))
    dbm = np.full(gx.shape, np.nan)
    dbm[inside] = power + source.power_dbm
    return _fill_nearest(plan, grid, dbm)


def _fill_nearest(plan, grid: MapGrid, dbm: np.ndarray) -> np.ndarray:
    """``dbm`` with each NaN cell (no ray reached it, or no receiver was put there) given the power
    of the nearest of its ``FILL_CANDIDATES`` nearest cells that has one, that no wall separates
    from it and that no wall runs through (such a cell holds both sides' rays); with none such, it
    stays NaN (read as no signal: behind a metal wall, say)."""
    gx, gy = np.meshgrid(grid.x, grid.y)
    half = grid.cell / 2
    boxes = shapely.box(gx - half, gy - half, gx + half, gy + half)
    known = np.isfinite(dbm) & ~shapely.intersects(boxes, plan.wall_area)
    if np.isfinite(dbm).all() or not known.any():
        return dbm
    from scipy.spatial import cKDTree

    missing = ~np.isfinite(dbm)
    have, want = np.column_stack([gx[known], gy[known]]), np.column_stack([gx[missing], gy[missing]])
    k = min(FILL_CANDIDATES, len(have))
    _, near = cKDTree(have).query(want, k=k)
    near = near.reshape(len(want), k)
    walls = wall_counter(plan)
    clear = np.column_stack([walls.crossing_loss(want, have[near[:, j]]) == 0 for j in range(k)])
    first = np.argmax(clear, axis=1)
    values = dbm[known][near[np.arange(len(want)), first]]
    out = dbm.copy()
    out[missing] = np.where(clear.any(axis=1), values, np.nan)
    return out
