name: simulate_past_onset
description: >
  Nonlinear simulation of eq. 2deqs past onset: phi = 0.5, e = 0.6, H = 40, about
  3.2 H_c (H_c = 12.54).  Modes beta = 1, 2, 3 are unstable (omega = 3.44e-4, 8.87e-4, 3.55e-4).
  The start is the USF plus 1e-4 times the beta = 1 eigenfunction; the linear phase grows at
  omega(beta = 1) (checked to 1 %), the faster beta = 2 takes over at t ~ 1e4 and the flow
  saturates at t ~ 1.7e4 into two dense, cold, slowly sheared bands at the walls around a
  dilute, hot, fast-sheared core (phi from 0.31 to 0.81, shear rate 0.17 in the bands and 1.31
  in the core).  Mass is conserved to round-off.  About 30 s at N = 64 (BDF, steps capped at dt).
model: {variant: full}
parameters: {phi: 0.5, e: 0.6, H: 40}
analyses:
  - simulate: {t_end: 40000, dt: 10, N: 64, init: {mode: 1, amplitude: 1.0e-4}}
output: {dir: out/simulate_past_onset, formats: [json, csv, png]}
