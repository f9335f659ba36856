name: hard_high_mode_beta_200
description: >
  Hard case 'high mode β = 200' of docs/robustness.md: mode β = 200 at H = 20, N = 524. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, dedalus), each cross-checked against L1.
parameters: {phi: 0.5, e: 0.6, H: 20}
analyses:
  - dominant: {method: analytic}
  - spectrum: {method: ultraspherical, N: 524, k: 12, target: -2.010509}
  - spectrum: {method: dedalus-sparse, N: 524, k: 12, target: -2.010509}
output:
  dir: out/hard_high_mode_beta_200
  formats: [json, csv]
