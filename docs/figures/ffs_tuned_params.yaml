# Best parameters of ffs from ffs-bullet tune: evaluation #8 of 60 on steinman6_office,
# objective 2.412 (mean over the trials of the cost indicator; a failed trial counts max(60, its cost indicator)); defaults 3.955.
# Use: ffs-bullet run --controller ffs --params best_params.yaml
controller: ffs
params:
  commitment: 30.88186810553998
  eps_hat: -0.3524633064501169
  eta1: 0.5499396640214458
  eta2: 0.7665600176336635
  step_length: 0.6313106283262555
  tau_B: 0.8699299254900922
  tau_C: 0.31034487973520547
  tau_G: 0.4003415253840316
  zeta_B: 3.4337819161685035
  zeta_C: 22.16708983465822
