# `make paper-quick`: the reduced study (issue 18 §5): 1,000-sphere RV, 8 states, 11 × and
# 22 × RV, 3 signals; ≤ 1 h CPU on this machine. Same driver, units and outputs as plan_full.yaml
# (keys there), into out/paper/ too: the full study reuses every unit the quick one finished.
name: paper-quick
out: out/paper
record: ../shared/data/glass_beads_oedometer/obsdata.dat

# Cut to stay ≤ 1 h CPU (cases/paper/README.md "Cost"): frequency-domain runs of 4 transits
# L/v instead of granwave's 8 (run length = transits × N_RV × rv_height / speed; the speeds are
# the static estimates at 0.11 %, the lowest of the path, so every state gets ≥ 4 transits).
# Checked against 8 transits at 0.11 %: docs/paper_reproduction.md, "Run length".
frequency_domain:
  transits: 4
  speed: {P: 1389.0, S: 886.0}       # [m/s]
  rv_height: {1000: 4.434e-4}        # RV height of the 1,000-sphere RV [m]

sizes:
  - {count: 1000, rv: cases/paper/rv1000.yaml, path: cases/paper/path1000.yaml}

state_probes:
  sizes: [1000]
  # 0.11 %, 0.9 % and the turning point 1.69 % on first loading, 1.68 % and 1.61 % after the
  # first reversal, 1.09 % (reversal) and 1.13 % on reloading, 1.62 % on the second unloading.
  states: [state_b1_e0.0011, state_b1_e0.0090, state_b1_e0.0169, state_b2_e0.0168,
           state_b2_e0.0161, state_b3_e0.0109, state_b3_e0.0113, state_b4_e0.0162]
  relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 1000000}
  static:
    modes: [axial_zz, shear_xz, shear_yz]
    magnitudes: {from: 1.0e-8, to: 1.0e-4, per_decade: 4}
    relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 200000}
    plateau: {tolerance: 0.01, min_points: 3}
  dynamic:
    - {name: p_impulse_11, copies: 11, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
    - {name: s_impulse_11, copies: 11, signal: {shape: impulse, polarisation: S}, analyses: [dispersion, vdos]}

# The run-length check of the 4-transit cut: the 0.11 % state's 11 × RV P and S impulses at
# granwave's default 8 transits, no static probes (≈ 4 min CPU; docs/paper_reproduction.md,
# "Run length").
run_length_reference:
  sizes: [1000]
  states: [state_b1_e0.0011]

# The column study at 0.11 %: 11 × RV P and S, 22 × RV P (cut: 22 × RV S, 1,000 s CPU of the
# ≈ 1 h measured under load, is left to the full plan), three signals each; S(k, ω) of the cosine
# and sine on 11 × RV only (their time domain on both; the impulse gets both domains).
column_study:
  - sizes: [1000]
    state: state_b1_e0.0011
    polarisations: [P, S]
    signal_dispersion_on: [11]
    columns:
      11: [impulse, cosine_380kHz, sine_380kHz]
  - sizes: [1000]
    state: state_b1_e0.0011
    polarisations: [P]
    signal_dispersion_on: [11]
    columns:
      22: [impulse, cosine_380kHz, sine_380kHz]
