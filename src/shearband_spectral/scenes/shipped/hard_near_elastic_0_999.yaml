name: hard_near_elastic_0_999
description: >
  Hard case 'near elastic 0.999' of docs/robustness.md: T0 large, weak dissipation. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.6, e: 0.999, H: 200}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_near_elastic_0_999
  formats: [json, csv]
