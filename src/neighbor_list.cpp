// Verlet list from a cell list in fractional coordinates, with history carried across builds.
#include "neighbor_list.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <tuple>

namespace granwave {
namespace {

using Key = std::tuple<std::int32_t, std::int32_t, int, int, int>;

Key key_of(std::int32_t i, std::int32_t j, const IVec3& s) {
  return {i, j, s[0], s[1], s[2]};
}

struct Candidate {
  std::int32_t i, j;
  IVec3 shift;
};

// The list's order: by j, then i (< j), then shift. The force evaluation sweeps the contacts in
// this order, so each contact's other sphere i lies behind the sweep, touched as a j moments
// before, mostly still in cache; sorted by i, the j spheres lay ahead of it, not yet loaded
// (docs/results.md: 1.08× at 16,000 and 1,024,000 spheres).
bool less_candidate(const Candidate& a, const Candidate& b) {
  return key_of(a.j, a.i, a.shift) < key_of(b.j, b.i, b.shift);
}

// All images, for cells too small for a 3×3×3 cell stencil.
void brute_force_pairs(const Particles& p, const PeriodicCell& cell, double skin,
                       std::vector<Candidate>& out) {
  const std::size_t n = p.size();
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const Vec3 widths = cell.perpendicular_widths();
  IVec3 range;
  for (int a = 0; a < 3; ++a)
    range[a] = static_cast<int>(std::ceil((2.0 * rmax + skin) / widths[a])) + 1;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j)
      for (int sx = -range[0]; sx <= range[0]; ++sx)
        for (int sy = -range[1]; sy <= range[1]; ++sy)
          for (int sz = -range[2]; sz <= range[2]; ++sz) {
            const IVec3 s(sx, sy, sz);
            if (!canonical_pair(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), s))
              continue;
            const Vec3 d = p.position[j] + cell.image_offset(s) - p.position[i];
            const double cut = p.radius[i] + p.radius[j] + skin;
            if (d.squaredNorm() < cut * cut)
              out.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), s});
          }
}

