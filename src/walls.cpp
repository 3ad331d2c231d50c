// Sphere–wall contacts (walls.hpp): the contact law of the sphere pairs with the wall as
// partner j, R* = R_i, m* = m_i, zero spin. A scalar loop over the dense (wall, sphere) table:
// walls are few and this runs only in scenes that have them.
#include "walls.hpp"

#include "physics.hpp"
#include "state.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

namespace granwave {

void WallContacts::resize(std::size_t n) {
  normal.assign(n, Vec3::Zero());
  shear_force.assign(n, Vec3::Zero());
  rolling_moment.assign(n, Vec3::Zero());
  twisting_moment.assign(n, 0.0);
  overlap.assign(n, 0.0);
  normal_force.assign(n, 0.0);
  potential_energy.assign(n, 0.0);
  force.assign(n, Vec3::Zero());
}

namespace {

Triple triple(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
Vec3 vec(const Triple& t) {
  return {t.x, t.y, t.z};
}

template <class Law> void add_wall_forces(State& s, const Law& law, double dt) {
  Particles& p = s.particles;
  const std::size_t count = p.size();
  WallContacts& c = s.wall_contacts;
  if (c.size() != count * s.walls.size()) c.resize(count * s.walls.size());
  const Mat3 L = s.cell.velocity_gradient;
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const Wall& wall = s.walls[w];
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t e = w * count + k;
      const double radius = p.radius[k];
      const double overlap = radius - (p.position[k] - wall.point).dot(wall.normal);
      c.overlap[e] = overlap;
      if (!(overlap > 0.0)) { // apart: history reset, as for a sphere pair
        c.normal[e] = c.shear_force[e] = c.rolling_moment[e] = c.force[e] = Vec3::Zero();
        c.twisting_moment[e] = c.normal_force[e] = c.potential_energy[e] = 0.0;
        continue;
      }
      const Triple n = triple(-wall.normal); // from the sphere to the wall
      ContactGeometry g;
      g.normal = n;
      g.overlap = overlap;
      g.radius_i = radius;
      g.radius_j = radius; // the rolling cap's mean radius (R_i + R_j)/2 is the sphere's
      g.contact_radius = std::sqrt(radius * overlap); // R* = R_i
      const double lever = radius - 0.5 * overlap;
      const Triple spin = triple(p.angular_velocity[k]);
      // Velocity of the wall relative to the sphere's centre (the sphere's full velocity: the
      // fluctuation plus the affine L x of a deforming cell).
      const Triple v = triple(wall.velocity - p.velocity[k] - times(L, p.position[k]));
      const double inverse_mass = p.motion[k] == Motion::free ? 1.0 / p.mass[k] : 0.0;
      g.effective_mass = inverse_mass > 0.0 ? 1.0 / inverse_mass : 0.0;
      g.normal_velocity = -dot(v, n);

      // History rotated with the contact frame (the tilt of n plus half the sphere's spin
      // about it, the wall's spin being zero), then onto the tangent plane.
      const Triple n_old = triple(c.normal[e]);
      const Triple rotation = cross(n_old, n) + (0.5 * dt * dot(spin, n)) * n;
      const auto rotated = [&](const Vec3& stored) {
        Triple t = triple(stored);
        t = t + cross(rotation, t);
        return t - dot(t, n) * n;
      };
      const ContactHistory history{rotated(c.shear_force[e]), rotated(c.rolling_moment[e]),
                                   c.twisting_moment[e]};
      const Triple slip = v - cross(lever * spin, n);
      g.tangential_displacement = dt * (slip - dot(slip, n) * n);
      const Triple relative_spin = -1.0 * spin;
      const double spin_normal = dot(relative_spin, n);
      g.rolling_increment = dt * (relative_spin - spin_normal * n);
      g.twisting_increment = dt * spin_normal;

      const ContactResponse r = law.respond(g, history);
      const Triple fs = r.history.shear_force;
      const Triple force = r.normal_force * n + fs;
      const Triple moment = r.history.rolling_moment + r.history.twisting_moment * n;
      const Triple torque_sphere = -1.0 * moment - lever * cross(n, fs);
      c.normal[e] = vec(n);
      c.shear_force[e] = vec(fs);
      c.rolling_moment[e] = vec(r.history.rolling_moment);
      c.twisting_moment[e] = r.history.twisting_moment;
      c.normal_force[e] = r.normal_force;
      c.potential_energy[e] = r.potential_energy;
      c.force[e] = vec(force);
      p.force[k] -= vec(force);
      p.torque[k] += vec(torque_sphere);
    }
  }
}

} // namespace

void add_wall_forces(State& state, const Physics& physics, double dt) {
  std::visit([&](const auto& law) { add_wall_forces(state, law, dt); }, physics.wall_law);
}

double wall_power(const State& state) {
  double power = 0.0;
  const std::size_t count = state.particles.size();
  for (std::size_t w = 0; w < state.walls.size(); ++w)
    for (std::size_t k = 0; k < count && w * count + k < state.wall_contacts.size(); ++k)
      power += state.wall_contacts.force[w * count + k].dot(state.walls[w].velocity);
  return power;
}

} // namespace granwave
