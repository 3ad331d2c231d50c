// Tests of src/protocol: the oedometric strain path keeps the lateral strains exactly zero, hits
// h_zz = h0 (1 − e_a) to round-off at every increment, records only relaxed rows and writes the
// (branch, e_a) checkpoints; the compress servo drives the shear stresses to their targets;
// lowering the friction during compression densifies the packing and the friction tuning moves
// the porosity to its target. Small packings (≤ 200 spheres).
#include "src/build_state.hpp"
#include "src/protocol.hpp"
#include "src/scene.hpp"
#include "src/timestep.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <tuple>
#include <unistd.h>
#include <vector>

namespace granwave {
namespace {

std::filesystem::path write_case(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("granwave_test_protocol_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file) << text;
  return file;
}

const std::string head = R"(
name: t
seed: 11
packing:
  generate: {count: 150, solid_fraction: 0.3,
             diameter: {distribution: lognormal, min: 40.0e-6, max: 80.0e-6, number_mean: 45.9e-6}}
material: {density: 2465.9, young_modulus: 1.37e11, poisson_ratio: 0.2}
contact:
  normal: hertz
  tangential: {model: mindlin, friction_angle: 0.36}
  rolling: {model: elastic_plastic, rolling_stiffness: 2.46e-6, rolling_friction: 0.4}
  twisting: {model: elastic, twisting_stiffness: 2.46e-6}
damping: {model: cundall, coefficient: 0.2}
timestep: {estimate: p_wave, fraction: 0.3}
neighbors: {skin: 4.0e-6}
)";

const std::string compress_stage =
    "  - {stage: compress, target_stress: 5.0e6, tolerance: 0.02, unbalanced_force: 1e-3, "
    "strain_rate: 1e4, damping: 0.2, max_steps: 100000}\n";

// A compressed, relaxed packing shared by the strain-path tests.
const Simulation& compressed() {
  static const Simulation sim = [] {
    const Scene s = load_scene(write_case(
        "compress.yaml",
        head + "stages:\n" + compress_stage +
            "  - {stage: relax, unbalanced_force: 1e-4, damping: 0.9, max_steps: 100000}\n"));
    std::ostringstream log;
    Simulation out = build_simulation(s, log);
    run_protocol(s, out, 0, ProtocolObserver{}, log);
    return out;
  }();
  return sim;
}

struct Row {
  Mat3 h;
  double ratio;
  PathPoint at;
};

TEST(StrainPath, LateralStrainZeroHeightExactRowsRelaxedCheckpoints) {
  const Scene s = load_scene(write_case("path.yaml", head + R"(stages:
  - stage: strain_path
    turning_points: [0.0, 0.002, 0.001, 0.0015]
    increment: 5.0e-4
    unbalanced_force: 1.0e-4
    strain_rate: 5.0e3
    checkpoints:
      - {branch: 1, axial_strain: 0.0003}
      - {branch: 3, axial_strain: 0.001}
      - {branch: 2, axial_strain: 0.0015}
)"));
  const auto& path = std::get<StrainPathStage>(s.stages[0]);
  // 4 up + 2 down + 1 up, plus the inserted 0.0003 (0.0015 on branch 2 is a point already).
  ASSERT_EQ(path.points.size(), 1u + 5 + 2 + 1);

  Simulation sim = compressed();
  const Mat3 h0 = sim.state.cell.h;
  std::vector<Row> rows;
  std::vector<std::string> checkpoints;
  ProtocolObserver obs;
  obs.on_row = [&](const std::string&, const State& st, const Measures& m, const PathPoint& at) {
    rows.push_back({st.cell.h, m.unbalanced_force_ratio, at});
  };
  obs.on_checkpoint = [&](const std::string& name, const State&) { checkpoints.push_back(name); };
  std::ostringstream log;
  const auto results = run_protocol(s, sim, 0, obs, log);
  EXPECT_TRUE(results.at(0).converged) << log.str();

  ASSERT_EQ(rows.size(), path.points.size());
  const std::vector<int> branch = strain_path_branches(path.points);
  for (std::size_t q = 0; q < rows.size(); ++q) {
    const Row& r = rows[q];
    // L_xx = L_yy = 0 exactly: the lateral cell vectors do not change by a single bit.
    EXPECT_EQ(r.h(0, 0), h0(0, 0)) << q;
    EXPECT_EQ(r.h(1, 1), h0(1, 1)) << q;
    EXPECT_EQ(r.h.col(0), h0.col(0)) << q;
    EXPECT_EQ(r.h.col(1), h0.col(1)) << q;
    const double target = h0(2, 2) * (1.0 - path.points[q]);
    EXPECT_NEAR(r.h(2, 2), target, 1e-15 * h0(2, 2)) << q;
    EXPECT_LT(r.ratio, 1e-4) << q;
    EXPECT_NEAR(r.at.axial_strain, path.points[q], 1e-15) << q;
    EXPECT_EQ(r.at.branch, branch[q]) << q;
  }
  EXPECT_EQ(checkpoints,
            (std::vector<std::string>{"state_b1_e0.0003", "state_b2_e0.0015", "state_b3_e0.0010"}));
}

// The servo with target_shear_stress drives the shear stresses of a sheared packing to zero;
// without it they stay. The packing is first sheared at a fixed rate (ε_xz, ε_yz, ε_xy of a few
// 1e-4), which leaves shear stresses above 5 % of p (checked); 0.01 is the stage's tolerance
// relative to the mean target, the servo's own stop criterion.
TEST(CompressServo, ShearStressesDrivenToTheTarget) {
  const std::string shear_run = "  - {stage: run, steps: 2000, damping: 0.2, velocity_gradient: "
                                "[[0, 1.0e2, 2.0e2], [1.0e2, 0, -1.5e2], [2.0e2, -1.5e2, 0]]}\n";
  const std::string servo =
      "  - {stage: compress, target_stress: [4.0e6, 4.0e6, 5.0e6], tolerance: 0.01, "
      "unbalanced_force: 1e-3, strain_rate: 1e4, damping: 0.2, max_steps: 100000";
  const auto shear_stress = [](const Mat3& sigma) {
    return Vec3(0.5 * (sigma(1, 2) + sigma(2, 1)), 0.5 * (sigma(0, 2) + sigma(2, 0)),
                0.5 * (sigma(0, 1) + sigma(1, 0)));
  };
  const double tolerance = 0.01 * (4.0e6 + 4.0e6 + 5.0e6) / 3.0;
  for (const bool controlled : {false, true}) {
    const Scene s = load_scene(
        write_case("shear.yaml", head + "stages:\n" + shear_run + servo +
                                     (controlled ? ", target_shear_stress: 0.0}\n" : "}\n")));
    Simulation sim = compressed();
    std::ostringstream log;
    std::vector<Vec3> shear; // after the shear run, after the servo
    ProtocolObserver obs;
    obs.on_stage_done = [&](std::size_t, const State& st) {
      shear.push_back(shear_stress(measure(st).stress));
    };
    const auto results = run_protocol(s, sim, 0, obs, log);
    ASSERT_EQ(shear.size(), 2u);
    // The test would pass trivially without a sheared start.
    EXPECT_GT(shear[0].cwiseAbs().maxCoeff(), 5.0 * tolerance) << shear[0].transpose();
    const Measures m = measure(sim.state);
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(m.stress(a, a), a == 2 ? 5.0e6 : 4.0e6, 0.01 * 5.0e6) << a;
    EXPECT_TRUE(results.at(1).converged) << log.str();
    if (controlled) {
      EXPECT_LT(shear[1].cwiseAbs().maxCoeff(), tolerance) << shear[1].transpose();
    } else {
      // The diagonal servo leaves most of the shear stress where it was.
      EXPECT_GT(shear[1].cwiseAbs().maxCoeff(), 2.0 * tolerance) << shear[1].transpose();
    }
  }
}

double compressed_porosity(double friction_angle) {
  const Scene s = load_scene(write_case("c.yaml", head + "stages:\n" + compress_stage));
  std::ostringstream log;
  Simulation sim = build_simulation(s, log);
  set_friction_coefficient(sim.physics.law, std::tan(friction_angle));
  run_protocol(s, sim, 0, ProtocolObserver{}, log);
  return measure(sim.state).porosity;
}

TEST(FrictionTuning, SetAndReadFriction) {
  Physics ph;
  ph.law =
      compose_contact_law(HertzNormal{1.0}, MindlinTangential{1.0, 0.5}, NoRolling{}, NoTwisting{});
  EXPECT_EQ(friction_coefficient(ph.law), 0.5);
  set_friction_coefficient(ph.law, 0.1);
  EXPECT_EQ(friction_coefficient(ph.law), 0.1);
  ph.law = compose_contact_law(HertzNormal{1.0}, NoTangential{}, NoRolling{}, NoTwisting{});
  EXPECT_TRUE(std::isnan(friction_coefficient(ph.law)));
}

TEST(FrictionTuning, LowerFrictionDensifiesAndTuningHitsTarget) {
  // 0.05 rad, not 0: a frictionless compression runs to max_steps (it never settles).
  const double n_low = compressed_porosity(0.05);
  const double n_high = compressed_porosity(0.36);
  // Monotone relation the tuning relies on.
  EXPECT_LT(n_low + 0.005, n_high) << n_low << " " << n_high;

  const double target = 0.5 * (n_low + n_high);
  const Scene s = load_scene(write_case(
      "tune.yaml", head +
                       "stages:\n  - {stage: compress, target_stress: 5.0e6, tolerance: 0.02, "
                       "unbalanced_force: 1e-3, strain_rate: 1e4, damping: 0.2, max_steps: 100000, "
                       "target_porosity: " +
                       std::to_string(target) +
                       ", porosity_tolerance: 0.003, "
                       "friction_angle: 0.36, max_trials: 6}\n"));
  std::ostringstream log;
  Simulation sim = build_simulation(s, log);
  const auto results = run_protocol(s, sim, 0, ProtocolObserver{}, log);
  const double n = measure(sim.state).porosity;
  EXPECT_LT(std::abs(n - target), 0.003) << log.str();
  EXPECT_TRUE(results.at(0).converged) << log.str();
  // The first trial (the scene's friction) is too loose: the search steps down along the secant
  // and brackets the target without the frictionless trial, whose servo passes never settle.
  EXPECT_EQ(log.str().find("mu_c 0 rad"), std::string::npos) << log.str();
  // The scene's friction is restored.
  EXPECT_DOUBLE_EQ(friction_coefficient(sim.physics.law), std::tan(0.36));
}

// Below the frictionless packing (first trial at μ_c = 0) and above the packing at the scene's
// friction (first trial at 0.36 rad): one trial each tells the target cannot be reached.
TEST(FrictionTuning, UnreachableTargetIsOneLineError) {
  for (const auto& [porosity, first, fragment] : {std::tuple{"0.27", "0.0", "densest packing"},
                                                  std::tuple{"0.6", "0.36", "loosest packing"}}) {
    const Scene s = load_scene(
        write_case("unreach.yaml",
                   head +
                       "stages:\n  - {stage: compress, target_stress: 5.0e6, tolerance: 0.02, "
                       "unbalanced_force: 1e-3, strain_rate: 1e4, damping: 0.2, max_steps: 100000, "
                       "target_porosity: " +
                       porosity + ", friction_angle: " + first + "}\n"));
    std::ostringstream log;
    Simulation sim = build_simulation(s, log);
    try {
      run_protocol(s, sim, 0, ProtocolObserver{}, log);
      ADD_FAILURE() << "no InputError for target_porosity " << porosity;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("unreach.yaml: key 'stages[0].target_porosity': " + std::string(porosity) +
                         " is not reachable"),
                std::string::npos)
          << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_EQ(log.str().find("friction trial 2"), std::string::npos) << log.str();
    }
  }
}

// Load, unload: seven relaxed rows on the compressed packing; `keys` are added to the stage.
Scene short_path(const std::string& name, const std::string& keys) {
  return load_scene(write_case(name + ".yaml", head + R"(stages:
  - stage: strain_path
    turning_points: [0.0, 0.002, 0.001]
    increment: 5.0e-4
    strain_rate: 1.0e3
    unbalanced_force: 1.0e-5
)" + keys));
}

// relax_method adaptive against the damped relaxation (cundall) on the same packing and path: the
// recorded p and q of every row agree, every row meets the one criterion (force and torque
// ratios below the stage's 1e-5), and the relaxation takes fewer steps. Both methods strain
// alike (the straining steps are the same), so the step difference is the relaxation's.
TEST(Relaxation, AdaptiveMatchesCundallOnAPathInFewerSteps) {
  const auto run = [](const std::string& method) {
    const Scene s = short_path("relax_" + method, "    relax_method: " + method + "\n");
    Simulation sim = compressed();
    std::vector<Measures> rows;
    ProtocolObserver obs;
    obs.on_row = [&](const std::string&, const State&, const Measures& m, const PathPoint&) {
      rows.push_back(m);
    };
    std::ostringstream log;
    const auto results = run_protocol(s, sim, 0, obs, log);
    EXPECT_TRUE(results.at(0).converged) << log.str();
    return std::pair{rows, results.at(0).steps};
  };
  const auto [damped, damped_steps] = run("cundall");
  const auto [adaptive, adaptive_steps] = run("adaptive");
  ASSERT_EQ(damped.size(), 7u);
  ASSERT_EQ(adaptive.size(), damped.size());
  for (std::size_t q = 0; q < damped.size(); ++q) {
    EXPECT_TRUE(is_balanced(adaptive[q], 1e-5)) << q << ": " << adaptive[q].unbalanced_force_ratio
                                                << " " << adaptive[q].unbalanced_torque_ratio;
    // 1e-3: issue 17's bound on the recorded stresses. A relaxation stopped at a ratio of 1e-5
    // is not a unique state: on the 1,000-sphere glass-bead path the damped relaxation itself
    // moves q by up to 8.4e-4 (relative) when only its check interval changes (25 to 200 steps)
    // and by 1.3e-3 when relaxed to 1e-6; the adaptive method stays within 5.9e-4 to 8.4e-4 on
    // three such paths (cases/README.md), and within 3e-4 on this one.
    EXPECT_NEAR(adaptive[q].mean_stress, damped[q].mean_stress, 1e-3 * damped[q].mean_stress) << q;
    EXPECT_NEAR(adaptive[q].deviatoric_stress, damped[q].deviatoric_stress,
                1e-3 * damped[q].deviatoric_stress)
        << q;
  }
  EXPECT_LT(adaptive_steps, damped_steps);
}

// relax_step_fraction against the scene's time step on the same packing and path: the recorded
// p and q agree within issue 17's 1e-3, every row meets the criterion, the straining is the
// same (equal steps, the same h_zz to the bit: the scene's Δt is back after every relaxation)
// and the relaxation takes fewer steps; the scene's time step is the simulation's afterwards.
TEST(Relaxation, LargerStepMatchesTheSceneStepOnAPathInFewerSteps) {
  const auto run = [](const std::string& name, const std::string& keys) {
    const Scene s = short_path("relax_step_" + name, keys);
    Simulation sim = compressed();
    const double scene_step = sim.physics.time_step;
    std::vector<Measures> rows;
    std::vector<double> heights;
    ProtocolObserver obs;
    obs.on_row = [&](const std::string&, const State& st, const Measures& m, const PathPoint&) {
      rows.push_back(m);
      heights.push_back(st.cell.h(2, 2));
    };
    std::ostringstream log;
    const auto results = run_protocol(s, sim, 0, obs, log);
    EXPECT_TRUE(results.at(0).converged) << log.str();
    EXPECT_EQ(sim.physics.time_step, scene_step);
    return std::tuple{rows, heights, results.at(0).steps, log.str()};
  };
  const auto [scene, scene_heights, scene_steps, scene_log] = run("scene", "");
  const auto [larger, larger_heights, larger_steps, larger_log] =
      run("larger", "    relax_step_fraction: 0.5\n");
  ASSERT_EQ(scene.size(), 7u);
  ASSERT_EQ(larger.size(), scene.size());
  for (std::size_t q = 0; q < scene.size(); ++q) {
    EXPECT_EQ(larger_heights[q], scene_heights[q]) << q;
    EXPECT_TRUE(is_balanced(larger[q], 1e-5)) << q << ": " << larger[q].unbalanced_force_ratio;
    // 1e-3: issue 17's bound; the spread of the damped relaxation itself is of that order (see
    // AdaptiveMatchesCundallOnAPathInFewerSteps). Measured here: p within 5e-5, q 3e-4.
    EXPECT_NEAR(larger[q].mean_stress, scene[q].mean_stress, 1e-3 * scene[q].mean_stress) << q;
    EXPECT_NEAR(larger[q].deviatoric_stress, scene[q].deviatoric_stress,
                1e-3 * scene[q].deviatoric_stress)
        << q;
  }
  const auto straining = [](const std::string& log) {
    const auto end = log.find(" steps straining");
    if (end == std::string::npos) return std::string();
    const auto begin = log.rfind(' ', end - 1) + 1;
    return log.substr(begin, end - begin);
  };
  EXPECT_FALSE(straining(scene_log).empty()) << scene_log;
  EXPECT_EQ(straining(larger_log), straining(scene_log));
  // The p_wave step is ~13× below 2/ω_max on such packings: half of it is > 5× the scene's.
  EXPECT_LT(2 * larger_steps, scene_steps);
}

// Stopped early, the Lanczos estimate's θ + residual stays above the converged ω_max², so the
// 30-iteration step of relax_step_fraction is below the converged 2/ω_max, on the dense packing.
TEST(Relaxation, EarlyStoppedStiffnessEstimateIsOnTheSafeSide) {
  const Simulation& sim = compressed();
  const double converged = stiffness_time_step(sim.state, sim.physics.law);
  ASSERT_TRUE(std::isfinite(converged));
  for (const int iterations : {5, 10, 20, 30, 60})
    EXPECT_LE(stiffness_time_step(sim.state, sim.physics.law, iterations), converged) << iterations;
  // The relaxation's step: a multiple of the scene's step/32 within one such quantum below
  // fraction × the converged estimate, or the scene's step where that is larger.
  const double scene = sim.physics.time_step;
  const double step = relaxation_time_step(sim.state, sim.physics.law, scene, 0.5);
  EXPECT_LE(step, 0.5 * converged);
  EXPECT_GT(step, 0.5 * converged - scene / 32.0);
  EXPECT_NEAR(32.0 * step / scene, std::round(32.0 * step / scene), 1e-9);
  EXPECT_EQ(relaxation_time_step(sim.state, sim.physics.law, 0.6 * converged, 0.5),
            0.6 * converged);
  // With a wall the scene's step: the estimate has no wall contacts.
  State walled = sim.state;
  walled.walls.push_back(Wall{});
  EXPECT_EQ(relaxation_time_step(walled, sim.physics.law, scene, 0.5), scene);
  // And not far below it, or the relaxation would gain little (measured: 0.98 of it after 5
  // iterations, 1.0 after 20).
  EXPECT_GT(stiffness_time_step(sim.state, sim.physics.law, 30), 0.5 * converged);
}

// A relax stage with relax_method adaptive, stopped between every few blocks and resumed from
// where it stood (the State and the stage's progress, as granwave run saves them), ends in the
// same bits as the uninterrupted stage, and meets its criterion. The run stage before it leaves
// the packing well above adaptive_below, so both kinds of block are crossed.
// With relax_step_fraction, each block's time step is the state's too: the same holds.
class RelaxStageResume : public testing::TestWithParam<std::string> {};

TEST_P(RelaxStageResume, ResumesBitIdentically) {
  const Scene s = load_scene(write_case("relax_resume.yaml", head + R"(stages:
  - {stage: run, steps: 300, damping: 0.2, velocity_gradient: [[0, 0, 0], [0, 0, 0], [0, 0, -2.0e3]]}
  - {stage: relax, unbalanced_force: 1.0e-6, damping: 0.9, max_steps: 100000, check_every: 50,
     )" + GetParam() + R"(}
)"));
  std::ostringstream log;
  Simulation straight = compressed();
  std::vector<double> start_ratio;
  ProtocolObserver first;
  first.on_stage_done = [&](std::size_t k, const State& st) {
    if (k == 0) start_ratio.push_back(measure(st).unbalanced_force_ratio);
  };
  const auto results = run_protocol(s, straight, 0, first, log);
  ASSERT_EQ(start_ratio.size(), 1u);
  EXPECT_GT(start_ratio[0], 3.0e-4); // the default adaptive_below: damped blocks first
  EXPECT_TRUE(results.at(1).converged) << log.str();
  EXPECT_TRUE(is_balanced(measure(straight.state), 1e-6));

  Simulation resumed = compressed();
  int calls = 0, stops = 0;
  ProtocolObserver obs;
  obs.stop_requested = [&] { return ++calls % 3 == 0; };
  std::size_t stage = 0;
  StageProgress progress;
  while (true) {
    try {
      run_protocol(s, resumed, stage, obs, log, progress);
      break;
    } catch (const Interrupted& e) {
      ASSERT_TRUE(e.resumable);
      ++stops;
      stage = e.stage_index;
      progress = e.progress;
    }
  }
  EXPECT_GT(stops, 3);
  EXPECT_EQ(resumed.state.step, straight.state.step);
  const Particles& a = straight.state.particles;
  const Particles& b = resumed.state.particles;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.position[k], b.position[k]) << k;
    ASSERT_EQ(a.velocity[k], b.velocity[k]) << k;
    ASSERT_EQ(a.angular_velocity[k], b.angular_velocity[k]) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Relaxation, RelaxStageResume,
                         testing::Values("relax_method: adaptive",
                                         "relax_method: adaptive, relax_step_fraction: 0.5",
                                         "relax_step_fraction: 0.5"));

} // namespace
} // namespace granwave
