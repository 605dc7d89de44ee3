"""Tiny traced maps (two rooms, coarse cells, few rays): what Sionna RT's map says, cached by content.

Marked ``rt``; skipped, with the reason, where the rt extra or the LLVM library is missing."""

import time

import numpy as np
import pytest

from ffs_bullet.radio import RadioConfig, make_radio_sensor
from ffs_bullet.radio.sionna import SionnaConfig, available, traced_field
from ffs_bullet.radio.sionna.runtime import sionna_version
from ffs_bullet.radio.sionna.store import map_key, map_path

OK, WHY = available()
pytestmark = [pytest.mark.rt, pytest.mark.skipif(not OK, reason=f"sionna engine unavailable: {WHY}")]

FAST = SionnaConfig(cell_m=0.5, samples=200_000, passes=2, max_depth=3)


def rooms_doc(partition="drywall"):
    return {
        "name": "rt-rooms",
        "walls": [
            {"polyline": [[0, 0], [8, 0], [8, 4], [0, 4]], "closed": True, "thickness": 0.2, "material": "concrete"},
            {"from": [4, 0], "to": [4, 4], "thickness": 0.1, "material": partition},
        ],
        "sources": [{"name": "A", "position": [2.0, 2.0], "height": 1.0}],
    }


@pytest.fixture(autouse=True)
def own_cache(monkeypatch, tmp_path_factory):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.getbasetemp() / "rt-cache"))


def room_means(field):
    """Mean power (dBm) of the cells inside the source's room and inside the other room (no door),
    leaving out the cells the partition at x = 4 m runs through."""
    gx, gy = np.meshgrid(field.grid.x, field.grid.y)
    inside = (gx > 0.4) & (gx < 7.6) & (gy > 0.4) & (gy < 3.6)
    return field.dbm[inside & (gx < 3.6)].mean(), field.dbm[inside & (gx > 4.4)].mean()


def test_a_wall_between_the_rooms_costs_power_and_metal_lets_nothing_through(make_world):
    plan = make_world(rooms_doc())
    field = traced_field(plan, plan.source("A"), RadioConfig(), FAST, progress=False)
    assert field.dbm.shape == (8, 16)
    near, far = room_means(field)
    free_space_4m = RadioConfig().antenna_gain_dbi * 2 + 20 * np.log10(0.1229 / (4 * np.pi * 4.0))
    assert -90 < far < near < -30
    assert near - far > 3.0  # a plasterboard partition, and twice the distance
    assert abs(near - (free_space_4m + 6)) < 15  # the source's room: free space, give or take its reflections
    metal = make_world(rooms_doc("metal"))
    _, far_metal = room_means(traced_field(metal, metal.source("A"), RadioConfig(), FAST, progress=False))
    assert far_metal < far - 30


def test_maps_are_cached_by_content_and_load_fast(make_world):
    plan = make_world(rooms_doc())
    source = plan.source("A")
    first = traced_field(plan, source, RadioConfig(), FAST, progress=False)
    path = map_path(map_key(plan, source, RadioConfig(), FAST, sionna_version()))
    assert path.is_file()
    from ffs_bullet.radio.sionna import _field

    _field.cache_clear()
    start = time.perf_counter()
    again = traced_field(make_world({**rooms_doc(), "name": "renamed"}), source, RadioConfig(), FAST, progress=False)
    assert time.perf_counter() - start < 1.0
    np.testing.assert_array_equal(again.dbm, first.dbm)


def test_trials_read_the_traced_map(make_world):
    plan = make_world(rooms_doc())
    sensor = make_radio_sensor(plan, plan.source("A"), RadioConfig(), engine="sionna", engine_cfg=FAST)
    field = traced_field(plan, plan.source("A"), RadioConfig(), FAST, progress=False)
    a = sensor.read([6.1, 1.1, 0.45], np.random.default_rng(2))
    b = sensor.read([6.1, 1.1, 0.45], np.random.default_rng(2))
    np.testing.assert_array_equal(a, b)
    assert abs(np.mean(a) - field.power_dbm(np.array([[6.1, 1.1]]))[0]) < 2.0
    assert -45 < sensor.calibration.p0_dbm < -30


def dipole_dbi(cos_from_axis):
    """Gain (dBi) of a vertical half-wave dipole at an angle from its axis (given as its cosine)."""
    sin = np.sqrt(1 - cos_from_axis**2)
    return 2.15 + 20 * np.log10(np.cos(np.pi / 2 * cos_from_axis) / sin)


@pytest.mark.parametrize("solver", ["map", "paths"])
def test_line_of_sight_is_friis_with_the_dipole_pattern(make_world, solver):
    """Direct rays only, in a room too large for its walls to matter: P = Pt + Gt + Gr + 20 log10(lambda / 4 pi d),
    the transmitter's gain from the dipole's pattern; the receiver's too for ``paths``, its peak 2.15 dBi for
    ``map`` (which measures for an isotropic receiver)."""
    doc = {"name": "hall", "walls": [{"polyline": [[0, 0], [20, 0], [20, 20], [0, 20]], "closed": True}],
           "sources": [{"name": "A", "position": [10.0, 10.0], "height": 1.2, "power_dbm": 3.0}]}
    plan = make_world(doc)
    cfg = SionnaConfig(cell_m=1.0, samples=1_000_000, passes=1, max_depth=0, solver=solver, receivers_per_call=64)
    field = traced_field(plan, plan.source("A"), RadioConfig(), cfg, progress=False)
    points = np.array([[13.2, 10.2], [10.2, 16.2], [17.5, 10.5]])
    row, col = field.grid.index(points)
    d_h = np.hypot(field.grid.x[col] - 10.0, field.grid.y[row] - 10.0)
    d = np.hypot(d_h, 1.2 - 0.45)
    tx = dipole_dbi((1.2 - 0.45) / d)
    rx = tx if solver == "paths" else 2.15
    wavelength = 299_792_458.0 / RadioConfig().frequency_hz
    expected = 3.0 + tx + rx + 20 * np.log10(wavelength / (4 * np.pi * d))
    np.testing.assert_allclose(field.power_dbm(points), expected, atol=0.3 if solver == "paths" else 0.5)
