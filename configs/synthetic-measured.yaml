# The shipped synthetic "measured" set, data/measured/synthetic-silica-300 (see its README):
# five random 300-particle silica aggregates (seeds 101-105, not the default seed 1) pressed
# 150 nm by the flat punch, bonds 25 times the paper's default strength (they break late in
# the loading), written as TriboScan-style .txt files with sensor noise, contact-point scatter,
# a load-cell offset and a small thermal drift. Regenerate with
#   aggfit synthesize configs/synthetic-measured.yaml -o data/measured/synthetic-silica-300
aggregate:
  structure: random
  particle_count: 300
bond:
  strength_factor: 25
indentation:
  max_displacement: 150 nm
  record_interval: 1 nm
synthetic:
  curves: 5
  first_seed: 101
  noise_seed: 7
  name: silica300
  approach: 30 nm
  rate: 10 nm/s
  sample_interval: 0.02 s
  hold: 2 s
  depth_noise: 0.2 nm
  force_noise: 0.1 uN
  force_offset: 0.5 uN
  contact_scatter: 3 nm
  drift_rate: 0.05 nm/s
parallel:
  threads: 2
