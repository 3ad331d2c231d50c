# Calibration of E_c, μ, k_m, η_m against the measured oedometric record (SCIENCE §4, §8):
#   granwave calibrate cases/glass_beads/calibration.yaml [--resume]         # → out/glass_beads
#   mpirun -np K granwave-mpi calibrate cases/glass_beads/calibration.yaml   # across processes
# One forward run = servo + 101 relaxed strain points on the RV of calibration_oedometer.yaml.
name: glass_beads
seed: 1
threads: 1                                # samples in parallel (OpenMP threads)

data:
  file: ../shared/data/glass_beads_oedometer/obsdata.dat   # relative to the repo root
  optional: true                 # the record lives outside the repo: skip (exit 0) when absent
  control: e_a
  observables: [p, q, n]
  units: {p: MPa, q: MPa, n: "1"}
  covariance_factors: {p: 1, q: 1, n: 0.01}   # as published

parameters:
  - {name: young_modulus, lower: 0.7e11, upper: 2.1e11, unit: Pa}          # E_c
  - {name: friction_angle, lower: 0.2, upper: 0.6, unit: rad}              # μ
  - {name: rolling_stiffness, lower: 1.0e-6, upper: 5.0e-6, unit: N·m/rad}  # k_m (k_tw = k_m)
  - {name: rolling_friction, lower: 0.2, upper: 0.8, unit: "1"}            # η_m

filter: {samples: 40, target_ess: 0.25, max_iterations: 5, max_runs: 200}
model: {type: dem_oedometer, scene: cases/glass_beads/calibration_oedometer.yaml}
