# The README's main job: calibrate the bond strength and stiffness proportionalities (N, Nsf)
# of random 300-particle silica aggregates against the shipped synthetic measured set
# (data/measured/synthetic-silica-300: made with N = 25, Nsf = 1 on aggregate seeds 101-105;
# the calibration uses its own seeds 1-3, so it never sees those aggregates). The curves are
# normalized by fixed references (the set's mean h_max and F_max), which keeps the absolute
# force scale that the stiffness needs. The population objective (MODEL.md §12a), the bayes
# driver (a Sobol design of 12, then rounds of 4 candidates chosen on a Gaussian-process
# surrogate), the posterior's 95 % intervals; about 11 minutes on 2 cores. Measured (README):
# N = 35.0 [21.4, 268], Nsf = 1.17 [0.40, 4.49]: both hold the truth (the posterior given the
# three fit aggregates, widened by its mean's spread over them: the seed jackknife; three seeds
# are few for this mixed population: `adaptive_seeds: {max: 8}` gives candidates more where it
# matters).
aggregate:
  structure: random
  particle_count: 300
indentation:
  max_displacement: 150 nm
import:
  normalization: fixed-reference
calibration:
  data: ../data/measured/synthetic-silica-300
  parameters:
    - {path: bond.strength_factor, lower: 3, upper: 300, scale: log}
    - {path: bond.stiffness_factor, lower: 0.1, upper: 10, scale: log}
  driver: bayes
  aggregate_seeds: 3
  max_evaluations: 30
  profile_points: 5
  fresh_seeds: 2
  bayes: {initial: 12, batch: 4}
