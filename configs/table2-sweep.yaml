# The paper's Table 2 on the paper aggregate (3300 silica spheres, configs/paper.yaml, seed 1:
# the same aggregate as data/aggregates/paper-random-3300.h5, bonded at paper.yaml's 32 nm
# creation gap): the bond strength proportionality N at the paper's eleven values times 1e4.
# aggfit's N is not the paper's (MODEL.md decision 11): with MODEL.md's bond strengths the
# aggregate stops breaking between N = 50 and 100 where the paper's stops between 0.005 and
# 0.01, so the paper's rows map onto aggfit's at N_aggfit = 1e4 N_paper (docs/table2.md,
# docs/decisions.md 54). Reference row 1e4, the paper's N = 1. 11 indentations, about 6 hours
# of one core (3 on 2 cores).
#   aggfit sweep configs/table2-sweep.yaml -o out/table2
#   python3 scripts/table2_shape.py out/table2 --reference 10000 --paper-scale 1e4
bond:
  create_gap: 32 nm   # as configs/paper.yaml (MODEL.md §8: coordination about 8)
sweep:
  design: one-at-a-time
  parameters:
    - path: bond.strength_factor
      values: "10000, 5000, 1000, 500, 100, 50, 30, 20, 10, 5, 1"
      reference: 10000
  outputs: "F_max, E_el, E_pl, Ep_over_Eel, breakage_force, intact_bond_fraction, kinetic_to_work_max, unrelaxed_holds, drift_over_diameter_max"
