# Is A_H identifiable at the demo's size? (issue 18, docs/calibration.md): random 300-particle
# aggregates, the demo's 150 nm, the synthetic set's truth N = 25, Nsf = 1 and its aggregate
# seeds 101-105; A_H over a factor 26, five aggregates a value. 127 s on 2 threads:
#   aggfit sweep configs/hamaker-sweep.yaml -o out/hamaker
aggregate: {structure: random, particle_count: 300}
indentation: {max_displacement: 150 nm}
bond: {strength_factor: 25, stiffness_factor: 1}
sweep:
  design: one-at-a-time
  aggregate_seeds: 5
  first_seed: 101
  parameters:
    - {path: vdw.hamaker, values: "1e-20, 6.5e-20, 2.6e-19", reference: 6.5e-20}
  outputs: "F_max, E_el, E_pl, Ep_over_Eel, breakage_force, intact_bond_fraction"
