"""The ray-traced engine without tracing: the scene's sheets, the map grid and its readings, the
settings, the cache and the runtime's environment (none of it needs Sionna installed)."""

import os

import numpy as np
import pytest

from ffs_bullet.cache import cache_dir
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.trial import RADIO_ENGINES, TrialSettings
from ffs_bullet.radio import RadioConfig
from ffs_bullet.radio.engines import ENGINES, check_engine
from ffs_bullet.radio.mapfield import NO_RAY_DBM, MapField, MapGrid
from ffs_bullet.radio.model import measure
from ffs_bullet.radio.sensor import ModelSensor
from ffs_bullet.radio.sionna.config import SionnaConfig
from ffs_bullet.radio.sionna.runtime import prepare_environment
from ffs_bullet.radio.sionna.scene import ITU_MATERIALS, MARGIN_M, scene_sheets
from ffs_bullet.radio.sionna.store import load_map, map_key, save_map
from ffs_bullet.radio.stats import grid_cells

TWO_ROOMS = {
    "name": "two-rooms",
    "walls": [
        {"polyline": [[0, 0], [6, 0], [6, 3], [0, 3]], "closed": True, "thickness": 0.2, "material": "concrete"},
        {"from": [3, 0], "to": [3, 1.2], "thickness": 0.1},
        {"from": [3, 2.0], "to": [3, 3], "thickness": 0.1},
        {"from": [1, 3], "to": [2, 3], "thickness": 0.05, "material": "glass"},
    ],
    "sources": [{"name": "A", "position": [1.5, 1.5], "height": 1.2, "power_dbm": 3.0}],
}


@pytest.fixture
def rooms(make_world):
    return make_world(TWO_ROOMS)


def test_each_wall_is_one_sheet_on_its_centre_line_floor_to_ceiling(rooms):
    sheets = scene_sheets(rooms, ceiling_m=2.5, slab_m=0.2)
    names = [s.name for s in sheets]
    assert names == ["walls-0-concrete", "walls-1-drywall", "walls-2-glass", "floor", "ceiling"]
    concrete, drywall, glass, floor, ceiling = sheets
    assert len(concrete.quads) == 4 and len(drywall.quads) == 2 and len(glass.quads) == 1
    assert (concrete.itu_type, concrete.thickness) == ("concrete", 0.2)
    assert (drywall.itu_type, drywall.thickness) == ("plasterboard", 0.1)
    assert (glass.itu_type, glass.thickness) == ("glass", 0.05)
    np.testing.assert_allclose(drywall.quads[0], [[3, 0, 0], [3, 1.2, 0], [3, 1.2, 2.5], [3, 0, 2.5]])
    np.testing.assert_allclose(concrete.quads[:, :, 2].min(), 0.0)
    np.testing.assert_allclose(concrete.quads[:, :, 2].max(), 2.5)
    m = MARGIN_M
    np.testing.assert_allclose(floor.quads[0], [[-m - 0.1, -m - 0.1, 0], [6.1 + m, -m - 0.1, 0],
                                                [6.1 + m, 3.1 + m, 0], [-m - 0.1, 3.1 + m, 0]])
    np.testing.assert_allclose(ceiling.quads[0, :, 2], 2.5)
    assert (floor.itu_type, floor.thickness) == ("concrete", 0.2)
    assert floor.material_name == concrete.material_name == "concrete-0.2m"  # one shared material


def test_sheets_triangulate_two_triangles_a_quad(rooms):
    vertices, faces = scene_sheets(rooms, 2.5, 0.2)[0].triangles()
    assert vertices.shape == (16, 3) and faces.shape == (8, 3)
    np.testing.assert_array_equal(faces[0], [0, 1, 2])
    np.testing.assert_array_equal(faces[4], [0, 2, 3])
    assert faces.max() == 15


def test_every_world_material_has_an_itu_material():
    from ffs_bullet.world import MATERIALS

    assert set(ITU_MATERIALS) == set(MATERIALS)
    assert ITU_MATERIALS["drywall"] == "plasterboard"


def test_grid_is_aligned_with_the_survey_grid(rooms):
    grid = MapGrid.of_plan(rooms, 0.5)
    # bounds -0.1..6.1 x -0.1..3.1: 12 x 6 whole cells from the lower-left corner, centres 0.25 in
    assert (grid.nx, grid.ny) == (12, 6)
    assert (grid.x0, grid.y0) == pytest.approx((0.15, 0.15))
    assert grid.size == pytest.approx((6.0, 3.0))
    assert grid.centre == pytest.approx((0.15 + 2.75, 0.15 + 1.25))
    gx, gy = np.meshgrid(grid.x, grid.y)
    cells = {tuple(p) for p in np.round(np.column_stack([gx.ravel(), gy.ravel()]), 6)}
    assert {tuple(p) for p in np.round(grid_cells(rooms, 0.5), 6)} <= cells


