# aggfit defaults: MODEL.md §1 (Schilde et al., Powder Technology 259 (2014), Table 1 as
# interpreted in MODEL.md §15). Every key not written here keeps its built-in default; the
# resolved config written next to each output lists them all.
material:                 # primary particles: Stöber silica
  shear_modulus: 3.1e10 Pa  # E = 2 G (1 + nu) = 7.254e10 Pa
  poisson_ratio: 0.17
  density: 2200 kg/m^3
  restitution: 0.85       # particle-particle and particle-wall
  friction: 0.4           # static friction mu_s
  rolling_friction: 0.01  # mu_r, EDEM constant directional torque
particles:
  diameter: 400 nm
substrate:                # glass (not in the paper)
  youngs_modulus: 6.3e10 Pa
  poisson_ratio: 0.22
punch:                    # hardened steel flat punch (not in the paper)
  youngs_modulus: 2.1e11 Pa
  poisson_ratio: 0.30
  diameter: 50 um
time:
  step: 0 s               # 0: 0.2 x Rayleigh time of the smallest particle
  rayleigh_fraction: 0.2
damping:
  global: 0 1/s           # no artificial damping (MODEL.md §6)
