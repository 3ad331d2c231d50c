// A scene (case file) parsed once into typed, validated structs. Key names equal the YAML keys
// of cases/*.yaml; all values SI. Nothing downstream reads YAML.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "contact_law.hpp"
#include "physics.hpp"

namespace granwave {

// Bad input: one line naming file, key and value. The CLI maps it to exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Material {
  double density = 0.0;        // ρ_s [kg/m³]
  double young_modulus = 0.0;  // E_c [Pa]
  double poisson_ratio = 0.0;  // ν_c [-]
};

struct DiameterDistribution {
  // `uniform`: uniform in [min, max]; `lognormal`: log-normal truncated to [min, max] whose
  // truncated number mean equals number_mean; `list`: values with weights (number fractions).
  std::string distribution = "uniform";
  double min = 0.0;           // [m]
  double max = 0.0;           // [m]
  double number_mean = 0.0;   // [m], lognormal only
  std::vector<double> values;   // [m], list only
  std::vector<double> weights;  // [-], list only
};

struct GeneratePacking {
  std::int64_t count = 0;               // number of spheres
  DiameterDistribution diameter;
  double solid_fraction = 0.3;          // initial (loose) solid fraction [-]
};

struct ImportPacking {
  std::filesystem::path file;  // text rows `x y z r` [m], optional 3 rows of cell vectors first
  std::optional<Mat3> cell;    // cell vectors (columns) [m] when not in the file
};

struct TimeStepSettings {
  std::string estimate = "p_wave";  // p_wave | stiffness | fixed
  double fraction = 0.1;            // Δt = fraction × estimate [-]
  double value = 0.0;               // Δt [s] when estimate = fixed
};

struct GuardSettings {
  std::int64_t check_every = 100;  // steps between checks
  double energy_growth = 1.0e3;    // stop when E_kin exceeds this × (energy budget) [-]
};

struct CompressStage {
  Vec3 target_stress = Vec3::Zero();  // σ_xx, σ_yy, σ_zz targets [Pa], compression positive
  double strain_rate = 0.0;           // max |ε̇| of the servo [1/s]; 0 picks one from Δt
  double tolerance = 0.01;            // relative stress error to stop [-]
  double unbalanced_force = 1.0e-3;   // ratio to stop [-]
  std::optional<double> damping;      // λ during the stage [-]
  std::int64_t max_steps = 1000000;
};

struct RelaxStage {
  double unbalanced_force = 1.0e-5;  // stop when the ratio falls below [-]
  std::optional<double> damping;     // λ during the stage [-]
  std::int64_t max_steps = 1000000;
};

struct RunStage {
  std::int64_t steps = 0;
  Mat3 velocity_gradient = Mat3::Zero();  // L of the cell during the stage [1/s]
  std::optional<double> damping;
};

struct CheckpointStage {
  std::string name;  // file name (in the output folder) without extension
};

using Stage = std::variant<CompressStage, RelaxStage, RunStage, CheckpointStage>;

struct OutputSettings {
  std::int64_t every = 0;            // steps between rows of the time series; 0: end of stages
  std::string snapshots = "none";    // none | xdmf (snapshot at the end of every stage)
};

struct Scene {
  std::filesystem::path file;  // the case file it came from
  std::string name;
  std::uint64_t seed = 0;
  std::variant<GeneratePacking, ImportPacking> packing;
  Material material;
  NormalPart normal = HertzNormal{0.0};
  TangentialPart tangential = NoTangential{};
  RollingPart rolling = NoRolling{};
  TwistingPart twisting = NoTwisting{};
  double damping = 0.0;  // Cundall λ of the scene [-]; stages may override
  IntegratorScheme scheme = IntegratorScheme::velocity_verlet;
  TimeStepSettings time_step;
  double skin = 0.0;     // Verlet skin [m]; 0: 0.1 × smallest diameter... set by loader
  GuardSettings guard;
  std::vector<Stage> stages;
  OutputSettings output;
};

// Parses and validates a case file. Throws InputError naming file, key and value.
Scene load_scene(const std::filesystem::path& file);

}  // namespace granwave