void cell_list_pairs(const Particles& p, const PeriodicCell& cell, const std::vector<Vec3>& frac,
                     const std::array<int, 3>& bins, double skin, std::vector<Candidate>& out) {
  const std::size_t n = p.size();
  const int total = bins[0] * bins[1] * bins[2];
  std::vector<int> bin_of(n);
  std::vector<int> start(total + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    int b[3];
    for (int a = 0; a < 3; ++a)
      b[a] = std::min(static_cast<int>(frac[k][a] * bins[a]), bins[a] - 1);
    bin_of[k] = (b[0] * bins[1] + b[1]) * bins[2] + b[2];
    ++start[bin_of[k] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> members(n);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < n; ++k)
    members[fill[bin_of[k]]++] = static_cast<int>(k);

  for (std::size_t i = 0; i < n; ++i) {
    const int bi = bin_of[i];
    const int b0 = bi / (bins[1] * bins[2]);
    const int b1 = (bi / bins[2]) % bins[1];
    const int b2 = bi % bins[2];
    for (int o0 = -1; o0 <= 1; ++o0)
      for (int o1 = -1; o1 <= 1; ++o1)
        for (int o2 = -1; o2 <= 1; ++o2) {
          int c[3] = {b0 + o0, b1 + o1, b2 + o2};
          IVec3 s = IVec3::Zero();
          for (int a = 0; a < 3; ++a) {
            if (c[a] < 0) {
              c[a] += bins[a];
              s[a] = -1;
            } else if (c[a] >= bins[a]) {
              c[a] -= bins[a];
              s[a] = 1;
            }
          }
          const int cb = (c[0] * bins[1] + c[1]) * bins[2] + c[2];
          for (int m = start[cb]; m < start[cb + 1]; ++m) {
            const int j = members[m];
            if (static_cast<std::size_t>(j) <= i) continue;
            const Vec3 d = p.position[j] + cell.image_offset(s) - p.position[i];
            const double cut = p.radius[i] + p.radius[j] + skin;
            if (d.squaredNorm() < cut * cut) out.push_back({static_cast<std::int32_t>(i), j, s});
          }
        }
  }
}

// 10 bits of each bin index interleaved (x highest): the Z-order curve through the bins.
std::uint32_t morton_key(const std::array<int, 3>& b) {
  std::uint32_t key = 0;
  for (int bit = 9; bit >= 0; --bit)
    for (int a = 0; a < 3; ++a)
      key = (key << 1) | ((static_cast<std::uint32_t>(b[a]) >> bit) & 1u);
  return key;
}

// new_to_old of the Z-order of the particles' bins (ties: old order), or empty when the order
// is already that one.
std::vector<std::int32_t> spatial_order(const std::vector<Vec3>& frac,
                                        const std::array<int, 3>& bins) {
  const std::size_t n = frac.size();
  std::vector<std::pair<std::uint32_t, std::int32_t>> keyed(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::array<int, 3> b{};
    for (int a = 0; a < 3; ++a)
      b[a] = std::min(static_cast<int>(frac[k][a] * bins[a]), bins[a] - 1);
    keyed[k] = {morton_key(b), static_cast<std::int32_t>(k)};
  }
  if (std::is_sorted(keyed.begin(), keyed.end())) return {};
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::int32_t> new_to_old(n);
  for (std::size_t k = 0; k < n; ++k)
    new_to_old[k] = keyed[k].second;
  return new_to_old;
}

// Applies new_to_old to the particles and to what is indexed by particle in this build (the
// fractional positions, the wrap jumps, the old contacts' keys, kept canonical).
void reorder(const std::vector<std::int32_t>& new_to_old, Particles& particles,
             std::vector<Vec3>& frac, std::vector<IVec3>& jump, ContactList& contacts) {
  particles.permute(new_to_old);
  const std::size_t n = new_to_old.size();
  std::vector<std::int32_t> old_to_new(n);
  std::vector<Vec3> frac_new(n);
  std::vector<IVec3> jump_new(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto old = static_cast<std::size_t>(new_to_old[k]);
    old_to_new[old] = static_cast<std::int32_t>(k);
    frac_new[k] = frac[old];
    jump_new[k] = jump[old];
  }
  frac = std::move(frac_new);
  jump = std::move(jump_new);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    contacts.i[c] = old_to_new[static_cast<std::size_t>(contacts.i[c])];
    contacts.j[c] = old_to_new[static_cast<std::size_t>(contacts.j[c])];
    if (!canonical_pair(contacts.i[c], contacts.j[c], contacts.shift[c])) contacts.flip(c);
  }
}

} // namespace

double skin_reach(const NeighborList& list, const PeriodicCell& cell, double max_u) {
  const Mat3 affine = matrix_times(cell.h, list.reference_h.inverse());
  const double distortion = (affine - Mat3::Identity()).norm(); // Frobenius ≥ spectral norm
  return 2.0 * max_u + distortion * (2.0 * list.max_radius + list.skin);
}

bool needs_rebuild(const NeighborList& list, const Particles& particles, const PeriodicCell& cell,
                   double* max_u2_out) {
  if (max_u2_out) *max_u2_out = 0.0;
  if (list.fixed) return false;
  const std::size_t n = particles.size();
  if (list.reference_position.size() != n) return true;
  const Mat3 affine = matrix_times(cell.h, list.reference_h.inverse());
  double max_u2 = 0.0; // a maximum is exact in any order: the same for any thread count
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) reduction(max : max_u2) if (count >= parallel_threshold)
  for (std::ptrdiff_t k = 0; k < count; ++k)
    max_u2 = std::max(
        max_u2, (particles.position[k] - times(affine, list.reference_position[k])).squaredNorm());
  if (max_u2_out) *max_u2_out = max_u2;
  return skin_reach(list, cell, std::sqrt(max_u2)) >= list.skin;
}

void index_contact_order(NeighborList& list, const ContactList& contacts) {
  list.sorted_by_j = std::is_sorted(contacts.j.begin(), contacts.j.end());
  list.far_contacts.clear();
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const std::int64_t apart = std::int64_t{contacts.j[c]} - std::int64_t{contacts.i[c]};
    if (apart > far_partner_places || apart < -far_partner_places)
      list.far_contacts.push_back(static_cast<std::int32_t>(c));
  }
}

