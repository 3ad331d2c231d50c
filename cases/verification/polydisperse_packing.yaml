# Verification (checks time_step_threshold and stability_past_limit of `granwave verify`): a
# small random polydisperse Hertz–Mindlin packing of glass spheres with free rotations, diameters
# uniform in [0.5, 1.5] mm (size ratio 1:3), generated loose, servo-compressed isotropically to
# 1 MPa and relaxed to an unbalanced force ratio of 1e-6, so that it is at rest in equilibrium
# before the checks perturb it. The checks read this scene as written (the seed too). Units SI.
name: verification_polydisperse_packing
seed: 16                             # [-]

packing:
  generate:
    count: 120                       # spheres [-]
    solid_fraction: 0.3              # loose initial solid fraction [-]
    diameter:
      distribution: uniform          # number density uniform in [min, max]
      min: 0.5e-3                    # [m]
      max: 1.5e-3                    # [m]

material:                            # glass
  density: 2500.0                    # ρ_s [kg/m³]
  young_modulus: 7.0e10              # E [Pa]
  poisson_ratio: 0.2                 # ν [-]

contact:
  normal: hertz                      # F_n = 4/3 E* √R* δ^{3/2}
  tangential:
    model: mindlin                   # k_t = 8 G* a, Coulomb cap
    friction_angle: 0.5              # μ [rad]

damping:
  model: cundall
  coefficient: 0.7                   # λ [-]: quasi-static compression

integrator: velocity_verlet

timestep:
  estimate: p_wave                   # 0.3 × R_min √(ρ/E)
  fraction: 0.3                      # [-]

stages:
  - stage: compress
    target_stress: [1.0e6, 1.0e6, 1.0e6]   # σ_xx, σ_yy, σ_zz [Pa]
    tolerance: 0.005                 # relative stress error [-]
    unbalanced_force: 1.0e-4         # servo stop ratio [-]
    damping: 0.7                     # λ [-]
    max_steps: 400000                # [-]
  - stage: relax
    unbalanced_force: 1.0e-6         # [-]: residual forces move the spheres by ~1e-6 of an overlap, far below the checks' 1e-3
    damping: 0.9                     # λ [-]
    max_steps: 400000                # [-]
