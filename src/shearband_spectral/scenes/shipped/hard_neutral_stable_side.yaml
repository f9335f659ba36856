name: hard_neutral_stable_side
description: >
  Hard case 'neutral, stable side' of docs/robustness.md: H = H_c (1 − 1e-9): ω^d ≈ −7e-12. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.5, e: 0.6, H: 12.541489880757792}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_neutral_stable_side
  formats: [json, csv]
