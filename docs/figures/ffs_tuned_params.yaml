# Best parameters of ffs from ffs-bullet tune: evaluation #32 of 60 on steinman6_office,
# objective 2.607 (mean over the trials of the cost indicator; a failed trial counts max(60, its cost indicator)); defaults 3.958.
# Use: ffs-bullet run --controller ffs --params best_params.yaml
controller: ffs
params:
  commitment: 450.2362420496686
  eps_hat: -0.5703552298979777
  eta1: 0.3747128221992543
  eta2: 0.8709221144416115
  step_length: 0.9341301081822587
  tau_B: 0.3665668399864235
  tau_C: 0.8548041826912924
  tau_G: 0.01874896875902532
  zeta_B: 2.1923969812045145
  zeta_C: 3.038830812868349
