// Contact laws as small value types (SCIENCE §1, paper Eqs. 1–5): a law is composed of a
// normal, a tangential, a rolling and a twisting part and a normal damping part, chosen once
// when the scene is built.
// `none` parts are empty types, so a law without rolling compiles to a loop without it.
//
// Every part carries what the rest of the code needs from it, so that adding one is its struct
// here and its entry in its slot's list (PartList below), plus its reference formula in
// tests/contact_part_references.hpp; the scene loader, the law variant (the product of the
// slot lists) and the test suites are generated from the lists. A part has:
//   name             its model name in the case file (`contact.<slot>.model`);
//   parse(r)         reads its keys (its field names) through a reader r: r.positive(key),
//                    r.non_negative(key), r.angle(key) (a friction angle in [0, π/2) rad),
//                    r.optional_angle(key) (std::optional<double>), r.restitution(key) (a
//                    coefficient of restitution in (0, 1]);
//   derive(m)        optional: fills the constants derived from the material and the angles
//                    (E*, G*, tan μ), called by compose_contact_law(..., material), the one
//                    place they are derived;
//   carries_tension  whether it has a law for δ < 0 (the bonded contacts of a fixed list);
//   evaluate(...)    the formula, branch-free (the kernel vectorises across contacts).
#pragma once

#include "vec.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>
#include <variant>

