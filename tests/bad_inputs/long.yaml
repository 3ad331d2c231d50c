# The interruption test (interrupt_resume.sh): tiny.yaml with a long fixed-step stage 3 to stop
# with SIGTERM inside; the relax stage runs to its max_steps, so the run stage starts on moving
# particles. Not a physical study.
name: tiny_long                    # run name (output folder) [-]
seed: 3                              # random seed [-]
packing:
  generate:
    count: 40                        # number of spheres [-]
    solid_fraction: 0.3              # loose initial solid fraction [-]
    diameter: {distribution: uniform, min: 40.0e-6, max: 60.0e-6}   # [m]
material: {density: 2465.9, young_modulus: 1.37e11, poisson_ratio: 0.2}   # [kg/m³, Pa, -]
contact:
  normal: hertz
  tangential: {model: mindlin, friction_angle: 0.36}   # μ [rad]
damping: {model: cundall, coefficient: 0.2}            # λ [-]
timestep: {estimate: p_wave, fraction: 0.3}            # [-]
neighbors: {skin: 10.0e-6}                             # Verlet skin [m]
stages:
  - stage: run                       # uniform compression by about 25 %
    steps: 400
    velocity_gradient: [[-7.0e5, 0, 0], [0, -7.0e5, 0], [0, 0, -7.0e5]]   # [1/s]
  - stage: relax
    unbalanced_force: 1.0e-2         # [-]
    max_steps: 300                   # [-]
  - stage: run                       # cell held, particles keep moving
    steps: 300000
    damping: 0.05                    # λ [-]
  - stage: checkpoint
    name: state                      # → <out>/state.h5 [-]
output: {every: 1000}                # steps between rows [-]
