"""The privileged reference searchers: bayes-map's map is the floor plan, bayes-model's
likelihood is the radio model's mean field (built by reciprocity, deterministic, cached by
content), neither runs without the world bound, and both finish a trial."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from ffs_bullet.controllers import TaskInfo, controller_class, make_controller
from ffs_bullet.controllers.bayes.grid import map_layers
from ffs_bullet.controllers.oracle import OracleController
from ffs_bullet.errors import InputError
from ffs_bullet.experiments.trial import TrialSession, TrialSettings, TrialSpec, run_trial
from ffs_bullet.observation import Calibration, Observation
from ffs_bullet.radio import RadioConfig
from ffs_bullet.radio import field as radio_field_module
from ffs_bullet.radio.field import radio_field
from ffs_bullet.radio.model import RadioModel, wall_arrays
from ffs_bullet.world import parse_world

# A 6 m x 3 m room split by a concrete wall from x = 3 up to y = 2 (a way round above it).
ROOM = {"name": "room", "walls": [{"polyline": [[0, 0], [6, 0], [6, 3], [0, 3]], "closed": True, "thickness": 0.1},
                                  {"from": [3, 0], "to": [3, 2], "thickness": 0.1, "material": "concrete"}],
        "sources": [{"name": "A", "position": [4.6, 1.0]}]}
TASK = TaskInfo(calibration=Calibration(-40.0))


@pytest.fixture(scope="module")
def room():
    return parse_world(ROOM, "room.yaml")


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One cache folder for the module's fields (each is built once)."""
    folder = tmp_path_factory.mktemp("cache")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("XDG_CACHE_HOME", str(folder))
        yield folder / "ffs_bullet" / "radio-fields"


def bound(name, plan, radio=RadioConfig(), source=None):
    c = make_controller(name)
    c.reset(TASK, np.random.default_rng(0))
    c.bind_world(plan, source or plan.sources[0], radio=radio)
    return c


def mean_power(parts) -> np.ndarray:
    """The model's mean power (dBm): the rays' power plus the mean diffuse power."""
    return 10 * np.log10(10 ** (parts.specular_dbm / 10) + 10 ** (parts.diffuse_dbm / 10))


def test_registered_as_privileged_references():
    for name in ("bayes-map", "bayes-model"):
        cls = controller_class(name)
        assert cls.privileged and not cls.reads_scan
        assert "privileged" in cls.__doc__.splitlines()[0]


def test_bayes_map_blocks_the_corridor_walls_and_has_no_frontier(corridor):
    """The corridor's free space is x in [0.075, 29.925], y in [0.075, 1.925]: its faces run through
    cell rows j = 0 and 4 for every column i = 0 .. 74 and columns i = 0 and 74 between them, the
    3 x 73 cells inside are known and reachable, and nothing is unknown or a frontier."""
    c = bound("bayes-map", corridor)
    w = c.window
    layers = map_layers(w, c.map, np.array([3.0, 1.0]), c.params.clearance)
    i, j = np.floor(w.centres / w.size).astype(int).T
    walls = ((np.isin(j, [0, 4]) & (0 <= i) & (i <= 74)) | (np.isin(i, [0, 74]) & (1 <= j) & (j <= 3)))
    inside = (1 <= i) & (i <= 73) & (1 <= j) & (j <= 3)
    assert np.array_equal(layers.blocked, walls)
    assert np.array_equal(layers.known, inside) and np.array_equal(layers.reachable, inside)
    assert not layers.frontier.any()


def test_the_field_is_the_model_with_its_ends_swapped(room, cache):
    """F[r, c] from one model per row with the transmitter at r (0.45 m) equals the model of a
    source at c (1 m) read at r, the walls and their materials included: every ray's path,
    wall losses and reflection coefficients are the same run backwards. What may differ is the
    image method's tabulated loss before a second bounce (sampled every 2 cm along each face),
    measured below 0.05 dB on steinman6's 44 walls; in this room the pairs agree to 1e-3 dB."""
    cfg = RadioConfig()
    places = np.array([[1.0, 1.0], [4.6, 1.0], [5.0, 2.6], [2.0, 2.5], [4.0, 0.4], [0.5, 0.5]])
    field = radio_field(room, places, cfg, 1.0, 0.0, 0.45, 0.4, workers=1, progress=False)
    walls = wall_arrays(room.walls, cfg)
    for r, c in [(0, 1), (1, 0), (2, 5), (3, 4), (4, 2)]:
        direct = mean_power(RadioModel(walls, places[c], 1.0, 0.0, cfg).parts(places[r:r + 1], 0.45))[0]
        assert field.mean_dbm[r, c] == pytest.approx(direct, abs=1e-3)
    # across the concrete wall the power is lower than at the same distance in the open
    assert field.mean_dbm[0, 1] < field.mean_dbm[3, 0] - 10


def test_the_field_is_the_same_whatever_the_workers_and_is_cached(room, tmp_path, monkeypatch):
    places = np.array([[1.0, 1.0], [4.6, 1.0], [5.0, 2.6], [2.0, 2.5], [4.0, 0.4]] * 4) + \
        np.repeat(np.arange(4) * 0.1, 5)[:, None]
    fields = []
    for workers in (1, 2):
        monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / str(workers)))
        fields.append(radio_field(room, places, RadioConfig(), 1.0, 0.0, 0.45, 0.4, workers=workers, progress=False))
    assert fields[0].mean_dbm.tobytes() == fields[1].mean_dbm.tobytes()
    assert fields[0].spread_db == fields[1].spread_db > 0

    def no_build(*args, **kwargs):
        raise AssertionError("built again")

    monkeypatch.setattr(radio_field_module, "_build", no_build)
    again = radio_field(room, places, RadioConfig(), 1.0, 0.0, 0.45, 0.4, progress=False)
    assert again.path == fields[1].path and again.mean_dbm.tobytes() == fields[1].mean_dbm.tobytes()
    with pytest.raises(AssertionError, match="built again"):
        radio_field(room, places, RadioConfig(wall_loss_concrete_db=13.0), 1.0, 0.0, 0.45, 0.4, progress=False)
    with pytest.raises(AssertionError, match="built again"):
        radio_field(room, places, RadioConfig(), 1.2, 0.0, 0.45, 0.4, progress=False)
    assert [p.name for p in (tmp_path / "2" / "ffs_bullet" / "radio-fields").glob("*.npz")] == \
        [again.path.split("/")[-1]]