namespace granwave {

// The sphere material (both spheres of a contact are of it).
struct Material {
  double density = 0.0;       // ρ_s [kg/m³]
  double young_modulus = 0.0; // E_c [Pa]
  double poisson_ratio = 0.0; // ν_c [-]
};

// E* = E / (2 (1 − ν²)) of two identical spheres [Pa] (Hertz, SCIENCE §1).
inline double effective_modulus(const Material& m) {
  return m.young_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
}
// G* = G / (2 (2 − ν)) with G = E / (2 (1 + ν)) of two identical spheres [Pa] (Mindlin,
// SCIENCE §1: 8 G* = 2 E / ((1 + ν)(2 − ν))).
inline double effective_shear_modulus(const Material& m) {
  const double shear_modulus = m.young_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return shear_modulus / (2.0 * (2.0 - m.poisson_ratio));
}

// A 3-vector as three plain doubles: the contact loop works on one contact per SIMD lane, so
// its arithmetic is written on scalars the compiler vectorises across contacts.
struct Triple {
  double x, y, z;
};
inline Triple operator+(Triple a, Triple b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Triple operator-(Triple a, Triple b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Triple operator*(double s, Triple a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline double dot(Triple a, Triple b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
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
  // Filled only for a law with a damping part (0 otherwise, and unused):
  double normal_velocity; // δ̇ = −n · (v_j − v_i) [m/s], approach positive
  double effective_mass;  // m* = m_i m_j / (m_i + m_j) [kg], a held sphere's mass infinite
};

// Stored incremental quantities of a contact, rotated into the current contact plane.
struct ContactHistory {
  Triple shear_force;     // F_s [N] on j
  Triple rolling_moment;  // M_r [N·m] on j
  double twisting_moment; // M_t [N·m] on j about n
};

struct ContactResponse {
  double normal_force;         // F_n [N], repulsive positive
  double normal_stiffness;     // k_n = dF_n/dδ [N/m]
  double tangential_stiffness; // k_t [N/m]
  double potential_energy;     // U [J], elastic energy stored in the contact
  ContactHistory history;      // updated stored force and moments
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
inline double positive_part(double x) {
  return x > 0.0 ? x : 0.0;
}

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
  static constexpr std::string_view name = "hertz";
  static constexpr bool carries_tension = false; // √δ of a negative overlap
  // s of RestitutionDamping: √(5/6), so that 2ζ s √(m* k_n) = √5 ζ √(m* k_H) δ^{1/4}.
  static constexpr double viscous_scale = 0.91287092917527685576;
  double effective_modulus = 0.0; // E* [Pa], derived from the material
  template <class Reader> static HertzNormal parse(const Reader&) { return {}; }
  void derive(const Material& m) { effective_modulus = granwave::effective_modulus(m); }
  void evaluate(const ContactGeometry& g, ContactResponse& r) const {
    r.normal_stiffness = 2.0 * effective_modulus * g.contact_radius;
    r.normal_force = (2.0 / 3.0) * r.normal_stiffness * g.overlap;
    r.potential_energy = 0.4 * r.normal_force * g.overlap;
  }
};

// Linear spring: F_n = k_n δ (for verification).
struct LinearNormal {
  static constexpr std::string_view name = "linear";
  static constexpr bool carries_tension = true;
  static constexpr double viscous_scale = 1.0; // s of RestitutionDamping: the damped oscillator
  double normal_stiffness = 0.0;               // k_n [N/m]
  template <class Reader> static LinearNormal parse(const Reader& r) {
    return {r.positive("normal_stiffness")};
  }
  void evaluate(const ContactGeometry& g, ContactResponse& r) const {
    r.normal_stiffness = normal_stiffness;
    r.normal_force = normal_stiffness * g.overlap;
    r.potential_energy = 0.5 * normal_stiffness * g.overlap * g.overlap;
  }
};

// ---- tangential parts ----------------------------------------------------------------------

// Incremental Mindlin (no-slip stiffness) with Coulomb cap |F_s| ≤ tan(μ) F_n:
// ΔF_s = −8 G* a Δu_s.
struct MindlinTangential {
  static constexpr std::string_view name = "mindlin";
  static constexpr bool carries_tension = false; // a = √(R* δ)
  double effective_shear_modulus = 0.0;          // G* [Pa], derived from the material
  double friction_coefficient = 0.0;             // tan μ [-], derived from friction_angle
  double friction_angle = 0.0;                   // μ [rad]
  template <class Reader> static MindlinTangential parse(const Reader& r) {
    return {.friction_angle = r.angle("friction_angle")};
  }
  void derive(const Material& m) {
    effective_shear_modulus = granwave::effective_shear_modulus(m);
    friction_coefficient = std::tan(friction_angle);
  }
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
  static constexpr std::string_view name = "linear";
  static constexpr bool carries_tension = true;
  double tangential_stiffness = 0.0;                                     // k_t [N/m]
  double friction_coefficient = std::numeric_limits<double>::infinity(); // tan μ [-], derived
  std::optional<double> friction_angle = std::nullopt;                   // μ [rad]; none: no cap
  template <class Reader> static LinearTangential parse(const Reader& r) {
    return {.tangential_stiffness = r.positive("tangential_stiffness"),
            .friction_angle = r.optional_angle("friction_angle")};
  }
  void derive(const Material&) {
    friction_coefficient =
        friction_angle ? std::tan(*friction_angle) : std::numeric_limits<double>::infinity();
  }
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    r.tangential_stiffness = tangential_stiffness;
    r.history.shear_force =
        cap_magnitude(h.shear_force - tangential_stiffness * g.tangential_displacement,
                      friction_coefficient * positive_part(r.normal_force));
    r.potential_energy +=
        spring_energy(dot(r.history.shear_force, r.history.shear_force), tangential_stiffness);
  }
};

struct NoTangential {
  static constexpr std::string_view name = "none";
  static constexpr bool carries_tension = true;
  template <class Reader> static NoTangential parse(const Reader&) { return {}; }
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.tangential_stiffness = 0.0;
    r.history.shear_force = {0.0, 0.0, 0.0};
  }
};

// ---- rolling parts -------------------------------------------------------------------------

// Elastic–plastic rolling resistance: M_r = −k_m θ_r, |M_r| ≤ η_m F_n (R_i + R_j)/2.
struct ElasticPlasticRolling {
  static constexpr std::string_view name = "elastic_plastic";
  static constexpr bool carries_tension = true;
  double rolling_stiffness = 0.0; // k_m [N·m/rad]
  double rolling_friction = 0.0;  // η_m [-]
  template <class Reader> static ElasticPlasticRolling parse(const Reader& r) {
    return {r.non_negative("rolling_stiffness"), r.non_negative("rolling_friction")};
  }
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    r.history.rolling_moment = cap_magnitude(
        h.rolling_moment - rolling_stiffness * g.rolling_increment,
        rolling_friction * positive_part(r.normal_force) * 0.5 * (g.radius_i + g.radius_j));
    r.potential_energy +=
        spring_energy(dot(r.history.rolling_moment, r.history.rolling_moment), rolling_stiffness);
  }
};

struct NoRolling {
  static constexpr std::string_view name = "none";
  static constexpr bool carries_tension = true;
  template <class Reader> static NoRolling parse(const Reader&) { return {}; }
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.history.rolling_moment = {0.0, 0.0, 0.0};
  }
};

// ---- twisting parts ------------------------------------------------------------------------

// Elastic twisting: M_t = −k_tw θ_t about n, no cap (the published model).
struct ElasticTwisting {
  static constexpr std::string_view name = "elastic";
  static constexpr bool carries_tension = true;
  double twisting_stiffness = 0.0; // k_tw [N·m/rad]
  template <class Reader> static ElasticTwisting parse(const Reader& r) {
    return {r.non_negative("twisting_stiffness")};
  }
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    const double m = h.twisting_moment - twisting_stiffness * g.twisting_increment;
    r.history.twisting_moment = m;
    r.potential_energy += spring_energy(m * m, twisting_stiffness);
  }
};

