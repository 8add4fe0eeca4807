# A quick flat-punch indentation (MODEL.md §9): a 400-particle FCC ball of 400 nm silica,
# pressed 100 nm and unloaded. Bonds ten times the paper's default strength break gradually
# (about a quarter of them), so the curve shows plastic work and breakage. A few seconds.
aggregate:
  structure: fcc
  particle_count: 400
bond:
  strength_factor: 10
indentation:
  speed: 0.25 m/s
  max_displacement: 100 nm
  snapshots: [{at: 0.5}]
