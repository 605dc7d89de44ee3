# Suite of worlds for `ffs-bullet batch --suite` (format: ffs_bullet/worldgen/suite.py): the first
# two worlds of each kind of the generated suite, for studies that cannot afford all 24 (the
# searchers that wander, GACRW, TGS and chemotaxis, cost minutes a trial in a hall).
name: generated_small
description: >
  Two generated worlds of each kind (hallway, office, hall; seeds 0-1), every source of each: the
  first six worlds of the generated suite.
sources: all
worlds:
  - {generate: {kind: hallway, seed: 0}}
  - {generate: {kind: office, seed: 0}}
  - {generate: {kind: hall, seed: 0}}
  - {generate: {kind: hallway, seed: 1}}
  - {generate: {kind: office, seed: 1}}
  - {generate: {kind: hall, seed: 1}}