struct NoTwisting {
  static constexpr std::string_view name = "none";
  static constexpr bool carries_tension = true;
  template <class Reader> static NoTwisting parse(const Reader&) { return {}; }
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.history.twisting_moment = 0.0;
  }
};

// ---- normal damping parts ------------------------------------------------------------------

// Viscous normal damping set by a coefficient of restitution e: F_n += c δ̇ with
// c = 2 ζ s √(m* k_n), ζ = −ln e / √(π² + ln² e), k_n the normal part's tangent stiffness and
// s its viscous_scale. Linear spring (s = 1): the damped oscillator m* δ̈ + c δ̇ + k_n δ = 0,
// whose half period gives e = exp(−πζ / √(1 − ζ²)) exactly. Hertz (s = √(5/6)):
// c δ̇ = α √(m* k_H) δ^{1/4} δ̇ with k_H = (4/3) E* √R* and α = √5 ζ, the form of Tsuji, Tanaka &
// Ishida (1992, Powder Technol. 71, 239), whose e is independent of the impact speed; δ =
// (5/4)^{2/5} x^{4/5} maps its phase-space equation onto the damped oscillator's with ratio
// α/√5 (Antypov & Elliott 2011, EPL 94, 50004), so e(α) above is exact too. Both are exact for
// a contact that ends at δ = 0 with the dashpot force kept to the end, which then is briefly
// attractive: the force is not clipped (clipping raises e; Thornton et al. 2013, Powder
// Technol. 233, 30, app. B). The stored energy stays the springs'; the Coulomb cap sees the
// total F_n.
struct RestitutionDamping {
  static constexpr std::string_view name = "restitution";
  static constexpr bool carries_tension = true;
  double restitution = 1.0;   // e [-], in (0, 1]
  double damping_ratio = 0.0; // ζ [-], derived from e
  static RestitutionDamping of(double restitution) {
    const double log_e = std::log(restitution);
    const double pi = 3.14159265358979323846;
    return {restitution, -log_e / std::sqrt(pi * pi + log_e * log_e)};
  }
  template <class Reader> static RestitutionDamping parse(const Reader& r) {
    return of(r.restitution("restitution"));
  }
  void derive(const Material&) { *this = of(restitution); }
  void evaluate(const ContactGeometry& g, double viscous_scale, ContactResponse& r) const {
    const double coefficient =
        2.0 * damping_ratio * viscous_scale * std::sqrt(g.effective_mass * r.normal_stiffness);
    r.normal_force += coefficient * g.normal_velocity;
  }
};

struct NoDamping {
  static constexpr std::string_view name = "none";
  static constexpr bool carries_tension = true;
  template <class Reader> static NoDamping parse(const Reader&) { return {}; }
  void evaluate(const ContactGeometry&, double, ContactResponse&) const {}
};

// ---- the slots: the parts of each, in the order the case-file errors list them ------------

template <class... Parts> struct PartList {};

using NormalParts = PartList<HertzNormal, LinearNormal>;
using TangentialParts = PartList<MindlinTangential, LinearTangential, NoTangential>;
using RollingParts = PartList<ElasticPlasticRolling, NoRolling>;
using TwistingParts = PartList<ElasticTwisting, NoTwisting>;
using DampingParts = PartList<RestitutionDamping, NoDamping>;

// ---- composition ---------------------------------------------------------------------------

template <class Normal, class Tangential, class Rolling, class Twisting, class Damping = NoDamping>
struct ContactLaw {
  Normal normal;
  Tangential tangential;
  Rolling rolling;
  Twisting twisting;
  Damping damping{};

  static constexpr bool has_tangential = !std::is_same_v<Tangential, NoTangential>;
  static constexpr bool has_rolling = !std::is_same_v<Rolling, NoRolling>;
  static constexpr bool has_twisting = !std::is_same_v<Twisting, NoTwisting>;
  static constexpr bool has_damping = !std::is_same_v<Damping, NoDamping>;
  // Bonded contacts (δ < 0, tension) need every part to have a law there.
  static constexpr bool carries_tension = Normal::carries_tension && Tangential::carries_tension &&
                                          Rolling::carries_tension && Twisting::carries_tension &&
                                          Damping::carries_tension;

  ContactResponse respond(const ContactGeometry& g, const ContactHistory& h) const {
    ContactResponse r{};
    normal.evaluate(g, r);
    damping.evaluate(g, Normal::viscous_scale, r); // before the cap, which sees the total F_n
    tangential.evaluate(g, h, r);
    rolling.evaluate(g, h, r);
    twisting.evaluate(g, h, r);
    return r;
  }

