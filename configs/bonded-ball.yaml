# A bonded FCC ball of 400 nm silica spheres (1 nm gaps, all nearest neighbors bonded) pressed
# by a flat punch onto the substrate: bonds break under the punch; van der Waals acts between
# the unbonded pairs. Run: aggfit simulate configs/bonded-ball.yaml -o out/bonded-ball
simulate:
  source: lattice
  lattice: {structure: fcc, gap: 1 nm, ball_radius: 1.2 um}
  create_bonds: true
  walls:
    - {name: substrate, point: [0, 0, -1.401 um], normal: [0, 0, 1], material: substrate}
    - {name: punch, point: [0, 0, 1.401 um], normal: [0, 0, -1], material: punch,
       velocity: [0, 0, -0.2 m/s], travel: 150 nm, reverse: true}
  duration: 1.6 us        # 0.75 us in, 0.75 us out, 0.1 us at rest
  records: 120
damping:
  local: 0                # dynamics is the point here: no local damping (the default 0.3 is the
                          # quasi-static indentation's, docs/quasi-static.md)
