# A small random packing of 400 nm silica spheres compressed between two plane walls and
# released: the `aggfit simulate` demo. Material defaults as in paper.yaml.
# Run: aggfit simulate configs/compress-small.yaml -o out/compress-small
particles:
  diameter: 400 nm
simulate:
  source: packing
  packing:
    count: 1000
    box_min: [0, 0, 0]
    box_max: [5 um, 5 um, 5 um]
    seed: 7
  walls:
    - {name: substrate, point: [0, 0, 0], normal: [0, 0, 1], material: substrate}
    - {name: punch, point: [0, 0, 5 um], normal: [0, 0, -1], material: punch,
       velocity: [0, 0, -2 m/s], travel: 2.5 um, reverse: true}
    - {name: x-, point: [0, 0, 0], normal: [1, 0, 0], material: substrate}
    - {name: x+, point: [5 um, 0, 0], normal: [-1, 0, 0], material: substrate}
    - {name: y-, point: [0, 0, 0], normal: [0, 1, 0], material: substrate}
    - {name: y+, point: [0, 5 um, 0], normal: [0, -1, 0], material: substrate}
  duration: 2.6 us        # 1.25 us down, 1.25 us back, then 0.1 us at rest
  records: 260
damping:
  local: 0                # dynamics is the point here: no local damping (the default 0.3 is the
                          # quasi-static indentation's, docs/quasi-static.md)
