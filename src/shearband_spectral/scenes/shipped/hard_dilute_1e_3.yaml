name: hard_dilute_1e_3
description: >
  Hard case 'dilute 1e-3' of docs/robustness.md: T'/φ' ~ 1e8: needs the equilibrated pencil. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.001, e: 0.6, H: 20}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_dilute_1e_3
  formats: [json, csv]
