name: hard_huge_channel_e_0_5
description: >
  Hard case 'huge channel, e = 0.5' of docs/robustness.md: dominant β = 868, N = 2194. Dominant mode on the analytic path and on
  every wall-bounded path that runs it (ultraspherical), each cross-checked against L1.
parameters: {phi: 0.6, e: 0.5, H: 10000.0}
analyses:
  - dominant: {method: analytic}
  - dominant: {method: ultraspherical}
output:
  dir: out/hard_huge_channel_e_0_5
  formats: [json, csv]
