# Twin experiment, forward scene: a short oedometric load–unload path on the prepared 500-sphere
# RV of twin_rv.yaml (e_a 0 → 0.4 % → 0.2 % in increments of 5e-4: 13 rows with the starting
# state), each increment relaxed as in oedometer.yaml. At the parameters written here (the truth
# of the twin) it makes the synthetic record; the calibration sets E_c, μ, k_m, η_m per sample
# (commands in twin.yaml). The RV is prepared at E_c = 1.37e11 Pa, μ = 0.36 rad: its starting
# state is in equilibrium at the truth only.
name: glass_beads_twin_oedometer

packing:
  checkpoint: {file: out/glass_beads_twin_rv/rv.h5}

material: {density: 2465.9, young_modulus: 1.37e11, poisson_ratio: 0.2}   # ρ [kg/m³], E_c [Pa], ν [-]
contact:
  normal: hertz
  tangential: {model: mindlin, friction_angle: 0.36}                      # μ [rad]
  rolling: {model: elastic_plastic, rolling_stiffness: 2.46e-6, rolling_friction: 0.4}  # k_m [N·m/rad], η_m [-]
  twisting: {model: elastic, twisting_stiffness: 2.46e-6}                 # k_tw = k_m [N·m/rad]
damping: {model: cundall, coefficient: 0.2}
timestep: {estimate: p_wave, fraction: 0.3}
neighbors: {skin: 4.0e-6}                                                 # [m]

stages:
  - stage: strain_path
    turning_points: [0.0, 0.004, 0.002]   # e_a [-]
    increment: 5.0e-4                     # max Δe_a per increment [-]
    strain_rate: 1.0e3                    # |ε̇_zz| while straining [1/s]
    straining_damping: 0.2
    relaxing_damping: 0.9
    relax_step_fraction: 0.5         # relaxing Δt [-] × 2/ω_max (~6× the scene's; cases/README.md)
    unbalanced_force: 1.0e-5              # relaxation stop ratio [-]
    max_relax_steps: 200000

output: {every: 0, snapshots: none}
