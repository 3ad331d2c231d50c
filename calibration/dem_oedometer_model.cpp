// DEM adapter: θ → oedometric run → (p, q_s, n) at the data points (SCIENCE §4, §8).
#include "calibration/dem_oedometer_model.hpp"

#include "calibration/dem_parameters.hpp"
#include "src/build_state.hpp"
#include "src/checkpoint.hpp"
#include "src/protocol.hpp"
#include "src/scene.hpp"

#include <cmath>
#include <sstream>

namespace granwave::calibration {

ForwardModel make_dem_oedometer_model(const std::filesystem::path& scene_file,
                                      const std::vector<Parameter>& parameters,
                                      const Observations& data) {
  auto scene = std::make_shared<const Scene>(load_scene(scene_file));
  const auto* checkpoint = std::get_if<CheckpointPacking>(&scene->packing);
  if (!checkpoint)
    throw InputError(scene_file.string() +
                     ": packing: the calibration needs a checkpoint packing (the prepared RV)");
  auto initial = std::make_shared<const State>(read_valid_checkpoint(checkpoint->file));
  const std::vector<std::string> names = [&] {
    std::vector<std::string> v;
    for (const auto& p : parameters)
      v.push_back(p.name);
    return v;
  }();
  check_dem_parameter_names(names, "");
  // The strain path counts e_a from its starting state (a strain_file's first row is shifted to
  // 0): the data's strain points are matched the same way.
  const Eigen::VectorXd strains = (data.control.array() - data.control(0)).matrix();
  const std::vector<std::string> observables = data.names;
  return [scene, initial, names, strains, observables](const Eigen::VectorXd& theta) {
    Scene s = *scene;
    apply_parameters(s, names, theta);
    std::ostringstream log;
    Simulation sim = simulation_from_state(s, *initial, log);
    Eigen::MatrixXd out =
        Eigen::MatrixXd::Constant(strains.size(), static_cast<Eigen::Index>(observables.size()),
                                  std::numeric_limits<double>::quiet_NaN());
    Eigen::Index next = 0; // rows arrive in path order: match them to the data points in order
    ProtocolObserver observer;
    observer.on_row = [&](const std::string&, const State&, const Measures& m,
                          const PathPoint& at) {
      if (at.branch == 0 || next >= strains.size()) return;
      if (std::abs(at.axial_strain - strains(next)) > 1e-9 * std::max(1.0, std::abs(strains(next))))
        return;
      for (std::size_t k = 0; k < observables.size(); ++k) {
        const std::string& o = observables[k];
        out(next, static_cast<Eigen::Index>(k)) = o == "p"   ? m.mean_stress
                                                  : o == "q" ? m.signed_deviatoric_stress
                                                  : o == "n"
                                                      ? m.porosity
                                                      : std::numeric_limits<double>::quiet_NaN();
      }
      ++next;
    };
    run_protocol(s, sim, 0, observer, log);
    if (next < strains.size())
      throw std::runtime_error("the strain path reached " + std::to_string(next) + " of " +
                               std::to_string(strains.size()) + " data points");
    return out;
  };
}

} // namespace granwave::calibration
