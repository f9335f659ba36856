name: hard_huge_channel_e_0_9
description: >
  Hard case 'huge channel, e = 0.9' of docs/robustness.md: dominant β = 225, N = 587. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical, collocation, dedalus), each cross-checked against L1.
parameters: {phi: 0.6, e: 0.9, H: 10000.0}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
  - dominant: {method: collocation}
  - dominant: {method: dedalus}
output:
  dir: out/hard_huge_channel_e_0_9
  formats: [json, csv]
