// Contact laws as small value types (SCIENCE §1, paper Eqs. 1–5): a law is composed of a
// normal, a tangential, a rolling and a twisting part, chosen once when the scene is built.
// `none` parts are empty types, so a law without rolling compiles to a loop without it.
#pragma once

#include <cmath>
#include <type_traits>
#include <variant>

#include "vec.hpp"

namespace granwave {

// A 3-vector as three plain doubles: the contact loop works on one contact per SIMD lane, so
// its arithmetic is written on scalars the compiler vectorises across contacts.
struct Triple {
  double x, y, z;
};
inline Triple operator+(Triple a, Triple b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Triple operator-(Triple a, Triple b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Triple operator*(double s, Triple a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Triple a, Triple b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Triple cross(Triple a, Triple b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Kinematics of one contact during one step, already expressed in the new contact frame; all
// increments are over the step. For a pair that does not touch, overlap and contact radius
// are 0 and the kernel discards the response.
struct ContactGeometry {
  Triple normal;                  // n, unit, from i to j
  double overlap;                 // δ ≥ 0 [m]
  double radius_i, radius_j;      // R_i, R_j [m]
  double contact_radius;          // a = √(R* δ) [m], the Hertz contact radius
  Triple tangential_displacement; // Δu_s [m], relative displacement of j's contact point
  Triple rolling_increment;       // Δθ_r [rad], tangent-plane part of (ω_j − ω_i) Δt
  double twisting_increment;      // Δθ_t [rad], n · (ω_j − ω_i) Δt
};

// Stored incremental quantities of a contact, rotated into the current contact plane.
struct ContactHistory {
  Triple shear_force;      // F_s [N] on j
  Triple rolling_moment;   // M_r [N·m] on j
  double twisting_moment;  // M_t [N·m] on j about n
};

struct ContactResponse {
  double normal_force;          // F_n [N], repulsive positive
  double normal_stiffness;      // k_n = dF_n/dδ [N/m]
  double tangential_stiffness;  // k_t [N/m]
  double potential_energy;      // U [J], elastic energy stored in the contact
  ContactHistory history;       // updated stored force and moments
};

// Scales v back onto the sphere |v| ≤ limit. Branch-free: the quotient is computed for every
// contact and kept by a select, so the contact loop vectorises (a branch would guard the
// division, which the compiler may not speculate).
inline Triple cap_magnitude(Triple v, double limit) {
  const double magnitude2 = dot(v, v);
  const double shrink = limit / std::sqrt(magnitude2);
  const double scale = magnitude2 > limit * limit ? shrink : 1.0;
  return scale * v;
}

// max(x, 0) on values (std::max takes references, which keeps the response in memory and the
// contact loop from vectorising).
inline double positive_part(double x) { return x > 0.0 ? x : 0.0; }

// ½ m² / k, or 0 for a zero stiffness (a part switched off by its parameter), branch-free.
// Written m² · (½/k): for a law constant k the quotient is loop-invariant, one division per
// block instead of one per contact.
inline double spring_energy(double m2, double stiffness) {
  const double energy = m2 * (0.5 / stiffness);
  return stiffness > 0.0 ? energy : 0.0;
}

// ---- normal parts --------------------------------------------------------------------------

// Hertz: F_n = (4/3) E* √R* δ^{3/2}, k_n = 2 E* √(R* δ), U = (8/15) E* √R* δ^{5/2}.
struct HertzNormal {
  double effective_modulus;  // E* = E / (2 (1 − ν²)) for identical materials [Pa]
  void evaluate(const ContactGeometry& g, ContactResponse& r) const {
    r.normal_stiffness = 2.0 * effective_modulus * g.contact_radius;
    r.normal_force = (2.0 / 3.0) * r.normal_stiffness * g.overlap;
    r.potential_energy = 0.4 * r.normal_force * g.overlap;
  }
};

// Linear spring: F_n = k_n δ (for verification).
struct LinearNormal {
  double stiffness;  // k_n [N/m]
  void evaluate(const ContactGeometry& g, ContactResponse& r) const {
    r.normal_stiffness = stiffness;
    r.normal_force = stiffness * g.overlap;
    r.potential_energy = 0.5 * stiffness * g.overlap * g.overlap;
  }
};

// ---- tangential parts ----------------------------------------------------------------------

// Incremental Mindlin (no-slip stiffness) with Coulomb cap |F_s| ≤ tan(μ) F_n:
// ΔF_s = −8 G* a Δu_s.
struct MindlinTangential {
  double effective_shear_modulus;  // G* = G / (2 (2 − ν)) for identical materials [Pa]
  double friction_coefficient;     // tan μ (μ is the friction angle) [-]
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    const double k = 8.0 * effective_shear_modulus * g.contact_radius;
    r.tangential_stiffness = k;
    r.history.shear_force = cap_magnitude(h.shear_force - k * g.tangential_displacement,
                                          friction_coefficient * positive_part(r.normal_force));
    r.potential_energy += 0.5 * dot(r.history.shear_force, r.history.shear_force) / k;
  }
};

// Linear tangential spring with Coulomb cap (for verification). An infinite coefficient means
// no cap: the limit is then ∞ (or NaN at F_n = 0), and neither compares below |F_s|².
struct LinearTangential {
  double stiffness;             // k_t [N/m]
  double friction_coefficient;  // tan μ [-]; infinity for no cap
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    r.tangential_stiffness = stiffness;
    r.history.shear_force = cap_magnitude(h.shear_force - stiffness * g.tangential_displacement,
                                          friction_coefficient * positive_part(r.normal_force));
    r.potential_energy += spring_energy(dot(r.history.shear_force, r.history.shear_force), stiffness);
  }
};

struct NoTangential {
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.tangential_stiffness = 0.0;
    r.history.shear_force = {0.0, 0.0, 0.0};
  }
};

// ---- rolling parts -------------------------------------------------------------------------

// Elastic–plastic rolling resistance: M_r = −k_m θ_r, |M_r| ≤ η_m F_n (R_i + R_j)/2.
struct ElasticPlasticRolling {
  double stiffness;  // k_m [N·m/rad]
  double friction;   // η_m [-]
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    r.history.rolling_moment = cap_magnitude(
        h.rolling_moment - stiffness * g.rolling_increment,
        friction * positive_part(r.normal_force) * 0.5 * (g.radius_i + g.radius_j));
    r.potential_energy +=
        spring_energy(dot(r.history.rolling_moment, r.history.rolling_moment), stiffness);
  }
};

struct NoRolling {
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.history.rolling_moment = {0.0, 0.0, 0.0};
  }
};

