# Particles from a table: a staggered column of five spheres pressed onto the substrate by a
# strong body force (scaled gravity) and a descending punch; it topples and settles.
# Run: aggfit simulate configs/table-drop.yaml -o out/table-drop
gravity: [0, 0, -1e9 m/s^2]
simulate:
  source: table
  table: ../data/particles/column.txt   # relative to this file
  walls:
    - {name: substrate, normal: [0, 0, 1], material: substrate}
    - {name: punch, point: [0, 0, 2.4 um], normal: [0, 0, -1], material: punch,
       velocity: [0, 0, -2 m/s], travel: 1 um, reverse: true}
  duration: 2 us
  records: 100
damping:
  local: 0                # dynamics is the point here: no local damping (the default 0.3 is the
                          # quasi-static indentation's, docs/quasi-static.md)
