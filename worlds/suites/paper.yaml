# Suite of the paper's world for `ffs-bullet batch --suite` (format: ffs_bullet/worldgen/suite.py).
name: paper
description: >
  The reconstructed 6th-floor hallway of Steinman Hall where the FFS paper recorded its data,
  with its three sources.
worlds:
  - {world: steinman6, sources: [A, B, C]}
