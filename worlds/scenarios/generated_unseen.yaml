# Scenario set for `ffs-bullet tune` (format: ffs_bullet/experiments/tuning/scenarios.py).
name: generated_unseen
description: >
  Tune on two generated worlds of each kind of the generated suite (seeds 0-1, all their
  sources: 18 trials an evaluation) and hold out two others of each (seeds 6-7): whole buildings
  that no evaluation of the study sees. (`heldout: rest` would hold out all 18 other worlds of
  the suite, at three times the cost of the held-out runs.)
suite: ../suites/generated.yaml
starts: 1             # seeded starts per tuning scenario (trial 0 of the study's seed)
heldout_starts: 1     # per held-out scenario, for the best and the default parameters
tuning: [hallway_0, hallway_1, office_0, office_1, hall_0, hall_1]
heldout: [hallway_6, hallway_7, office_6, office_7, hall_6, hall_7]
objective:
  statistic: mean       # of the trials' scores
  failure_penalty: 60   # a failed trial scores max(60, its cost indicator); 60 = the default travel budget
budget:
  travel_factor: 30     # a trial gives up after 30 x its initial distance (default 60) to bound run time
