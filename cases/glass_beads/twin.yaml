# Twin experiment (issue: calibration): a synthetic record made by our own DEM at known
# parameters, then the calibration of E_c, μ, k_m, η_m against it. The truth is what
# twin_oedometer.yaml says: E_c = 1.37e11 Pa, μ = 0.36 rad, k_m = 2.46e-6 N·m/rad, η_m = 0.4.
#   granwave run cases/glass_beads/twin_rv.yaml                    # the 500-sphere RV
#   granwave run cases/glass_beads/twin_oedometer.yaml --out out/glass_beads_twin_truth
#   awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { split($i, h, " \\["); c[h[1]] = i }
#            print "e_a p q n"; next }
#            { print $c["axial_strain"], $c["p"], $c["q_signed"], $c["porosity"] }' \
#     out/glass_beads_twin_truth/timeseries.csv > out/glass_beads_twin_truth/data.txt
#   granwave calibrate cases/glass_beads/twin.yaml                  # → out/glass_beads_twin
# (resumable: add --resume after an interruption; across processes: mpirun -np K granwave-mpi).
name: glass_beads_twin
seed: 1
threads: 1

data:
  file: out/glass_beads_twin_truth/data.txt    # 13 points: e_a [-], p [Pa], q [Pa], n [-]
  control: e_a
  observables: [p, q, n]
  units: {p: Pa, q: Pa, n: "1"}
  covariance_factors: {p: 1, q: 1, n: 0.01}    # as for the measured record (SCIENCE §8)

# Boxes around the published values, the truth off their centres.
parameters:
  - {name: young_modulus, lower: 0.7e11, upper: 2.1e11, unit: Pa}        # E_c
  - {name: friction_angle, lower: 0.2, upper: 0.6, unit: rad}            # μ
  - {name: rolling_stiffness, lower: 1.0e-6, upper: 5.0e-6, unit: N·m/rad}  # k_m (k_tw = k_m)
  - {name: rolling_friction, lower: 0.2, upper: 0.8, unit: "1"}          # η_m

filter: {samples: 40, target_ess: 0.25, max_iterations: 5, max_runs: 200}
model: {type: dem_oedometer, scene: cases/glass_beads/twin_oedometer.yaml}
