// Verlet list: finds every touching pair that an all-images search finds, through shear and
// compression of the cell, with rebuilds only when the skin criterion asks for them.
#include "src/integrator.hpp"
#include "src/neighbor_list.hpp"

#include <gtest/gtest.h>
#include <random>
#include <set>
#include <tuple>

namespace granwave {
namespace {

using PairKey = std::tuple<int, int, int, int, int>;

// Independent reference: every pair and every image within reach, touching (δ > 0).
std::set<PairKey> touching_pairs_brute_force(const State& s) {
  std::set<PairKey> out;
  const auto& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i; j < p.size(); ++j)
      for (int a = -2; a <= 2; ++a)
        for (int b = -2; b <= 2; ++b)
          for (int c = -2; c <= 2; ++c) {
            const IVec3 sh(a, b, c);
            if (i == j && (sh.isZero() || std::make_tuple(a, b, c) < std::make_tuple(0, 0, 0)))
              continue;
            const Vec3 d = p.position[j] + s.cell.image_offset(sh) - p.position[i];
            if (d.norm() < p.radius[i] + p.radius[j]) out.insert({int(i), int(j), a, b, c});
          }
  return out;
}

std::set<PairKey> touching_pairs_from_list(const State& s) {
  std::set<PairKey> out;
  for (std::size_t c = 0; c < s.contacts.size(); ++c)
    if (s.contacts.overlap[c] > 0.0)
      out.insert({s.contacts.i[c], s.contacts.j[c], s.contacts.shift[c][0], s.contacts.shift[c][1],
                  s.contacts.shift[c][2]});
  return out;
}

State random_dense_state(std::size_t n, double box, std::uint64_t seed) {
  State s;
  s.cell.h = box * Mat3::Identity();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k)
    s.particles.add_sphere(box * Vec3(u(rng), u(rng), u(rng)), 0.5 + 0.5 * u(rng), 1.0);
  s.neighbors.skin = 0.1;
  return s;
}

TEST(NeighborList, FindsAllContactsUnderShearAndCompression) {
  State s = random_dense_state(120, 6.0, 3);
  Physics ph;
  ph.law = compose_contact_law(LinearNormal{10.0}, NoTangential{}, NoRolling{}, NoTwisting{});
  ph.time_step = 1e-3;
  prepare(s, ph);
  // Shear plus compression: the affine motion alone must not break the list.
  s.cell.velocity_gradient << -0.02, 0.0, 0.3, 0.0, -0.02, 0.0, 0.0, 0.0, -0.05;
  for (int step = 0; step < 1000; ++step) {
    advance(s, ph);
    if (step % 100 == 0) {
      ASSERT_EQ(touching_pairs_from_list(s), touching_pairs_brute_force(s)) << "step " << step;
    }
  }
  EXPECT_GT(s.neighbors.builds, 1);
}

TEST(NeighborList, AffineMotionAloneRebuildsOnlyWhenTheCellHasDeformedBeyondTheSkin) {
  State s = random_dense_state(50, 8.0, 5);
  s.neighbors.skin = 0.2;
  Physics ph;
  ph.law = compose_contact_law(LinearNormal{1.0}, NoTangential{}, NoRolling{}, NoTwisting{});
  ph.time_step = 1e-3;
  for (auto& v : s.particles.velocity)
    v.setZero();
  prepare(s, ph);
  const auto builds = s.neighbors.builds;
  // Affine strain of 1e-3 (far below skin / (2 R_max + skin) ≈ 0.09): no rebuild expected.
  EXPECT_FALSE(needs_rebuild(s.neighbors, s.particles, s.cell));
  Mat3 f = Mat3::Identity();
  f(0, 2) = 1e-3;
  s.cell.h = f * s.cell.h;
  for (auto& x : s.particles.position)
    x = f * x;
  EXPECT_FALSE(needs_rebuild(s.neighbors, s.particles, s.cell));
  // A fluctuation displacement of more than skin/2 of one particle must trigger one.
  s.particles.position[0].x() += 0.11;
  EXPECT_TRUE(needs_rebuild(s.neighbors, s.particles, s.cell));
  EXPECT_EQ(s.neighbors.builds, builds);
}

} // namespace
} // namespace granwave
