# Verification: a simple cubic crystal along [111] at zero pre-force on the bonded contact list
# (linear normal, tangential and twisting springs; the twist makes a rotational optical branch
# the transverse branch couples to). Its Bloch reference: verification/lattice_reference.
#   granwave run cases/verification/lattices/lattice_sc_111_bonded.yaml        (no stages: writes final.h5)
#   granwave probe cases/verification/lattices/lattice_sc_111_bonded_probes.yaml
name: lattice_sc_111_bonded

packing:
  lattice:
    type: sc                          # sc | bcc | fcc
    constant: 1.0000000000e-03             # a: cubic cell edge [m]; nearest-neighbour distance 2R = 1 mm
    orientation: "[111]"                 # crystal direction along z (the probe column's axis)
    copies: 1                          # orthogonal cells along x, y, z [-]: the cell (6 sites) alone
    bonded: true                       # nearest pairs: a fixed list of springs carrying tension
                                       # radius: default half the nearest-neighbour distance (touching)

material:                              # glass
  density: 2500.0                      # ρ_s [kg/m³]
  young_modulus: 7.0e10                # E [Pa]
  poisson_ratio: 0.2                   # ν [-]

contact:                             # linear springs, no friction cap (bonded: they never open)
  normal: {model: linear, normal_stiffness: 1.0e5}           # k_n [N/m]
  tangential: {model: linear, tangential_stiffness: 8.0e4}   # k_t [N/m]
  twisting: {model: elastic, twisting_stiffness: 3.0e-3}     # k_tw [N·m/rad] = 0.12 k_n R²

integrator: velocity_verlet
timestep: {estimate: stiffness, fraction: 0.1}   # Δt = 0.1 × 2/ω_max of the contacts [-]
# no stages: `granwave run` writes the built crystal as final.h5, the probe case's checkpoint
