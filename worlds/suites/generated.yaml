# Suite of worlds for `ffs-bullet batch --suite` and for scenario sets of `tune` (format:
# ffs_bullet/worldgen/suite.py). The worlds are generated from their kind and seed when a batch
# or a study starts and written into its folder. The kinds take turns, so that the first worlds
# of a batch that has not finished are a fair sample of all three.
name: generated
description: >
  Eight generated worlds of each kind (hallway, office, hall; seeds 0-7), every source of each:
  source A is hidden from most of the free space, B and C are elsewhere (hallway: corridors;
  office: a corridor and another room; hall: the hall and a corridor or room).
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
  - {generate: {kind: hallway, seed: 3}}
  - {generate: {kind: office, seed: 3}}
  - {generate: {kind: hall, seed: 3}}
  - {generate: {kind: hallway, seed: 4}}
  - {generate: {kind: office, seed: 4}}
  - {generate: {kind: hall, seed: 4}}
  - {generate: {kind: hallway, seed: 5}}
  - {generate: {kind: office, seed: 5}}
  - {generate: {kind: hall, seed: 5}}
  - {generate: {kind: hallway, seed: 6}}
  - {generate: {kind: office, seed: 6}}
  - {generate: {kind: hall, seed: 6}}
  - {generate: {kind: hallway, seed: 7}}
  - {generate: {kind: office, seed: 7}}
  - {generate: {kind: hall, seed: 7}}
