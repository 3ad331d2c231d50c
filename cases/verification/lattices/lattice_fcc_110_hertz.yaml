# Verification: a face-centred cubic crystal of glass spheres along [110], Hertz-precompressed
# (δ₀ ≈ 1e-3 R, ≈ 0.8 MPa for FCC) with Mindlin, rolling and twisting stiffness (k_r ≈ 0.2 k_n R²,
# k_tw ≈ 0.12 k_n R²). Its Bloch reference (verification/lattice_reference) takes k_n = 2E*a,
# k_t = 8G*a, F₀ = 4/3 E*√R* δ₀^{3/2} from the material below and the pre-overlap.
#   granwave run cases/verification/lattices/lattice_fcc_110_hertz.yaml        (no stages: writes final.h5)
#   granwave probe cases/verification/lattices/lattice_fcc_110_hertz_probes.yaml
name: lattice_fcc_110_hertz

packing:
  lattice:
    type: fcc                          # sc | bcc | fcc
    constant: 1.4135064556e-03             # a: cubic cell edge [m]; nearest-neighbour distance (2 − 1e-3) R
    orientation: "[110]"                 # crystal direction along z (the probe column's axis)
    copies: 1                          # orthogonal cells along x, y, z [-]: the cell (2 sites) alone
    radius: 5.0e-4                     # R [m]: pre-overlap δ₀ = 2R − r_nn ≈ 1e-3 R

material:                              # glass
  density: 2500.0                      # ρ_s [kg/m³]
  young_modulus: 7.0e10                # E [Pa]
  poisson_ratio: 0.2                   # ν [-]

contact:
  normal: hertz                        # F_n = 4/3 E* √R* δ^{3/2}, k_n = 2 E* a
  tangential: {model: mindlin, friction_angle: 0.5}                      # k_t = 8 G* a; μ [rad]
  rolling: {model: elastic_plastic, rolling_stiffness: 0.04, rolling_friction: 1.0}   # k_r [N·m/rad], η [-]
  twisting: {model: elastic, twisting_stiffness: 0.025}                  # k_tw [N·m/rad]

integrator: velocity_verlet
timestep: {estimate: stiffness, fraction: 0.1}   # Δt = 0.1 × 2/ω_max of the contacts [-]
# no stages: `granwave run` writes the built crystal as final.h5, the probe case's checkpoint
