// Benchmark packing: the glass-bead state at 5 MPa (dense, Z ≈ 6), made once and cached as a
// packing text file with a provenance file next to it.
#include "app/bench_packing.hpp"

#include "granwave_version.hpp"
#include "src/integrator.hpp"
#include "src/packing.hpp"
#include "src/protocol.hpp"
#include "src/results_writer.hpp"
#include "src/stress.hpp"

#include <chrono>
#include <cmath>
#include <ostream>
#include <sstream>

namespace granwave::app {
namespace {

// The friction angle of the compression to 5 MPa [rad]. The published glass-bead workflow
// compresses with a lowered friction and restores the real one at the target (cases/glass_beads/
// rv.yaml): on the 1,000-sphere RV μ_c 0.072 gives n 0.386. A fixed μ_c (no tuning trials)
// keeps the preparation to one compression; 0.06 lands in the RV's range n ≈ 0.37–0.39.
constexpr double compaction_friction_angle = 0.06;

CompressStage servo_to_5_mpa(double tolerance, double unbalanced_force, std::int64_t max_steps) {
  CompressStage c;
  c.target_stress = Vec3::Constant(5e6);
  c.tolerance = tolerance;
  c.unbalanced_force = unbalanced_force;
  c.strain_rate = 1e4; // as the glass-bead RV [1/s]
  c.max_steps = max_steps;
  return c;
}

} // namespace

Scene bench_scene() {
  Scene s;
  s.name = "bench";
  s.seed = 2024;
  GeneratePacking g;
  g.count = 2000;
  g.diameter.distribution = "lognormal";
  g.diameter.min = 40e-6;
  g.diameter.max = 80e-6;
  g.diameter.number_mean = 45.9e-6;
  g.solid_fraction = 0.3;
  s.packing = g;
  s.material = {2465.9, 1.37e11, 0.2};
  s.normal = HertzNormal{}; // E*, G*, tan μ are derived by physics_of
  s.tangential = MindlinTangential{.friction_angle = 0.36};
  s.rolling = ElasticPlasticRolling{2.46e-6, 0.4};
  s.twisting = ElasticTwisting{2.46e-6};
  s.damping = 0.2;
  s.time_step = {TimeStepEstimate::p_wave, 0.3, 0.0};
  s.skin = 4e-6; // as the glass-bead RV [m]
  return s;
}

std::filesystem::path bench_packing_file(const std::filesystem::path& cache_dir) {
  return cache_dir / "glass_beads_2000_5mpa.txt";
}

namespace {

// Compression at μ_c to 5 MPa, the real friction restored and the servo back on 5 MPa, then a
// relaxation with λ 0.9 (as the strain path's relaxing damping). The last two are capped at
// 20,000 steps each: the bench needs a dense loaded state, not the last digit of equilibrium
// (its unbalanced force ratio is in the provenance file).
Packing make_bench_packing(const Scene& scene, std::ostream& log, std::string& provenance) {
  const auto start = std::chrono::steady_clock::now();
  Simulation sim = build_simulation(scene, log);
  const double real = friction_coefficient(sim.physics.law);
  Scene phase = scene;
  phase.stages.clear();
  phase.stages.emplace_back(std::in_place_type<CompressStage>, servo_to_5_mpa(0.01, 1e-2, 100000));
  set_friction_coefficient(sim.physics.law, std::tan(compaction_friction_angle));
  run_protocol(phase, sim, 0, {}, log);
  set_friction_coefficient(sim.physics.law, real);
  phase.stages.clear();
  phase.stages.emplace_back(std::in_place_type<CompressStage>, servo_to_5_mpa(0.005, 1e-3, 20000));
  RelaxStage relax;
  relax.unbalanced_force = 1e-4;
  relax.damping = 0.9;
  relax.max_steps = 20000;
  phase.stages.emplace_back(std::in_place_type<RelaxStage>, relax);
  run_protocol(phase, sim, 0, {}, log);
  const Measures m = measure(sim.state);
  Packing p;
  p.cell = sim.state.cell;
  p.position = sim.state.particles.position.to_vector();
  p.radius = sim.state.particles.radius.to_vector();
  std::ostringstream js;
  js.precision(10);
  js << "{\"what\": \"granwave bench packing: the glass-bead parameters (cases/glass_beads/rv.yaml)"
     << ", 2,000 spheres, servo to 5 MPa at friction angle " << compaction_friction_angle
     << " rad, real friction restored, servo (1e-3) and relax (lambda 0.9, 1e-4), each at most "
        "20000 steps\", \"git\": \""
     << git_hash << "\", \"seed\": " << scene.seed << ", \"steps\": " << sim.state.step
     << ", \"wall_s\": "
     << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
     << ", \"mean_stress_pa\": " << m.mean_stress << ", \"porosity\": " << m.porosity
     << ", \"coordination\": " << m.coordination << ", \"contacts\": " << m.contacts
     << ", \"unbalanced_force_ratio\": " << m.unbalanced_force_ratio << "}\n";
  provenance = js.str();
  return p;
}

} // namespace

Simulation bench_simulation(const std::filesystem::path& cache_dir, int copies, std::ostream& log) {
  const Scene scene = bench_scene();
  const auto file = bench_packing_file(cache_dir);
  Packing base;
  if (std::filesystem::exists(file)) {
    base = read_packing_text(file, std::nullopt);
  } else {
    log << "bench: making the 2,000-sphere glass-bead packing at 5 MPa (about a minute; cached "
           "in "
        << file.string() << ")\n";
    std::string provenance;
    base = make_bench_packing(scene, log, provenance);
    std::filesystem::create_directories(cache_dir);
    write_text_atomic(file.string() + ".json", provenance);
    write_packing_text(file, base);
  }
  Packing p;
  p.cell.h = base.cell.h * static_cast<double>(copies);
  for (int a = 0; a < copies; ++a)
    for (int b = 0; b < copies; ++b)
      for (int c = 0; c < copies; ++c)
        for (std::size_t k = 0; k < base.radius.size(); ++k) {
          p.position.push_back(base.position[k] + base.cell.h * Vec3(a, b, c));
          p.radius.push_back(base.radius[k]);
        }
  Simulation sim;
  sim.state.cell = p.cell;
  for (std::size_t k = 0; k < p.radius.size(); ++k)
    sim.state.particles.add_sphere(p.position[k], p.radius[k], scene.material.density);
  sim.state.neighbors.skin = 4e-6;                         // as the glass-bead RV [m]
  sim.state.neighbors.spatial_order = scene.spatial_order; // as `granwave run`
  sim.physics = physics_of(scene);
  prepare(sim.state, sim.physics);
  sim.time_step = choose_time_step(scene, sim.state, sim.physics);
  return sim;
}

} // namespace granwave::app
