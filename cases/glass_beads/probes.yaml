# Glass beads: static and dynamic probes (SCIENCE §5, §6) at the four probe states of
# oedometer.yaml — (branch, e_a) = (1, 0.11 %), (2, 1.68 %), (3, 1.09 %), (4, 1.62 %).
# Run oedometer.yaml first, then
#   granwave probe cases/glass_beads/probes.yaml          # out/glass_beads_probes/
# Each state is relaxed to an unbalanced-force ratio of 1e-9 first; states run in parallel.
name: glass_beads_probes
scene: cases/glass_beads/oedometer.yaml   # the case that wrote the checkpoints (contact law, Δt)
checkpoints:                              # HDF5 states of `granwave run` (paths from the repo root)
  - out/glass_beads_oedometer/state_b1_e0.0011.h5
  - out/glass_beads_oedometer/state_b2_e0.0168.h5
  - out/glass_beads_oedometer/state_b3_e0.0109.h5
  - out/glass_beads_oedometer/state_b4_e0.0162.h5
threads: 2                                # states probed at once (one core each) [-]
# Base state relaxed to 1e-9, not SCIENCE §6's 1e-7: at 1e-7 the 1,000-sphere state at
# ε_a = 0.11 % holds a particle that reaches 4.8e-4 m/s without signal after ~4,000 steps
# (0.17 × a 0.38 MHz cosine's peak source speed: the no-signal control stops the case) and
# opens or closes one contact per RV copy; at 1e-9 (16,000 relaxation steps instead of 4,200)
# the control stays at 6.7e-8 m/s with no contact changed.
relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 1000000}   # base state [-, -, steps]

static:
  modes: [axial_zz, shear_xz, shear_yz]   # Δε_zz → M_z; simple shear Δε_xz, Δε_yz → G_xz, G_yz
  magnitudes: {from: 1.0e-8, to: 1.0e-4, per_decade: 4}   # ξ, both signs [-]
  relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 200000}  # after each increment
  plateau: {tolerance: 0.01, min_points: 3}   # elastic plateau: spread ≤ 1 % over ≥ 3 ξ [-]

dynamic:
  # Frequency domain: broadband impulses on the periodic column → S(k, ω), ω(k), v⁰, vDOS.
  - name: p_impulse
    copies: 11                            # N_RV [-]
    signal: {shape: impulse, polarisation: P, amplitude: 1.0e-2}   # A / mean overlap [-]
    analyses: [dispersion, vdos]
  - name: s_impulse
    copies: 11
    signal: {shape: impulse, polarisation: S, amplitude: 1.0e-2}
    analyses: [dispersion, vdos]
  # Time domain: the 0.38 MHz cosine (the flattest v(L) in the paper) on the held column.
  - name: p_cosine_380kHz
    copies: 11
    signal: {shape: cosine, frequency: 3.8e5, polarisation: P}    # f [Hz]
    analyses: [time_domain]
  - name: s_cosine_380kHz
    copies: 11
    signal: {shape: cosine, frequency: 3.8e5, polarisation: S}
    analyses: [time_domain]
