// Benchmark packing: servo-compressed once, cached as a packing text file.
#include "app/bench_packing.hpp"

#include "src/integrator.hpp"
#include "src/packing.hpp"
#include "src/protocol.hpp"

#include <cmath>
#include <ostream>

namespace granwave::app {

Scene bench_scene() {
  Scene s;
  s.name = "bench";
  s.seed = 2024;
  GeneratePacking g;
  g.count = 2000;
  g.diameter.distribution = "uniform";
  g.diameter.min = 40e-6;
  g.diameter.max = 80e-6;
  g.solid_fraction = 0.35;
  s.packing = g;
  s.material = {2500.0, 70e9, 0.2};
  s.normal = HertzNormal{}; // E*, G*, tan μ are derived by physics_of
  s.tangential = MindlinTangential{.friction_angle = std::atan(0.4)};
  s.rolling = ElasticPlasticRolling{5e-6, 0.4};
  s.twisting = ElasticTwisting{5e-6};
  s.damping = 0.2;
  s.time_step = {TimeStepEstimate::p_wave, 0.3, 0.0};
  CompressStage c;
  c.target_stress = Vec3::Constant(5e6);
  c.tolerance = 0.02;
  c.unbalanced_force = 1e-2;
  c.max_steps = 400000;
  s.stages.emplace_back(std::in_place_type<CompressStage>, c);
  return s;
}

Simulation bench_simulation(const std::filesystem::path& cache_dir, int copies, std::ostream& log) {
  const Scene scene = bench_scene();
  const auto file = cache_dir / "packing_2000.txt";
  Packing base;
  if (std::filesystem::exists(file)) {
    base = read_packing_text(file, std::nullopt);
  } else {
    log << "bench: making the 2,000-sphere packing at 5 MPa (cached in " << file.string() << ")\n";
    Simulation sim = build_simulation(scene, log);
    run_protocol(scene, sim, 0, {}, log);
    base.cell = sim.state.cell;
    base.position = sim.state.particles.position;
    base.radius = sim.state.particles.radius;
    std::filesystem::create_directories(cache_dir);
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
  sim.state.neighbors.skin = 0.2 * 20e-6;
  sim.physics = physics_of(scene);
  prepare(sim.state, sim.physics);
  sim.time_step = choose_time_step(scene, sim.state, sim.physics);
  return sim;
}

} // namespace granwave::app
