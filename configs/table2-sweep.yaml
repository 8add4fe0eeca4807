# The paper's Table 2: the bond strength proportionality N over the eleven Table 2 values on
# the paper aggregate (3300 silica spheres, configs/paper.yaml, seed 1: the same aggregate as
# data/aggregates/paper-random-3300.h5, bonded at paper.yaml's 32 nm creation gap), normalized
# to N = 1, and six stronger values (1000 ... 3) that reach aggfit's no-breakage regime: with
# MODEL.md's default bond strength even N = 1 breaks bonds (docs/decisions.md 18).
# docs/table2.md. 17 indentations, about 75 minutes on 2 cores.
#   aggfit sweep configs/table2-sweep.yaml -o out/table2
bond:
  create_gap: 32 nm   # as configs/paper.yaml (MODEL.md §8: coordination about 8)
sweep:
  design: one-at-a-time
  parameters:
    - path: bond.strength_factor
      values: "1000, 300, 100, 30, 10, 3, 1, 0.5, 0.1, 0.05, 0.01, 0.005, 0.003, 0.002, 0.001, 0.0005, 0.0001"
      reference: 1
  outputs: "F_max, E_el, E_pl, Ep_over_Eel, breakage_force, intact_bond_fraction, kinetic_to_work_max, unrelaxed_holds, drift_over_diameter_max"