def test_bayes_model_finds_the_source_cell_from_readings_of_the_field(room, cache):
    """Readings that equal the field for a source at one cell, at four places (none near it), put
    the belief's largest cell on that cell, without the source's position ever being read."""
    blind = SimpleNamespace(name="A", height=1.0, power_dbm=0.0)  # no position to read
    c = bound("bayes-model", room, source=blind)
    evidence = c.evidence
    true = int(evidence.row(np.array([[4.6, 1.4]]))[0])
    for k, xy in enumerate([(1.0, 1.0), (1.5, 2.6), (4.0, 2.6), (5.4, 2.6)]):
        value = evidence.mean[evidence.row(np.array([xy]))[0], true]
        c.decide(Observation(time=float(k), step=k, pose=np.array([*xy, 0.0]), scan=None, rss=np.full(10, value)))
    best = c.window.centres[int(np.argmax(c.belief))]
    assert np.hypot(*(best - evidence.places[true])) <= 1e-9
    assert c.diagnose((4.6, 1.4))["belief_at_source"] > 0.5


def test_bayes_model_refuses_a_survey_and_both_refuse_to_run_unbound(room, cache):
    with pytest.raises(InputError, match="survey"):
        bound("bayes-model", room, radio=None)
    obs = Observation(time=0.0, step=0, pose=np.array([1.0, 1.0, 0.0]), scan=None, rss=np.full(10, -50.0))
    for name in ("bayes-map", "bayes-model"):
        c = make_controller(name)
        c.reset(TASK, np.random.default_rng(0))
        with pytest.raises(RuntimeError, match="bind_world"):
            c.decide(obs)


def test_a_privileged_controller_gets_the_trials_radio_configuration(corridor):
    seen = []

    class Recorder(OracleController):
        def bind_world(self, plan, source, radio=None):
            seen.append(radio)
            super().bind_world(plan, source)

    cfg = RadioConfig(noise_sigma_db=1.0)
    for settings in (TrialSettings(radio=cfg), TrialSettings()):
        with TrialSession(TrialSpec(world="corridor", source="A"), settings, plan=corridor, controller=Recorder()):
            pass
    assert seen == [cfg, RadioConfig()]


@pytest.mark.parametrize("name", ["bayes-map", "bayes-model"])
def test_a_short_trial_succeeds(name, cache):
    result = run_trial(TrialSpec(world="corridor", source="A", controller=name, seed=1))
    assert result.success and result.reason == "success"
    assert result.cost_indicator < 2.0


def test_bayes_model_uses_the_trials_configuration(room, cache):
    """The field is built for the configuration the trial's readings come from."""
    a = bound("bayes-model", room)
    b = bound("bayes-model", room, radio=dataclasses.replace(RadioConfig(), wall_loss_concrete_db=20.0))
    assert not np.array_equal(a.evidence.mean, b.evidence.mean)


def test_a_batch_worker_builds_the_field_itself(room, tmp_path, monkeypatch):
    """A batch's workers are daemonic processes, which may not start a pool of their own."""
    import multiprocessing

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    places = np.array([[1.0, 1.0], [4.6, 1.0], [5.0, 2.6]])
    worker = multiprocessing.get_context("fork").Process(
        target=radio_field, args=(room, places, RadioConfig(), 1.0, 0.0, 0.45, 0.4), kwargs={"workers": 2,
                                                                                         "progress": False},
        daemon=True)
    worker.start()
    worker.join(120)
    assert worker.exitcode == 0
    assert len(list((tmp_path / "ffs_bullet" / "radio-fields").glob("*.npz"))) == 1


def test_a_batch_prepares_each_privileged_controller_once_per_world_and_source(monkeypatch):
    from ffs_bullet.controllers import Controller
    from ffs_bullet.controllers.bayes.reference import BayesModelController
    from ffs_bullet.experiments.trial import prepare_controllers

    calls = []
    for cls in (Controller, BayesModelController):
        monkeypatch.setattr(cls, "prepare", lambda self, plan, source, radio=None: calls.append(
            (self.name, plan.name, source.name, radio)))
    specs = [TrialSpec(world="corridor", source=s, controller=c, trial=t)
             for s in ("A", "B") for c in ("bayes-model", "bayes", "oracle") for t in range(3)]
    prepare_controllers(specs, TrialSettings())
    assert calls == [("bayes-model", "corridor", "A", RadioConfig()), ("oracle", "corridor", "A", RadioConfig()),
                     ("bayes-model", "corridor", "B", RadioConfig()), ("oracle", "corridor", "B", RadioConfig())]
    calls.clear()
    prepare_controllers(specs[:1], TrialSettings(survey="readings.csv"))
    assert calls == [("bayes-model", "corridor", "A", None)]


def test_bayes_model_is_not_handed_the_image_model_when_another_engine_reads():
    from ffs_bullet.experiments.trial import model_config

    assert model_config(TrialSettings()) == RadioConfig()
    assert model_config(TrialSettings(radio_engine="sionna")) is None
    assert model_config(TrialSettings(survey="readings.csv")) is None
