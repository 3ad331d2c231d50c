# Demo: the cyclic oedometric path of cases/glass_beads/oedometer.yaml on the 300-sphere RV of
# cases/demo/rv_small.yaml, with increments of 6.8e-4 (about 60) instead of 3.4e-4.
name: demo_glass_beads_oedometer

packing:
  checkpoint: {file: out/demo/rv/rv.h5}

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
    increment: 6.8e-4                # max Δe_a per increment [-] (~60 increments)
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
