// Contact laws as small value types (SCIENCE §1, paper Eqs. 1–5): a law is composed of a
// normal, a tangential, a rolling and a twisting part, chosen once when the scene is built.
// `none` parts are empty types, so a law without rolling compiles to a loop without it.
#pragma once

#include <cmath>
#include <type_traits>
#include <variant>

#include "vec.hpp"

namespace granwave {

// Kinematics of one touching contact during one step, already expressed in the new contact
// frame; all increments are over the step.
struct ContactGeometry {
  Vec3 normal;                    // n, unit, from i to j
  double overlap;                 // δ > 0 [m]
  double radius_i, radius_j;      // R_i, R_j [m]
  double effective_radius;        // R* = R_i R_j / (R_i + R_j) [m]
  double contact_radius;          // a = √(R* δ) [m], the Hertz contact radius
  Vec3 tangential_displacement;   // Δu_s [m], relative displacement of j's contact point
  Vec3 rolling_increment;         // Δθ_r [rad], tangent-plane part of (ω_j − ω_i) Δt
  double twisting_increment;      // Δθ_t [rad], n · (ω_j − ω_i) Δt
};

// Stored incremental quantities of a contact, rotated into the current contact plane.
struct ContactHistory {
  Vec3 shear_force;        // F_s [N] on j
  Vec3 rolling_moment;     // M_r [N·m] on j
  double twisting_moment;  // M_t [N·m] on j about n
};

struct ContactResponse {
  double normal_force;          // F_n [N], repulsive positive
  double normal_stiffness;      // k_n = dF_n/dδ [N/m]
  double tangential_stiffness;  // k_t [N/m]
  double potential_energy;      // U [J], elastic energy stored in the contact
  ContactHistory history;       // updated stored force and moments
};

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

// Coulomb cap |F_s| ≤ tan(μ) F_n; returns true when the contact slides.
inline bool apply_coulomb_cap(Vec3& shear_force, double normal_force, double friction_coefficient) {
  const double limit = friction_coefficient * std::max(normal_force, 0.0);
  const double magnitude2 = shear_force.squaredNorm();
  if (magnitude2 > limit * limit) {
    shear_force *= limit / std::sqrt(magnitude2);
    return true;
  }
  return false;
}

// Incremental Mindlin (no-slip stiffness) with Coulomb cap: ΔF_s = −8 G* a Δu_s.
struct MindlinTangential {
  double effective_shear_modulus;  // G* = G / (2 (2 − ν)) for identical materials [Pa]
  double friction_coefficient;     // tan μ (μ is the friction angle) [-]
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    const double k = 8.0 * effective_shear_modulus * g.contact_radius;
    r.tangential_stiffness = k;
    r.history.shear_force = h.shear_force - k * g.tangential_displacement;
    apply_coulomb_cap(r.history.shear_force, r.normal_force, friction_coefficient);
    r.potential_energy += 0.5 * r.history.shear_force.squaredNorm() / k;
  }
};

// Linear tangential spring with Coulomb cap (for verification).
struct LinearTangential {
  double stiffness;             // k_t [N/m]
  double friction_coefficient;  // tan μ [-]; infinity for no cap
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    r.tangential_stiffness = stiffness;
    r.history.shear_force = h.shear_force - stiffness * g.tangential_displacement;
    if (std::isfinite(friction_coefficient))
      apply_coulomb_cap(r.history.shear_force, r.normal_force, friction_coefficient);
    r.potential_energy += 0.5 * r.history.shear_force.squaredNorm() / stiffness;
  }
};

struct NoTangential {
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.tangential_stiffness = 0.0;
    r.history.shear_force.setZero();
  }
};

// ---- rolling parts -------------------------------------------------------------------------

// Elastic–plastic rolling resistance: M_r = −k_m θ_r, |M_r| ≤ η_m F_n (R_i + R_j)/2.
struct ElasticPlasticRolling {
  double stiffness;  // k_m [N·m/rad]
  double friction;   // η_m [-]
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    r.history.rolling_moment = h.rolling_moment - stiffness * g.rolling_increment;
    const double limit =
        friction * std::max(r.normal_force, 0.0) * 0.5 * (g.radius_i + g.radius_j);
    const double m2 = r.history.rolling_moment.squaredNorm();
    if (m2 > limit * limit) r.history.rolling_moment *= limit / std::sqrt(m2);
    if (stiffness > 0.0)
      r.potential_energy += 0.5 * r.history.rolling_moment.squaredNorm() / stiffness;
  }
};

struct NoRolling {
  void evaluate(const ContactGeometry&, const ContactHistory&, ContactResponse& r) const {
    r.history.rolling_moment.setZero();
  }
};

// ---- twisting parts ------------------------------------------------------------------------

// Elastic twisting: M_t = −k_tw θ_t about n, no cap (the published model).
struct ElasticTwisting {
  double stiffness;  // k_tw [N·m/rad]
  void evaluate(const ContactGeometry& g, const ContactHistory& h, ContactResponse& r) const {
    r.history.twisting_moment = h.twisting_moment - stiffness * g.twisting_increment;
    if (stiffness > 0.0)
      r.potential_energy += 0.5 * r.history.twisting_moment * r.history.twisting_moment / stiffness;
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
