# Dynamic probes of lattice_sc_111_hertz.yaml (run it first): P and S impulses on the periodic column of
# 11 cells (33 lattice planes along [111]) → <probe>_dispersion.csv, checked against the
# Bloch branches by `granwave verify` (check lattice_cases). Record length (duration, s): 12 L/c with
# c = r_nn √(k_t/2m), below the slowest transverse speed: the lowest line completes > 12 periods.
name: lattice_sc_111_hertz_probes
scene: cases/verification/lattices/lattice_sc_111_hertz.yaml
checkpoints: [out/lattice_sc_111_hertz/final.h5]      # `granwave run` of the scene, no stages
threads: 1                              # [-]
relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 10000}   # the crystal is balanced [-, -, steps]
dynamic:
  - {name: p_impulse, copies: 11, signal: {shape: impulse, polarisation: P}, duration: 4.346e-04, analyses: [dispersion]}
  - {name: s_impulse, copies: 11, signal: {shape: impulse, polarisation: S}, duration: 4.346e-04, analyses: [dispersion]}
