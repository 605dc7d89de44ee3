"""The shipped robot descriptions, as the data package ``ffs_bullet.urdf``."""
