// Verlet list: finds every touching pair that an all-images search finds, through shear and
// compression of the cell, with rebuilds only when the skin criterion asks for them.
#include "src/checkpoint.hpp"
#include "src/integrator.hpp"
#include "src/neighbor_list.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <map>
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

// The spatial order relabels particles and contacts; the dynamics are those of the unordered run
// up to the summation order of each particle's force sum. Two runs through the same sheared,
// compressed history (rebuilds renew the order) against each other, particle by particle via
// the ids, and contact by contact with the flip of orientation.
TEST(NeighborList, SpatialOrderRelabelsWithoutChangingTheDynamics) {
  State plain = random_dense_state(300, 12.0, 7);
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{200.0}, MindlinTangential{80.0, 0.4},
                               ElasticPlasticRolling{0.2, 0.3}, ElasticTwisting{0.2});
  ph.damping = 0.2;
  ph.time_step = 2e-3;
  State ordered = plain;
  ordered.neighbors.spatial_order = true;
  prepare(plain, ph);
  prepare(ordered, ph);
  // The random insertion order is not the Z-order: the first build permuted.
  EXPECT_FALSE(std::is_sorted(ordered.particles.id.begin(), ordered.particles.id.end()));
  const Mat3 shear = (Mat3() << -0.01, 0.0, 0.2, 0.0, -0.01, 0.0, 0.0, 0.0, -0.03).finished();
  plain.cell.velocity_gradient = shear;
  ordered.cell.velocity_gradient = shear;
  for (int step = 0; step < 600; ++step) {
    advance(plain, ph);
    advance(ordered, ph);
  }
  ASSERT_GT(ordered.neighbors.builds, 3); // renewed several times
  ASSERT_EQ(touching_pairs_from_list(ordered), touching_pairs_brute_force(ordered));

  // Round-off: the same terms summed in another order differ by ~1e-16 relative; 600 steps with
  // 164 builds amplify that to (measured) 5e-15 of the box in position, 5e-14 of the largest
  // speed in v and ωR, 6e-14 of the largest shear force in the contacts' history. 1e-11 leaves
  // two decades; a history carried with the wrong sign through a flip fails it by far.
  const Particles& a = plain.particles;
  const Particles& b = ordered.particles;
  double v_max = 0.0;
  for (const Vec3& v : a.velocity)
    v_max = std::max(v_max, v.norm());
  ASSERT_GT(v_max, 0.0);
  double dx = 0.0, dv = 0.0, dw = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const auto id = static_cast<std::size_t>(b.id[k]);
    dx = std::max(dx, (b.position[k] - a.position[id]).norm());
    dv = std::max(dv, (b.velocity[k] - a.velocity[id]).norm());
    dw = std::max(dw, (b.angular_velocity[k] - a.angular_velocity[id]).norm() * a.radius[id]);
  }
  EXPECT_LT(dx, 1e-11 * 12.0);
  EXPECT_LT(dv, 1e-11 * v_max);
  EXPECT_LT(dw, 1e-11 * v_max);

  // Contact histories: the same pair by ids, its vectors negated where its orientation flipped.
  using IdKey = std::tuple<int, int, int, int, int>;
  std::map<IdKey, std::size_t> by_ids;
  for (std::size_t c = 0; c < plain.contacts.size(); ++c)
    if (plain.contacts.touching(c))
      by_ids[{plain.contacts.i[c], plain.contacts.j[c], plain.contacts.shift[c][0],
              plain.contacts.shift[c][1], plain.contacts.shift[c][2]}] = c;
  double shear_max = 0.0;
  for (const auto& [key, c] : by_ids)
    shear_max = std::max(shear_max, plain.contacts.shear_force[c].norm());
  ASSERT_GT(shear_max, 0.0);
  std::size_t matched = 0;
  double ds = 0.0, dr = 0.0;
  for (std::size_t c = 0; c < ordered.contacts.size(); ++c) {
    if (!ordered.contacts.touching(c)) continue;
    int i = b.id[static_cast<std::size_t>(ordered.contacts.i[c])];
    int j = b.id[static_cast<std::size_t>(ordered.contacts.j[c])];
    IVec3 s = ordered.contacts.shift[c].cast<int>();
    double sign = 1.0;
    if (!canonical_pair(i, j, s)) {
      std::swap(i, j);
      s = -s;
      sign = -1.0;
    }
    const auto it = by_ids.find({i, j, s[0], s[1], s[2]});
    ASSERT_NE(it, by_ids.end()) << "contact " << c << " has no partner in the unordered run";
    ++matched;
    ds = std::max(
        ds,
        (sign * ordered.contacts.shear_force[c] - plain.contacts.shear_force[it->second]).norm());
    dr = std::max(
        dr, (sign * ordered.contacts.rolling_moment[c] - plain.contacts.rolling_moment[it->second])
                .norm());
  }
  EXPECT_EQ(matched, by_ids.size());
  EXPECT_LT(ds, 1e-11 * shear_max);
  EXPECT_LT(dr, 1e-11 * shear_max); // R ~ 1 m: moments on the force scale
}

