# A reduced suite for quick benchmarks: the first nine worlds of `generated` (each kind, seeds 0-2),
# every source of each (format: ffs_bullet/worldgen/suite.py).
name: generated-small
description: >
  The first nine worlds of the generated suite (hallway, office, hall; seeds 0-2), every source of
  each, for benchmarks that cannot afford all 24.
sources: all
worlds:
  - {generate: {kind: hallway, seed: 0}}
  - {generate: {kind: office, seed: 0}}
  - {generate: {kind: hall, seed: 0}}
  - {generate: {kind: hallway, seed: 1}}
  - {generate: {kind: office, seed: 1}}
  - {generate: {kind: hall, seed: 1}}
  - {generate: {kind: hallway, seed: 2}}
  - {generate: {kind: office, seed: 2}}
  - {generate: {kind: hall, seed: 2}}
