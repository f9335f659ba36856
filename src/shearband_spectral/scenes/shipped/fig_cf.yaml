name: fig_cf
description: >
  dynamic friction coefficient C_f and dC_f/dphi against phi for e = 0.5, 0.7, 0.9, 0.95 (paper label fig:cf); PNG plus the CSV it is drawn from, with a wall-bounded re-check of a subset of points.
parameters: {phi: 0.5, e: 0.6, H: 20}
analyses:
  - figure: {name: "fig:cf"}
output:
  dir: out/fig_cf
  formats: [json, csv, png]
