// Tests of src/scene_loader: a full case parses into the expected typed values; every bad input
// fails with one line naming the file, the key and (for names) the valid choices.
#include "src/build_state.hpp"
#include "src/measured_record.hpp"
#include "src/scene.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <unistd.h>
#include <vector>

namespace granwave {
namespace {

class TempDir {
public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("granwave_test_scene_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file) << text;
    return file;
  }
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

const std::string full_case = R"(
name: demo_packing
seed: 7
packing:
  generate: {count: 500, solid_fraction: 0.3,
             diameter: {distribution: lognormal, min: 40.0e-6, max: 80.0e-6, number_mean: 45.9e-6}}
material: {density: 2465.9, young_modulus: 1.37e11, poisson_ratio: 0.2}
contact:
  normal: hertz
  tangential: {model: mindlin, friction_angle: 0.36}
  rolling: {model: elastic_plastic, rolling_stiffness: 2.46e-6, rolling_friction: 0.4}
  twisting: {model: elastic, twisting_stiffness: 2.46e-6}
damping: {model: cundall, coefficient: 0.2}
integrator: leapfrog
timestep: {estimate: p_wave, fraction: 0.3}
neighbors: {skin: 4.0e-6}
guard: {check_every: 50, energy_growth: 100}
stages:
  - {stage: compress, target_stress: [5e6, 5e6, 6e6], strain_rate: 0.5, tolerance: 0.01, unbalanced_force: 1e-3, damping: 0.2, max_steps: 200000, target_shear_stress: [1e3, -2e3, 0]}
  - {stage: relax, unbalanced_force: 1e-5, damping: 0.9, max_steps: 1e5, relax_method: adaptive, adaptive_below: 2e-4, relax_step_fraction: 0.5}
  - {stage: run, steps: 1000, velocity_gradient: [[0,0,0],[0,0,2.0],[0,0,-1.0]], damping: 0.0}
  - {stage: checkpoint, name: final}
output: {every: 1000, snapshots: xdmf}
)";

TEST(LoadScene, FullCase) {
  TempDir dir;
  const auto file = dir.write("case.yaml", full_case);
  const Scene s = load_scene(file);
  EXPECT_EQ(s.file, file);
  EXPECT_EQ(s.name, "demo_packing");
  EXPECT_EQ(s.seed, 7u);
  const auto& g = std::get<GeneratePacking>(s.packing);
  EXPECT_EQ(g.count, 500);
  EXPECT_EQ(g.solid_fraction, 0.3);
  EXPECT_EQ(g.diameter.distribution, "lognormal");
  EXPECT_EQ(g.diameter.min, 40.0e-6);
  EXPECT_EQ(g.diameter.max, 80.0e-6);
  EXPECT_EQ(g.diameter.number_mean, 45.9e-6);
  EXPECT_EQ(s.material.density, 2465.9);
  EXPECT_EQ(s.material.young_modulus, 1.37e11);
  EXPECT_EQ(s.material.poisson_ratio, 0.2);

  // The scene holds the keys; physics_of derives E* = E / (2 (1 − ν²)), G* = G / (2 (2 − ν))
  // with G = E / (2 (1 + ν)), and tan μ, once.
  const double e = 1.37e11, nu = 0.2;
  EXPECT_TRUE(std::holds_alternative<HertzNormal>(s.normal));
  EXPECT_EQ(std::get<MindlinTangential>(s.tangential).friction_angle, 0.36);
  const Physics physics = physics_of(s);
  const auto& law =
      std::get<ContactLaw<HertzNormal, MindlinTangential, ElasticPlasticRolling, ElasticTwisting>>(
          physics.law);
  EXPECT_DOUBLE_EQ(law.normal.effective_modulus, e / (2 * (1 - nu * nu)));
  const MindlinTangential& t = law.tangential;
  EXPECT_DOUBLE_EQ(t.effective_shear_modulus, e / (2 * (1 + nu)) / (2 * (2 - nu)));
  EXPECT_DOUBLE_EQ(t.friction_coefficient, std::tan(0.36));
  // 8 G* = 2 E / ((1 + ν)(2 − ν)) (SCIENCE §1).
  EXPECT_DOUBLE_EQ(8 * t.effective_shear_modulus, 2 * e / ((1 + nu) * (2 - nu)));
  const auto& r = std::get<ElasticPlasticRolling>(s.rolling);
  EXPECT_EQ(r.rolling_stiffness, 2.46e-6);
  EXPECT_EQ(r.rolling_friction, 0.4);
  EXPECT_EQ(std::get<ElasticTwisting>(s.twisting).twisting_stiffness, 2.46e-6);
  EXPECT_EQ(s.damping, 0.2);
  EXPECT_EQ(s.scheme, IntegratorScheme::leapfrog);
  EXPECT_EQ(s.time_step.estimate, TimeStepEstimate::p_wave);
  EXPECT_EQ(s.time_step.fraction, 0.3);
  EXPECT_EQ(s.skin, 4.0e-6);
  EXPECT_EQ(s.guard.check_every, 50);
  EXPECT_EQ(s.guard.energy_growth, 100.0);
  EXPECT_EQ(s.output.every, 1000);
  EXPECT_EQ(s.output.snapshots, SnapshotFormat::xdmf);

  ASSERT_EQ(s.stages.size(), 4u);
  const auto& c = std::get<CompressStage>(s.stages[0]);
  EXPECT_EQ(c.target_stress, Vec3(5e6, 5e6, 6e6));
  EXPECT_EQ(c.strain_rate, 0.5);
  EXPECT_EQ(c.tolerance, 0.01);
  EXPECT_EQ(c.unbalanced_force, 1e-3);
  EXPECT_EQ(c.damping, 0.2);
  EXPECT_EQ(c.max_steps, 200000);
  EXPECT_EQ(c.target_shear_stress, Vec3(1e3, -2e3, 0.0));
  const auto& x = std::get<RelaxStage>(s.stages[1]);
  EXPECT_EQ(x.unbalanced_force, 1e-5);
  EXPECT_EQ(x.damping, 0.9);
  EXPECT_EQ(x.max_steps, 100000);
  EXPECT_EQ(x.method, RelaxMethod::adaptive);
  EXPECT_EQ(x.adaptive_below, 2e-4);
  EXPECT_EQ(x.step_fraction, 0.5);
  const auto& u = std::get<RunStage>(s.stages[2]);
  EXPECT_EQ(u.steps, 1000);
  EXPECT_EQ(u.velocity_gradient(2, 2), -1.0); // rows of the YAML are rows of L
  EXPECT_EQ(u.velocity_gradient(1, 2), 2.0);
  EXPECT_EQ(u.velocity_gradient(2, 1), 0.0);
  EXPECT_EQ(u.damping, 0.0);
  EXPECT_EQ(std::get<CheckpointStage>(s.stages[3]).name, "final");
}

TEST(LoadScene, MinimalCaseDefaultsAndOtherModels) {
  TempDir dir;
  const auto file = dir.write("case.yaml", R"(
name: m
packing: {generate: {count: 10, diameter: {distribution: list, values: [1.0e-5, 2.0e-5]}}}
material: {density: 1, young_modulus: 1, poisson_ratio: 0}
contact:
  normal: {model: linear, normal_stiffness: 1e5}
  tangential: {model: linear, tangential_stiffness: 8e4}
  rolling: none
  twisting: {model: none}
damping: none
)");
  const Scene s = load_scene(file);
  EXPECT_EQ(s.seed, 0u);
  EXPECT_EQ(std::get<LinearNormal>(s.normal).normal_stiffness, 1e5);
  const auto& t = std::get<LinearTangential>(s.tangential);
  EXPECT_EQ(t.tangential_stiffness, 8e4);
  EXPECT_FALSE(t.friction_angle.has_value()); // no cap
  EXPECT_EQ(derived(t, s.material).friction_coefficient, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::holds_alternative<NoRolling>(s.rolling));
  EXPECT_TRUE(std::holds_alternative<NoTwisting>(s.twisting));
  EXPECT_EQ(s.damping, 0.0);
  EXPECT_EQ(s.skin, 0.0); // the builder picks the default
  EXPECT_EQ(s.scheme, IntegratorScheme::velocity_verlet);
  EXPECT_EQ(s.shear_kinematics, ShearKinematics::contact_point); // the default
  EXPECT_TRUE(s.stages.empty());
  const auto& d = std::get<GeneratePacking>(s.packing).diameter;
  EXPECT_EQ(d.min, 1.0e-5);
  EXPECT_EQ(d.max, 2.0e-5);
  EXPECT_TRUE(d.weights.empty());

  const auto fixed = dir.write("fixed.yaml", R"(
name: f
packing: {generate: {count: 10, diameter: {distribution: uniform, min: 1.0e-5, max: 1.0e-5}}}
material: {density: 1, young_modulus: 1, poisson_ratio: -0.5}
contact: {normal: hertz, tangential: {model: linear, tangential_stiffness: 1, friction_angle: 0.5}}
timestep: {estimate: fixed, value: 1e-9}
stages: []
)");
  const Scene f = load_scene(fixed);
  EXPECT_EQ(physics_of(f).shear_kinematics, ShearKinematics::contact_point);
  const auto packing_file = dir.write("p.txt", "0 0 0 1\n");
  const auto ratcheting_free = dir.write(
      "ratcheting_free.yaml",
      "name: r\npacking: {import: {file: " + packing_file.string() + ", format: yade}}\n" + R"(
material: {density: 1, young_modulus: 1, poisson_ratio: 0.2}
contact: {normal: hertz, tangential: {model: mindlin, friction_angle: 0.5},
          shear_kinematics: ratcheting_free}
)");
  const Scene r = load_scene(ratcheting_free);
  EXPECT_EQ(r.shear_kinematics, ShearKinematics::ratcheting_free);
  EXPECT_EQ(physics_of(r).shear_kinematics, ShearKinematics::ratcheting_free);
  EXPECT_EQ(std::get<ImportPacking>(r.packing).cell_rows, CellRows::matrix_rows);
  EXPECT_EQ(f.time_step.estimate, TimeStepEstimate::fixed);
  EXPECT_EQ(f.time_step.value, 1e-9);
  EXPECT_DOUBLE_EQ(
      derived(std::get<LinearTangential>(f.tangential), f.material).friction_coefficient,
      std::tan(0.5));
  EXPECT_TRUE(std::holds_alternative<NoDamping>(f.normal_damping)); // absent: no damping part

  // Viscous normal damping by restitution; e = 1 (the closed end of (0, 1]) is accepted.
  for (const double e : {0.3, 1.0}) {
    const auto damped = dir.write("damped.yaml", R"(
name: d
packing: {generate: {count: 10, diameter: {distribution: uniform, min: 1.0e-5, max: 1.0e-5}}}
material: {density: 1, young_modulus: 1, poisson_ratio: 0.2}
contact: {normal: hertz, normal_damping: {model: restitution, restitution: )" +
                                                     std::to_string(e) + "}}\n");
    const Scene damped_scene = load_scene(damped);
    const auto& part = std::get<RestitutionDamping>(damped_scene.normal_damping);
    EXPECT_EQ(part.restitution, e);
    // ζ = −ln e/√(π² + ln² e): 0.3579... at e = 0.3, 0 at e = 1.
    const double log_e = std::log(e);
    EXPECT_DOUBLE_EQ(part.damping_ratio, -log_e / std::sqrt(M_PI * M_PI + log_e * log_e));
  }
}

TEST(LoadScene, ImportResolvesRelativePathsAndStoresCellRowsAsColumns) {
  TempDir dir;
  dir.write("p.txt", "0 0 0 1\n");
  const std::string body = R"(
name: i
material: {density: 1, young_modulus: 1, poisson_ratio: 0.2}
contact: {normal: hertz}
packing: {import: {file: p.txt, cell: [[10, 0, 0], [0.5, 10, 0], [0, 0, 10]]}}
)";
  const auto file = dir.write("case.yaml", body);
  const auto old = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  Scene s;
  try {
    s = load_scene(file);
  } catch (...) {
    std::filesystem::current_path(old);
    throw;
  }
  std::filesystem::current_path(old);
  const auto& im = std::get<ImportPacking>(s.packing);
  EXPECT_EQ(im.file, dir.path() / "p.txt");
  ASSERT_TRUE(im.cell.has_value());
  EXPECT_EQ(im.cell->col(1), Vec3(0.5, 10, 0)); // the second row is cell vector b
  EXPECT_EQ(im.cell->col(0), Vec3(10, 0, 0));
  EXPECT_EQ(im.cell_rows, CellRows::cell_vectors); // the default format: granwave

  // From another working directory the relative file is not found: the key and path are named.
  try {
    load_scene(file);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("key 'packing.import.file'"), std::string::npos) << msg;
    EXPECT_NE(msg.find((old / "p.txt").string()), std::string::npos) << msg;
  }
}

// ---- errors --------------------------------------------------------------------------------

// A minimal valid case as ordered top-level sections; a case replaces or removes sections.
const std::vector<std::pair<std::string, std::string>> base_sections = {
    {"name", "t"},
    {"packing",
     "{generate: {count: 10, diameter: {distribution: uniform, min: 1.0e-5, max: 2.0e-5}}}"},
    {"material", "{density: 2500, young_modulus: 1e11, poisson_ratio: 0.2}"},
    {"contact", "{normal: hertz}"},
};

struct ErrorCase {
  std::string label;
  std::map<std::string, std::string> sections; // "" removes a section; new ones are appended
  std::vector<std::string> fragments;          // the message must contain each
};

void PrintTo(const ErrorCase& c, std::ostream* os) {
  *os << c.label;
}

std::string compose(const ErrorCase& c) {
  std::string text;
  std::map<std::string, std::string> rest = c.sections;
  for (const auto& [k, v] : base_sections) {
    auto it = rest.find(k);
    const std::string value = it == rest.end() ? v : it->second;
    if (it != rest.end()) rest.erase(it);
    if (!value.empty()) text += k + ": " + value + "\n";
  }
  for (const auto& [k, v] : rest)
    text += k + ": " + v + "\n";
  return text;
}

const std::string stage_prefix = "[{stage: compress, target_stress: 1e6, ";
const std::string uniform_d = "{generate: {count: 10, diameter: {distribution: uniform, ";

const std::vector<ErrorCase> error_cases = {
    {"unknown_top_key",
     {{"nmae", "x"}},
     {"key 'nmae'", "unknown key", "valid: name, seed, packing"}},
    {"unknown_material_key",
     {{"material", "{densty: 1, young_modulus: 1, poisson_ratio: 0.2}"}},
     {"key 'material.densty'", "valid: density, young_modulus, poisson_ratio"}},
    {"duplicate_key",
     {{"material", "{density: 1, density: 2, young_modulus: 1, poisson_ratio: 0.2}"}},
     {"material.density", "duplicate"}},
    {"unknown_tangential_model",
     {{"contact", "{normal: hertz, tangential: {model: mindlinn}}"}},
     {"key 'contact.tangential.model'", "unknown value 'mindlinn' (valid: mindlin, linear, none)"}},
    {"unknown_tangential_scalar",
     {{"contact", "{normal: hertz, tangential: mindlinn}"}},
     {"key 'contact.tangential'", "'mindlinn' (valid: mindlin, linear, none)"}},
    {"unknown_normal_model", {{"contact", "{normal: hartz}"}}, {"'hartz' (valid: hertz, linear)"}},
    {"unknown_rolling_model",
     {{"contact", "{normal: hertz, rolling: elastic}"}},
     {"contact.rolling", "(valid: elastic_plastic, none)"}},
    {"unknown_twisting_model",
     {{"contact", "{normal: hertz, twisting: plastic}"}},
     {"contact.twisting", "(valid: elastic, none)"}},
    {"restitution_zero",
     {{"contact", "{normal: hertz, normal_damping: {model: restitution, restitution: 0}}"}},
     {"key 'contact.normal_damping.restitution'", "must lie in (0, 1], got '0'"}},
    {"restitution_above_one",
     {{"contact", "{normal: hertz, normal_damping: {model: restitution, restitution: 1.5}}"}},
     {"key 'contact.normal_damping.restitution'", "(0, 1], got '1.5'"}},
    {"restitution_missing",
     {{"contact", "{normal: hertz, normal_damping: restitution}"}},
     {"contact.normal_damping.restitution", "missing"}},
    {"unknown_damping_model",
     {{"contact", "{normal: hertz, normal_damping: tsuji}"}},
     {"contact.normal_damping", "'tsuji' (valid: restitution, none)"}},
    {"unknown_contact_key",
     {{"contact", "{normal: hertz, sliding: none}"}},
     {"key 'contact.sliding'", "valid: normal, tangential, rolling, twisting"}},
    {"unknown_model_parameter",
     {{"contact",
       "{normal: hertz, tangential: {model: linear, tangential_stiffness: 1, stiffness: 2}}"}},
     {"key 'contact.tangential.stiffness'", "model 'linear'",
      "valid: model, tangential_stiffness, friction_angle"}},
    {"hertz_takes_no_stiffness",
     {{"contact", "{normal: {model: hertz, normal_stiffness: 1}}"}},
     {"contact.normal.normal_stiffness", "valid: model)"}},
    {"missing_model_parameter",
     {{"contact", "{normal: linear}"}},
     {"key 'contact.normal.normal_stiffness'", "missing", "model 'linear'"}},
    {"mindlin_needs_friction",
     {{"contact", "{normal: hertz, tangential: mindlin}"}},
     {"contact.tangential.friction_angle", "missing"}},
    {"missing_model_key",
     {{"contact", "{normal: {normal_stiffness: 1}}"}},
     {"contact.normal.model", "missing"}},
    {"slot_wrong_type",
     {{"contact", "{normal: [hertz]}"}},
     {"contact.normal", "valid models: hertz, linear"}},
    {"unknown_damping",
     {{"damping", "{model: viscous, coefficient: 0.1}"}},
     {"key 'damping.model'", "'viscous' (valid: cundall, none)"}},
    {"damping_coefficient_one",
     {{"damping", "{model: cundall, coefficient: 1.0}"}},
     {"damping.coefficient", "[0, 1)", "'1.0'"}},
    {"unknown_integrator",
     {{"integrator", "euler"}},
     {"key 'integrator'", "(valid: velocity_verlet, leapfrog)"}},
    {"unknown_estimate",
     {{"timestep", "{estimate: cfl}"}},
     {"timestep.estimate", "(valid: p_wave, stiffness, fixed)"}},
    {"fixed_needs_value", {{"timestep", "{estimate: fixed}"}}, {"key 'timestep.value'", "missing"}},
    {"fixed_takes_no_fraction",
     {{"timestep", "{estimate: fixed, value: 1e-9, fraction: 0.1}"}},
     {"timestep.fraction", "valid: estimate, value"}},
    {"fraction_zero", {{"timestep", "{fraction: 0}"}}, {"timestep.fraction", "'0'"}},
    {"fraction_above_one",
     {{"timestep", "{fraction: 1.5}"}},
     {"timestep.fraction", "(0, 1]", "'1.5'"}},
    {"density_text",
     {{"material", "{density: abc, young_modulus: 1, poisson_ratio: 0.2}"}},
     {"key 'material.density'", "expected a number, got 'abc'"}},
    {"density_quoted",
     {{"material", "{density: '1', young_modulus: 1, poisson_ratio: 0.2}"}},
     {"material.density", "expected a number"}},
    {"density_list",
     {{"material", "{density: [1], young_modulus: 1, poisson_ratio: 0.2}"}},
     {"material.density", "expected a number, got a list"}},
    {"density_null",
     {{"material", "{density: , young_modulus: 1, poisson_ratio: 0.2}"}},
     {"material.density", "got null"}},
    {"density_nan",
     {{"material", "{density: .nan, young_modulus: 1, poisson_ratio: 0.2}"}},
     {"material.density", "finite", "'.nan'"}},
    {"modulus_inf",
     {{"material", "{density: 1, young_modulus: .inf, poisson_ratio: 0.2}"}},
     {"material.young_modulus", "finite", "'.inf'"}},
    {"modulus_overflow",
     {{"material", "{density: 1, young_modulus: 1e999, poisson_ratio: 0.2}"}},
     {"material.young_modulus", "'1e999'"}},
    {"density_negative",
     {{"material", "{density: -1, young_modulus: 1, poisson_ratio: 0.2}"}},
     {"material.density", "must be > 0, got '-1'"}},
    {"modulus_zero",
     {{"material", "{density: 1, young_modulus: 0, poisson_ratio: 0.2}"}},
     {"material.young_modulus", "must be > 0, got '0'"}},
    {"poisson_half",
     {{"material", "{density: 1, young_modulus: 1, poisson_ratio: 0.5}"}},
     {"material.poisson_ratio", "(-1, 0.5)", "'0.5'"}},
    {"poisson_minus_one",
     {{"material", "{density: 1, young_modulus: 1, poisson_ratio: -1}"}},
     {"material.poisson_ratio", "'-1'"}},
    {"missing_density",
     {{"material", "{young_modulus: 1, poisson_ratio: 0.2}"}},
     {"key 'material.density'", "missing required key"}},
    {"friction_negative",
     {{"contact", "{normal: hertz, tangential: {model: mindlin, friction_angle: -0.1}}"}},
     {"contact.tangential.friction_angle", "[0, pi/2)", "'-0.1'"}},
    {"friction_right_angle",
     {{"contact", "{normal: hertz, tangential: {model: mindlin, friction_angle: 1.5708}}"}},
     {"contact.tangential.friction_angle", "'1.5708'"}},
    {"normal_stiffness_negative",
     {{"contact", "{normal: {model: linear, normal_stiffness: -1}}"}},
     {"contact.normal.normal_stiffness", "'-1'"}},
    {"rolling_stiffness_negative",
     {{"contact", "{normal: hertz, rolling: {model: elastic_plastic, rolling_stiffness: -1, "
                  "rolling_friction: 0.4}}"}},
     {"contact.rolling.rolling_stiffness", "must be >= 0", "'-1'"}},
    {"twisting_stiffness_negative",
     {{"contact", "{normal: hertz, twisting: {model: elastic, twisting_stiffness: -2e-6}}"}},
     {"contact.twisting.twisting_stiffness", "'-2e-6'"}},
    {"missing_name", {{"name", ""}}, {"key 'name'", "missing required key"}},
    {"missing_packing", {{"packing", ""}}, {"key 'packing'", "missing"}},
    {"missing_material", {{"material", ""}}, {"key 'material'", "missing"}},
    {"missing_contact", {{"contact", ""}}, {"key 'contact'", "missing"}},
    {"missing_normal", {{"contact", "{tangential: none}"}}, {"key 'contact.normal'", "missing"}},
    {"name_not_string", {{"name", "{a: 1}"}}, {"key 'name'", "expected a string, got a map"}},
    {"seed_negative", {{"seed", "-3"}}, {"key 'seed'", "'-3'"}},
    {"seed_float", {{"seed", "1.5"}}, {"key 'seed'", "'1.5'"}},
    {"packing_both",
     {{"packing", "{generate: {count: 1}, import: {file: x}}"}},
     {"key 'packing'", "exactly one of generate, import"}},
    {"packing_none", {{"packing", "{}"}}, {"key 'packing'", "exactly one"}},
    {"packing_unknown",
     {{"packing", "{generat: {}}"}},
     {"key 'packing.generat'", "valid: generate, import"}},
    {"count_zero",
     {{"packing",
       "{generate: {count: 0, diameter: {distribution: uniform, min: 1.0e-5, max: 2.0e-5}}}"}},
     {"key 'packing.generate.count'", "'0'"}},
    {"count_negative",
     {{"packing",
       "{generate: {count: -5, diameter: {distribution: uniform, min: 1.0e-5, max: 2.0e-5}}}"}},
     {"packing.generate.count", "'-5'"}},
    {"count_fraction",
     {{"packing",
       "{generate: {count: 1.5, diameter: {distribution: uniform, min: 1.0e-5, max: 2.0e-5}}}"}},
     {"packing.generate.count", "expected an integer, got '1.5'"}},
    {"solid_fraction_high",
     {{"packing", "{generate: {count: 5, solid_fraction: 0.8, diameter: {distribution: uniform, "
                  "min: 1.0e-5, max: 2.0e-5}}}"}},
     {"packing.generate.solid_fraction", "(0, 0.74)", "'0.8'"}},
    {"solid_fraction_zero",
     {{"packing", "{generate: {count: 5, solid_fraction: 0, diameter: {distribution: uniform, min: "
                  "1.0e-5, max: 2.0e-5}}}"}},
     {"packing.generate.solid_fraction", "'0'"}},
    {"diameter_missing",
     {{"packing", "{generate: {count: 5}}"}},
     {"key 'packing.generate.diameter'", "missing"}},
    {"distribution_duplicate",
     {{"packing", uniform_d + "min: 1.0e-5, max: 2.0e-5, distribution: normal}}}"}},
     {"packing.generate.diameter", "duplicate"}},
    {"distribution_unknown_value",
     {{"packing",
       "{generate: {count: 5, diameter: {distribution: normal, min: 1.0e-5, max: 2.0e-5}}}"}},
     {"key 'packing.generate.diameter.distribution'",
      "'normal' (valid: uniform, lognormal, list)"}},
    {"diameter_min_above_max",
     {{"packing", uniform_d + "min: 3.0e-5, max: 2.0e-5}}}"}},
     {"packing.generate.diameter.max", "must be >= min", "'2.0e-5'"}},
    {"diameter_min_negative",
     {{"packing", uniform_d + "min: -1.0e-5, max: 2.0e-5}}}"}},
     {"packing.generate.diameter.min", "'-1.0e-5'"}},
    {"diameter_unknown_key",
     {{"packing", uniform_d + "min: 1.0e-5, max: 2.0e-5, number_mean: 1.5e-5}}}"}},
     {"packing.generate.diameter.number_mean", "distribution 'uniform'",
      "valid: distribution, min, max)"}},
    {"lognormal_mean_outside",
     {{"packing", "{generate: {count: 5, diameter: {distribution: lognormal, min: 4.0e-5, max: "
                  "8.0e-5, number_mean: 9.0e-5}}}"}},
     {"packing.generate.diameter.number_mean", "(min, max)", "'9.0e-5'"}},
    {"lognormal_mean_missing",
     {{"packing",
       "{generate: {count: 5, diameter: {distribution: lognormal, min: 4.0e-5, max: 8.0e-5}}}"}},
     {"packing.generate.diameter.number_mean", "missing"}},
    {"lognormal_mean_unreachable",
     {{"packing", "{generate: {count: 5, diameter: {distribution: lognormal, min: 4.0e-5, max: "
                  "8.0e-5, number_mean: 4.00001e-5}}}"}},
     {"packing.generate.diameter.number_mean", "too close", "'4.00001e-5'"}},
    {"list_weights_length",
     {{"packing", "{generate: {count: 5, diameter: {distribution: list, values: [1.0e-5, 2.0e-5], "
                  "weights: [1]}}}"}},
     {"packing.generate.diameter.weights", "1 weights for 2 values"}},
    {"list_value_zero",
     {{"packing", "{generate: {count: 5, diameter: {distribution: list, values: [1.0e-5, 0]}}}"}},
     {"packing.generate.diameter.values[1]", "'0'"}},
    {"list_weight_negative",
     {{"packing",
       "{generate: {count: 5, diameter: {distribution: list, values: [1.0e-5], weights: [-1]}}}"}},
     {"packing.generate.diameter.weights[0]", "'-1'"}},
    {"import_missing_file",
     {{"packing", "{import: {file: /nonexistent/granwave/p.txt}}"}},
     {"key 'packing.import.file'", "/nonexistent/granwave/p.txt"}},
    {"import_bad_cell",
     {{"packing", "{import: {file: /nonexistent/p.txt, cell: [[1, 0], [0, 1, 0], [0, 0, 1]]}}"}},
     {"key 'packing.import.cell[0]'", "3 numbers"}},
    {"import_bad_format",
     {{"packing", "{import: {file: /nonexistent/p.txt, format: lammps}}"}},
     {"key 'packing.import.format'", "'lammps'", "granwave, yade"}},
    {"shear_kinematics_unknown",
     {{"contact", "{normal: hertz, shear_kinematics: rachet_free}"}},
     {"key 'contact.shear_kinematics'", "'rachet_free'", "contact_point, ratcheting_free"}},
    {"import_degenerate_cell",
     {{"packing", "{import: {file: /nonexistent/p.txt, cell: [[1, 0, 0], [0, 1, 0], [1, 1, 0]]}}"}},
     {"key 'packing.import.cell'", "degenerate"}},
    {"stage_unknown",
     {{"stages", "[{stage: compres}]"}},
     {"key 'stages[0].stage'", "'compres' (valid: compress, relax, run, checkpoint, strain_path)"}},
    {"stage_missing_type", {{"stages", "[{steps: 10}]"}}, {"key 'stages[0].stage'", "missing"}},
    {"stage_unknown_key",
     {{"stages", "[{stage: relax, stepz: 10}]"}},
     {"key 'stages[0].stepz'", "stage 'relax'",
      "valid: stage, unbalanced_force, damping, max_steps"}},
    {"stage_damping_one",
     {{"stages", "[{stage: relax}, {stage: relax, damping: 1.0}]"}},
     {"key 'stages[1].damping'", "[0, 1)", "'1.0'"}},
    {"stage_damping_negative",
     {{"stages", stage_prefix + "damping: -0.1}]"}},
     {"stages[0].damping", "'-0.1'"}},
    {"stage_target_missing",
     {{"stages", "[{stage: compress}]"}},
     {"stages[0].target_stress", "missing"}},
    {"stage_target_two",
     {{"stages", "[{stage: compress, target_stress: [1, 2]}]"}},
     {"stages[0].target_stress", "3 numbers"}},
    {"stage_target_negative",
     {{"stages", "[{stage: compress, target_stress: [1e6, -1e6, 1e6]}]"}},
     {"stages[0].target_stress", "must be > 0"}},
    {"stage_tolerance",
     {{"stages", stage_prefix + "tolerance: 0}]"}},
     {"stages[0].tolerance", "'0'"}},
    {"stage_max_steps",
     {{"stages", stage_prefix + "max_steps: 0}]"}},
     {"stages[0].max_steps", "'0'"}},
    {"stage_target_porosity_range",
     {{"stages", stage_prefix + "target_porosity: 0.2}]"}},
     {"stages[0].target_porosity", "'0.2'", "(0.26, 1)"}},
    {"stage_porosity_tolerance_alone",
     {{"stages", stage_prefix + "porosity_tolerance: 0.002}]"}},
     {"stages[0].porosity_tolerance", "only valid with target_porosity"}},
    {"stage_shear_target_nan",
     {{"stages", stage_prefix + "target_shear_stress: [0, .nan, 0]}]"}},
     {"stages[0].target_shear_stress", "'.nan'"}},
    {"stage_shear_target_two",
     {{"stages", stage_prefix + "target_shear_stress: [0, 0]}]"}},
     {"stages[0].target_shear_stress", "3 numbers"}},
    {"stage_pre_stress_negative",
     {{"stages", stage_prefix + "pre_stress: [-5e6]}]"}},
     {"stages[0].pre_stress[0]", "must be > 0"}},
    {"strain_path_no_points",
     {{"stages", "[{stage: strain_path}]"}},
     {"key 'stages[0]'", "exactly one of turning_points, strain_file"}},
    {"strain_path_no_increment",
     {{"stages", "[{stage: strain_path, turning_points: [0, 0.01]}]"}},
     {"stages[0].increment", "missing"}},
    {"strain_path_strain_above_half",
     {{"stages", "[{stage: strain_path, turning_points: [0, 0.6], increment: 0.1}]"}},
     {"stages[0].turning_points[1]", "[-0.5, 0.5]", "'0.6'"}},
    {"strain_path_file_absent",
     {{"stages", "[{stage: strain_path, strain_file: /nonexistent/obsdata.dat}]"}},
     {"stages[0].strain_file", "no such file '/nonexistent/obsdata.dat'", "measured record"}},
    {"strain_path_checkpoint_off_branch",
     {{"stages", "[{stage: strain_path, turning_points: [0, 0.01, 0.005], increment: 0.001, "
                 "checkpoints: [{branch: 2, axial_strain: 0.002}]}]"}},
     {"stages[0].checkpoints[0].axial_strain", "'0.002'", "not on branch 2"}},
    {"relax_method_unknown",
     {{"stages", "[{stage: relax, relax_method: kinetic}]"}},
     {"key 'stages[0].relax_method'", "'kinetic'", "cundall, adaptive"}},
    {"strain_path_relax_method_unknown",
     {{"stages", "[{stage: strain_path, turning_points: [0, 0.01], increment: 0.001, "
                 "relax_method: fire}]"}},
     {"key 'stages[0].relax_method'", "'fire'", "cundall, adaptive"}},
    {"adaptive_below_without_adaptive",
     {{"stages", "[{stage: relax, adaptive_below: 1e-4}]"}},
     {"key 'stages[0].adaptive_below'", "only valid with relax_method: adaptive"}},
    {"relax_step_fraction_out_of_range",
     {{"stages", "[{stage: relax, relax_step_fraction: 1}]"}},
     {"key 'stages[0].relax_step_fraction'", "'1'"}},
    {"relax_step_fraction_not_positive",
     {{"stages", "[{stage: strain_path, turning_points: [0, 0.01], increment: 0.005, "
                 "relax_step_fraction: 0}]"}},
     {"key 'stages[0].relax_step_fraction'", "'0'"}},
    {"adaptive_below_out_of_range",
     {{"stages", "[{stage: relax, relax_method: adaptive, adaptive_below: 2}]"}},
     {"key 'stages[0].adaptive_below'", "'2'"}},
    {"strain_path_unknown_key",
     {{"stages", "[{stage: strain_path, turning_points: [0, 0.01], increment: 0.001, rate: 1}]"}},
     {"stages[0].rate", "valid: stage, turning_points"}},
    {"packing_checkpoint_absent",
     {{"packing", "{checkpoint: {file: /nonexistent/rv.h5}}"}},
     {"packing.checkpoint.file", "/nonexistent/rv.h5", "run the case that writes it first"}},
    {"stage_run_steps_missing", {{"stages", "[{stage: run}]"}}, {"stages[0].steps", "missing"}},
    {"stage_run_gradient",
     {{"stages", "[{stage: run, steps: 1, velocity_gradient: [[0,0,0],[0,0,0],[0,0,x]]}]"}},
     {"stages[0].velocity_gradient[2][2]", "'x'"}},
    {"stage_checkpoint_name",
     {{"stages", "[{stage: checkpoint, name: a/b}]"}},
     {"stages[0].name", "'a/b'"}},
    {"stage_checkpoint_duplicate",
     {{"stages", "[{stage: checkpoint, name: a}, {stage: checkpoint, name: a}]"}},
     {"stages[1].name", "duplicate"}},
    {"stages_not_list", {{"stages", "{stage: relax}"}}, {"key 'stages'", "expected a list"}},
    {"skin_negative", {{"neighbors", "{skin: -1e-6}"}}, {"key 'neighbors.skin'", "'-1e-6'"}},
    {"neighbors_unknown", {{"neighbors", "{skn: 1e-6}"}}, {"key 'neighbors.skn'", "valid: skin"}},
    {"guard_check_every", {{"guard", "{check_every: 0}"}}, {"guard.check_every", "'0'"}},
    {"guard_unknown",
     {{"guard", "{every: 1}"}},
     {"guard.every", "valid: check_every, energy_growth"}},
    {"output_snapshots",
     {{"output", "{snapshots: vtk}"}},
     {"output.snapshots", "'vtk' (valid: none, xdmf)"}},
    {"output_every_negative", {{"output", "{every: -1}"}}, {"output.every", "'-1'"}},
};

class LoadSceneError : public testing::TestWithParam<ErrorCase> {};

TEST_P(LoadSceneError, NamesFileKeyAndValue) {
  const ErrorCase& c = GetParam();
  TempDir dir;
  const std::string text = compose(c);
  const auto file = dir.write(c.label + ".yaml", text);
  try {
    load_scene(file);
    ADD_FAILURE() << "no InputError for:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << "starts with the file: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    for (const auto& f : c.fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << f << " | " << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, LoadSceneError, testing::ValuesIn(error_cases),
                         [](const testing::TestParamInfo<ErrorCase>& info) {
                           return info.param.label;
                         });

TEST(LoadScene, MalformedYamlAndNonMapTopLevel) {
  TempDir dir;
  for (const auto& [text, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"name: t\nmaterial: {density: 1\n", "YAML error at line"},
           {"name: t\n  bad: indentation\n", "YAML error at line 2"},
           {"- a\n- b\n", "expected a map of keys at the top level, got a list"},
           {"", "expected a map of keys at the top level, got null"}}) {
    const auto file = dir.write("bad.yaml", text);
    try {
      load_scene(file);
      ADD_FAILURE() << "no InputError for " << text;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}

TEST(LoadScene, MissingCaseFile) {
  try {
    load_scene("/nonexistent/granwave/case.yaml");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/granwave/case.yaml: cannot open"),
              std::string::npos)
        << e.what();
  }
}

// The measured record (obsdata.dat format): bad rows name file, line and value.
TEST(LoadScene, StrainFileRowsAreChecked) {
  TempDir dir;
  const std::string base = compose({"x", {}, {}});
  for (const auto& [rows, fragments] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           // A missing column (the record's own tab layout, trailing tabs included).
           {"#\te_a\tp\tq\tn\n0\t5.6\t1.8\t0.39\t\t\n0.01\t7\t3\t\t\n",
            {"data.dat:3:", "expected 4 columns", "got 3", "'0.01 7 3'"}},
           // Rows with differing column counts: the first one that differs is named.
           {"0 5.6 1.8 0.39\n0.005 6 2.5 0.389\n0.01 7 3 0.38 0.1\n",
            {"data.dat:3:", "got 5", "'0.01 7 3 0.38 0.1'"}},
           {"0 5.6 1.8 0.39 1\n", {"data.dat:1:", "got 5"}},
           {"0 5.6 1.8 0.39\n0.01 7 abc 0.38\n", {"data.dat:2:", "column 3", "'abc'"}},
           {"0 5.6 1.8 0.39\n0.01 7 3.1x 0.38\n", {"data.dat:2:", "column 3", "'3.1x'"}},
           {"0 5.6 1.8 0.39\n0.01 nan 3 0.38\n", {"data.dat:2:", "column 2", "'nan'"}},
           {"0 5.6 1.8 0.39\n0.7 7 3 0.38\n", {"data.dat:2:", "above 50 %", "'0.7'"}},
           {"0 5.6 1.8 0.39\n-0.51 7 3 0.38\n", {"data.dat:2:", "above 50 %", "'-0.51'"}}}) {
    const auto data = dir.write("data.dat", rows);
    const auto file = dir.write(
        "c.yaml", base + "stages: [{stage: strain_path, strain_file: " + data.string() + "}]\n");
    try {
      load_scene(file);
      ADD_FAILURE() << "no InputError for " << rows;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_NE(msg.find("stages[0].strain_file"), std::string::npos) << msg;
      for (const auto& f : fragments)
        EXPECT_NE(msg.find(f), std::string::npos) << f << " | " << msg;
    }
  }
}

TEST(LoadScene, StrainPathFromTurningPointsAndFile) {
  TempDir dir;
  const std::string base = compose({"x", {}, {}});
  const Scene s = load_scene(dir.write(
      "t.yaml", base + "stages: [{stage: strain_path, turning_points: [0, 0.01, 0.004], "
                       "increment: 0.004, checkpoints: [{branch: 1, axial_strain: 0.001}]}]\n"));
  const auto& p = std::get<StrainPathStage>(s.stages[0]);
  // 0 → 0.01 in 3 equal steps, 0.01 → 0.004 in 2, plus the inserted checkpoint strain.
  const std::vector<double> expect = {0.0, 0.001, 0.01 / 3, 0.02 / 3, 0.01, 0.007, 0.004};
  ASSERT_EQ(p.points.size(), expect.size());
  for (std::size_t k = 0; k < expect.size(); ++k)
    EXPECT_NEAR(p.points[k], expect[k], 1e-15);
  EXPECT_EQ(p.checkpoints.at(0).name, "state_b1_e0.0010");

  const auto data =
      dir.write("d.dat", "# e_a p q n\n1e-7 5.5873 1.79 0.391\n0.0005 6.1 2.9 0.3907\n");
  const Scene f = load_scene(dir.write(
      "f.yaml", base + "stages: [{stage: strain_path, strain_file: " + data.string() + "}]\n"));
  const auto& q = std::get<StrainPathStage>(f.stages[0]);
  ASSERT_EQ(q.points.size(), 2u);
  EXPECT_EQ(q.points[0], 0.0);
  EXPECT_NEAR(q.points[1], 0.0005 - 1e-7, 1e-18);
  EXPECT_EQ(q.compare_file, data);
  const auto record = read_measured_record(data);
  EXPECT_DOUBLE_EQ(record.at(0).mean_stress, 5.5873e6); // MPa → Pa
}

TEST(LoadScene, GlassBeadCasesLoad) {
  const Scene rv = load_scene("cases/glass_beads/rv.yaml");
  const auto& c = std::get<CompressStage>(rv.stages.at(0));
  EXPECT_EQ(c.target_porosity, 0.391);
  EXPECT_EQ(c.target_stress, Vec3(4.99e6, 4.99e6, 6.78e6));
  if (!std::filesystem::exists("out/glass_beads_rv/rv.h5"))
    GTEST_SKIP() << "out/glass_beads_rv/rv.h5 absent (run cases/glass_beads/rv.yaml): "
                    "oedometer.yaml not loaded";
  const Scene oe = load_scene("cases/glass_beads/oedometer.yaml");
  EXPECT_EQ(std::get<StrainPathStage>(oe.stages.at(0)).checkpoints.size(), 4u);
  if (!std::filesystem::exists("../shared/data/glass_beads_oedometer/obsdata.dat"))
    GTEST_SKIP() << "../shared/data/glass_beads_oedometer/obsdata.dat absent: "
                    "oedometer_record.yaml not loaded";
  const Scene rec = load_scene("cases/glass_beads/oedometer_record.yaml");
  const auto& path = std::get<StrainPathStage>(rec.stages.at(0));
  // The record's 101 strain points, none of them a probe strain, plus the 4 probe checkpoints.
  EXPECT_EQ(path.points.size(), 101u + 4u);
  EXPECT_EQ(path.points.front(), 0.0);
  EXPECT_EQ(strain_path_branches(path.points).back(), 4);
}

TEST(LoadScene, DemoCaseLoads) {
  // The shipped demo (tests run from the repository root).
  const Scene s = load_scene("cases/demo/periodic_packing.yaml");
  EXPECT_EQ(s.material.density, 2465.9);
  EXPECT_FALSE(s.stages.empty());
  EXPECT_TRUE(std::holds_alternative<CheckpointStage>(s.stages.back()));
}

} // namespace
} // namespace granwave
