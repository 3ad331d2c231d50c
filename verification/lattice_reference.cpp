// Bloch reference of a lattice case file (verification_formulas §0, §1c).
#include "verification/lattice_reference.hpp"

#include "verification/references.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <variant>

namespace granwave::verification {
namespace {

// Rows: the cell axes in crystal coordinates, written out here (not taken from src/) so the
// reference does not share the geometry it checks.
Mat3 cell_axes(const std::string& type, const std::string& orientation) {
  const double r2 = 1.0 / std::sqrt(2.0), r3 = 1.0 / std::sqrt(3.0), r6 = 1.0 / std::sqrt(6.0);
  Mat3 m;
  if (orientation == "[001]") {
    if (type == "fcc")
      m << r2, r2, 0, -r2, r2, 0, 0, 0, 1;
    else
      m = Mat3::Identity();
  } else if (orientation == "[110]") {
    m << r2, -r2, 0, 0, 0, 1, r2, r2, 0;
  } else if (orientation == "[111]") {
    m << r2, -r2, 0, r6, r6, -2 * r6, r3, r3, r3;
  } else {
    throw std::invalid_argument("lattice_reference: unknown orientation '" + orientation + "'");
  }
  return m;
}

LatticeSprings closed_form_springs(const Scene& scene, double radius, double overlap) {
  const double e = scene.material.young_modulus, nu = scene.material.poisson_ratio;
  const double r_eff = effective_radius(radius, radius);
  LatticeSprings s;
  s.lever_arm = radius - 0.5 * overlap;
  std::visit(
      [&](const auto& normal) {
        using T = std::decay_t<decltype(normal)>;
        if constexpr (std::is_same_v<T, HertzNormal>) {
          const double e_eff = effective_young_modulus(e, nu, e, nu);
          s.normal_stiffness = hertz_normal_stiffness(e_eff, r_eff, overlap);
          s.normal_force = hertz_normal_force(e_eff, r_eff, overlap);
        } else {
          s.normal_stiffness = normal.normal_stiffness;
          s.normal_force = normal.normal_stiffness * overlap;
        }
      },
      scene.normal);
  std::visit(
      [&](const auto& tangential) {
        using T = std::decay_t<decltype(tangential)>;
        if constexpr (std::is_same_v<T, MindlinTangential>) {
          const double g = shear_modulus(e, nu);
          s.tangential_stiffness =
              mindlin_tangential_stiffness(effective_shear_modulus(g, nu, g, nu), r_eff, overlap);
        } else if constexpr (std::is_same_v<T, LinearTangential>) {
          s.tangential_stiffness = tangential.tangential_stiffness;
        }
      },
      scene.tangential);
  if (const auto* r = std::get_if<ElasticPlasticRolling>(&scene.rolling))
    s.rolling_stiffness = r->rolling_stiffness;
  if (const auto* t = std::get_if<ElasticTwisting>(&scene.twisting))
    s.twisting_stiffness = t->twisting_stiffness;
  return s;
}

} // namespace

LatticeReference lattice_reference(const Scene& scene) {
  const auto* l = std::get_if<LatticePacking>(&scene.packing);
  if (!l) throw std::invalid_argument(scene.file.string() + ": the packing is not a lattice");
  LatticeReference ref;
  ref.cube_edge = l->constant;
  ref.axes = cell_axes(l->type, l->orientation);
  const double a = l->constant;
  ref.nearest = l->type == "sc"    ? a
                : l->type == "bcc" ? std::sqrt(3.0) / 2.0 * a
                                   : a / std::sqrt(2.0);
  ref.radius = l->radius.value_or(0.5 * ref.nearest);
  ref.overlap = 2.0 * ref.radius - ref.nearest;
  const double mass = sphere_mass(ref.radius, scene.material.density);
  const double inertia = 0.4 * mass * ref.radius * ref.radius;
  const LatticeSprings springs = closed_form_springs(scene, ref.radius, ref.overlap);
  ref.lattice = l->type == "sc"    ? simple_cubic_lattice(a, mass, inertia, springs)
                : l->type == "bcc" ? bcc_lattice(a, mass, inertia, springs)
                                   : fcc_lattice(a, mass, inertia, springs);
  for (Vec3& d : ref.lattice.half_neighbors)
    d = ref.axes * d;
  return ref;
}

std::array<ColumnMode, 6> column_modes(const SphereLattice& lattice, double wavenumber) {
  const BlochModes m = bloch_modes(lattice, wavenumber * Vec3::UnitZ());
  std::array<ColumnMode, 6> out;
  for (int b = 0; b < 6; ++b) {
    const auto x = m.amplitude.col(b);
    double total = 0.0;
    for (int c = 0; c < 3; ++c) {
      out[b].translation[c] = lattice.mass * std::norm(x(c));
      total += out[b].translation[c];
    }
    out[b].rotation = lattice.inertia * x.tail<3>().squaredNorm();
    total += out[b].rotation;
    out[b].translation /= total;
    out[b].rotation /= total;
    out[b].frequency = m.frequency[b];
  }
  return out;
}

double acoustic_frequency(const SphereLattice& lattice, double wavenumber, int axis) {
  for (const ColumnMode& mode : column_modes(lattice, wavenumber)) // ascending
    if (mode.translation[axis] > polarisation_threshold) return mode.frequency;
  throw std::invalid_argument("acoustic_frequency: no mode polarised along the axis");
}

} // namespace granwave::verification
