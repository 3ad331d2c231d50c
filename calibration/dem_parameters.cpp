// θ → scene (SCIENCE §1, §8).
#include "calibration/dem_parameters.hpp"

#include "src/input_error.hpp"

#include <algorithm>

namespace granwave::calibration {

const std::vector<std::string>& dem_parameter_names() {
  static const std::vector<std::string> names{"young_modulus", "friction_angle",
                                              "rolling_stiffness", "rolling_friction"};
  return names;
}

void check_dem_parameter_names(const std::vector<std::string>& names, const std::string& where) {
  const std::vector<std::string>& valid = dem_parameter_names();
  for (const std::string& n : names)
    if (std::find(valid.begin(), valid.end(), n) == valid.end()) {
      std::string list;
      for (const std::string& v : valid)
        list += (list.empty() ? "" : ", ") + v;
      throw InputError(where + "parameters." + n + ": not a DEM parameter (valid: " + list + ")");
    }
}

void apply_parameters(Scene& s, const std::vector<std::string>& names,
                      const Eigen::VectorXd& theta) {
  // The scene holds the case keys; physics_of derives E*, G* and tan μ from them.
  for (std::size_t j = 0; j < names.size(); ++j) {
    const double v = theta(static_cast<Eigen::Index>(j));
    if (names[j] == "young_modulus") {
      s.material.young_modulus = v;
    } else if (names[j] == "friction_angle") {
      if (auto* m = std::get_if<MindlinTangential>(&s.tangential)) m->friction_angle = v;
    } else if (names[j] == "rolling_stiffness") {
      if (auto* r = std::get_if<ElasticPlasticRolling>(&s.rolling)) r->rolling_stiffness = v;
      if (auto* t = std::get_if<ElasticTwisting>(&s.twisting))
        t->twisting_stiffness = v; // k_tw follows k_m
    } else if (names[j] == "rolling_friction") {
      if (auto* r = std::get_if<ElasticPlasticRolling>(&s.rolling)) r->rolling_friction = v;
    }
  }
}

} // namespace granwave::calibration
