"""Atomic writes: a process killed with SIGKILL while it overwrites a file leaves a whole file."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from ffs_bullet.experiments.files import atomic_write

#: Overwrites one JSON file and one .npz over and over, each version self-consistent and large.
WRITER = """
import sys
import numpy as np
from ffs_bullet.experiments.files import atomic_write
from ffs_bullet.experiments.recording import save_npz_atomic
folder = sys.argv[1]
for version in range(10**9):
    atomic_write(folder + "/summary.json", '{"version": %d, "pad": "%s"}' % (version, "x" * 2_000_000))
    save_npz_atomic(folder + "/trial.npz", {"version": np.array(version), "x": np.full(300_000, float(version))})
    print(version, flush=True)
"""


@pytest.mark.parametrize("delay", [0.37, 0.91])
def test_sigkill_mid_write_leaves_a_whole_file(tmp_path, delay):
    writer = subprocess.Popen([sys.executable, "-c", WRITER, str(tmp_path)], stdout=subprocess.PIPE)
    assert writer.stdout.readline()  # both files written once
    time.sleep(delay)
    writer.send_signal(signal.SIGKILL)
    writer.wait()
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert len(summary["pad"]) == 2_000_000
    with np.load(tmp_path / "trial.npz") as data:
        assert (data["x"] == float(data["version"])).all() and len(data["x"]) == 300_000


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "out.json"
    atomic_write(target, "old")

    with pytest.raises(TypeError):  # fails in the middle of the write
        atomic_write(target, object())
    assert target.read_text() == "old" and sorted(os.listdir(tmp_path)) == ["out.json"]


def test_written_files_get_the_usual_permissions(tmp_path):
    umask = os.umask(0o022)
    try:
        path = atomic_write(tmp_path / "summary.json", "{}")
    finally:
        os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o644
