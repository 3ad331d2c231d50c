// Contact force evaluation: one pair kernel per contact-law type (visited once per evaluation),
// then a per-particle gather in a fixed order (bit-identical for any thread count).
//
// The pair kernel works on blocks of contacts in three passes: gather the pair's particle data
// and history into plain arrays (one per component), evaluate the law on all contacts of the
// block in one branch-free loop the compiler vectorises (one contact per SIMD lane), scatter
// the results back. A contact's result does not depend on its block or lane: the vector and
// the scalar remainder code perform the same IEEE operations in the same order (the build
// turns FMA contraction off), and a contact's block and lane do not depend on the thread count.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "integrator.hpp"

namespace granwave {
namespace {

constexpr std::ptrdiff_t block_size = 64;

// One block of contacts, one array per component; inputs are overwritten by the outputs
// where they share a meaning (the history).
struct alignas(64) ContactBlock {
  double dx[block_size], dy[block_size], dz[block_size];  // branch d = x_j + h s − x_i [m]
  double ri[block_size], rj[block_size];                  // radii [m]
  double vx[block_size], vy[block_size], vz[block_size];  // v_j − v_i + L d [m/s]
  double wix[block_size], wiy[block_size], wiz[block_size];  // ω_i [rad/s]
  double wjx[block_size], wjy[block_size], wjz[block_size];  // ω_j [rad/s]
  double nx[block_size], ny[block_size], nz[block_size];  // n: last step's in, this step's out
  double fsx[block_size], fsy[block_size], fsz[block_size];  // F_s [N], history in and out
  double mrx[block_size], mry[block_size], mrz[block_size];  // M_r [N·m], history in and out
  double mt[block_size];                                   // M_t [N·m], history in and out
  double overlap[block_size];                              // δ [m], ≤ 0 apart
  double fx[block_size], fy[block_size], fz[block_size];   // total force on j [N]
  double tix[block_size], tiy[block_size], tiz[block_size];  // torque on i [N·m]
  double tjx[block_size], tjy[block_size], tjz[block_size];  // torque on j [N·m]
  double fn[block_size], kn[block_size], kt[block_size], u[block_size];
};

template <class Law>
constexpr bool needs_spin = Law::has_tangential || Law::has_rolling || Law::has_twisting;

template <class Law, bool Deforming>
void load_block(std::ptrdiff_t begin, std::ptrdiff_t count, const Particles& p,
                const ContactList& c, const Mat3& h, const Mat3& L, ContactBlock& b) {
  for (std::ptrdiff_t l = 0; l < count; ++l) {
    const std::ptrdiff_t k = begin + l;
    const int i = c.i[k];
    const int j = c.j[k];
    const Vec3 d = p.position[j] + h * c.shift[k].cast<double>() - p.position[i];
    b.dx[l] = d.x();
    b.dy[l] = d.y();
    b.dz[l] = d.z();
    b.ri[l] = p.radius[i];
    b.rj[l] = p.radius[j];
    b.nx[l] = c.normal[k].x();
    b.ny[l] = c.normal[k].y();
    b.nz[l] = c.normal[k].z();
    if constexpr (Law::has_tangential) {
      Vec3 v = p.velocity[j] - p.velocity[i];
      if constexpr (Deforming) v += L * d;  // the affine velocity difference
      b.vx[l] = v.x();
      b.vy[l] = v.y();
      b.vz[l] = v.z();
      b.fsx[l] = c.shear_force[k].x();
      b.fsy[l] = c.shear_force[k].y();
      b.fsz[l] = c.shear_force[k].z();
    }
    if constexpr (needs_spin<Law>) {
      const Vec3& wi = p.angular_velocity[i];
      const Vec3& wj = p.angular_velocity[j];
      b.wix[l] = wi.x();
      b.wiy[l] = wi.y();
      b.wiz[l] = wi.z();
      b.wjx[l] = wj.x();
      b.wjy[l] = wj.y();
      b.wjz[l] = wj.z();
    }
    if constexpr (Law::has_rolling) {
      b.mrx[l] = c.rolling_moment[k].x();
      b.mry[l] = c.rolling_moment[k].y();
      b.mrz[l] = c.rolling_moment[k].z();
    }
    if constexpr (Law::has_twisting) b.mt[l] = c.twisting_moment[k];
  }
}

// The law on every contact of the block. A pair that does not touch gets zero history and
// outputs (so a pair that just separated is reset); its lane computes with δ = 0 and the
// results are discarded by selects, never by branches.
template <class Law>
void evaluate_block(std::ptrdiff_t count, const Law& law_parameters, double dt, ContactBlock& b) {
  // A local copy: the law's parameters read through a reference might alias the block, and
  // the alias checks that would need are more than the vectoriser accepts.
  const Law law = law_parameters;
  for (std::ptrdiff_t l = 0; l < count; ++l) {
    const Triple d{b.dx[l], b.dy[l], b.dz[l]};
    const double distance = std::sqrt(dot(d, d));
    const double ri = b.ri[l];
    const double rj = b.rj[l];
    const double overlap = ri + rj - distance;
    const bool touching = overlap > 0.0;
    const double delta = touching ? overlap : 0.0;
    const Triple n = (1.0 / distance) * d;

    ContactGeometry g;
    g.normal = n;
    g.overlap = delta;
    g.radius_i = ri;
    g.radius_j = rj;
    g.contact_radius = std::sqrt(ri * rj / (ri + rj) * delta);
    const double lever_i = ri - 0.5 * delta;
    const double lever_j = rj - 0.5 * delta;

    // Rotate the stored force and moments with the contact frame: tilt of the normal plus the
    // mean spin about it (as YADE's ScGeom), then back onto the tangent plane. A new contact
    // (n_old = 0) has zero history, which the rotation leaves zero.
    ContactHistory history{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.0};
    Triple wi{0.0, 0.0, 0.0};
    Triple wj{0.0, 0.0, 0.0};
    if constexpr (needs_spin<Law>) {
      wi = {b.wix[l], b.wiy[l], b.wiz[l]};
      wj = {b.wjx[l], b.wjy[l], b.wjz[l]};
    }
    if constexpr (Law::has_tangential || Law::has_rolling) {
      const Triple n_old{b.nx[l], b.ny[l], b.nz[l]};
      const Triple rotation = cross(n_old, n) + (0.5 * dt * dot(wi + wj, n)) * n;
      if constexpr (Law::has_tangential) {
        Triple fs{b.fsx[l], b.fsy[l], b.fsz[l]};
        fs = fs + cross(rotation, fs);
        history.shear_force = fs - dot(fs, n) * n;
      }
      if constexpr (Law::has_rolling) {
        Triple mr{b.mrx[l], b.mry[l], b.mrz[l]};
        mr = mr + cross(rotation, mr);
        history.rolling_moment = mr - dot(mr, n) * n;
      }
    }
    if constexpr (Law::has_twisting) history.twisting_moment = b.mt[l];

    if constexpr (Law::has_tangential) {
      const Triple v{b.vx[l], b.vy[l], b.vz[l]};
      const Triple relative_velocity = v - cross(lever_i * wi + lever_j * wj, n);
      g.tangential_displacement = dt * (relative_velocity - dot(relative_velocity, n) * n);
    } else {
      g.tangential_displacement = {0.0, 0.0, 0.0};
    }
    const Triple relative_spin = wj - wi;
    const double spin_normal = dot(relative_spin, n);
    if constexpr (Law::has_rolling) g.rolling_increment = dt * (relative_spin - spin_normal * n);
    else g.rolling_increment = {0.0, 0.0, 0.0};
    g.twisting_increment = dt * spin_normal;

    const ContactResponse r = law.respond(g, history);
    const Triple fs = r.history.shear_force;
    const Triple force = r.normal_force * n + fs;
    Triple moment{0.0, 0.0, 0.0};
    if constexpr (Law::has_rolling) moment = r.history.rolling_moment;
    if constexpr (Law::has_twisting) moment = moment + r.history.twisting_moment * n;
    Triple torque_i = -1.0 * moment;
    Triple torque_j = moment;
    if constexpr (Law::has_tangential) {
      const Triple arm_cross = cross(n, fs);
      torque_i = torque_i - lever_i * arm_cross;
      torque_j = torque_j - lever_j * arm_cross;
    }

    const auto keep = [touching](double x) { return touching ? x : 0.0; };
    b.overlap[l] = overlap;
    b.nx[l] = keep(n.x);
    b.ny[l] = keep(n.y);
    b.nz[l] = keep(n.z);
    b.fsx[l] = keep(fs.x);
    b.fsy[l] = keep(fs.y);
    b.fsz[l] = keep(fs.z);
    b.mrx[l] = keep(r.history.rolling_moment.x);
    b.mry[l] = keep(r.history.rolling_moment.y);
    b.mrz[l] = keep(r.history.rolling_moment.z);
    b.mt[l] = keep(r.history.twisting_moment);
    b.fx[l] = keep(force.x);
    b.fy[l] = keep(force.y);
    b.fz[l] = keep(force.z);
    b.tix[l] = keep(torque_i.x);
    b.tiy[l] = keep(torque_i.y);
    b.tiz[l] = keep(torque_i.z);
    b.tjx[l] = keep(torque_j.x);
    b.tjy[l] = keep(torque_j.y);
    b.tjz[l] = keep(torque_j.z);
    b.fn[l] = keep(r.normal_force);
    b.kn[l] = keep(r.normal_stiffness);
    b.kt[l] = keep(r.tangential_stiffness);
    b.u[l] = keep(r.potential_energy);
  }
}

void store_block(std::ptrdiff_t begin, std::ptrdiff_t count, const ContactBlock& b,
                 ContactList& c) {
  for (std::ptrdiff_t l = 0; l < count; ++l) {
    const std::ptrdiff_t k = begin + l;
    c.overlap[k] = b.overlap[l];
    c.branch[k] = {b.dx[l], b.dy[l], b.dz[l]};
    c.normal[k] = {b.nx[l], b.ny[l], b.nz[l]};
    c.shear_force[k] = {b.fsx[l], b.fsy[l], b.fsz[l]};
    c.rolling_moment[k] = {b.mrx[l], b.mry[l], b.mrz[l]};
    c.twisting_moment[k] = b.mt[l];
    c.force[k] = {b.fx[l], b.fy[l], b.fz[l]};
    c.torque_i[k] = {b.tix[l], b.tiy[l], b.tiz[l]};
    c.torque_j[k] = {b.tjx[l], b.tjy[l], b.tjz[l]};
    c.normal_force[k] = b.fn[l];
    c.normal_stiffness[k] = b.kn[l];
    c.tangential_stiffness[k] = b.kt[l];
    c.potential_energy[k] = b.u[l];
  }
}

template <class Law, bool Deforming>
void evaluate_contacts(State& state, const Law& law, double dt) {
  const Particles& p = state.particles;
  ContactList& c = state.contacts;
  const Mat3 h = state.cell.h;
  const Mat3 L = state.cell.velocity_gradient;
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(c.size());
  const std::ptrdiff_t blocks = (count + block_size - 1) / block_size;
#pragma omp parallel if (count >= parallel_threshold)
  {
    ContactBlock b;  // per thread, on its stack: stays in L1
#pragma omp for schedule(static)
    for (std::ptrdiff_t block = 0; block < blocks; ++block) {
      const std::ptrdiff_t begin = block * block_size;
      const std::ptrdiff_t n = std::min(block_size, count - begin);
      load_block<Law, Deforming>(begin, n, p, c, h, L, b);
      evaluate_block(n, law, dt, b);
      store_block(begin, n, b, c);
    }
  }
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
      // Branch-free on the side (i or j), which is random from entry to entry: ±F is exact.
      const std::int32_t code = nl.contact_of[e];
      const std::int32_t contact = code >> 1;
      const bool is_j = code & 1;
      f += (is_j ? 1.0 : -1.0) * c.force[contact];
      t += is_j ? c.torque_j[contact] : c.torque_i[contact];
    }
    p.force[k] = f;
    p.torque[k] = t;
  }
}

void evaluate(State& state, const Physics& physics, double dt) {
  const bool deforming = !state.cell.velocity_gradient.isZero(0.0);
  std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        if (deforming) evaluate_contacts<Law, true>(state, law, dt);
        else evaluate_contacts<Law, false>(state, law, dt);
      },
      physics.law);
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
