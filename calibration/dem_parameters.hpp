// The calibration parameters of the DEM model (SCIENCE §8) and how a sample θ sets them in a
// scene: the one mapping used by the DEM forward model and by the posterior propagation.
#pragma once

#include "src/scene.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace granwave::calibration {

// young_modulus E_c [Pa], friction_angle μ [rad], rolling_stiffness k_m [N·m/rad] (the twisting
// stiffness k_tw follows it, as in the published model), rolling_friction η_m [-].
const std::vector<std::string>& dem_parameter_names();

// Throws InputError `<where>: parameters.<name>: not a DEM parameter (valid: ...)` for a name
// outside dem_parameter_names().
void check_dem_parameter_names(const std::vector<std::string>& names, const std::string& where);

// Sets θ_j of parameter names[j] as the scene's case keys (material and contact law); the law
// constants that derive from them (E*, G*, tan μ) follow in physics_of. A parameter whose part
// the scene does not have (e.g. rolling_friction without rolling resistance) leaves the scene
// unchanged.
void apply_parameters(Scene& scene, const std::vector<std::string>& names,
                      const Eigen::VectorXd& theta);

} // namespace granwave::calibration
