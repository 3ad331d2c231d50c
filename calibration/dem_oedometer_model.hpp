// The one DEM adapter of calibration/ (SCIENCE §8): a ForwardModel that sets θ = (E_c, μ, k_m,
// η_m) in a scene starting from a prepared RV checkpoint, runs its stages (servo back to the
// record's first stress state, then the strain path) and returns p, q_s = σ_a − σ_r and n at
// the data's strain points.
#pragma once

#include "calibration/sis.hpp"

#include <filesystem>
#include <memory>
#include <vector>

namespace granwave::calibration {

// Parameter names understood: young_modulus [Pa], friction_angle [rad], rolling_stiffness
// [N·m/rad] (the twisting stiffness follows it), rolling_friction [-]. The scene's packing must
// be a checkpoint; it must contain a strain_path stage passing through every data strain point
// (use strain_file: the record). Throws granwave::InputError for an unknown parameter name or a
// scene without these.
ForwardModel make_dem_oedometer_model(const std::filesystem::path& scene_file,
                                      const std::vector<Parameter>& parameters,
                                      const Observations& data);

} // namespace granwave::calibration
