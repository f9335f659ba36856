name: hard_just_above_phi_f
description: >
  Hard case 'just above φ_f' of docs/robustness.md: dense branch of χ. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.6901, e: 0.6, H: 40}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_just_above_phi_f
  formats: [json, csv]
