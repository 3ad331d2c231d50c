# Glass beads: the cyclic oedometric path of the record (SCIENCE §4) on the RV of rv.yaml:
# ε_xx = ε_yy = 0, e_a 0 → 1.69 % → 1.09 % → 1.72 % → 0.89 % in uniform increments, each
# followed by relaxation (λ 0.2 straining, 0.9 relaxing) to an unbalanced force ratio of 1e-5,
# one row per increment; measured curve overlaid on strain_path.png. Checkpoints at the probe
# states (branch, e_a) = (1, 0.11 %), (2, 1.68 %), (3, 1.09 %), (4, 1.62 %) and every 4th
# increment. Run rv.yaml first:
#   granwave run cases/glass_beads/rv.yaml && granwave run cases/glass_beads/oedometer.yaml
# The record's own 101 strain points instead (with the RMS error against it computable row by
# row): oedometer_record.yaml, which names the record as strain_file.
name: glass_beads_oedometer

packing:
  checkpoint: {file: out/glass_beads_rv/rv.h5}

material: {density: 2465.9, young_modulus: 1.37e11, poisson_ratio: 0.2}
contact:
  normal: hertz
  tangential: {model: mindlin, friction_angle: 0.36}
  rolling: {model: elastic_plastic, rolling_stiffness: 2.46e-6, rolling_friction: 0.4}
  twisting: {model: elastic, twisting_stiffness: 2.46e-6}
damping: {model: cundall, coefficient: 0.2}
timestep: {estimate: p_wave, fraction: 0.3}
neighbors: {skin: 4.0e-6}

stages:
  - stage: strain_path
    turning_points: [0.0, 0.0169, 0.0109, 0.0172, 0.0089]   # e_a [-]
    increment: 3.4e-4                # max Δe_a per increment [-] (~110 increments)
    compare_file: ../shared/data/glass_beads_oedometer/obsdata.dat   # measured curve to overlay
    strain_rate: 1.0e3               # |ε̇_zz| while straining [1/s]
    straining_damping: 0.2
    relaxing_damping: 0.9
    relax_step_fraction: 0.5         # relaxing Δt [-] × 2/ω_max (~6× the scene's; cases/README.md)
    unbalanced_force: 1.0e-5
    max_relax_steps: 200000
    checkpoint_every: 4
    checkpoints:
      - {branch: 1, axial_strain: 0.0011}
      - {branch: 2, axial_strain: 0.0168}
      - {branch: 3, axial_strain: 0.0109}
      - {branch: 4, axial_strain: 0.0162}

output: {every: 0, snapshots: none}
