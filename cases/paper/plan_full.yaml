# `make paper`: the paper's study at its own scale (issue 18; cases/paper/README.md). Read by
# cases/paper/reproduce.py, which runs `granwave run` / `granwave probe` once per unit of work
# (a state, a column length × polarisation) into out/paper/, skips finished units and prints an
# ETA. Sized to ≤ 8 h CPU on this 2-core machine from measured rates (cases/paper/README.md,
# "Cost", which says what was cut and why).
name: paper
out: out/paper                       # output root, relative to the repository root
# The measured record (columns e_a p q n; p, q in MPa). A setting, never copied; where it is
# absent the record comparisons (RMS p', q, K0, the calibration-gap design) are skipped with a
# message and the rest runs.
record: ../shared/data/glass_beads_oedometer/obsdata.dat

# Frequency-domain (S(k, ω)) run length: `transits` × L/v, L = N_RV × rv_height, v the static
# speed estimate at 0.11 % (the lowest along the path, so every state gets ≥ that many);
# granwave's default is 8. Cut to 4 (README "Cost": v⁰ moves by < 1 % against 8 at 0.11 %).
frequency_domain:
  transits: 4
  speed: {P: 1389.0, S: 886.0}               # [m/s] (1,000-sphere RV at 0.11 %)
  rv_height: {1000: 4.434e-4, 5000: 7.59e-4} # RV heights [m]

sizes:                               # RV sizes; each: RV preparation, then the cyclic path
  - {count: 5000, rv: cases/paper/rv5000.yaml, path: cases/paper/path5000.yaml}
  - {count: 1000, rv: cases/paper/rv1000.yaml, path: cases/paper/path1000.yaml}

# Probes per state, one probe case per state (resumable per state). Blocks: a block without
# `dynamic` runs static probes only (unit kind `static`); `except` drops states of `all`.
state_probes:
  # 1,000 spheres: all 30 states, static probes and 11 × RV P and S impulses (the path-resolved
  # findings 3 and 4).
  - sizes: [1000]
    states: all
    relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 1000000}   # base state [-, -, steps]
    static: &static
      modes: [axial_zz, shear_xz, shear_yz]
      magnitudes: {from: 1.0e-8, to: 1.0e-4, per_decade: 4}   # ξ [-]
      relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 200000}
      plateau: {tolerance: 0.01, min_points: 3}
    dynamic: &impulses
      - {name: p_impulse_11, copies: 11, signal: {shape: impulse, polarisation: P}, analyses: [dispersion, vdos]}
      - {name: s_impulse_11, copies: 11, signal: {shape: impulse, polarisation: S}, analyses: [dispersion, vdos]}
  # 5,000 spheres: the P and S impulses at the two ends of first loading (finding 4's fall);
  # static probes (M_z, G_xz; G_yz equals G_xz by the oedometric symmetry: 1.203 against
  # 1.204 GPa at 1,000 spheres) at all 30 states.
  - sizes: [5000]
    states: [state_b1_e0.0011, state_b1_e0.0169]
    relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 1000000}
    static: &static5000
      modes: [axial_zz, shear_xz]
      magnitudes: {from: 1.0e-8, to: 1.0e-4, per_decade: 4}
      relax: {unbalanced_force: 1.0e-7, damping: 0.7, max_steps: 200000}
      plateau: {tolerance: 0.01, min_points: 3}
    dynamic: *impulses
  - sizes: [5000]
    states: all
    except: [state_b1_e0.0011, state_b1_e0.0169]
    relax: {unbalanced_force: 1.0e-9, damping: 0.7, max_steps: 1000000}
    static: *static5000

# The run-length check of the 4-transit cut: the 0.11 % state's 11 × RV P and S impulses at
# granwave's default 8 transits, no static probes (≈ 4 min CPU; docs/paper_reproduction.md,
# "Run length").
run_length_reference:
  sizes: [1000]
  states: [state_b1_e0.0011]

# The column-length and signal study at ε_a = 0.11 % (one unit per column length and
# polarisation, its signals sharing the column's no-signal controls). Where to cut (issue 18):
# the nine signals on 11 × and 22 × RV, three (impulse, the 0.38 MHz cosine, the 0.38 MHz sine)
# on 33 × and 44 × RV. Further cuts for ≤ 8 h (README "Cost"): at 1,000 spheres only (at 5,000
# a 44 × RV column has 220,000 spheres, 2 × the cost per particle-step); no 44 × RV column (its
# P unit alone ≈ 48 min); S(k, ω) of the single-period signals on 11 × RV only
# (`signal_dispersion_on`; the impulse gets it on every length). At 5,000 spheres the time
# domain of three signals on 11 × RV.
column_study:
  - sizes: [1000]
    state: state_b1_e0.0011
    polarisations: [P, S]
    signal_dispersion_on: [11]
    columns:
      11: [impulse, cosine_750kHz, cosine_380kHz, cosine_250kHz, cosine_190kHz, sine_750kHz, sine_380kHz, sine_250kHz, sine_190kHz]
      22: [impulse, cosine_750kHz, cosine_380kHz, cosine_250kHz, cosine_190kHz, sine_750kHz, sine_380kHz, sine_250kHz, sine_190kHz]
      33: [impulse, cosine_380kHz, sine_380kHz]
  - sizes: [5000]
    state: state_b1_e0.0011
    polarisations: [P, S]
    impulse_dispersion: false
    signal_dispersion_on: []
    columns:
      11: [impulse, cosine_380kHz, sine_380kHz]

# The calibration gap (issue 18 §3): RV size × parameter set × packing seed, each an RV and the
# record's own strain path (cases/paper/gap/, made by cases/paper/gap/make_cases.py).
calibration_gap:
  sizes: [1000, 5000]
  parameter_sets: [published, ours]
  seeds: [2024, 2025, 2026]
