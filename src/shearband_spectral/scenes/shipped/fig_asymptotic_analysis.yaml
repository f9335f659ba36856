name: fig_asymptotic_analysis
description: >
  the four L1 eigenvalues against H (phi = 0.6, e = 0.5, beta = 1): numerical vs the large-H asymptotic roots (paper label fig:asymptotic_analysis); PNG plus the CSV it is drawn from, with a wall-bounded re-check of a subset of points.
parameters: {phi: 0.5, e: 0.6, H: 20}
analyses:
  - figure: {name: "fig:asymptotic_analysis"}
output:
  dir: out/fig_asymptotic_analysis
  formats: [json, csv, png]