def test_map_reads_the_cell_the_point_is_in(rooms):
    grid = MapGrid(x0=0.25, y0=0.25, cell=0.5, nx=3, ny=2)
    dbm = np.array([[-40.0, -50.0, -60.0], [-45.0, np.nan, -np.inf]])
    field = MapField(rooms, rooms.source("A"), grid, dbm)
    xy = np.array([[0.01, 0.01], [0.49, 0.3], [0.51, 0.3], [1.4, 0.9], [0.7, 0.6], [9.0, 9.0], [-3.0, 0.2]])
    np.testing.assert_array_equal(field.power_dbm(xy), [-40, -40, -50, NO_RAY_DBM, NO_RAY_DBM, NO_RAY_DBM, -40])
    with pytest.raises(ValueError):
        MapField(rooms, rooms.source("A"), grid, np.zeros((3, 2)))


def test_map_sensor_draws_the_survey_noise_around_the_cell(rooms):
    cfg = RadioConfig()
    grid = MapGrid.of_plan(rooms, 0.5)
    dbm = -40.0 - np.arange(grid.nx * grid.ny, dtype=float).reshape(grid.ny, grid.nx) / 4
    field = MapField(rooms, rooms.source("A"), grid, dbm)
    sensor = ModelSensor(field, cfg)
    readings = sensor.read([4.3, 2.2, 0.45], np.random.default_rng(5))
    row, col = 4, 8  # cell centres 0.15 + 0.5 k: 4.3 is in the cell of centre 4.15, 2.2 in that of 2.15
    expected = measure(dbm[row, col], np.random.default_rng(5), cfg, cfg.readings_per_position)
    np.testing.assert_array_equal(readings, expected)
    taken = [sensor.take([4.3, 2.2, 0.45], np.random.default_rng(5))]
    np.testing.assert_array_equal(sensor.complete(taken)[0], expected)


def test_map_calibration_is_fitted_like_a_survey(rooms):
    """A map that follows free space exactly, P = P0 - 20 log10(d), gives back its P0."""
    grid = MapGrid.of_plan(rooms, 0.25)
    gx, gy = np.meshgrid(grid.x, grid.y)
    d = np.maximum(np.hypot(gx - 1.5, gy - 1.5), 0.1)
    field = MapField(rooms, rooms.source("A"), grid, -37.0 - 20 * np.log10(d))
    assert field.calibration.p0_dbm == pytest.approx(-37.0, abs=1e-9)
    parts = field.parts(np.array([[2.0, 1.5], [5.0, 1.5], [5.0, 0.5]]))
    np.testing.assert_array_equal(parts.los_loss_db, [0, 0, 1])  # through the doorway; behind the partition


def test_settings_validate_and_reject_unknown_keys(tmp_path):
    assert SionnaConfig().solver == "map"
    with pytest.raises(InputError, match="solver"):
        SionnaConfig(solver="fast")
    with pytest.raises(InputError, match="cell_m"):
        SionnaConfig(cell_m=0.0)
    with pytest.raises(InputError, match="did you mean 'samples'"):
        SionnaConfig.from_mapping({"sample": 10}, source="rt.yaml")
    assert SionnaConfig.from_mapping({"cell_m": 0.5, "solver": "paths"}) == SionnaConfig(cell_m=0.5, solver="paths")


def test_trial_settings_name_the_engines():
    assert set(RADIO_ENGINES) == set(ENGINES)
    with pytest.raises(InputError, match="--radio-engine"):
        TrialSettings(radio_engine="raytrace")
    with pytest.raises(InputError, match="not both"):
        TrialSettings(radio_engine="sionna", survey="survey.csv")
    with pytest.raises(InputError, match="unknown radio engine 'x'"):
        check_engine("x")


def test_map_key_follows_the_content_not_the_name(rooms, make_world):
    radio, cfg = RadioConfig(), SionnaConfig()
    key = map_key(rooms, rooms.source("A"), radio, cfg, "2.2.0")
    renamed = make_world({**TWO_ROOMS, "name": "other"})
    assert map_key(renamed, renamed.source("A"), radio, cfg, "2.2.0") == key
    glass_to_metal = {**TWO_ROOMS["walls"][3], "material": "metal"}
    metal = make_world({**TWO_ROOMS, "walls": [*TWO_ROOMS["walls"][:3], glass_to_metal]})
    moved = make_world({**TWO_ROOMS, "sources": [{**TWO_ROOMS["sources"][0], "height": 1.0}]})
    changed = {map_key(metal, metal.source("A"), radio, cfg, "2.2.0"),
               map_key(moved, moved.source("A"), radio, cfg, "2.2.0"),
               map_key(rooms, rooms.source("A"), RadioConfig(rx_height_m=0.5), cfg, "2.2.0"),
               map_key(rooms, rooms.source("A"), radio, SionnaConfig(samples=10**6), "2.2.0"),
               map_key(rooms, rooms.source("A"), radio, cfg, "2.3.0")}
    assert len(changed) == 5 and key not in changed
    assert map_key(rooms, rooms.source("A"), RadioConfig(noise_sigma_db=2.0), cfg, "2.2.0") == key  # noise: not traced