// A checkpoint holds the order and the ids: the ordered run resumes bit-identically, its later
// rebuilds renewing the order as the uninterrupted run does.
TEST(NeighborList, SpatialOrderResumesBitIdentically) {
  State s = random_dense_state(250, 11.0, 9);
  s.neighbors.spatial_order = true;
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{200.0}, MindlinTangential{80.0, 0.4},
                               ElasticPlasticRolling{0.2, 0.3}, ElasticTwisting{0.2});
  ph.damping = 0.2;
  ph.time_step = 2e-3;
  prepare(s, ph);
  s.cell.velocity_gradient << 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, -0.02;
  for (int k = 0; k < 200; ++k)
    advance(s, ph);
  const auto file = std::filesystem::temp_directory_path() / "granwave_spatial_order_test.h5";
  write_checkpoint(file, s, {"spatial_order_test", "", "", "test", ""});
  State r = read_checkpoint(file);
  std::filesystem::remove(file);
  EXPECT_TRUE(r.neighbors.spatial_order);
  EXPECT_EQ(r.particles.id, s.particles.id);
  const auto builds = s.neighbors.builds;
  for (int k = 0; k < 300; ++k) {
    advance(s, ph);
    advance(r, ph);
  }
  ASSERT_GT(s.neighbors.builds, builds); // the order was renewed after the restart
  EXPECT_EQ(r.particles.id, s.particles.id);
  const auto same = [](const auto& field_x, const auto& field_y) {
    const std::vector<Vec3> x = field_x.to_vector(), y = field_y.to_vector();
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(Vec3)) == 0;
  };
  EXPECT_TRUE(same(r.particles.position, s.particles.position));
  EXPECT_TRUE(same(r.particles.angular_velocity, s.particles.angular_velocity));
  EXPECT_EQ(r.contacts.shear_force, s.contacts.shear_force);
}

// The force sweep prefetches the i spheres of the contacts whose spheres lie far apart in the
// particle order: that list holds exactly those contacts, ascending, after a build and after a
// checkpoint is read back (it is derived, not stored). A build sorts the contacts by j, which the
// team's sweep relies on when sorted_by_j says so: also derived, and false for another order.
TEST(NeighborList, FarPartnersAreTheContactsApartBeyondTheWindow) {
  State s = random_dense_state(3000, 22.0, 5); // volume fraction ≈ 0.5: ~4 pairs a sphere
  s.neighbors.spatial_order = true;
  rebuild(s.neighbors, s.particles, s.cell, s.contacts);
  const auto far_of = [](const ContactList& c) {
    std::vector<std::int32_t> out;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (std::abs(c.j[k] - c.i[k]) > far_partner_places)
        out.push_back(static_cast<std::int32_t>(k));
    return out;
  };
  const std::vector<std::int32_t> expected = far_of(s.contacts);
  // 3,000 spheres in Z-order have partners beyond 1,024 places (across the curve's big blocks
  // and the periodic faces): the comparison is not between two empty lists.
  ASSERT_GT(expected.size(), s.contacts.size() / 100);
  EXPECT_EQ(s.neighbors.far_contacts, expected);
  EXPECT_TRUE(std::is_sorted(s.contacts.j.begin(), s.contacts.j.end()));
  EXPECT_TRUE(s.neighbors.sorted_by_j);
  const auto file = std::filesystem::temp_directory_path() / "granwave_far_partners_test.h5";
  write_checkpoint(file, s, {"far_partners_test", "", "", "test", ""});
  State r = read_checkpoint(file);
  std::filesystem::remove(file);
  EXPECT_EQ(r.neighbors.far_contacts, expected);
  EXPECT_TRUE(r.neighbors.sorted_by_j);
  // The first and last contacts swapped: j decreases at both places.
  ASSERT_LT(r.contacts.j.front(), r.contacts.j.back());
  ContactList swapped;
  const std::size_t last = r.contacts.size() - 1;
  for (std::size_t k = 0; k <= last; ++k) {
    const std::size_t from = k == 0 ? last : k == last ? 0 : k;
    swapped.push_back_key(r.contacts.i[from], r.contacts.j[from],
                          r.contacts.shift[from].cast<int>());
    swapped.copy_state(k, r.contacts, from);
  }
  rebuild_gather_index(r.neighbors, r.particles.size(), swapped);
  EXPECT_FALSE(r.neighbors.sorted_by_j);
}

// A contact stores its image shift in 16 bits: exactly within ±32767, refused beyond (a cell that
// narrow would be a malformed input, not a rounding).
TEST(ContactList, ImageShiftIsStoredExactlyOrRefused) {
  const IVec3 widest(-32767, 0, 32767);
  EXPECT_EQ(IVec3(narrow_shift(widest).cast<int>()), widest);
  EXPECT_THROW(narrow_shift(IVec3(0, 32768, 0)), std::out_of_range);
  EXPECT_THROW(narrow_shift(IVec3(-40000, 0, 0)), std::out_of_range);
  ContactList c;
  EXPECT_THROW(c.push_back_key(0, 1, IVec3(1 << 20, 0, 0)), std::out_of_range);
}

} // namespace
} // namespace granwave
