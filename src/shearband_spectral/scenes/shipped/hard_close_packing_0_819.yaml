name: hard_close_packing_0_819
description: >
  Hard case 'close packing 0.819' of docs/robustness.md: χ ≈ 100: stiff coefficients. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.819, e: 0.6, H: 50}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_close_packing_0_819
  formats: [json, csv]
