# Verification (check emt_packings of `granwave verify`): a random isotropic monodisperse
# Hertz–Mindlin packing of glass spheres, generated loose and servo-compressed isotropically,
# then relaxed. The check reads this scene and sets packing.generate.count (100 quick, 400 full;
# 50–1600 for the particle-count study), the seed and the compress target (0.1, 1, 10 MPa) itself;
# everything else is as written here. Units SI.
name: verification_emt_packing
seed: 100                            # replaced by the check per packing [-]

packing:
  generate:
    count: 100                       # spheres [-]; replaced by the check
    solid_fraction: 0.3              # loose initial solid fraction [-]
    diameter:
      distribution: list             # monodisperse: EMT's identical spheres
      values: [1.0e-3]               # diameter 2R [m]
      weights: [1.0]                 # number fraction [-]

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
  estimate: p_wave                   # 0.3 × R √(ρ/E): below 2/ω_max at these pressures, checked by the guard
  fraction: 0.3                      # [-]

stages:
  - stage: compress
    target_stress: [1.0e6, 1.0e6, 1.0e6]   # σ_xx, σ_yy, σ_zz [Pa]; replaced by the check
    tolerance: 0.005                 # relative stress error [-]
    unbalanced_force: 1.0e-4         # servo stop ratio [-]: near equilibrium, so the relax stage keeps P
    damping: 0.7                     # λ [-]
    max_steps: 1000000               # [-]: a cap, not a budget. The 100-sphere packing at 0.1 MPa
                                     # (seed 100) stopped after 266,000 or 490,000 steps, with the
                                     # force sums in another order: round-off moves the servo's path
  - stage: relax
    unbalanced_force: 1.0e-5         # [-]
    damping: 0.9                     # λ [-]
    max_steps: 200000                # [-]