def test_maps_round_trip_through_the_store(tmp_path):
    grid = MapGrid(0.25, 0.5, 0.5, 3, 2)
    dbm = np.array([[-40.0, -50.5, -60.0], [-45.0, -70.0, -80.25]])
    path = save_map(tmp_path / "m" / "map-x.npz", grid, dbm, {"world": "w"})
    assert [p.name for p in path.parent.iterdir()] == ["map-x.npz"]  # no temporary file left
    got_grid, got = load_map(path)
    assert got_grid == grid
    np.testing.assert_array_equal(got, dbm)
    (tmp_path / "broken.npz").write_bytes(b"not a map")
    assert load_map(tmp_path / "broken.npz") is None
    assert load_map(tmp_path / "missing.npz") is None


def test_cache_dir_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir("sionna") == tmp_path / "xdg" / "ffs_bullet" / "sionna"
    assert cache_dir("sionna").is_dir()
    monkeypatch.setenv("XDG_CACHE_HOME", "")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache_dir() == tmp_path / "home" / ".cache" / "ffs_bullet"


def test_environment_points_drjit_at_llvm_19_and_the_cache_only_when_unset(monkeypatch, tmp_path):
    import ffs_bullet.radio.sionna.runtime as runtime

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    library = tmp_path / "libLLVM.so.19.1"
    library.write_bytes(b"")
    monkeypatch.setattr(runtime, "LLVM_LIBRARIES", (str(tmp_path / "absent.so"), str(library)))
    env = {}
    runtime.prepare_environment(env)
    assert env == {"DRJIT_LIBLLVM_PATH": str(library), "DRJIT_CACHE_DIR": str(tmp_path / "ffs_bullet" / "drjit")}
    mine = {"DRJIT_LIBLLVM_PATH": "/opt/llvm.so", "DRJIT_CACHE_DIR": "/tmp/k"}
    runtime.prepare_environment(mine)
    assert mine == {"DRJIT_LIBLLVM_PATH": "/opt/llvm.so", "DRJIT_CACHE_DIR": "/tmp/k"}
    monkeypatch.setattr(runtime, "LLVM_LIBRARIES", (str(tmp_path / "absent.so"),))
    env = {}
    prepare_environment(env)
    assert "DRJIT_LIBLLVM_PATH" not in env and os.path.isdir(env["DRJIT_CACHE_DIR"])


def test_a_missing_extra_is_named(monkeypatch):
    import importlib.metadata

    import ffs_bullet.radio.sionna.runtime as runtime

    def absent(name):
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(importlib.metadata, "version", absent)
    with pytest.raises(InputError, match=r"sionna-rt.*pip install 'ffs-bullet\[rt\]'"):
        runtime.sionna_version()


@pytest.mark.parametrize("extra, says", [
    (["--radio-engine", "raytrace"], "--radio-engine: unknown radio engine 'raytrace'; expected one of image, sionna"),
    (["--sionna", "rt.yaml"], "--sionna: engine settings for the sionna engine: add --radio-engine sionna"),
])
@pytest.mark.parametrize("command", [
    ["batch", "--world", "corridor", "--controllers", "oracle", "--trials", "1", "--workers", "1", "--no-progress"],
    ["run", "--world", "corridor", "--controller", "oracle"],
    ["rss-map", "--world", "corridor"],
])
def test_engine_options_are_checked_before_any_work(capsys, tmp_path, command, extra, says):
    from ffs_bullet.cli import main

    target = tmp_path / "out"
    code = main(command + extra + ["--out", str(target)])
    err = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert code == 2 and len(err) == 1 and says in err[0], err
    assert not target.exists()


def test_a_survey_and_a_traced_engine_are_refused_together(capsys, tmp_path):
    from ffs_bullet.cli import main

    survey = tmp_path / "s.csv"
    survey.write_text("x_m,y_m,source,rss_dbm\n1.0,1.0,A,-50\n")
    code = main(["run", "--world", "corridor", "--controller", "oracle", "--survey", str(survey), "--radio-engine",
                 "sionna", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 2 and "--radio-engine: a survey replaces the radio engine" in err, err