void rebuild_gather_index(NeighborList& list, std::size_t particle_count,
                          const ContactList& contacts) {
  list.offset.assign(particle_count + 1, 0);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    ++list.offset[contacts.i[c] + 1];
    ++list.offset[contacts.j[c] + 1];
  }
  std::partial_sum(list.offset.begin(), list.offset.end(), list.offset.begin());
  list.contact_of.assign(2 * contacts.size(), 0);
  std::vector<std::int32_t> fill(list.offset.begin(), list.offset.end() - 1);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    list.contact_of[fill[contacts.i[c]]++] = static_cast<std::int32_t>(2 * c);
    list.contact_of[fill[contacts.j[c]]++] = static_cast<std::int32_t>(2 * c + 1);
  }
  index_contact_order(list, contacts);
}

void rebuild(NeighborList& list, Particles& particles, const PeriodicCell& cell,
             ContactList& contacts) {
  const std::size_t n = particles.size();
  // Wrap into the primary cell; remember each particle's lattice jump to remap old keys.
  const Mat3 h_inv = cell.h.inverse();
  std::vector<Vec3> frac(n);
  std::vector<IVec3> jump(n);
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 s = times(h_inv, particles.position[k]);
    IVec3 w;
    for (int a = 0; a < 3; ++a)
      w[a] = static_cast<int>(std::floor(s[a]));
    s -= w.cast<double>();
    for (int a = 0; a < 3; ++a)
      s[a] = std::clamp(s[a], 0.0, std::nextafter(1.0, 0.0));
    particles.position[k] -= cell.image_offset(w);
    frac[k] = s;
    jump[k] = w;
  }

  const double rmax = n ? *std::max_element(particles.radius.begin(), particles.radius.end()) : 0.0;
  const Vec3 widths = cell.perpendicular_widths();
  std::array<int, 3> bins{};
  bool small = false;
  for (int a = 0; a < 3; ++a) {
    bins[a] = std::clamp(static_cast<int>(widths[a] / (2.0 * rmax + list.skin)), 1, 1024);
    small = small || bins[a] < 3;
  }
  if (list.spatial_order && !list.fixed && n > 1) {
    const std::vector<std::int32_t> new_to_old = spatial_order(frac, bins);
    if (!new_to_old.empty()) reorder(new_to_old, particles, frac, jump, contacts);
  }
  std::vector<Candidate> pairs;
  pairs.reserve(8 * n);
  if (n > 0) {
    if (small)
      brute_force_pairs(particles, cell, list.skin, pairs);
    else
      cell_list_pairs(particles, cell, frac, bins, list.skin, pairs);
  }
  std::sort(pairs.begin(), pairs.end(), less_candidate);

  // Old keys in the new (wrapped) frame: d = x_j + h s − x_i with x → x − h w gives s + w_j − w_i.
  const std::size_t old_count = contacts.size();
  std::vector<std::pair<Key, std::size_t>> old_keys;
  old_keys.reserve(old_count);
  for (std::size_t c = 0; c < old_count; ++c) {
    if (!contacts.touching(c)) continue;
    const IVec3 s = contacts.shift[c].cast<int>() + jump[contacts.j[c]] - jump[contacts.i[c]];
    old_keys.emplace_back(key_of(contacts.i[c], contacts.j[c], s), c);
  }
  std::sort(old_keys.begin(), old_keys.end());

  ContactList fresh;
  fresh.resize(pairs.size());
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    fresh.i[c] = pairs[c].i;
    fresh.j[c] = pairs[c].j;
    fresh.shift[c] = narrow_shift(pairs[c].shift);
    const Key k = key_of(pairs[c].i, pairs[c].j, pairs[c].shift);
    auto it = std::lower_bound(old_keys.begin(), old_keys.end(), std::make_pair(k, std::size_t{0}));
    if (it != old_keys.end() && it->first == k) {
      fresh.copy_state(c, contacts, it->second);
    }
  }
  contacts = std::move(fresh);

  list.reference_position = particles.position.to_vector();
  list.reference_h = cell.h;
  list.max_radius = rmax;
  ++list.builds;
  rebuild_gather_index(list, n, contacts);
}

} // namespace granwave
