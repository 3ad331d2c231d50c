# The 120-sphere RV that the probe tests (test_probe_cli.sh, test_probe_golden.sh) make first:
# glass beads compressed to 5 MPa and relaxed, checkpointed as rv.h5. Small and quick, not a
# physical sample.
name: probe_test_rv
seed: 3
packing:
  generate:
    count: 120
    solid_fraction: 0.3
    diameter: {distribution: lognormal, min: 40.0e-6, max: 80.0e-6, number_mean: 45.9e-6}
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
  - {stage: compress, target_stress: [5.0e6, 5.0e6, 5.0e6], strain_rate: 2.0e4, tolerance: 0.01,
     unbalanced_force: 1.0e-3, damping: 0.2, max_steps: 200000}
  - {stage: relax, unbalanced_force: 1.0e-5, damping: 0.9, max_steps: 100000}
  - {stage: checkpoint, name: rv}
output: {every: 0, snapshots: none}
