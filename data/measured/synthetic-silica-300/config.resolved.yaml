# aggfit resolved config: every key, SI values with their unit
material:
  shear_modulus: 3.1e+10 Pa
  poisson_ratio: 0.17
  density: 2200 kg/m^3
  restitution: 0.85
  friction: 0.4
  rolling_friction: 0.01
particles:
  diameter: 4e-07 m
bond:
  radius: 2e-08 m
  normal_strength: 5e+07 Pa
  shear_strength: 1.1e+09 Pa
  strength_factor: 25
  stiffness_factor: 1
  shear_stiffness_ratio: 0.886
  youngs_modulus: 0 Pa
  create_gap: 4e-09 m
  damping_ratio: 0
vdw:
  hamaker: 6.5e-20 J
  min_separation: 4e-10 m
  cutoff: 1e-08 m
  wall_hamaker: -1 J
substrate:
  youngs_modulus: 6.3e+10 Pa
  poisson_ratio: 0.22
punch:
  youngs_modulus: 2.1e+11 Pa
  poisson_ratio: 0.3
  diameter: 5e-05 m
time:
  step: 0 s
  rayleigh_fraction: 0.2
  bond_fraction: 0.2
gravity: [0 m/s^2, 0 m/s^2, 0 m/s^2]
damping:
  global: 0 1/s
  local: 0.3
neighbor:
  skin: 4e-08 m
parallel:
  threads: 2
simulate:
  source: "packing"
  table: ""
  packing:
    count: 500
    diameter_min: 0 m
    diameter_max: 0 m
    box_min: [0 m, 0 m, 0 m]
    box_max: [8e-06 m, 8e-06 m, 8e-06 m]
    speed: 0 m/s
    seed: 1
  lattice:
    structure: "fcc"
    gap: 1e-09 m
    ball_radius: 1e-06 m
    centre: [0 m, 0 m, 0 m]
  walls:
    []
  create_bonds: false
  duration: 1e-08 s
  records: 200
aggregate:
  structure: "random"
  particle_count: 300
  particle_diameter: 4e-07 m
  diameter_spread: 0
  seed: 1
  friction: 0
  hamaker: 6.5e-20 J
  drift_speed: 5 m/s
  damping: 1e+07 1/s
  cloud_fraction: 0.1
  settle_energy: 1e-04
  max_steps: 1000000
  vacancy_fraction: 0
  lattice_gap: 0 m
indentation:
  speed: 0.25 m/s
  max_displacement: 1.5e-07 m
  record_interval: 1e-09 m
  record_force_step: 0.005
  start_gap: 1.2e-08 m
  ramp: 2e-08 m
  quasi_static:
    kinetic_limit: 0.01
    kinetic_floor: 0.01
    resume_fraction: 0.1
    max_hold: 1e-06 s
    hold_damping: 0.9
    hold_drag: 1e+08 1/s
    inertial_limit: 0.00025
    inertial_min_speed: 0.125
    force_balance: 0.01
    recovery_min_speed: 0.01
    recovery_response: 1e-08 s
  equilibrate:
    local_damping: 0.7
    kinetic_tolerance: 1e-14
    min_steps: 2000
    max_steps: 200000
  snapshots:
    []
  layer_spacing: 0.1
  layers: 5
breakage:
  drop_fraction: 0.05
similarity:
  scale: 1
import:
  format: "auto"
  columns:
    depth: ""
    force: ""
    time: ""
    depth_unit: ""
    force_unit: ""
    time_unit: ""
    decimal: "auto"
  contact:
    method: "auto"
    baseline_points: 20
    sigma_factor: 5
    persist_points: 3
    fit_fraction: 0.05
    depth: 0 m
  contact_overrides:
    []
  drift:
    correct: false
    source: "auto"
    discard_fraction: 0.2
  hold_tolerance: 0.1
  normalization: "per-curve"
  reference_depth: 0 m
  reference_force: 0 N
  grid_intervals: 100
  outlier_limit: 3.5
synthetic:
  curves: 5
  first_seed: 101
  noise_seed: 7
  name: "silica300"
  approach: 3e-08 m
  rate: 1e-08 m/s
  sample_interval: 0.02 s
  hold: 2 s
  depth_noise: 2e-10 m
  force_noise: 1.0000000000000001e-07 N
  force_offset: 5e-07 N
  contact_scatter: 3e-09 m
  drift_rate: 5e-11 m/s
calibration:
  data: ""
  parameters:
    []
  driver: "global+local"
  aggregate_seeds: 1
  first_seed: 1
  fresh_seeds: 3
  max_evaluations: 200
  threads: 0
  profile_points: 7
  objective:
    loading_weight: 1
    unloading_weight: 1
    use_sd: true
    sd_floor: 0.01
    ep_over_eel_weight: 0
    breakage_weight: 0
    fmax_weight: 0
  nlopt:
    starts: 2
    xtol_rel: 0.001
    ftol_rel: 1e-04
    initial_step: 0.1
  ceres:
    step: 0.02
    central: false
    max_iterations: 30
    starts: 1
  global:
    design: "sobol"
    points: 12
    refine: 1
    local: "ceres"
    seed: 1
sweep:
  design: "one-at-a-time"
  parameters:
    []
  outputs: "F_max, E_el, E_pl, Ep_over_Eel, breakage_force, intact_bond_fraction"
  samples: 16
  levels: 4
  seed: 1
  bootstrap: 200
  aggregate_seeds: 1
  first_seed: 1
  threads: 0
