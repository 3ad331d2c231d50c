# Glass beads: the column-length study of the paper at ε_a = 0.11 % (first loading): P waves in
# columns of 11, 22, 33 and 44 × RV, frequency domain (impulse, periodic column) and time domain
# (0.38 MHz cosine, held column). Run oedometer.yaml first, then
#   granwave probe cases/glass_beads/column_length.yaml   # out/glass_beads_column_length/
name: glass_beads_column_length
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
  - {name: p_impulse_11, copies: 11, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
  - {name: p_impulse_22, copies: 22, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
  - {name: p_impulse_33, copies: 33, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
  - {name: p_impulse_44, copies: 44, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
  - {name: p_cosine_11, copies: 11, signal: {shape: cosine, frequency: 3.8e5, polarisation: P}, analyses: [time_domain]}
  - {name: p_cosine_22, copies: 22, signal: {shape: cosine, frequency: 3.8e5, polarisation: P}, analyses: [time_domain]}
  - {name: p_cosine_33, copies: 33, signal: {shape: cosine, frequency: 3.8e5, polarisation: P}, analyses: [time_domain]}
  - {name: p_cosine_44, copies: 44, signal: {shape: cosine, frequency: 3.8e5, polarisation: P}, analyses: [time_domain]}