  // k_n, k_t and U of a contact whose history h the step has already updated (g: the overlap,
  // radii and contact radius of that step, zero increments): the parts evaluated without the
  // caps (h meets them already) and without damping, which are the operations and so the bits
  // the step computed them with. The normal force returned is the spring's alone.
  ContactResponse at_rest(const ContactGeometry& g, const ContactHistory& h) const {
    ContactResponse r{};
    normal.evaluate(g, r);
    const double spring_force = r.normal_force;
    r.normal_force = std::numeric_limits<double>::infinity(); // no Coulomb or rolling cap
    tangential.evaluate(g, h, r);
    rolling.evaluate(g, h, r);
    twisting.evaluate(g, h, r);
    r.normal_force = spring_force;
    return r;
  }
};

namespace detail {
template <class List> struct VariantOf;
template <class... Ts> struct VariantOf<PartList<Ts...>> { using type = std::variant<Ts...>; };
template <class A, class B> struct Concat;
template <class... As, class... Bs> struct Concat<PartList<As...>, PartList<Bs...>> {
  using type = PartList<As..., Bs...>;
};
// Laws<PartList<Chosen...>, Slots...>: every ContactLaw<Chosen..., one part of each slot>.
template <class Chosen, class... Slots> struct Laws;
template <class... Chosen> struct Laws<PartList<Chosen...>> {
  using type = PartList<ContactLaw<Chosen...>>;
};
template <class... Chosen, class... Rest> struct Laws<PartList<Chosen...>, PartList<>, Rest...> {
  using type = PartList<>;
};
template <class... Chosen, class First, class... Others, class... Rest>
struct Laws<PartList<Chosen...>, PartList<First, Others...>, Rest...> {
  using type =
      typename Concat<typename Laws<PartList<Chosen..., First>, Rest...>::type,
                      typename Laws<PartList<Chosen...>, PartList<Others...>, Rest...>::type>::type;
};
} // namespace detail

using NormalPart = detail::VariantOf<NormalParts>::type;
using TangentialPart = detail::VariantOf<TangentialParts>::type;
using RollingPart = detail::VariantOf<RollingParts>::type;
using TwistingPart = detail::VariantOf<TwistingParts>::type;
using DampingPart = detail::VariantOf<DampingParts>::type;

// Every composition of the parts above (the product of the slot lists); visited once per force
// evaluation.
using ContactLawVariant =
    detail::VariantOf<typename detail::Laws<PartList<>, NormalParts, TangentialParts, RollingParts,
                                            TwistingParts, DampingParts>::type>::type;

// The part with its derived constants filled from the material (a no-op for parts without).
template <class Part> Part derived(Part part, const Material& material) {
  if constexpr (requires { part.derive(material); }) part.derive(material);
  return part;
}

// The law of the chosen parts, used as given (their derived constants already set).
inline ContactLawVariant compose_contact_law(const NormalPart& n, const TangentialPart& t,
                                             const RollingPart& r, const TwistingPart& w,
                                             const DampingPart& d) {
  return std::visit(
      [](const auto& nn, const auto& tt, const auto& rr, const auto& ww,
         const auto& dd) -> ContactLawVariant {
        return ContactLaw<std::decay_t<decltype(nn)>, std::decay_t<decltype(tt)>,
                          std::decay_t<decltype(rr)>, std::decay_t<decltype(ww)>,
                          std::decay_t<decltype(dd)>>{nn, tt, rr, ww, dd};
      },
      n, t, r, w, d);
}
inline ContactLawVariant compose_contact_law(const NormalPart& n, const TangentialPart& t,
                                             const RollingPart& r, const TwistingPart& w) {
  return compose_contact_law(n, t, r, w, NoDamping{});
}

// The law of the chosen parts with E*, G*, tan μ (and ζ) derived from the material and the
// angles (and the restitution).
inline ContactLawVariant compose_contact_law(const NormalPart& n, const TangentialPart& t,
                                             const RollingPart& r, const TwistingPart& w,
                                             const DampingPart& d, const Material& material) {
  return std::visit(
      [&material](const auto& nn, const auto& tt, const auto& rr, const auto& ww,
                  const auto& dd) -> ContactLawVariant {
        return ContactLaw<std::decay_t<decltype(nn)>, std::decay_t<decltype(tt)>,
                          std::decay_t<decltype(rr)>, std::decay_t<decltype(ww)>,
                          std::decay_t<decltype(dd)>>{derived(nn, material), derived(tt, material),
                                                      derived(rr, material), derived(ww, material),
                                                      derived(dd, material)};
      },
      n, t, r, w, d);
}
inline ContactLawVariant compose_contact_law(const NormalPart& n, const TangentialPart& t,
                                             const RollingPart& r, const TwistingPart& w,
                                             const Material& material) {
  return compose_contact_law(n, t, r, w, NoDamping{}, material);
}

} // namespace granwave
