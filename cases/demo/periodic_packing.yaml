# Demo: a small periodic packing of glass beads (SCIENCE §1, §4), generated loose, compressed
# isotropically to 5 MPa with a stress servo, relaxed, and checkpointed. ~500 spheres: minutes,
# not hours; the paper's RV has ~5,000. Units SI throughout.
name: demo_periodic_packing          # run name (output folder) [-]
seed: 7                              # random seed of diameters and positions [-]

packing:
  generate:
    count: 500                       # number of spheres [-]
    solid_fraction: 0.3              # loose initial solid fraction [-]
    diameter:
      distribution: lognormal        # truncated log-normal on [min, max] (SCIENCE §4)
      min: 40.0e-6                   # smallest diameter [m]
      max: 80.0e-6                   # largest diameter [m]
      number_mean: 45.9e-6           # number-mean diameter [m] (paper: 45.916 µm)

material:                            # glass beads, published calibration (SCIENCE §1)
  density: 2465.9                    # ρ_s [kg/m³]
  young_modulus: 1.37e11             # E_c [Pa]
  poisson_ratio: 0.2                 # ν_c [-]

contact:
  normal: hertz                      # F_n = 4/3 E* √R* δ^{3/2}, E* from the material [-]
  tangential:
    model: mindlin                   # incremental Mindlin, stiffness 8 G* a
    friction_angle: 0.36             # μ [rad]: Coulomb cap |F_s| ≤ tan(μ) F_n
  rolling:
    model: elastic_plastic
    rolling_stiffness: 2.46e-6       # k_m [N·m/rad] (published 2458.66 × 1e-9)
    rolling_friction: 0.4            # η_m [-]: cap |M_r| ≤ η_m F_n (R_i + R_j)/2
  twisting:
    model: elastic
    twisting_stiffness: 2.46e-6      # k_tw [N·m/rad] (= k_m, the published model)

damping:
  model: cundall                     # local non-viscous damping
  coefficient: 0.2                   # λ [-] while loading (SCIENCE §2)

integrator: velocity_verlet          # [-]

# Δt = fraction × min R √(ρ/E). The published 0.1 of the P-wave estimate is conservative: the
# stiffness-based critical step is 3–4× larger for Hertz contacts at small δ/R (SCIENCE §2), so
# 0.3 is still below it and makes the ~1e5-step compression 3× cheaper. The stability guard
# checks Δt against the stiffness-based value during the run. Use 0.1 for production cases.
timestep:
  estimate: p_wave                   # p_wave | stiffness | fixed
  fraction: 0.3                      # [-]

neighbors:
  skin: 4.0e-6                       # Verlet skin [m] (≈ 0.1 × smallest diameter)

guard:
  check_every: 100                   # steps between stability checks [-]
  energy_growth: 1000                # stop if kinetic energy exceeds this × energy budget [-]

stages:
  - stage: compress                  # stress servo on the cell
    target_stress: [5.0e6, 5.0e6, 5.0e6]   # σ_xx, σ_yy, σ_zz [Pa], compression positive
    strain_rate: 1.0e4               # max |ε̇| of the servo [1/s]: ~1e-5 of strain per step at this Δt
    tolerance: 0.01                  # relative stress error to stop [-]
    unbalanced_force: 1.0e-3         # unbalanced force ratio to stop [-]
    damping: 0.2                     # λ [-]
    max_steps: 200000                # [-]
  - stage: relax                     # cell held, particles settle
    unbalanced_force: 1.0e-4         # stop below this ratio [-] (a recorded point needs < 1e-4)
    damping: 0.9                     # λ [-] while relaxing (SCIENCE §2)
    max_steps: 100000                # [-]
  - stage: checkpoint
    name: final                      # checkpoint file name in the output folder [-]

output:
  every: 1000                        # steps between time-series rows [-]
  snapshots: xdmf                    # none | xdmf: parsed, not written yet (issue 18)
