// Scene → State + Physics.
#include "build_state.hpp"

#include "integrator.hpp"
#include "packing.hpp"
#include "timestep.hpp"

#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace granwave {

Physics physics_of(const Scene& scene) {
  Physics ph;
  ph.law = compose_contact_law(scene.normal, scene.tangential, scene.rolling, scene.twisting,
                               scene.normal_damping, scene.material);
  // A rigid wall: 1/E* = (1 − ν²)/E and 1/G* = (2 − ν)/G are those of two spheres of 2E, ν.
  Material rigid_partner = scene.material;
  rigid_partner.young_modulus *= 2.0;
  ph.wall_law = compose_contact_law(scene.normal, scene.tangential, scene.rolling, scene.twisting,
                                    scene.normal_damping, rigid_partner);
  ph.damping = scene.damping;
  ph.scheme = scene.scheme;
  ph.shear_kinematics = scene.shear_kinematics;
  return ph;
}

TimeStepReport choose_time_step(const Scene& scene, const State& state, Physics& physics) {
  TimeStepReport r;
  r.p_wave = p_wave_time_step(state.particles, scene.material.young_modulus);
  r.stiffness = stiffness_time_step(state, physics.law);
  const TimeStepSettings& t = scene.time_step;
  if (t.estimate == TimeStepEstimate::fixed) {
    r.used = t.value;
    r.basis = "fixed";
    r.fraction = std::isfinite(r.stiffness) ? t.value / r.stiffness : 0.0;
    if (std::isfinite(r.stiffness) && t.value > r.stiffness) {
      std::ostringstream msg;
      msg << scene.file.string() << ": key 'timestep.value': " << t.value
          << " s exceeds the stiffness-based critical time step " << r.stiffness
          << " s of the initial packing (unstable)";
      throw InputError(msg.str());
    }
  } else if (t.estimate == TimeStepEstimate::stiffness && std::isfinite(r.stiffness)) {
    r.used = t.fraction * r.stiffness;
    r.basis = "stiffness";
    r.fraction = t.fraction;
  } else {
    r.used = t.fraction * r.p_wave;
    r.basis = t.estimate == TimeStepEstimate::stiffness
                  ? "p_wave (no contacts yet for the stiffness estimate)"
                  : "p_wave";
    r.fraction = t.fraction;
  }
  physics.time_step = r.used;
  return r;
}

namespace {

// A bonded list must hold the nearest pairs only, with springs that carry tension.
void check_bonded_lattice(const Scene& scene, const LatticePacking& lattice, double skin) {
  const std::string where = scene.file.string() + ": key ";
  if (!std::holds_alternative<LinearNormal>(scene.normal) ||
      std::holds_alternative<MindlinTangential>(scene.tangential))
    throw InputError(where +
                     "'packing.lattice.bonded': 'true' needs linear normal and tangential "
                     "springs (contact.normal linear, contact.tangential linear or none): Hertz "
                     "and Mindlin contacts cannot carry tension");
  const double second = lattice_cell(lattice.type, lattice.orientation).second * lattice.constant;
  const double reach = 2.0 * lattice_radius(lattice) + skin;
  if (reach >= second) {
    std::ostringstream msg;
    msg << where << "'neighbors.skin': " << skin << " m reaches the second neighbours of the "
        << "bonded lattice (2R + skin = " << reach << " m >= " << second << " m); use a skin below "
        << second - 2.0 * lattice_radius(lattice) << " m";
    throw InputError(msg.str());
  }
}

void print_time_step(const TimeStepReport& t, std::ostream& log) {
  log << "time step: p_wave estimate " << t.p_wave << " s, stiffness estimate ";
  // std::to_string would print the nanosecond estimate as 0.000000.
  if (std::isfinite(t.stiffness))
    log << t.stiffness << " s";
  else
    log << "n/a (no contacts)";
  log << "; using " << t.used << " s = " << t.fraction << " x " << t.basis << "\n";
}
} // namespace

Simulation build_simulation(const Scene& scene, std::ostream& log) {
  Simulation sim;
  Packing packing = std::visit(
      [&](const auto& spec) -> Packing {
        using T = std::decay_t<decltype(spec)>;
        if constexpr (std::is_same_v<T, GeneratePacking>) {
          try {
            return generate_loose_packing(spec, scene.seed);
          } catch (const InputError& e) { // the generator does not know the case file
            throw InputError(scene.file.string() + ": key 'packing.generate': " + e.what());
          }
        } else if constexpr (std::is_same_v<T, ImportPacking>)
          return read_packing_text(spec.file, spec.cell, spec.max_overlap, spec.cell_rows);
        else if constexpr (std::is_same_v<T, LatticePacking>)
          return lattice_packing(spec);
        else
          throw InputError(scene.file.string() + ": key 'packing.checkpoint': a checkpoint is read "
                                                 "by the I/O layer; use simulation_from_state");
      },
      scene.packing);
  State& s = sim.state;
  s.cell = packing.cell;
  for (std::size_t k = 0; k < packing.radius.size(); ++k)
    s.particles.add_sphere(packing.position[k], packing.radius[k], scene.material.density);
  double min_radius = std::numeric_limits<double>::infinity();
  for (double r : packing.radius)
    min_radius = std::min(min_radius, r);
  s.neighbors.skin = scene.skin > 0.0 ? scene.skin : 0.2 * min_radius;

  sim.physics = physics_of(scene);
  sim.physics.time_step = 0.0;
  const auto* lattice = std::get_if<LatticePacking>(&scene.packing);
  if (lattice && lattice->bonded) check_bonded_lattice(scene, *lattice, s.neighbors.skin);
  s.neighbors.spatial_order = scene.spatial_order && !lattice && s.walls.empty();
  prepare(s, sim.physics);
  // The list just built holds exactly the nearest pairs (checked above): it becomes the bonds.
  // The forces again, now of bonds (a pair at δ ≤ 0 by rounding was left out as apart).
  if (lattice && lattice->bonded) {
    s.neighbors.fixed = true;
    prepare(s, sim.physics);
  }
  sim.time_step = choose_time_step(scene, s, sim.physics);
  print_time_step(sim.time_step, log);
  return sim;
}

void use_spatial_order(State& state, const Physics& physics) {
  if (!state.walls.empty())
    throw std::invalid_argument("spatial order: not for a state with walls");
  state.neighbors.spatial_order = true;
  if (state.neighbors.fixed) return; // a fixed list keeps its order
  rebuild(state.neighbors, state.particles, state.cell, state.contacts);
  prepare(state, physics);
}

Simulation simulation_from_state(const Scene& scene, State state, std::ostream& log) {
  Simulation sim;
  sim.state = std::move(state);
  sim.state.cell.velocity_gradient.setZero();
  sim.physics = physics_of(scene);
  // The scene's choice; a state already in the order (a checkpoint of a run that had it) is
  // taken as it is, so that every command continues it alike.
  NeighborList& list = sim.state.neighbors;
  if (!scene.spatial_order || std::holds_alternative<LatticePacking>(scene.packing))
    list.spatial_order = false;
  else if (!list.spatial_order && !list.fixed && sim.state.walls.empty())
    use_spatial_order(sim.state, sim.physics);
  sim.time_step = choose_time_step(scene, sim.state, sim.physics);
  prepare(sim.state, sim.physics);
  print_time_step(sim.time_step, log);
  return sim;
}

} // namespace granwave
