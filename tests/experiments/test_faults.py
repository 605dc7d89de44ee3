import numpy as np
import pytest

from ffs_bullet.errors import InputError
from ffs_bullet.experiments.faults import FaultSpec, load_faults, parse_faults
from ffs_bullet.experiments.trial import TrialSettings, TrialSpec, run_trial
from ffs_bullet.observation import LaserScan


class _NoScene:
    def set_wheel_friction(self, left, right):
        self.friction = (left, right)


def active(spec, seed=0):
    return spec.start(_NoScene(), None, np.random.default_rng(seed), (0.0, 0.0), (1.0, 1.0))


def scan(n=360):
    return LaserScan(origin=(0.0, 0.0, 0.0), angles=np.linspace(-np.pi, np.pi, n, endpoint=False),
                     ranges=np.full(n, 3.0), hit=np.ones(n, bool), max_range=10.0)


def test_laser_faults_drop_and_shorten_beams_at_their_rates():
    f = active(FaultSpec(laser_dropout=0.2, laser_spurious=0.1))
    out = f.scan(scan(20000))
    dropped = ~out.hit
    assert dropped.mean() == pytest.approx(0.2, abs=0.02)
    assert (out.ranges[dropped] == 10.0).all()
    short = out.hit & (out.ranges < 3.0)
    assert short.mean() == pytest.approx(0.8 * 0.1, abs=0.01)
    assert f.counts["beams_dropped"] == dropped.sum()


def test_rss_faults_drop_and_spike_readings():
    f = active(FaultSpec(rss_dropout=0.5, rss_spike=0.2, rss_spike_db=15.0))
    draw = f.rss_draw(10000, np.random.default_rng(3))  # drawn when the readings are taken, applied once they are complete
    out = f.rss_apply(np.full(10000, -60.0), draw)
    assert np.isnan(out).mean() == pytest.approx(0.5, abs=0.03)
    finite = out[np.isfinite(out)]
    assert set(np.unique(finite)) <= {-75.0, -60.0, -45.0}
    assert (finite != -60.0).mean() == pytest.approx(0.2, abs=0.03)
    assert f.counts["rss_dropped"] == np.isnan(out).sum()
    assert active(FaultSpec(laser_dropout=0.1)).rss_draw(10, np.random.default_rng(3)) is None


def test_wheel_slip_lowers_the_left_wheel_friction():
    f = active(FaultSpec(wheel_slip=0.3))
    assert f.scene.friction == (0.3, 1.0)


def test_same_stream_same_faults():
    a = active(FaultSpec(laser_dropout=0.3), seed=4).scan(scan())
    b = active(FaultSpec(laser_dropout=0.3), seed=4).scan(scan())
    assert np.array_equal(a.hit, b.hit)


def test_fault_specs_are_validated():
    with pytest.raises(InputError, match=r"f.yaml: laser_dropot: unknown key \(did you mean 'laser_dropout'\?\)"):
        parse_faults({"laser_dropot": 0.1}, "f.yaml")
    with pytest.raises(InputError, match=r"faults.rss_dropout: expected a value <= 1"):
        parse_faults({"rss_dropout": 2.0}, "f.yaml")
    with pytest.raises(InputError, match="block_at"):
        load_faults(None, ["block_at=here"])
    assert load_faults(None, ["rss_spike=0.1", "block_at=3,1"]).active == {"rss_spike": 0.1, "block_at": "3,1"}


def test_a_trial_records_its_faults_and_a_blocked_passage_is_driven_around():
    spec = TrialSpec(world="corridor", source="A", controller="oracle", seed=1, start=(3.0, 1.0))
    faults = FaultSpec(block_at="14,0.6", block_size=0.5, block_from=0.0, block_for=60.0, laser_dropout=0.1)
    result = run_trial(spec, TrialSettings(faults=faults))
    assert result.success
    assert result.faults["block_shown"] and result.faults["beams_dropped"] > 0
    assert result.faults["spec"]["laser_dropout"] == 0.1
