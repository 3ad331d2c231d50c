// Contact force evaluation: one generic pair loop per contact-law type (visited once per
// evaluation), then a per-particle gather in a fixed order (bit-identical for any thread count).
#include <cmath>
#include <cstddef>

#include "integrator.hpp"

namespace granwave {
namespace {

// One contact: geometry, history rotation, law, and the per-side torques. Flattened so the
// small Eigen expressions and the law parts inline into one straight-line body.
template <class Law>
[[gnu::flatten]] inline void evaluate_contact(std::ptrdiff_t k, const Particles& p, ContactList& c,
                                              const Mat3& h, const Mat3& L, const Law& law,
                                              double dt) {
  const int i = c.i[k];
  const int j = c.j[k];
  const Vec3 d = p.position[j] + h * c.shift[k].cast<double>() - p.position[i];
  const double distance = d.norm();
  const double ri = p.radius[i];
  const double rj = p.radius[j];
  const double overlap = ri + rj - distance;
  c.overlap[k] = overlap;
  c.branch[k] = d;
  if (overlap <= 0.0) {
    if (c.normal[k].squaredNorm() > 0.0) {  // just separated: reset history and outputs
      c.normal[k].setZero();
      c.shear_force[k].setZero();
      c.rolling_moment[k].setZero();
      c.twisting_moment[k] = 0.0;
      c.force[k].setZero();
      c.torque_i[k].setZero();
      c.torque_j[k].setZero();
      c.normal_force[k] = 0.0;
      c.normal_stiffness[k] = 0.0;
      c.tangential_stiffness[k] = 0.0;
      c.potential_energy[k] = 0.0;
    }
    return;
  }
  const Vec3 n = (1.0 / distance) * d;
  const Vec3& wi = p.angular_velocity[i];
  const Vec3& wj = p.angular_velocity[j];
  ContactHistory history{c.shear_force[k], c.rolling_moment[k], c.twisting_moment[k]};
  const Vec3 n_old = c.normal[k];
  if (n_old.squaredNorm() > 0.0) {
    // Rotate the stored force and moments with the contact frame: tilt of the normal plus
    // the mean spin about it (as YADE's ScGeom), then back onto the tangent plane.
    const Vec3 rotation = n_old.cross(n) + (0.5 * dt * (wi + wj).dot(n)) * n;
    if constexpr (Law::has_tangential) {
      history.shear_force += rotation.cross(history.shear_force);
      history.shear_force -= history.shear_force.dot(n) * n;
    }
    if constexpr (Law::has_rolling) {
      history.rolling_moment += rotation.cross(history.rolling_moment);
      history.rolling_moment -= history.rolling_moment.dot(n) * n;
    }
  }
  const double lever_i = ri - 0.5 * overlap;
  const double lever_j = rj - 0.5 * overlap;
  ContactGeometry g;
  g.normal = n;
  g.overlap = overlap;
  g.radius_i = ri;
  g.radius_j = rj;
  g.effective_radius = ri * rj / (ri + rj);
  g.contact_radius = std::sqrt(g.effective_radius * overlap);
  if constexpr (Law::has_tangential) {
    const Vec3 relative_velocity =
        p.velocity[j] - p.velocity[i] + L * d - (lever_i * wi + lever_j * wj).cross(n);
    g.tangential_displacement = dt * (relative_velocity - relative_velocity.dot(n) * n);
  } else {
    g.tangential_displacement.setZero();
  }
  const Vec3 relative_spin = wj - wi;
  const double spin_normal = relative_spin.dot(n);
  if constexpr (Law::has_rolling) g.rolling_increment = dt * (relative_spin - spin_normal * n);
  else g.rolling_increment.setZero();
  g.twisting_increment = dt * spin_normal;

  const ContactResponse r = law.respond(g, history);
  c.normal[k] = n;
  c.shear_force[k] = r.history.shear_force;
  c.rolling_moment[k] = r.history.rolling_moment;
  c.twisting_moment[k] = r.history.twisting_moment;
  c.normal_force[k] = r.normal_force;
  c.normal_stiffness[k] = r.normal_stiffness;
  c.tangential_stiffness[k] = r.tangential_stiffness;
  c.potential_energy[k] = r.potential_energy;
  c.force[k] = r.normal_force * n + r.history.shear_force;
  Vec3 moment = Vec3::Zero();
  if constexpr (Law::has_rolling) moment += r.history.rolling_moment;
  if constexpr (Law::has_twisting) moment += r.history.twisting_moment * n;
  if constexpr (Law::has_tangential) {
    const Vec3 arm_cross = n.cross(r.history.shear_force);
    c.torque_i[k] = -lever_i * arm_cross - moment;
    c.torque_j[k] = -lever_j * arm_cross + moment;
  } else {
    c.torque_i[k] = -moment;
    c.torque_j[k] = moment;
  }
}

template <class Law>
void evaluate_contacts(State& state, const Law& law, double dt) {
  const Particles& p = state.particles;
  ContactList& c = state.contacts;
  const Mat3 h = state.cell.h;
  const Mat3 L = state.cell.velocity_gradient;
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(c.size());
#pragma omp parallel for schedule(static) if (count >= parallel_threshold)
  for (std::ptrdiff_t k = 0; k < count; ++k) evaluate_contact(k, p, c, h, L, law, dt);
}

void gather(State& state) {
  Particles& p = state.particles;
  const ContactList& c = state.contacts;
  const NeighborList& nl = state.neighbors;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    Vec3 f = Vec3::Zero();
    Vec3 t = Vec3::Zero();
    for (std::int32_t e = nl.offset[k]; e < nl.offset[k + 1]; ++e) {
      const std::int32_t code = nl.contact_of[e];
      const std::int32_t contact = code >> 1;
      if (code & 1) {
        f += c.force[contact];
        t += c.torque_j[contact];
      } else {
        f -= c.force[contact];
        t += c.torque_i[contact];
      }
    }
    p.force[k] = f;
    p.torque[k] = t;
  }
}

void evaluate(State& state, const Physics& physics, double dt) {
  std::visit([&](const auto& law) { evaluate_contacts(state, law, dt); }, physics.law);
  gather(state);
}

}  // namespace

void compute_forces(State& state, const Physics& physics) {
  evaluate(state, physics, physics.time_step);
}

void prepare(State& state, const Physics& physics) {
  if (needs_rebuild(state.neighbors, state.particles, state.cell))
    rebuild(state.neighbors, state.particles, state.cell, state.contacts);
  evaluate(state, physics, 0.0);
}

}  // namespace granwave
