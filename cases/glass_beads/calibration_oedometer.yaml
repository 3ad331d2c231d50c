# Calibration forward scene (calibration.yaml): per sample, the prepared RV is servoed back to the
# record's first stress state with the sample's E_c, μ, k_m, η_m (the RV was prepared at one set
# of them, so its state is not in equilibrium at another), then follows the record's own 101
# strain points (strain_file: e_a counted from the first row), one relaxed row per point.
# The RV: the 300-sphere one of cases/demo/rv_small.yaml,
#   granwave run cases/demo/rv_small.yaml --out out/glass_beads_rv300
# (for the 1,000-sphere RV of rv.yaml: checkpoint file out/glass_beads_rv/rv.h5, about 3× the cost).
name: glass_beads_calibration_oedometer

packing:
  checkpoint: {file: out/glass_beads_rv300/rv.h5}

# Published values; the calibration overrides E_c, μ, k_m (and k_tw = k_m), η_m per sample.
material: {density: 2465.9, young_modulus: 1.37e11, poisson_ratio: 0.2}   # ρ [kg/m³], E_c [Pa], ν [-]
contact:
  normal: hertz
  tangential: {model: mindlin, friction_angle: 0.36}                      # μ [rad]
  rolling: {model: elastic_plastic, rolling_stiffness: 2.46e-6, rolling_friction: 0.4}  # k_m [N·m/rad], η_m [-]
  twisting: {model: elastic, twisting_stiffness: 2.46e-6}                 # k_tw [N·m/rad]
damping: {model: cundall, coefficient: 0.2}
timestep: {estimate: p_wave, fraction: 0.3}
neighbors: {skin: 4.0e-6}                                                 # [m]

stages:
  - stage: compress                     # back onto the record's first state, quasi-static
    target_stress: [4.99e6, 4.99e6, 6.78e6]   # σ_xx, σ_yy, σ_zz [Pa]
    tolerance: 0.003                    # relative stress error per component [-]
    unbalanced_force: 1.0e-4            # servo stop ratio [-]
    strain_rate: 2.0e3                  # max |ε̇| of the servo [1/s]
    damping: 0.2
    max_steps: 200000
  - stage: strain_path
    strain_file: ../shared/data/glass_beads_oedometer/obsdata.dat   # relative to the repo root
    strain_rate: 1.0e3                  # |ε̇_zz| while straining [1/s]
    straining_damping: 0.2
    relaxing_damping: 0.9
    relax_step_fraction: 0.5         # relaxing Δt [-] × 2/ω_max (~6× the scene's; cases/README.md)
    unbalanced_force: 1.0e-5            # relaxation stop ratio [-]
    max_relax_steps: 200000

output: {every: 0, snapshots: none}