// ---- twisting parts ------------------------------------------------------------------------

// Elastic twisting: M_t = −k_tw θ_t about n, no cap (the published model).
struct ElasticTwisting {
  double stiffness;  // k_tw [N·m/rad]
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    const double m = h.twisting_moment - stiffness * g.twisting_increment;
    r.history.twisting_moment = m;
    r.potential_energy += spring_energy(m * m, stiffness);
  }
};

struct NoTwisting {
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.history.twisting_moment = 0.0;
  }
};

// ---- composition ---------------------------------------------------------------------------

template <class Normal, class Tangential, class Rolling, class Twisting>
struct ContactLaw {
  Normal normal;
  Tangential tangential;
  Rolling rolling;
  Twisting twisting;

  static constexpr bool has_tangential = !std::is_same_v<Tangential, NoTangential>;
  static constexpr bool has_rolling = !std::is_same_v<Rolling, NoRolling>;
  static constexpr bool has_twisting = !std::is_same_v<Twisting, NoTwisting>;

  ContactResponse respond(const ContactGeometry& g, const ContactHistory& h) const {
    ContactResponse r{};
    normal.evaluate(g, r);
    tangential.evaluate(g, h, r);
    rolling.evaluate(g, h, r);
    twisting.evaluate(g, h, r);
    return r;
  }
};

using NormalPart = std::variant<HertzNormal, LinearNormal>;
using TangentialPart = std::variant<MindlinTangential, LinearTangential, NoTangential>;
using RollingPart = std::variant<ElasticPlasticRolling, NoRolling>;
using TwistingPart = std::variant<ElasticTwisting, NoTwisting>;

namespace detail {
template <class... Ts>
struct TypeList {};
template <class A, class B>
struct Concat;
template <class... As, class... Bs>
struct Concat<TypeList<As...>, TypeList<Bs...>> {
  using type = TypeList<As..., Bs...>;
};
template <class N, class T, class R, class... Ws>
using LawsOverTwisting = TypeList<ContactLaw<N, T, R, Ws>...>;
template <class N, class T, class... Rs>
struct LawsOverRolling;
template <class N, class T>
struct LawsOverRolling<N, T> {
  using type = TypeList<>;
};
template <class N, class T, class R, class... Rs>
struct LawsOverRolling<N, T, R, Rs...> {
  using type = typename Concat<LawsOverTwisting<N, T, R, ElasticTwisting, NoTwisting>,
                               typename LawsOverRolling<N, T, Rs...>::type>::type;
};
template <class N, class... Ts>
struct LawsOverTangential;
template <class N>
struct LawsOverTangential<N> {
  using type = TypeList<>;
};
template <class N, class T, class... Ts>
struct LawsOverTangential<N, T, Ts...> {
  using type = typename Concat<typename LawsOverRolling<N, T, ElasticPlasticRolling, NoRolling>::type,
                               typename LawsOverTangential<N, Ts...>::type>::type;
};
template <class N>
using LawsOver = typename LawsOverTangential<N, MindlinTangential, LinearTangential, NoTangential>::type;
template <class L>
struct VariantOf;
template <class... Ls>
struct VariantOf<TypeList<Ls...>> {
  using type = std::variant<Ls...>;
};
}  // namespace detail

// Every composition of the parts above; visited once per force evaluation.
using ContactLawVariant = typename detail::VariantOf<typename detail::Concat<
    detail::LawsOver<HertzNormal>, detail::LawsOver<LinearNormal>>::type>::type;

inline ContactLawVariant compose_contact_law(const NormalPart& n, const TangentialPart& t,
                                             const RollingPart& r, const TwistingPart& w) {
  return std::visit(
      [](const auto& nn, const auto& tt, const auto& rr, const auto& ww) -> ContactLawVariant {
        return ContactLaw<std::decay_t<decltype(nn)>, std::decay_t<decltype(tt)>,
                          std::decay_t<decltype(rr)>, std::decay_t<decltype(ww)>>{nn, tt, rr, ww};
      },
      n, t, r, w);
}

}  // namespace granwave
