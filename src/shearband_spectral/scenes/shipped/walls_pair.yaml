name: walls_pair
description: >
  An asymmetric shear cell: the idealized wall (no slip, zero heat flux) at y = -1/2 and a sink
  wall, Johnson-Jackson with specularity 0.5 and wall restitution e_w = 0.7, at y = +1/2
  (docs/walls.md, "A different wall at each side"). The steady Couette state at (phi, e, H) =
  (0.42, 0.6, 12), dense at the sink wall; its least stable mode and eigenfunctions; and the
  leading growth rate over (H, k_x) about the Couette state of each width (a long travelling
  wave at k_x ~ 0.01 turns unstable between H = 14 and 18, while the k_x = 0 mode still decays).
model:
  closure: gdl-disks
  walls:
    bottom: {kind: idealized}
    top: {specularity: 0.5, e_w: 0.7}
parameters:
  phi: 0.42
  e: 0.6
  H: 12
analyses:
  - couette
  - dominant
  - eigenfunctions: {N: 50, modes: 2}
  - streamwise_map:
      parameters:
        phi: 0.42
        e: 0.6
        H: [8, 10, 12, 14, 18]
        kx: [0, 0.01, 0.03, 0.1, 0.3, 1]
output:
  dir: out/walls_pair
  formats: [json, csv, png]
