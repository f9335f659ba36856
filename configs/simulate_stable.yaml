name: simulate_stable
description: >
  Nonlinear simulation of a linearly stable USF: phi = 0.3, e = 0.6, H = 20 (below
  the onset density at e = 0.6, H_c = infinity).  The USF plus 1e-4 times the least stable
  beta = 1 eigenfunction (omega = -4.63e-3) decays back to the USF at that rate (checked to 1 %),
  by six decades by t = 3000.  A few seconds at N = 64.
model: {variant: full}
parameters: {phi: 0.3, e: 0.6, H: 20}
analyses:
  - simulate: {t_end: 3000, dt: 10, N: 64, init: {mode: 1, amplitude: 1.0e-4}}
output: {dir: out/simulate_stable, formats: [json, csv, png]}
