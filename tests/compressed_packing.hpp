// A 2,000-sphere glass packing under the full contact model, compressed by the cell (contacts
// form and slide): large enough that every parallel loop of the step runs on a team (above
// parallel_threshold). For the thread-count and fused-step tests.
#pragma once

#include "src/integrator.hpp"
#include "src/packing.hpp"

#include <cstdint>

namespace granwave {

struct CompressedPacking {
  State state;
  Physics physics;
};

// Generated loose (solid fraction 0.45, diameters 40–80 µm, seed `seed`), prepared, with the
// cell's velocity gradient −2e4 I [1/s] set (not yet stepped); damping 0.2, Δt 1 ns.
inline CompressedPacking compressed_packing(std::uint64_t seed = 5) {
  GeneratePacking g;
  g.count = 2000;
  g.diameter.distribution = "uniform";
  g.diameter.min = 40e-6;
  g.diameter.max = 80e-6;
  g.solid_fraction = 0.45;
  const Packing packing = generate_loose_packing(g, seed);
  CompressedPacking out;
  State& start = out.state;
  start.cell = packing.cell;
  for (std::size_t k = 0; k < packing.radius.size(); ++k)
    start.particles.add_sphere(packing.position[k], packing.radius[k], 2500.0);
  start.neighbors.skin = 4e-6;
  start.neighbors.spatial_order = true; // as `granwave run`
  const double e = 70e9, nu = 0.2, shear = e / (2 * (1 + nu));
  Physics& ph = out.physics;
  ph.law = compose_contact_law(HertzNormal{e / (2 * (1 - nu * nu))},
                               MindlinTangential{shear / (2 * (2 - nu)), 0.4},
                               ElasticPlasticRolling{5e-6, 0.4}, ElasticTwisting{5e-6});
  ph.damping = 0.2;
  ph.time_step = 1e-9;
  start.cell.velocity_gradient = -2e4 * Mat3::Identity();
  prepare(start, ph);
  return out;
}

} // namespace granwave
