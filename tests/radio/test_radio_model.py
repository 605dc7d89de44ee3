"""The model of a world: fixed by the field seed, readings from the trial's generator only."""

import dataclasses

import numpy as np
import pytest

from ffs_bullet.radio import RadioConfig, make_radio_sensor, model_for
from ffs_bullet.radio.model import RadioModel, measure, wall_arrays
from ffs_bullet.world import load_world

POINTS = np.array([[2.0, 1.0], [8.5, 1.6], [11.0, 6.0], [29.9, 9.0], [24.0, 17.0]])


def _built(plan, name="A", cfg=RadioConfig()):
    """A model built afresh (not the shared one)."""
    source = plan.source(name)
    return RadioModel(wall_arrays(plan.walls, cfg), source.position, source.height, source.power_dbm, cfg,
                      world=plan.name, source=name)


def test_same_seed_same_field_in_fresh_models():
    a, b = _built(load_world("steinman6")), _built(load_world("steinman6"))
    assert a is not b
    assert np.array_equal(a.power_dbm(POINTS), b.power_dbm(POINTS))


def test_field_seed_changes_the_building_and_sources_differ(steinman6):
    base = model_for(steinman6, steinman6.source("A"), RadioConfig()).power_dbm(POINTS)
    other = model_for(steinman6, steinman6.source("A"), RadioConfig(field_seed=1)).power_dbm(POINTS)
    assert not np.allclose(base, other, atol=0.1)
    shadow_a = model_for(steinman6, steinman6.source("A"), RadioConfig()).shadow.db(POINTS)
    shadow_b = model_for(steinman6, steinman6.source("B"), RadioConfig()).shadow.db(POINTS)
    assert not np.allclose(shadow_a, shadow_b)


def test_a_model_is_shared_by_content_not_by_name(steinman6):
    cfg = RadioConfig(field_seed=5)
    shared = model_for(steinman6, steinman6.source("B"), cfg)
    again = load_world("steinman6")  # a fresh load of the same world: the same model
    assert model_for(again, again.source("B"), cfg) is shared
    assert np.array_equal(shared.power_dbm(POINTS), _built(steinman6, "B", cfg).power_dbm(POINTS))
    # the same name with one wall moved, and the same walls under another name, are other models
    w = steinman6.walls[0]
    moved = dataclasses.replace(steinman6, walls=(dataclasses.replace(w, end=(w.end[0], w.end[1] + 0.5)),
                                                  *steinman6.walls[1:]))
    renamed = dataclasses.replace(steinman6, name="steinman6-copy")
    for other in (moved, renamed):
        model = model_for(other, other.source("B"), cfg)
        assert model is not shared
        assert np.array_equal(model.power_dbm(POINTS), _built(other, "B", cfg).power_dbm(POINTS))
    assert not np.allclose(model_for(renamed, renamed.source("B"), cfg).power_dbm(POINTS), shared.power_dbm(POINTS))


def test_same_generator_same_readings(steinman6):
    sensor = make_radio_sensor(steinman6, steinman6.source("A"), RadioConfig())
    xyz = np.array([9.0, 1.2, 0.45])
    one = sensor.read(xyz, np.random.default_rng(11))
    assert np.array_equal(one, sensor.read(xyz, np.random.default_rng(11)))
    assert not np.array_equal(one, sensor.read(xyz, np.random.default_rng(12)))


@pytest.mark.parametrize("survey_mode", [False, True])
def test_readings_taken_now_and_completed_together_equal_readings_read_one_by_one(steinman6, tmp_path, survey_mode):
    survey = None
    if survey_mode:
        from ffs_bullet.radio.survey import model_survey, write_survey

        survey = write_survey(tmp_path / "s.csv", model_survey(steinman6, [steinman6.source("A")], RadioConfig()))
    sensor = make_radio_sensor(steinman6, steinman6.source("A"), RadioConfig(), survey=survey)
    positions = [np.array([9.0 + 0.37 * i, 1.2 - 0.05 * i, 0.45 + 1e-4 * i]) for i in range(5)]
    rng = np.random.default_rng(3)
    one_by_one = np.array([sensor.read(xyz, rng) for xyz in positions])
    rng = np.random.default_rng(3)
    together = sensor.complete([sensor.take(xyz, rng) for xyz in positions])
    assert np.array_equal(one_by_one, together)
    assert len(set(map(tuple, together))) > 1  # the positions read different values
    assert sensor.complete([]).shape == (0, RadioConfig().readings_per_position)


def test_readings_are_noisy_quantised_samples_of_the_field(steinman6):
    cfg = RadioConfig()
    sensor = make_radio_sensor(steinman6, steinman6.source("A"), cfg)
    xyz = np.array([9.0, 1.2, 0.45])
    readings = np.concatenate([sensor.read(xyz, np.random.default_rng(s)) for s in range(300)])
    assert len(sensor.read(xyz, np.random.default_rng(0))) == cfg.readings_per_position
    assert np.all(readings == np.round(readings))
    truth = sensor.model.power_dbm(xyz[None, :2], xyz[2])[0]
    assert readings.mean() == pytest.approx(truth, abs=0.1)
    assert readings.std() == pytest.approx(np.hypot(cfg.noise_sigma_db, 1 / np.sqrt(12)), rel=0.1)


def test_readings_clip_at_the_receiver_floor():
    cfg = RadioConfig(floor_dbm=-40.0)
    r = measure(np.array([-60.0, -39.2]), np.random.default_rng(0), cfg, 50)
    assert r.shape == (2, 50)
    assert np.all(r[0] == -40.0) and r[1].min() >= -40.0


def test_the_antenna_height_matters(steinman6):
    model = model_for(steinman6, steinman6.source("A"), RadioConfig())
    assert not np.allclose(model.power_dbm(POINTS, 0.45), model.power_dbm(POINTS, 1.5))
    assert np.array_equal(model.power_dbm(POINTS), model.power_dbm(POINTS, RadioConfig().rx_height_m))


def test_calibration_is_friis_at_one_metre_and_follows_power(steinman6):
    cfg = RadioConfig()
    p0 = make_radio_sensor(steinman6, steinman6.source("A"), cfg).calibration
    assert p0.d0 == 1.0 and p0.p0_dbm == pytest.approx(-35.9, abs=0.05)
    louder = dataclasses.replace(steinman6.source("A"), power_dbm=10.0)
    assert make_radio_sensor(steinman6, louder, cfg).calibration.p0_dbm == pytest.approx(p0.p0_dbm + 10)


def test_components_add_up(steinman6):
    model = model_for(steinman6, steinman6.source("A"), RadioConfig())
    parts = model.parts(POINTS)
    assert np.array_equal(parts.total_dbm, model.power_dbm(POINTS))
    assert parts.los_loss_db[0] == 0 and parts.los_loss_db[3] > 0  # (2, 1) sees A; (29.9, 9) is round a corner
    assert np.all(np.abs(parts.shadow_db) < 4 * RadioConfig().shadow_sigma_db)
