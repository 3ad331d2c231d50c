# Glass beads: the signal study of the paper at ε_a = 0.11 % (first loading): P waves on a
# 22 × RV column driven by an impulse and by cosine A(1 − cos ωt) and sine A sin ωt single
# periods at 0.75, 0.38, 0.25 and 0.19 MHz (A = 1e-2 × mean overlap); time domain (held
# column) and frequency domain (periodic column) from each. Run oedometer.yaml first, then
#   granwave probe cases/glass_beads/signals.yaml         # out/glass_beads_signals/
name: glass_beads_signals
scene: cases/glass_beads/oedometer.yaml
checkpoints:
  - out/glass_beads_oedometer/state_b1_e0.0011.h5
# Base state relaxed to 1e-9, not SCIENCE §6's 1e-7: at 1e-7 the 1,000-sphere state at
# ε_a = 0.11 % holds a particle that reaches 4.8e-4 m/s without signal after ~4,000 steps
# (0.17 × a 0.38 MHz cosine's peak source speed: the no-signal control stops the case) and
# opens or closes one contact per RV copy; at 1e-9 (16,000 relaxation steps instead of 4,200)
# the control stays at 6.7e-8 m/s with no contact changed.
relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 1000000}

dynamic:
  - {name: impulse, copies: 22, signal: {shape: impulse, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: cosine_750kHz, copies: 22, signal: {shape: cosine, frequency: 7.5e5, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: cosine_380kHz, copies: 22, signal: {shape: cosine, frequency: 3.8e5, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: cosine_250kHz, copies: 22, signal: {shape: cosine, frequency: 2.5e5, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: cosine_190kHz, copies: 22, signal: {shape: cosine, frequency: 1.9e5, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: sine_750kHz, copies: 22, signal: {shape: sine, frequency: 7.5e5, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: sine_380kHz, copies: 22, signal: {shape: sine, frequency: 3.8e5, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: sine_250kHz, copies: 22, signal: {shape: sine, frequency: 2.5e5, polarisation: P}, analyses: [time_domain, dispersion]}
  - {name: sine_190kHz, copies: 22, signal: {shape: sine, frequency: 1.9e5, polarisation: P}, analyses: [time_domain, dispersion]}
