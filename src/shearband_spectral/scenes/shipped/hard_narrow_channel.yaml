name: hard_narrow_channel
description: >
  Hard case 'narrow channel' of docs/robustness.md: H = 0.5: strongly damped, β = 1. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.5, e: 0.6, H: 0.5}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_narrow_channel
  formats: [json, csv]
