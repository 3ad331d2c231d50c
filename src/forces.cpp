// Contact force evaluation: one pair kernel per contact-law type (visited once per evaluation),
// with the force and torque sums per particle in a fixed order (bit-identical for any thread
// count): each contact's force and torques are computed once, in the vectorised law loop, and
// added to its spheres as its block is done (evaluate_contacts says how threads share that).
//
// The pair kernel works on blocks of contacts in two passes: gather the pair's particle data
// into plain arrays (one per component), then evaluate the law on all contacts of the block in
// one branch-free loop the compiler vectorises (one contact per SIMD lane), reading the history
// from and writing the results into the contact list's component arrays. A contact's result does
// not depend on its block or lane (which depend on the thread count): the vector and the scalar
// remainder code perform the same IEEE operations in the same order (the build turns FMA
// contraction off).
#include "forces.hpp"

#include "neighbor_list.hpp"
#include "parallel.hpp"
#include "simd_dispatch.hpp"
#include "sphere_update.hpp"
#include "walls.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <omp.h>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>
#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace granwave {
namespace {

constexpr std::ptrdiff_t block_size = 64;

// The pair's particle data of one block of contacts, gathered from the particle arrays (random
// access), one array per component.
struct alignas(64) ParticleBlock {
  double dx[block_size], dy[block_size], dz[block_size];    // branch d = x_j + h s − x_i [m]
  double ri[block_size], rj[block_size];                    // radii [m]
  double vx[block_size], vy[block_size], vz[block_size];    // v_j − v_i + L d [m/s]
  double wix[block_size], wiy[block_size], wiz[block_size]; // ω_i [rad/s]
  double wjx[block_size], wjy[block_size], wjz[block_size]; // ω_j [rad/s]
  double mstar[block_size];                                 // m* [kg], damped laws only
};

// The contact arrays of one block as restrict-qualified plain doubles: the contact loop reads
// the history from them and writes every result into them with whole SIMD vectors.
struct ContactColumns {
  double* __restrict nx, * __restrict ny, * __restrict nz;    // n: last step's in, this one's out
  double* __restrict fsx, * __restrict fsy, * __restrict fsz; // F_s [N], history in and out
  double* __restrict mrx, * __restrict mry, * __restrict mrz; // M_r [N·m], history in and out
  double* __restrict mt;                                      // M_t [N·m], history in and out
  double* __restrict overlap;                                 // δ [m], ≤ 0 apart
  double* __restrict fn;                                      // F_n [N]
};

// One block's contact forces and torques for the one-thread path, which adds them to the
// particles straight from here (L1) instead of summing them again per particle.
struct alignas(64) ForceBlock {
  double fx[block_size], fy[block_size], fz[block_size];    // F on j [N]
  double tix[block_size], tiy[block_size], tiz[block_size]; // τ_i [N·m]
  double tjx[block_size], tjy[block_size], tjz[block_size]; // τ_j [N·m]
};

// The columns of the block at contact k. With `discard` (2 × block_size doubles), δ and F_n go
// there instead of into the list: an evaluation whose δ and F_n nobody reads (evaluate_contacts).
ContactColumns columns_at(ContactList& c, std::ptrdiff_t k, double* discard) {
  const auto at = [k](std::vector<double>& v) { return v.data() + k; };
  double* const overlap = discard ? discard : at(c.overlap);
  double* const normal_force = discard ? discard + block_size : at(c.normal_force);
  return {at(c.normal.x),
          at(c.normal.y),
          at(c.normal.z),
          at(c.shear_force.x),
          at(c.shear_force.y),
          at(c.shear_force.z),
          at(c.rolling_moment.x),
          at(c.rolling_moment.y),
          at(c.rolling_moment.z),
          at(c.twisting_moment),
          overlap,
          normal_force};
}

template <class Law>
constexpr bool needs_spin = Law::has_tangential || Law::has_rolling || Law::has_twisting;

template <class Law>
GRANWAVE_HOT_LOOP void load_block(std::ptrdiff_t begin, std::ptrdiff_t count, const Particles& p,
                                  const ContactList& c, const Mat3& cell_h, ParticleBlock& b) {
  // A local copy: the stores to the block might alias the caller's matrix, which would then be
  // read again from memory for every contact.
  const Mat3 h = cell_h;
  for (std::ptrdiff_t l = 0; l < count; ++l) {
    const std::ptrdiff_t k = begin + l;
    const int i = c.i[k];
    const int j = c.j[k];
    const Vec3 d = p.position[j] + times(h, c.shift[k].cast<double>()) - p.position[i];
    b.dx[l] = d.x();
    b.dy[l] = d.y();
    b.dz[l] = d.z();
    b.ri[l] = p.radius[i];
    b.rj[l] = p.radius[j];
    if constexpr (Law::has_tangential || Law::has_damping) {
      const Vec3 v = p.velocity[j] - p.velocity[i]; // + L d on a deforming cell: see below
      b.vx[l] = v.x();
      b.vy[l] = v.y();
      b.vz[l] = v.z();
    }
    if constexpr (Law::has_damping) {
      // 1/m* = 1/m_i + 1/m_j, a held sphere counting as infinitely heavy (a pair of held
      // spheres gets m* = 0: no damping between bodies that do not respond).
      const double inverse = (p.motion[i] == Motion::free ? 1.0 / p.mass[i] : 0.0) +
                             (p.motion[j] == Motion::free ? 1.0 / p.mass[j] : 0.0);
      b.mstar[l] = inverse > 0.0 ? 1.0 / inverse : 0.0;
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
  }
}

// v += L d, the affine velocity difference of a deforming cell, over a block that load_block
// filled: a loop of its own vectorises, where the gather runs scalar (a deforming step at 2,000
// spheres spent 30 % longer in load_block with this product inside it).
GRANWAVE_HOT_LOOP void add_affine_velocity(std::ptrdiff_t count, const Mat3& cell_l,
                                           ParticleBlock& b) {
  const Mat3 L = cell_l;
  for (std::ptrdiff_t l = 0; l < count; ++l) {
    const double dx = b.dx[l], dy = b.dy[l], dz = b.dz[l];
    b.vx[l] += row_times(L, 0, dx, dy, dz);
    b.vy[l] += row_times(L, 1, dx, dy, dz);
    b.vz[l] += row_times(L, 2, dx, dy, dz);
  }
}

// The law on every contact of the block. A pair that does not touch gets zero history and
// outputs (so a pair that just separated is reset); its lane computes with δ = 0 and the
// results are discarded by selects, never by branches. Bonded contacts (a fixed contact list
// of linear springs) always count as touching: δ < 0 stretches the spring, F_n < 0 is tension.
// Kinematics chooses the tangential relative velocity (physics.hpp) at compile time.
// The block's forces and torques go to `out`, computed from the stored (kept) values with the
// operations of ContactList::force and torque_on: the bits the gather gets.
template <class Law, ShearKinematics Kinematics>
GRANWAVE_HOT_LOOP void evaluate_block(std::ptrdiff_t count, const Law& law_parameters, double dt,
                                      bool bonded, const ParticleBlock& b, const ContactColumns& c,
                                      ForceBlock& out) {
  // A local copy: the law's parameters read through a reference might alias the contact
  // arrays, and the alias checks that would need are more than the vectoriser accepts.
  const Law law = law_parameters;
  // The contact and block arrays never overlap (restrict on struct members is not used by the
  // compiler's dependence analysis, ivdep says it).
#pragma GCC ivdep
  for (std::ptrdiff_t l = 0; l < count; ++l) {
    const Triple d{b.dx[l], b.dy[l], b.dz[l]};
    const double distance = std::sqrt(dot(d, d));
    const double ri = b.ri[l];
    const double rj = b.rj[l];
    const double overlap = ri + rj - distance;
    const bool touching = overlap > 0.0 || bonded;
    const double delta = touching ? overlap : 0.0;
    const Triple n = (1.0 / distance) * d;

    ContactGeometry g;
    g.normal = n;
    g.overlap = delta;
    g.radius_i = ri;
    g.radius_j = rj;
    g.contact_radius = std::sqrt(ri * rj / (ri + rj) * delta);
    if constexpr (Law::has_damping) {
      g.normal_velocity = -dot(Triple{b.vx[l], b.vy[l], b.vz[l]}, n);
      g.effective_mass = b.mstar[l];
    } else {
      g.normal_velocity = 0.0;
      g.effective_mass = 0.0;
    }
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
      const Triple n_old{c.nx[l], c.ny[l], c.nz[l]};
      const Triple rotation = cross(n_old, n) + (0.5 * dt * dot(wi + wj, n)) * n;
      if constexpr (Law::has_tangential) {
        Triple fs{c.fsx[l], c.fsy[l], c.fsz[l]};
        fs = fs + cross(rotation, fs);
        history.shear_force = fs - dot(fs, n) * n;
      }
      if constexpr (Law::has_rolling) {
        Triple mr{c.mrx[l], c.mry[l], c.mrz[l]};
        mr = mr + cross(rotation, mr);
        history.rolling_moment = mr - dot(mr, n) * n;
      }
    }
    if constexpr (Law::has_twisting) history.twisting_moment = c.mt[l];

    if constexpr (Law::has_tangential) {
      const Triple v{b.vx[l], b.vy[l], b.vz[l]};
      Triple relative_velocity;
      if constexpr (Kinematics == ShearKinematics::ratcheting_free) {
        // Branches of constant length R: α v − (R_i ω_i + R_j ω_j) × n, α = (R_i + R_j)/|d|
        // (|d| = R_i + R_j − δ; a bonded pair at δ < 0 stretches its branches the same way).
        const double alpha = (ri + rj) / distance;
        relative_velocity = alpha * v - cross(ri * wi + rj * wj, n);
      } else {
        relative_velocity = v - cross(lever_i * wi + lever_j * wj, n);
      }
      g.tangential_displacement = dt * (relative_velocity - dot(relative_velocity, n) * n);
    } else {
      g.tangential_displacement = {0.0, 0.0, 0.0};
    }
    const Triple relative_spin = wj - wi;
    const double spin_normal = dot(relative_spin, n);
    if constexpr (Law::has_rolling)
      g.rolling_increment = dt * (relative_spin - spin_normal * n);
    else
      g.rolling_increment = {0.0, 0.0, 0.0};
    g.twisting_increment = dt * spin_normal;

    const ContactResponse r = law.respond(g, history);

    // The force and torques follow from these (ContactList::force, torque_on): the gather
    // computes them, so the step writes 12 numbers per contact instead of 27.
    const auto keep = [touching](double x) { return touching ? x : 0.0; };
    c.overlap[l] = overlap;
    c.nx[l] = keep(n.x);
    c.ny[l] = keep(n.y);
    c.nz[l] = keep(n.z);
    c.fsx[l] = keep(r.history.shear_force.x);
    c.fsy[l] = keep(r.history.shear_force.y);
    c.fsz[l] = keep(r.history.shear_force.z);
    c.mrx[l] = keep(r.history.rolling_moment.x);
    c.mry[l] = keep(r.history.rolling_moment.y);
    c.mrz[l] = keep(r.history.rolling_moment.z);
    c.mt[l] = keep(r.history.twisting_moment);
    c.fn[l] = keep(r.normal_force);
    {
      const Triple nk{keep(n.x), keep(n.y), keep(n.z)};
      const Triple fs{keep(r.history.shear_force.x), keep(r.history.shear_force.y),
                      keep(r.history.shear_force.z)};
      const Triple force = keep(r.normal_force) * nk + fs;
      const Triple arm = cross(nk, fs);
      const Triple torque_i_arm = (ri - 0.5 * overlap) * arm;
      const Triple torque_j_arm = (rj - 0.5 * overlap) * arm;
      Triple torque_i = -1.0 * torque_i_arm; // −ℓ a, exactly (−ℓ) a
      Triple torque_j = -1.0 * torque_j_arm;
      if constexpr (Law::has_rolling || Law::has_twisting) {
        const Triple mr{keep(r.history.rolling_moment.x), keep(r.history.rolling_moment.y),
                        keep(r.history.rolling_moment.z)};
        const Triple moment = mr + keep(r.history.twisting_moment) * nk;
        torque_i = -1.0 * moment - torque_i_arm;
        torque_j = moment - torque_j_arm; // 1 · M is M
      }
      out.fx[l] = force.x;
      out.fy[l] = force.y;
      out.fz[l] = force.z;
      out.tix[l] = torque_i.x;
      out.tiy[l] = torque_i.y;
      out.tiz[l] = torque_i.z;
      out.tjx[l] = torque_j.x;
      out.tjy[l] = torque_j.y;
      out.tjz[l] = torque_j.z;
    }
  }
}

// A contribution to a sphere's sums that its thread's sweep could not add in order (the sphere
// has contacts in an earlier thread's share, or is not in its range): −F or F [N], τ [N·m].
struct Deferred {
  std::int32_t sphere;
  double fx, fy, fz, tx, ty, tz;
};

// Which contributions a thread's sweep adds itself: all (one thread); those to the spheres of
// its range, from `from` to `last` (a team, when each of them has its first contact in the
// thread's share: always for a list sorted by j); or those to the spheres of its range that are
// flagged in `added` (a bonded list as given, a checkpoint of an older order).
enum class Adds { all, range, flagged };

// Adds the block's contact forces and torques to its spheres, in contact order (i's before j's),
// deferring the contributions this thread does not add, in the same order. The loop has no
// branch per contact: a contribution this thread does not add goes to a scratch record, and its
// lane is noted and deferred after the loop. The range test is two compares on registers, so a
// store's address is known as soon as the sphere's index: a branch per sphere, or a test that
// loads a flag, made the team's adds take 1.5× as long per contact as one thread's
// (docs/results.md).
template <Adds Which>
inline void add_block(std::ptrdiff_t block, std::ptrdiff_t n, const ForceBlock& f,
                      const ContactList& c, Particles& p, const std::vector<std::uint8_t>& added,
                      std::ptrdiff_t from, std::ptrdiff_t last, std::vector<Deferred>& deferred) {
  const auto adds = [&](std::int32_t k) -> bool {
    if constexpr (Which == Adds::all) return true;
    if constexpr (Which == Adds::range) return (k >= from) & (k < last);
    return (k >= from) & (k < last) & (added[static_cast<std::size_t>(k)] != 0);
  };
  SphereRecord* const records = p.spheres.data();
  SphereRecord scratch{};             // what is written here is never read
  std::int32_t later[2 * block_size]; // 2 × lane + 0 for an i, + 1 for a j
  std::ptrdiff_t count = 0;
  for (std::ptrdiff_t l = 0; l < n; ++l) {
    const Vec3 force(f.fx[l], f.fy[l], f.fz[l]);
    const std::int32_t i = c.i[block + l];
    const std::int32_t j = c.j[block + l];
    const bool to_i = adds(i);
    SphereRecord& on_i = to_i ? records[i] : scratch;
    on_i.force += -1.0 * force;
    on_i.torque += Vec3(f.tix[l], f.tiy[l], f.tiz[l]);
    later[count] = static_cast<std::int32_t>(2 * l);
    count += !to_i;
    const bool to_j = adds(j);
    SphereRecord& on_j = to_j ? records[j] : scratch;
    on_j.force += 1.0 * force;
    on_j.torque += Vec3(f.tjx[l], f.tjy[l], f.tjz[l]);
    later[count] = static_cast<std::int32_t>(2 * l + 1);
    count += !to_j;
  }
  for (std::ptrdiff_t q = 0; q < count && Which != Adds::all; ++q) {
    const std::ptrdiff_t l = later[q] >> 1;
    const double sign = later[q] & 1 ? 1.0 : -1.0;
    const Vec3 force = sign * Vec3(f.fx[l], f.fy[l], f.fz[l]);
    if (later[q] & 1)
      deferred.push_back(
          {c.j[block + l], force.x(), force.y(), force.z(), f.tjx[l], f.tjy[l], f.tjz[l]});
    else
      deferred.push_back(
          {c.i[block + l], force.x(), force.y(), force.z(), f.tix[l], f.tiy[l], f.tiz[l]});
  }
}

// Claiming a line for writing (PREFETCHW) before a store to it: a store to a line another core
// has just read waits for that core to drop its copy, and the stores behind it wait too (they
// leave a core in order). Written as the instruction: without -mprfchw (the x86-64 baseline)
// GCC turns a write prefetch into a read one, and it drops a call to a function that only
// prefetches. It runs where the CPU has it (on x86-64; elsewhere there are no claims).
#if defined(__x86_64__)
bool cpu_claims_lines() {
  static const bool has = [] {
    unsigned a = 0, b = 0, c = 0, d = 0;
    return __get_cpuid(0x80000001u, &a, &b, &c, &d) != 0 && (c & bit_PRFCHW) != 0;
  }();
  return has;
}

inline void claim_line(const double* at) {
  asm volatile("prefetchw %0" : : "m"(*reinterpret_cast<const char*>(at)));
}
#else
constexpr bool cpu_claims_lines() {
  return false;
}

inline void claim_line(const double*) {}
#endif

// Claims the force line of the spheres the contacts [from, to) add to: their j, and their i when
// it is this thread's (from `first` on; another thread's sphere is only read, and its owner keeps
// the line).
inline void claim_spheres(const double* records, const ContactList& c, std::ptrdiff_t from,
                          std::ptrdiff_t to, std::ptrdiff_t first) {
  for (std::ptrdiff_t k = from; k < to; ++k) {
    const std::int32_t i = c.i[k];
    if (i >= first) claim_line(records + record_doubles * std::ptrdiff_t{i} + 8);
    claim_line(records + record_doubles * std::ptrdiff_t{c.j[k]} + 8);
  }
}

// Adds the contributions the threads deferred to the spheres [first, last), the
// threads' lists in thread order: each thread's contacts come after the earlier threads', so
// each sphere gets them in ascending order, after the ones its own sweep added. They go to
// spheres another thread has just read: with `claim`, both lines of the sphere eight entries
// ahead are claimed for writing, for these adds and for the update's.
void add_deferred(Particles& p, const std::vector<std::vector<Deferred>>& deferred,
                  std::ptrdiff_t first, std::ptrdiff_t last, bool claim) {
  constexpr std::size_t claim_distance = 8;
  const double* records = p.sphere_doubles();
  for (const std::vector<Deferred>& list : deferred)
    for (std::size_t q = 0; q < list.size(); ++q) {
      if (claim && q + claim_distance < list.size()) {
        const std::int32_t ahead = list[q + claim_distance].sphere;
        if (ahead >= first && ahead < last) {
          claim_line(records + record_doubles * std::ptrdiff_t{ahead});
          claim_line(records + record_doubles * std::ptrdiff_t{ahead} + 8);
        }
      }
      const Deferred& d = list[q];
      if (d.sphere >= first && d.sphere < last) {
        p.force[d.sphere] += Vec3(d.fx, d.fy, d.fz);
        p.torque[d.sphere] += Vec3(d.tx, d.ty, d.tz);
      }
    }
}

// Equal shares of contacts: thread t of `threads` takes the spheres from the j of contact
// count·t/T on, and the contacts listed under them (those with j ≥ that sphere, the list being
// sorted by j); `particles` for t = T. For a list not sorted by j (a bonded list as given, a
// checkpoint of an older order) the split points are made monotone, so the ranges still cover
// every sphere and contact once, and more contributions are deferred.
inline std::ptrdiff_t sweep_first_sphere(const ContactList& c, std::ptrdiff_t threads,
                                         std::ptrdiff_t t, std::ptrdiff_t particles) {
  if (t == threads) return particles;
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(c.size());
  std::ptrdiff_t at = 0;
  for (std::ptrdiff_t s = 1; s <= t; ++s)
    at = std::max<std::ptrdiff_t>(at, c.j[static_cast<std::size_t>(count * s / threads)]);
  return at;
}

// Per thread of a team, for UpdateBalance: when it finished its share of the update, and how
// long the share took [s].
struct ShareTimes {
  std::vector<double> finish_s, update_s;
  explicit ShareTimes(int slots)
      : finish_s(static_cast<std::size_t>(slots), 0.0),
        update_s(static_cast<std::size_t>(slots), 0.0) {}
};

// The first sphere of each of the team's sweep ranges, and the sphere count after the last.
std::vector<std::ptrdiff_t> sweep_ranges(const ContactList& c, int threads,
                                         std::ptrdiff_t particles) {
  std::vector<std::ptrdiff_t> first(static_cast<std::size_t>(threads) + 1);
  for (int t = 0; t <= threads; ++t)
    first[static_cast<std::size_t>(t)] = sweep_first_sphere(c, threads, t, particles);
  return first;
}

// After the team's barrier, when every sphere's sweep contributions are in and any thread may
// complete and update it: thread `rank`'s share of the spheres (UpdateBalance over the sweep's
// ranges), its deferred adds and update, and its times. Kept out of the sweep's parallel region:
// inlined there, with its data in five variables of the region, the one-thread step at
// 1,024,000 spheres ran 5–10 % slower in the native build (the same prefetches, a larger
// function).
[[gnu::noinline]] void complete_share(Particles& p, const ContactList& c,
                                      const std::vector<std::vector<Deferred>>& deferred,
                                      const SphereUpdate* update, const UpdateBalance& balance,
                                      int threads, int rank, double& max_v2, ShareTimes& times) {
  const std::vector<std::ptrdiff_t> first =
      sweep_ranges(c, threads, static_cast<std::ptrdiff_t>(p.size()));
  const std::ptrdiff_t share = balance.share_begin(rank, first);
  const std::ptrdiff_t share_end = balance.share_begin(rank + 1, first);
  const auto start = std::chrono::steady_clock::now();
  add_deferred(p, deferred, share, share_end, cpu_claims_lines());
  // These spheres are complete: no other thread touches them until the next step.
  if (update) max_v2 = update_spheres(p, *update, share, share_end);
  const auto finish = std::chrono::steady_clock::now();
  const std::size_t r = static_cast<std::size_t>(rank);
  times.finish_s[r] = std::chrono::duration<double>(finish.time_since_epoch()).count();
  times.update_s[r] = std::chrono::duration<double>(finish - start).count();
}

// The law on every contact, and each particle's force and torque sums, in one pass (and, for
// advance_steps, the integrator's update of every sphere once all sums are complete). Each
// thread takes a contiguous range of spheres and the contacts listed under them as j (the list
// is sorted by j), an equal share of the contacts: it evaluates them block by block, each
// contact's force and torques computed once in the vectorised law loop, and adds them to both
// spheres when the sphere is in its range and has no contact in an earlier thread's share (in
// the order by j, every sphere of its range). A contribution to any other sphere (the i of a
// contact across the split, behind the sweep) is deferred, in sweep order, to a short list.
// After the barrier each thread adds the deferred contributions to a share of the spheres (its
// own range, its ends moved by UpdateBalance to even out the threads' finishing times), the
// threads' lists in thread order, and updates them: every sphere's sums are added in ascending
// contact order from zero, the one-thread path's operations, so the bits are the same for any
// number of threads and any split. No thread reads another's contact arrays, and a sphere's record
// moves between cores only where a contact crosses the split.
template <class Law, bool Deforming, ShearKinematics Kinematics>
double evaluate_contacts(State& state, const Law& law, double dt, const SphereUpdate* update,
                         bool sums_zeroed) {
  // Hertz and Mindlin have no law for a stretched contact (√δ of a negative overlap).
  const bool bonded = state.neighbors.fixed;
  if (bonded && !Law::carries_tension)
    throw std::invalid_argument(
        "a fixed (bonded) contact list needs linear normal and tangential springs: Hertz and "
        "Mindlin contacts cannot carry tension");
  Particles& p = state.particles;
  ContactList& c = state.contacts;
  const NeighborList& nl = state.neighbors;
  const Mat3 h = state.cell.h;
  const Mat3 L = state.cell.velocity_gradient;
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(c.size());
  const std::ptrdiff_t particles = static_cast<std::ptrdiff_t>(p.size());
  const bool team = count >= parallel_threshold && omp_get_max_threads() > 1 && !omp_in_parallel();
  // Inside a fused segment (the update drifts the spheres and zeroes their sums for the next
  // step), the state after this evaluation is mid-step: nothing reads δ and F_n before the next
  // evaluation, and the segment's last one (no next kick) writes them. Not storing them saves two
  // of the twelve columns' stores a step (one thread 1–2 % faster at 16,000 spheres and 1–4 % at
  // 1,024,000, docs/results.md).
  const bool store_outputs = update == nullptr || update->next_kick == 0.0;
  // 1: the sphere's sums are added as its contacts are evaluated; 0: all deferred.
  std::vector<std::uint8_t> added(team && !nl.sorted_by_j ? p.size() : 0);
  // Per thread, the contributions its sweep deferred, in sweep order.
  std::vector<std::vector<Deferred>> deferred(team ? omp_get_max_threads() : 1);
  // Per thread, its spheres' max |v|² from the update (a maximum: exact in any order).
  std::vector<double> max_v2(team ? omp_get_max_threads() : 1, 0.0);
  ShareTimes times(team ? omp_get_max_threads() : 0);
  int team_size = 1;
#pragma omp parallel if (team)
  {
    ParticleBlock b; // per thread, on its stack: stays in L1
    ForceBlock f;
    alignas(64) double discarded[2 * block_size]; // δ and F_n nobody reads (store_outputs)
    const std::ptrdiff_t threads = omp_get_num_threads();
    const std::ptrdiff_t rank = omp_get_thread_num();
    const auto first_sphere = [&](std::ptrdiff_t t) {
      return sweep_first_sphere(c, threads, t, particles);
    };
    const std::ptrdiff_t first = first_sphere(rank);
    const std::ptrdiff_t last = first_sphere(rank + 1);
    const auto first_contact = [&](std::ptrdiff_t sphere) {
      const auto below = [sphere](std::int32_t j) { return j < sphere; };
      return static_cast<std::ptrdiff_t>(std::partition_point(c.j.begin(), c.j.end(), below) -
                                         c.j.begin());
    };
    const auto contact_split = [&](std::ptrdiff_t t) {
      if (t == threads) return count;
      std::ptrdiff_t at = 0;
      for (std::ptrdiff_t s = 1; s <= t; ++s)
        at = std::max(at, first_contact(first_sphere(s)));
      return at;
    };
    const std::ptrdiff_t begin = contact_split(rank);
    const std::ptrdiff_t end = contact_split(rank + 1);
    const bool alone = threads == 1;
    if (alone && !sums_zeroed) {
      std::fill(p.force.begin(), p.force.end(), Vec3::Zero());
      std::fill(p.torque.begin(), p.torque.end(), Vec3::Zero());
    }
    // A sphere's gather entries ascend (checkpoint_validation checks it): its first entry is its
    // first contact. Only this thread reads the flags of its spheres, so no barrier is needed.
    // In a list sorted by j every sphere of the range has its first contact here (as j, or as i
    // of a contact with a later j), so the range says which spheres this sweep adds to, and the
    // flags are set only for other lists (their pass took 10 µs of a team's 620 µs step at
    // 16,000 spheres).
    bool flags_needed = false;
    for (std::ptrdiff_t k = first; k < last && !alone && !nl.sorted_by_j; ++k) {
      const std::int32_t e0 = nl.offset[k], e1 = nl.offset[k + 1];
      added[k] = e0 == e1 || (nl.contact_of[e0] >> 1) >= begin;
      flags_needed |= !added[k];
    }
    for (std::ptrdiff_t k = first; k < last && !alone && !sums_zeroed; ++k) {
      p.force[k] = Vec3::Zero();
      p.torque[k] = Vec3::Zero();
    }
    std::vector<Deferred>& later = deferred[rank];
    if (!alone) later.reserve(static_cast<std::size_t>((end - begin) / 16));
    // The far partners' i spheres are prefetched a block ahead (lines 0 and 1 of the record; the
    // second for writing, as the add writes F and τ there): behind the sweep by more than the L2
    // holds, their loads would wait for L3 or memory. The loop has to stay here: moved into a
    // helper function, GCC 12 emitted no prefetch at all.
    const std::vector<std::int32_t>& far = nl.far_contacts;
    std::size_t next_far = static_cast<std::size_t>(
        std::lower_bound(far.begin(), far.end(), begin + block_size) - far.begin());
    const double* records = p.sphere_doubles();
    const bool claims_ahead = rank + 1 < threads && cpu_claims_lines();
    for (std::ptrdiff_t block = begin; block < end; block += block_size) {
      const std::ptrdiff_t n = std::min(block_size, end - block);
      const std::ptrdiff_t ahead = std::min(end, block + 2 * block_size);
      for (; next_far < far.size() && far[next_far] < ahead; ++next_far) {
        const std::int32_t i = c.i[far[next_far]];
        const double* record = records + record_doubles * std::ptrdiff_t{i};
        __builtin_prefetch(record, 0, 2);
        if (i >= first) // another thread's sphere is only read: its owner keeps the line
          __builtin_prefetch(record + 8, 1, 2);
        else
          __builtin_prefetch(record + 8, 0, 2);
      }
      // A later thread reads some of this thread's spheres in its sweep (see claim_spheres).
      if (claims_ahead)
        claim_spheres(records, c, block + block_size, std::min(end, block + 2 * block_size), first);
      load_block<Law>(block, n, p, c, h, b);
      if constexpr (Deforming && (Law::has_tangential || Law::has_damping))
        add_affine_velocity(n, L, b);
      evaluate_block<Law, Kinematics>(n, law, dt, bonded, b,
                                      columns_at(c, block, store_outputs ? nullptr : discarded), f);
      if (alone)
        add_block<Adds::all>(block, n, f, c, p, added, first, last, later);
      else if (!flags_needed)
        add_block<Adds::range>(block, n, f, c, p, added, first, last, later);
      else
        add_block<Adds::flagged>(block, n, f, c, p, added, first, last, later);
    }
    // One thread updates the spheres after the sweep, in one pass. Updating them in batches
    // during the sweep, as each one's sums completed, ran 3 % slower (docs/results.md), and the
    // order by j completes a sphere's sums only once its last contact as i has passed.
    if (update && alone) max_v2[0] = update_spheres(p, *update, 0, particles);
    if (!alone) {
#pragma omp barrier
      complete_share(p, c, deferred, update, state.update_balance, static_cast<int>(threads),
                     static_cast<int>(rank), max_v2[rank], times);
      if (rank == 0) team_size = static_cast<int>(threads);
    }
  }
  if (team_size > 1 && update) {
    const std::size_t n = static_cast<std::size_t>(team_size);
    state.update_balance.record({times.finish_s.data(), n}, {times.update_s.data(), n},
                                sweep_ranges(c, team_size, particles));
  }
  double largest = 0.0; // a NaN (a diverged sphere) stays: the bound it gives forces a check
  for (const double v : max_v2)
    if (!std::isnan(largest) && !(v <= largest)) largest = v;
  return largest;
}

template <class Law, ShearKinematics Kinematics>
double evaluate_contacts(State& state, const Law& law, double dt, bool deforming,
                         const SphereUpdate* update, bool sums_zeroed) {
  return deforming ? evaluate_contacts<Law, true, Kinematics>(state, law, dt, update, sums_zeroed)
                   : evaluate_contacts<Law, false, Kinematics>(state, law, dt, update, sums_zeroed);
}

// Returns the update's max |v|² (update_spheres; 0 without an update).
double evaluate(State& state, const Physics& physics, double dt,
                const SphereUpdate* update = nullptr, bool sums_zeroed = false) {
  // Wall forces are added after the sweep: the update would come before them.
  if (update && !state.walls.empty())
    throw std::logic_error("the fused sphere update needs a state without walls");
  // Nothing to apply (a leapfrog step that ends a segment): no passes over the spheres.
  if (update && update->end_kick == 0.0 && update->next_kick == 0.0) update = nullptr;
  const bool deforming = !state.cell.velocity_gradient.isZero(0.0);
  const bool ratcheting_free = physics.shear_kinematics == ShearKinematics::ratcheting_free;
  double max_v2 = 0.0;
  std::visit(
      [&](const auto& law) {
        using Law = std::decay_t<decltype(law)>;
        // Without a tangential part the kinematics change nothing: one kernel for both.
        constexpr auto ratcheting = ShearKinematics::ratcheting_free;
        if constexpr (Law::has_tangential)
          if (ratcheting_free)
            max_v2 =
                evaluate_contacts<Law, ratcheting>(state, law, dt, deforming, update, sums_zeroed);
        if (!Law::has_tangential || !ratcheting_free)
          max_v2 = evaluate_contacts<Law, ShearKinematics::contact_point>(state, law, dt, deforming,
                                                                          update, sums_zeroed);
      },
      physics.law);
  if (!state.walls.empty()) add_wall_forces(state, physics, dt);
  return max_v2;
}

} // namespace

