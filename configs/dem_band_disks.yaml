name: dem_band_disks
description: >
  The bands themselves with particles: periodic Lees-Edwards boxes of disks at (phi, e) = (0.5, 0.6) of height
  1.28 and 1.75 times 2 H_c, started in the theory's steady band of the same (phi, e, L) (the channel band and
  its mirror image, one period); the n = 1 density amplitude in time and the late profiles of phi, u and T
  against the band's, with the verdict held / weakened / decaying / dissolved / undetermined (docs/dem.md).
  Needs LAMMPS (scripts/setup.sh installs it); about 15 minutes of one core.
model:
  closure: gdl-disks
parameters:
  phi: 0.5
  e: 0.6
analyses:
  - dem_band:
      L: [32.0, 44.0]
      strain: 1000
output:
  dir: out/dem_band_disks
  formats: [json, csv, png]
