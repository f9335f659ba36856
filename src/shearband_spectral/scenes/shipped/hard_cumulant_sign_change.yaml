name: hard_cumulant_sign_change
description: >
  Hard case 'cumulant sign change' of docs/robustness.md: c(e) = 0 at e = 1/√2. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.6, e: 0.7071067811865475, H: 30}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_cumulant_sign_change
  formats: [json, csv]
