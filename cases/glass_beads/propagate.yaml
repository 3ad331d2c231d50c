# Posterior propagation of the real-record calibration (calibration.yaml) through the static
# probes and broadband P and S impulses on the periodic 11 × RV column (dispersion: ω(k), v(k),
# v⁰) at the four probe states of probes.yaml, (branch, e_a) = (1, 0.11 %), (2, 1.68 %),
# (3, 1.09 %), (4, 1.62 %), inserted as exact points into the record's strain path:
#   granwave calibrate cases/glass_beads/calibration.yaml --out out/calib/real
#   granwave propagate out/calib/real cases/glass_beads/propagate.yaml --samples 10
# For propagate only the stems of `checkpoints` matter (they name the probe states); `scene` and
# the checkpoint files are each sample's own (written under the output folder). A changed probe
# case resumed (--resume) on an earlier output reruns only the probes.
name: glass_beads_propagate
scene: cases/glass_beads/calibration_oedometer.yaml   # replaced per sample
checkpoints:
  - state_b1_e0.0011.h5
  - state_b2_e0.0168.h5
  - state_b3_e0.0109.h5
  - state_b4_e0.0162.h5
threads: 2                                # states probed at once (one core each) [-]
relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 1000000}   # base state [-, -, steps]

static:
  modes: [axial_zz, shear_xz]             # Δε_zz → M_z, v_p; simple shear Δε_xz → G_xz, v_s
  # Two points per decade up to 1e-6: the elastic plateau of these packings (probes.yaml, which
  # samples 4 per decade up to 1e-4 for the whole degradation curve, at 2.5× the cost).
  magnitudes: {from: 1.0e-8, to: 1.0e-6, per_decade: 2}   # ξ, both signs [-]
  relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 200000}  # after each increment
  plateau: {tolerance: 0.01, min_points: 3}   # elastic plateau: spread ≤ 1 % over ≥ 3 ξ [-]

dynamic:
  # Broadband impulses on the periodic column (N_RV = 11): ω(k), v(k) and v⁰ per state, to set
  # beside the static v_p, v_s.
  - {name: p_impulse_11, copies: 11, signal: {shape: impulse, polarisation: P}, analyses: [dispersion]}
  - {name: s_impulse_11, copies: 11, signal: {shape: impulse, polarisation: S}, analyses: [dispersion]}
