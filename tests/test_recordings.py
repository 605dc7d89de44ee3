"""Every recording in tests/recordings replays within the stated tolerance."""

from pathlib import Path

import pytest

from ffs_bullet.experiments.replay import TOLERANCE, replay

RECORDINGS = sorted((Path(__file__).parent / "recordings").glob("*.npz"))


def test_there_are_recordings_for_every_shipped_world():
    names = {p.name.split("_")[0] for p in RECORDINGS if "_oracle_" in p.name}
    assert {"steinman6", "corridor", "office"} <= names


@pytest.mark.parametrize("path", RECORDINGS, ids=[p.stem for p in RECORDINGS])
def test_recording_replays(path):
    mismatch = replay(path, TOLERANCE)
    assert mismatch is None, mismatch
