# Scenario set for `ffs-bullet tune` (format: ffs_bullet/experiments/tuning/scenarios.py).
name: generated_unseen
description: >
  Tune on the first four generated worlds of each kind of the generated suite (seeds 0-3, all
  their sources) and hold out the other four of each (seeds 4-7): whole buildings that no
  evaluation of the study sees.
suite: ../suites/generated.yaml
starts: 1             # seeded starts per tuning scenario (trial 0 of the study's seed)
heldout_starts: 1     # per held-out scenario, for the best and the default parameters
tuning: [hallway_0, hallway_1, hallway_2, hallway_3, office_0, office_1, office_2, office_3, hall_0, hall_1, hall_2, hall_3]
heldout: rest         # every world of the suite that tuning does not name
objective:
  statistic: mean       # of the trials' scores
  failure_penalty: 60   # a failed trial scores max(60, its cost indicator); 60 = the default travel budget
budget:
  travel_factor: 30     # a trial gives up after 30 x its initial distance (default 60) to bound run time
