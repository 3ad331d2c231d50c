# Demo: static and dynamic probes (SCIENCE §5, §6) at the four checkpointed states of
# oedometer_small.yaml (300-sphere RV), run by `make demo` after it:
#   granwave probe cases/demo/probes_small.yaml --out out/demo/probes
# Static: Δε_zz and simple shear Δε_xz, ξ 1e-8…1e-6 (2 per decade) → M_z, G_xz, v_p, v_s.
# Dynamic: P and S impulses on the periodic 11 × RV column (3,300 particles) → S(k, ω), ω(k), v⁰.
# Plots: per state spectra, dispersion, static curves; velocities_vs_p.png, dispersion_normalised.png.
name: demo_probes
scene: cases/demo/oedometer_small.yaml    # the case that wrote the checkpoints (contact law, Δt)
checkpoints:
  - out/demo/oedometer/state_b1_e0.0011.h5
  - out/demo/oedometer/state_b2_e0.0168.h5
  - out/demo/oedometer/state_b3_e0.0109.h5
  - out/demo/oedometer/state_b4_e0.0162.h5
threads: 2                                # states probed at once (one core each) [-]
relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 1000000}   # base state [-, -, steps]
static:
  modes: [axial_zz, shear_xz]
  magnitudes: {from: 1.0e-8, to: 1.0e-6, per_decade: 2}   # ξ, both signs [-]
  relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 200000}  # after each increment
  plateau: {tolerance: 0.01, min_points: 3}   # elastic plateau: spread ≤ 1 % over ≥ 3 ξ [-]
dynamic:
  - {name: p_impulse, copies: 11, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
  - {name: s_impulse, copies: 11, signal: {shape: impulse, polarisation: S}, analyses: [dispersion, vdos]}
