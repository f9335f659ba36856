name: hard_near_elastic_0_99999
description: >
  Hard case 'near elastic 0.99999' of docs/robustness.md: T0 ≈ 1e5 × its e = 0.6 value. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.6, e: 0.99999, H: 200}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_near_elastic_0_99999
  formats: [json, csv]
