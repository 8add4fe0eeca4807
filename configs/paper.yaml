# aggfit defaults: MODEL.md §1 (Schilde et al., Powder Technology 259 (2014), Table 1 as
# interpreted in MODEL.md §15), with one change: bond.create_gap is 32 nm, not the built-in
# 4 nm, so that the paper aggregate has MODEL.md §8's bond coordination of about 8. Every key not
# written here keeps its built-in default; the resolved config written next to each output lists
# them all.
material:                 # primary particles: Stöber silica
  shear_modulus: 3.1e10 Pa  # E = 2 G (1 + nu) = 7.254e10 Pa
  poisson_ratio: 0.17
  density: 2200 kg/m^3
  restitution: 0.85       # particle-particle and particle-wall
  friction: 0.4           # static friction mu_s
  rolling_friction: 0.01  # mu_r, EDEM constant directional torque
particles:
  diameter: 400 nm
bond:                     # solid bonds, MODEL.md §3
  radius: 20 nm
  normal_strength: 0.05e9 Pa    # tensile, x strength_factor
  shear_strength: 1.1e9 Pa      # x strength_factor
  strength_factor: 1            # N, the main calibration parameter
  stiffness_factor: 1           # Nsf
  shear_stiffness_ratio: 0.886  # k_t / k_n, Saint-Venant factor for glass
  youngs_modulus: 0 Pa          # 0: E of the particles, k_n = E_b / L0
  create_gap: 32 nm             # 0.08 x the 400 nm diameter: bond coordination 7.9 (MODEL.md §8)
  damping_ratio: 0              # no bond damping (MODEL.md §6)
vdw:                      # van der Waals, MODEL.md §4
  hamaker: 6.5e-20 J            # silica in air
  min_separation: 0.4 nm
  cutoff: 10 nm
  wall_hamaker: -1 J            # < 0: vdw.hamaker (substrate and punch adhere, MODEL.md §4)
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
  bond_fraction: 0.2      # and at most 0.2 x the bond limit 2/sqrt(k/m*)
damping:
  global: 0 1/s           # no artificial damping (MODEL.md §6)
  local: 0.3              # local (Cundall) damping alpha, MODEL.md §6a (docs/quasi-static.md)
aggregate:                # the paper aggregate, MODEL.md §8 (aggfit generate)
  structure: random       # centripetal aggregation; fcc / hcp balls also available
  particle_count: 3300
  particle_diameter: 400 nm
  diameter_spread: 0      # monodisperse
  seed: 1
  friction: 0             # during aggregation: higher gives a looser aggregate
  hamaker: 6.5e-20 J      # attraction during aggregation
  drift_speed: 5 m/s
  damping: 1e7 1/s        # drag during aggregation only
  cloud_fraction: 0.1
  settle_energy: 1e-4     # stop aggregating at this kinetic / drift energy
  max_steps: 1000000
  vacancy_fraction: 0
  lattice_gap: 0 nm
indentation:              # flat punch, MODEL.md §9
  speed: 0.25 m/s         # docs/quasi-static.md
  max_displacement: 600 nm
  record_interval: 1 nm
  record_force_step: 0.005  # and where F moves 0.5 % of F_max (unloading: of F at the turn)
  start_gap: 12 nm        # beyond the vdW cut-off: the approach starts with nothing acting
  ramp: 20 nm             # speed-up from rest and slow-down at the turn (limits the impact)
  quasi_static:           # equilibrium-controlled loading, MODEL.md §6a (docs/quasi-static.md)
    kinetic_limit: 0.01   # hold while KE > max(0.01 punch work, 0.01 x 1/2 M v^2)
    kinetic_floor: 0.01   # the second 0.01: M the aggregate's mass, v the punch speed
    resume_fraction: 0.1  # move on below 0.1 of that limit
    max_hold: 1 us        # a hold longer than this ends, flagged
    hold_damping: 0.9     # local damping alpha while the punch holds (docs/decisions.md 48)
    hold_drag: 1e8 1/s    # and a viscous drag: the slow modes relax in ~10 ns, not ~1 us
    inertial_limit: 2.5e-4  # the broken aggregate's flow quasi-static, I <= 2.5e-4 (decisions.md 52, 55)
    inertial_min_speed: 0.125  # the governed speed never below 0.125 x speed
    force_balance: 0.01   # the turn and the elastic recovery in force balance within 1 % (decisions.md 53)
    recovery_min_speed: 0.01  # the balanced recovery never below 0.01 x speed
    recovery_response: 10 ns  # its speed changes by at most a factor e over this time
  equilibrate:            # the equilibrated start, MODEL.md §8
    local_damping: 0.7    # during the relaxation only
    kinetic_tolerance: 1e-14  # relaxed below this kinetic / cohesive energy
    min_steps: 2000
    max_steps: 200000     # then stops, reported as not converged
    quench_interval: 2000  # velocities zeroed this often (0: never; docs/quasi-static.md)
  layer_spacing: 0.1      # Fig. 8 slices, in aggregate radii
  layers: 5
breakage:
  drop_fraction: 0.05
similarity:
  scale: 1                # MODEL.md §7; 1e6 reproduces the paper's scaled system
