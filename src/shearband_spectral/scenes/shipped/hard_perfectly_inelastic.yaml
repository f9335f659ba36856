name: hard_perfectly_inelastic
description: >
  Hard case 'perfectly inelastic' of docs/robustness.md: e = 0. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.6, e: 0.0, H: 20}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_perfectly_inelastic
  formats: [json, csv]
