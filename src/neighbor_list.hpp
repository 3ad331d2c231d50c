// Verlet list with skin built from a cell list in fractional coordinates (periodic, any
// triclinic cell). The list is valid while no pair can have come into contact unseen:
// rebuild when 2·max|u| + ‖F − I‖·(2 R_max + skin) ≥ skin, with u the displacement of each
// particle since the last build after removing the affine motion F = h h_ref⁻¹ of the cell
// (so a deforming cell does not force rebuilds by itself).
#pragma once

#include "contacts.hpp"
#include "particles.hpp"
#include "periodic_cell.hpp"

#include <cstdint>
#include <vector>

namespace granwave {

struct NeighborList {
  double skin = 0.0;                    // extra search distance beyond R_i + R_j [m]
  std::vector<Vec3> reference_position; // x at the last build [m]
  Mat3 reference_h = Mat3::Identity();  // h at the last build [m]
  double max_radius = 0.0;              // R_max at the last build [m]
  // Per-particle gather index (CSR): entries of particle p are contact_of[offset[p] .. offset[p+1])
  // encoded as 2·c + side (side 0: p is i of contact c; side 1: p is j). Fixed order, so force
  // sums are identical for any thread count.
  std::vector<std::int32_t> offset;
  std::vector<std::int32_t> contact_of;
  // The contacts whose spheres lie more than far_partner_places apart in the particle order,
  // ascending: the force sweep prefetches their i sphere a block ahead. Derived from the
  // contacts (rebuild_gather_index, index_contact_order), not stored in checkpoints.
  std::vector<std::int32_t> far_contacts;
  // The contacts' j never decrease along the list (every build sorts them so; a bonded list as
  // given or a checkpoint of an older order may not be): then a team's sweep adds to every sphere
  // of its range without per-sphere flags. Derived with far_contacts, not stored in checkpoints.
  bool sorted_by_j = false;
  std::int64_t builds = 0;
  bool fixed = false; // a fixed contact list (bonded verification lattices): never rebuilt
  // Each build first puts the particles in a spatial (Morton, Z-order) order of their cell-list
  // bins, so that the contacts' gathers touch nearby memory: beyond the caches a random order
  // costs 2–3× per step (docs/results.md, Performance). The arrays are permuted; Particles::id
  // stays.
  // Off where index lists outlive a build (probes, verification set-ups).
  bool spatial_order = false;
};

// True when the list may miss a contact at the current configuration. max_u2, if given, gets
// max|u|² over the particles [m²] (0 where the reference does not hold them all).
bool needs_rebuild(const NeighborList& list, const Particles& particles, const PeriodicCell& cell,
                   double* max_u2 = nullptr);

// The check's reach 2 max|u| + ‖F − I‖ (2 R_max + skin) for a given max|u| [m]: a build is due
// when it reaches the skin.
double skin_reach(const NeighborList& list, const PeriodicCell& cell, double max_u);

// Wraps particles into the cell, puts them in the spatial order when list.spatial_order (the
// contacts' keys remapped, particle ids kept), rebuilds the candidate pairs
// (|d| < R_i + R_j + skin), carries the history of pairs already in `contacts` over (keys
// remapped by the wrap and the order) and rebuilds the gather index. Pairs are sorted by
// (j, i, shift), with i ≤ j (canonical_pair).
void rebuild(NeighborList& list, Particles& particles, const PeriodicCell& cell,
             ContactList& contacts);

// Rebuilds only the per-particle gather index and the far-partner list of `contacts` (after
// contacts were set directly).
void rebuild_gather_index(NeighborList& list, std::size_t particle_count,
                          const ContactList& contacts);

// A contact's spheres are far partners beyond this many places of the particle order. The step
// sweeps the contacts in the order of j and reads each i from behind the sweep: the last ~1,600
// spheres' data (641 bytes each) fit the 1 MB L2, so partners within 1,024 places are still
// there, and further ones come from L3 or memory (docs/results.md: 256, 1,024, 2,048 and
// 8,192 measured at 16,000 and 1,024,000 spheres).
inline constexpr std::int32_t far_partner_places = 1024;

// Rebuilds list.far_contacts and list.sorted_by_j from the contacts' i and j.
void index_contact_order(NeighborList& list, const ContactList& contacts);

} // namespace granwave
