# GrainLearning's linear test ensemble (calibration/testdata/grainlearning/, BSD-3, see its
# README), four iterations re-weighted in order from its native files, with GrainLearning's own
# σ fixed per iteration: granwave reproduces its posterior (test GrainLearning.ChainWithItsSigma).
#   granwave calibrate cases/grainlearning/linear_chain.yaml --out out/grainlearning/linear_chain
# The model f = a·u + b is GrainLearning's; its record is f = 0.2 u + 5 at u = 0…99.
name: linear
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
  iterations:   # σ: GrainLearning's own, from posterior.npy (posterior{k}_reference.txt)
    - {parameter_table: calibration/testdata/grainlearning/linear/iter0/smcTable0.txt,
       observables: calibration/testdata/grainlearning/linear/iter0/linear_Iter0_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter0/linear_Iter0_params.txt,
       sigma: 1.7317286713543609}
    - {parameter_table: calibration/testdata/grainlearning/linear/iter1/smcTable1.txt,
       observables: calibration/testdata/grainlearning/linear/iter1/linear_Iter1_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter1/linear_Iter1_params.txt,
       sigma: 0.074656329352286652}
    - {parameter_table: calibration/testdata/grainlearning/linear/iter2/smcTable2.txt,
       observables: calibration/testdata/grainlearning/linear/iter2/linear_Iter2_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter2/linear_Iter2_params.txt,
       sigma: 0.0087683554708961192}
    - {parameter_table: calibration/testdata/grainlearning/linear/iter3/smcTable3.txt,
       observables: calibration/testdata/grainlearning/linear/iter3/linear_Iter3_sim.npy,
       run_parameters: calibration/testdata/grainlearning/linear/iter3/linear_Iter3_params.txt,
       sigma: 0.0001}
