"""Experiments: the trial runner, recordings, batches, metrics and tuning (pictures: :mod:`ffs_bullet.figures`)."""
