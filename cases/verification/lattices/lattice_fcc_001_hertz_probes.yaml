# Dynamic probes of lattice_fcc_001_hertz.yaml (run it first): P and S impulses on the periodic column of
# 16 cells (32 lattice planes along [001]) → <probe>_dispersion.csv, checked against the
# Bloch branches by `granwave verify` (check lattice_cases). Record length (duration, s): 12 L/c with
# c = r_nn √(k_t/2m), below the slowest transverse speed: the lowest line completes > 12 periods.
name: lattice_fcc_001_hertz_probes
scene: cases/verification/lattices/lattice_fcc_001_hertz.yaml
checkpoints: [out/lattice_fcc_001_hertz/final.h5]      # `granwave run` of the scene, no stages
threads: 1                              # [-]
relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 10000}   # the crystal is balanced [-, -, steps]
dynamic:
  - {name: p_impulse, copies: 16, signal: {shape: impulse, polarisation: P}, duration: 5.161e-04, analyses: [dispersion]}
  - {name: s_impulse, copies: 16, signal: {shape: impulse, polarisation: S}, duration: 5.161e-04, analyses: [dispersion]}