void compute_forces(State& state, const Physics& physics) {
  evaluate(state, physics, physics.time_step);
}

double compute_forces(State& state, const Physics& physics, const SphereUpdate& update,
                      bool sums_zeroed) {
  return evaluate(state, physics, physics.time_step, &update, sums_zeroed);
}

ContactElastic contact_elastic(const State& state, const ContactLawVariant& law) {
  const Particles& p = state.particles;
  const ContactList& c = state.contacts;
  const bool bonded = state.neighbors.fixed;
  ContactElastic out;
  out.normal_stiffness.assign(c.size(), 0.0);
  out.tangential_stiffness.assign(c.size(), 0.0);
  out.potential_energy.assign(c.size(), 0.0);
  std::visit(
      [&](const auto& l) {
        for (std::size_t k = 0; k < c.size(); ++k) {
          if (!(c.overlap[k] > 0.0 || bonded)) continue; // apart: the step kept zeros
          // The geometry as evaluate_block builds it (the same operations).
          const double ri = p.radius[c.i[k]];
          const double rj = p.radius[c.j[k]];
          ContactGeometry g{};
          g.normal = {c.normal.x[k], c.normal.y[k], c.normal.z[k]};
          g.overlap = c.overlap[k];
          g.radius_i = ri;
          g.radius_j = rj;
          g.contact_radius = std::sqrt(ri * rj / (ri + rj) * g.overlap);
          const ContactHistory h{
              {c.shear_force.x[k], c.shear_force.y[k], c.shear_force.z[k]},
              {c.rolling_moment.x[k], c.rolling_moment.y[k], c.rolling_moment.z[k]},
              c.twisting_moment[k]};
          const ContactResponse r = l.at_rest(g, h);
          out.normal_stiffness[k] = r.normal_stiffness;
          out.tangential_stiffness[k] = r.tangential_stiffness;
          out.potential_energy[k] = r.potential_energy;
        }
      },
      law);
  return out;
}

void prepare(State& state, const Physics& physics) {
  if (needs_rebuild(state.neighbors, state.particles, state.cell))
    rebuild(state.neighbors, state.particles, state.cell, state.contacts);
  evaluate(state, physics, 0.0);
}

} // namespace granwave
