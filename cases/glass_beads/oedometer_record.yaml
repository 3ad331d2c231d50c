# Glass beads: the cyclic oedometric path of the measured record itself (SCIENCE §4,
# ../shared/data/glass_beads_oedometer/README.md) on the RV of rv.yaml: ε_xx = ε_yy = 0, e_a
# through the record's own 101 strain points (load to 1.69 %, unload to 1.09 %, reload to
# 1.72 %, unload to 0.89 %), counted from its first row (the RV's state), each increment followed
# by relaxation (λ 0.2 straining, 0.9 relaxing) to an unbalanced force ratio of 1e-5, one row per
# increment; the record is overlaid on strain_path.png. Checkpoints at the probe states
# (branch, e_a) = (1, 0.11 %), (2, 1.68 %), (3, 1.09 %), (4, 1.62 %) (inserted as extra points)
# and every 4th increment. oedometer.yaml is the same path in uniform increments, without the
# data. Run rv.yaml first:
#   granwave run cases/glass_beads/rv.yaml && granwave run cases/glass_beads/oedometer_record.yaml
name: glass_beads_oedometer_record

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
    # The record (columns e_a p q n; p, q in MPa), relative to the repo root; it is also the
    # curve overlaid on the plot.
    strain_file: ../shared/data/glass_beads_oedometer/obsdata.dat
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
