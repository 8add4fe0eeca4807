# Issue 21's paper-size calibration (bench/paper-calibration): N and Nsf of the paper's
# 3300-particle aggregates (the configs/paper.yaml defaults: bond.create_gap 32 nm, 600 nm and
# back) against five synthetic tests of paper aggregates the fit never sees (seeds 101-105,
# truth N = 20, Nsf = 0.7: bonds break at about a third of the peak force, docs/table2.md; off
# the centre of the box, N = 30 and Nsf = 1, which the Sobol design samples first). The
# calibration starts on three aggregates per candidate and adds seeds one at a time up to six
# where its objective's Monte-Carlo error is large (MODEL.md §12a). Each indentation takes
# 5-10 minutes of one core, so a full run is hours on 2 cores (docs/performance.md):
#   bash bench/paper-calibration            # synthesize the set, calibrate, print the figures
#   bash bench/paper-calibration --minutes 60   # stop after an hour and project the rest
bond:
  create_gap: 32 nm
  strength_factor: 20     # the truth of the synthetic set (synthesize); the fit searches the box
  stiffness_factor: 0.7
import:
  normalization: fixed-reference
synthetic:
  curves: 5
  first_seed: 101
  noise_seed: 7
  name: silica3300
  approach: 30 nm
  rate: 10 nm/s
  sample_interval: 0.02 s
  hold: 2 s
  depth_noise: 0.2 nm
  force_noise: 0.1 uN
  force_offset: 0.5 uN
  contact_scatter: 3 nm
  drift_rate: 0.05 nm/s
calibration:
  data: ../out/paper-calibration/measured   # bench/paper-calibration sets it
  parameters:
    - {path: bond.strength_factor, lower: 3, upper: 300, scale: log}
    - {path: bond.stiffness_factor, lower: 0.1, upper: 10, scale: log}
  driver: bayes
  aggregate_seeds: 3
  adaptive_seeds: {max: 6}
  max_evaluations: 16
  profile_points: 0
  fresh_seeds: 2
  bayes: {initial: 8, batch: 2}
