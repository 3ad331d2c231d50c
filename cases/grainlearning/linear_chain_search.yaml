# GrainLearning's linear test ensemble, four iterations re-weighted in order with granwave's own
# σ search (ESS/N = 0.3, capped by the previous σ); compare linear_chain.yaml (its σ fixed).
#   granwave calibrate cases/grainlearning/linear_chain_search.yaml --out out/grainlearning/linear_search
name: linear_search
seed: 1
data:
  file: calibration/testdata/grainlearning/linear/linear_obs.dat
  control: u
  observables: [f]
  units: {f: "1"}
  covariance_factors: {f: 1}
  relative_to: maximum       # GrainLearning's scale_cov_with_max: True
parameters:                  # its param_min / param_max
  - {name: a, lower: 0.001, upper: 1.0}
  - {name: b, lower: 0.001, upper: 10.0}
filter: {samples: 20, target_ess: 0.3, max_components: 1}
model:
  type: offline
  iterations:
    - {parameter_table: calibration/testdata/grainlearning/linear/iter0/smcTable0.txt,
       observables: calibration/testdata/grainlearning/linear/iter0/linear_Iter0_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter0/linear_Iter0_params.txt}
    - {parameter_table: calibration/testdata/grainlearning/linear/iter1/smcTable1.txt,
       observables: calibration/testdata/grainlearning/linear/iter1/linear_Iter1_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter1/linear_Iter1_params.txt}
    - {parameter_table: calibration/testdata/grainlearning/linear/iter2/smcTable2.txt,
       observables: calibration/testdata/grainlearning/linear/iter2/linear_Iter2_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter2/linear_Iter2_params.txt}
    - {parameter_table: calibration/testdata/grainlearning/linear/iter3/smcTable3.txt,
       observables: calibration/testdata/grainlearning/linear/iter3/linear_Iter3_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter3/linear_Iter3_params.txt}
