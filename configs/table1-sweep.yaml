# One-at-a-time over the paper's Table 1 ranges (MODEL.md §1, §13) on the paper aggregate,
# the others at the defaults: bond radius, Hamaker constant (the Table 1 values 0.01 ... 10,000
# of the paper's scaled system in physical units, A_H scaling with s^4: MODEL.md §7), the
# eleven Table 2 strengths and the bond stiffness proportionality. 33 indentations of the
# 3300-particle aggregate: about 8 hours on 2 cores with the quasi-static test at its shipped
# defaults (docs/sweeps.md; it took 20 minutes before step 10).
#   aggfit sweep configs/table1-sweep.yaml -o out/table1
bond:
  create_gap: 32 nm   # as configs/paper.yaml (MODEL.md §8: coordination about 8); a sweep
                      # config does not inherit paper.yaml (before session 22 this sweep bonded
                      # at the built-in 4 nm: tests/calibrate/schema_test.cpp)
sweep:
  design: one-at-a-time
  parameters:
    - path: bond.radius
      values: "5e-11, 1e-10, 5e-10, 1e-9, 5e-9, 1e-8, 1.5e-8, 2e-8, 2.5e-8"
    - path: vdw.hamaker
      values: "1e-26, 1e-25, 1e-24, 1e-23, 1e-22, 1e-21, 1e-20"
    - path: bond.strength_factor
      values: "1, 0.5, 0.1, 0.05, 0.01, 0.005, 0.003, 0.002, 0.001, 0.0005, 0.0001"
      reference: 1
    - path: bond.stiffness_factor
      values: "0.001, 0.01, 0.05, 0.1, 0.5, 1"
      reference: 1
