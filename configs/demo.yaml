# The README's main job: calibrate the bond strength and stiffness proportionalities (N, Nsf)
# of random 300-particle silica aggregates against the shipped synthetic measured set
# (data/measured/synthetic-silica-300: made with N = 25, Nsf = 1 on aggregate seeds 101-105;
# the calibration uses its own seeds 1-3, so it never sees those aggregates). The curves are
# normalized by fixed references (the set's mean h_max and F_max), which keeps the absolute
# force scale that the stiffness needs. A Sobol design in parallel, then Ceres from the best
# point; about 2 minutes on 2 cores. Measured: N = 34.9 [19.1, 63.5], Nsf = 1.04 [0.91, 1.18]
# (README: the fit depends on the aggregate realization, and the report flags it).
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
  driver: global+local
  aggregate_seeds: 3
  max_evaluations: 30
  profile_points: 5
  fresh_seeds: 2
  global: {design: sobol, points: 8, refine: 1, local: ceres}
