// Time-step estimates: P-wave, Gershgorin bound and Lanczos on the contact stiffness.
#include "timestep.hpp"

#include "forces.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace granwave {
namespace {

struct MomentStiffness {
  double rolling = 0.0;  // k_m [N·m/rad]
  double twisting = 0.0; // k_tw [N·m/rad]
};

MomentStiffness moment_stiffness(const ContactLawVariant& law) {
  return std::visit(
      [](const auto& l) {
        MomentStiffness m;
        using L = std::decay_t<decltype(l)>;
        if constexpr (L::has_rolling) m.rolling = l.rolling.rolling_stiffness;
        if constexpr (L::has_twisting) m.twisting = l.twisting.twisting_stiffness;
        return m;
      },
      law);
}

// Generalised force K·x of one contact on the 12 DOF (u_i, θ_i, u_j, θ_j), from the energy
// U = ½ Δᵀ K_t Δ + ½ Δθᵀ K_r Δθ with Δ = u_j − u_i + n × (ℓ_i θ_i + ℓ_j θ_j), Δθ = θ_j − θ_i.
struct ContactStiffness {
  Vec3 n;
  double kn, kt, kr, ktw, li, lj;
  void apply(const Vec3& ui, const Vec3& ti, const Vec3& uj, const Vec3& tj, Vec3& fi, Vec3& gi,
             Vec3& fj, Vec3& gj) const {
    const Vec3 delta = uj - ui + n.cross(li * ti + lj * tj);
    const Vec3 kd = kn * delta.dot(n) * n + kt * (delta - delta.dot(n) * n);
    const Vec3 dth = tj - ti;
    const Vec3 kth = ktw * dth.dot(n) * n + kr * (dth - dth.dot(n) * n);
    fi = -kd;
    fj = kd;
    gi = li * kd.cross(n) - kth;
    gj = lj * kd.cross(n) + kth;
  }
};

ContactStiffness stiffness_of(const State& s, std::size_t c, const ContactElastic& e,
                              const MomentStiffness& m) {
  const ContactList& cl = s.contacts;
  const double delta = cl.overlap[c];
  return {cl.normal[c],
          e.normal_stiffness[c],
          e.tangential_stiffness[c],
          m.rolling,
          m.twisting,
          s.particles.radius[cl.i[c]] - 0.5 * delta,
          s.particles.radius[cl.j[c]] - 0.5 * delta};
}

// M^{-1/2} K M^{-1/2} of the touching contacts on mass-weighted coordinates x = (√m u, √I θ):
// K the tangent stiffness of the header's stiffness_time_step; kinematic particles are held
// (their rows and columns are zero).
struct WeightedStiffness {
  std::vector<ContactStiffness> springs;
  std::vector<std::pair<int, int>> ends;
  std::vector<double> su, st; // 1/√m, 1/√I; 0 for a held particle

  WeightedStiffness(const State& s, const ContactLawVariant& law)
      : su(s.particles.size()), st(s.particles.size()) {
    const Particles& p = s.particles;
    const MomentStiffness m = moment_stiffness(law);
    const ContactElastic elastic = contact_elastic(s, law);
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      if (s.contacts.overlap[c] <= 0.0 && !s.neighbors.fixed)
        continue; // bonded: a spring at δ ≤ 0 too
      springs.push_back(stiffness_of(s, c, elastic, m));
      ends.emplace_back(s.contacts.i[c], s.contacts.j[c]);
    }
    for (std::size_t k = 0; k < p.size(); ++k) {
      const bool held = p.motion[k] == Motion::kinematic;
      su[k] = held ? 0.0 : 1.0 / std::sqrt(p.mass[k]);
      st[k] = held ? 0.0 : 1.0 / std::sqrt(p.inertia[k]);
    }
  }

  // (au, at) = M^{-1/2} K M^{-1/2} (u, t).
  void apply(const std::vector<Vec3>& u, const std::vector<Vec3>& t, std::vector<Vec3>& au,
             std::vector<Vec3>& at) const {
    for (std::size_t k = 0; k < u.size(); ++k) {
      au[k].setZero();
      at[k].setZero();
    }
    for (std::size_t c = 0; c < springs.size(); ++c) {
      const auto [i, j] = ends[c];
      Vec3 fi, gi, fj, gj;
      springs[c].apply(su[i] * u[i], st[i] * t[i], su[j] * u[j], st[j] * t[j], fi, gi, fj, gj);
      au[i] += su[i] * fi;
      at[i] += st[i] * gi;
      au[j] += su[j] * fj;
      at[j] += st[j] * gj;
    }
  }
};

} // namespace

double p_wave_time_step(const Particles& p, double young_modulus) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double r = p.radius[k];
    const double rho = p.mass[k] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    dt = std::min(dt, r * std::sqrt(rho / young_modulus));
  }
  return dt;
}

double gershgorin_time_step(const State& s, const ContactLawVariant& law) {
  const Particles& p = s.particles;
  const MomentStiffness m = moment_stiffness(law);
  const ContactElastic elastic = contact_elastic(s, law);
  std::vector<double> row(6 * p.size(), 0.0);
  for (std::size_t c = 0; c < s.contacts.size(); ++c) {
    if (s.contacts.overlap[c] <= 0.0 && !s.neighbors.fixed)
      continue; // bonded: a spring at δ ≤ 0 too
    const ContactStiffness k = stiffness_of(s, c, elastic, m);
    // The contact's 12×12 block in closed form (ContactStiffness): with P = n nᵀ, Q = I − P,
    // N = [n]×, K_t = k_n P + k_t Q, K_r = k_tw P + k_r Q, and K_t N = N K_t = k_t N, N² = −Q,
    //   ∂f_a/∂u_b = ±K_t,  ∂f_a/∂θ_b = ∓ℓ_b k_t N,  ∂g_a/∂u_b = ±ℓ_a k_t N,
    //   ∂g_a/∂θ_a = ℓ_a² k_t Q + K_r,  ∂g_i/∂θ_j = ∂g_j/∂θ_i = ℓ_i ℓ_j k_t Q − K_r.
    // Each row's absolute sum, per component r, from the rows of these 3×3 blocks.
    const Vec3& n = k.n;
    const double l[2] = {k.li, k.lj};
    const int ends[2] = {s.contacts.i[c], s.contacts.j[c]};
    double su[2], st[2]; // 1/√m, 1/√I of the two ends; 0 held, as in WeightedStiffness
    for (int e = 0; e < 2; ++e) {
      const bool held = p.motion[ends[e]] == Motion::kinematic;
      su[e] = held ? 0.0 : 1.0 / std::sqrt(p.mass[ends[e]]);
      st[e] = held ? 0.0 : 1.0 / std::sqrt(p.inertia[ends[e]]);
    }
    const double su_sum = su[0] + su[1];
    const double lever = st[0] * l[0] + st[1] * l[1];
    for (int r = 0; r < 3; ++r) {
      double translational = 0.0, skew = 0.0, same[2] = {0.0, 0.0}, cross = 0.0;
      for (int b = 0; b < 3; ++b) {
        const double pp = n[r] * n[b];
        const double qq = (r == b ? 1.0 : 0.0) - pp;
        translational += std::abs(k.kn * pp + k.kt * qq);
        const double moment = k.ktw * pp + k.kr * qq;
        for (int e = 0; e < 2; ++e)
          same[e] += std::abs(l[e] * l[e] * k.kt * qq + moment);
        cross += std::abs(l[0] * l[1] * k.kt * qq - moment);
      }
      // |N| row r: the two components of n other than n_r.
      skew = std::abs(n[(r + 1) % 3]) + std::abs(n[(r + 2) % 3]);
      for (int e = 0; e < 2; ++e) {
        const std::size_t at = 6 * static_cast<std::size_t>(ends[e]);
        row[at + r] += su[e] * (su_sum * translational + k.kt * lever * skew);
        row[at + 3 + r] +=
            st[e] * (su_sum * l[e] * k.kt * skew + st[e] * same[e] + st[1 - e] * cross);
      }
    }
  }
  double omega2 = 0.0;
  for (double v : row)
    omega2 = std::max(omega2, v);
  return omega2 > 0.0 ? 2.0 / std::sqrt(omega2) : std::numeric_limits<double>::infinity();
}

double stiffness_time_step(const State& s, const ContactLawVariant& law, int iterations) {
  const std::size_t n = s.particles.size();
  const WeightedStiffness k(s, law);
  if (k.springs.empty()) return std::numeric_limits<double>::infinity();
  std::vector<Vec3> xu(n), xt(n), yu(n), yt(n);
  for (std::size_t q = 0; q < n; ++q) {
    // Deterministic start vector with components on every mode.
    const double a = 0.7548776662466927 * static_cast<double>(q + 1);
    xu[q] = Vec3(std::sin(a), std::cos(1.3 * a), std::sin(2.1 * a + 0.5)) * k.su[q];
    xt[q] = Vec3(std::cos(0.9 * a), std::sin(1.7 * a + 0.3), std::cos(2.9 * a)) * k.st[q];
  }
  auto normalise = [&](std::vector<Vec3>& u, std::vector<Vec3>& t) {
    double norm2 = 0.0;
    for (std::size_t q = 0; q < n; ++q)
      norm2 += u[q].squaredNorm() + t[q].squaredNorm();
    const double inv = norm2 > 0.0 ? 1.0 / std::sqrt(norm2) : 0.0;
    for (std::size_t q = 0; q < n; ++q) {
      u[q] *= inv;
      t[q] *= inv;
    }
  };
  normalise(xu, xt);
  const auto apply = [&](const std::vector<Vec3>& u, const std::vector<Vec3>& t,
                         std::vector<Vec3>& au, std::vector<Vec3>& at) { k.apply(u, t, au, at); };
  auto dot = [&](const std::vector<Vec3>& au, const std::vector<Vec3>& at,
                 const std::vector<Vec3>& bu, const std::vector<Vec3>& bt) {
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k)
      sum += au[k].dot(bu[k]) + at[k].dot(bt[k]);
    return sum;
  };
  // Lanczos from the unit start vector x: the largest Ritz value θ of the tridiagonal T_m, a
  // lower bound of ω_max², plus the residual ‖Ay − θy‖ = β_m |s_m| of its Ritz vector y.
  // Power iteration (used before) converges at the rate of the top gap, which the clustered top
  // modes of a bidisperse crystal make ~1e-4: after 200 iterations its ρ + ‖r‖ still sat 1e-3
  // below ω_max² (measured on the 1:5 decorated crystal of verification/time_step_checks: Δt
  // 5e-4 above the stability threshold; 1e-4 at 1:10); the Krylov space converges at the rate
  // of the square root of the gap. No reorthogonalisation: the extreme Ritz value stays
  // accurate when orthogonality is lost (Paige), only copies of it appear.
  std::vector<Vec3> pu(n, Vec3::Zero()), pt(n, Vec3::Zero()); // previous Lanczos vector
  std::vector<double> alpha, beta;
  double theta = 0.0, residual = 0.0, previous_beta = 0.0;
  const int limit =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(iterations), 6 * n));
  for (int it = 0; it < limit; ++it) {
    apply(xu, xt, yu, yt);
    const double a = dot(xu, xt, yu, yt);
    for (std::size_t k = 0; k < n; ++k) {
      yu[k] -= a * xu[k] + previous_beta * pu[k];
      yt[k] -= a * xt[k] + previous_beta * pt[k];
    }
    // One pass of local reorthogonalisation against x keeps the recurrence accurate.
    const double again = dot(xu, xt, yu, yt);
    for (std::size_t k = 0; k < n; ++k) {
      yu[k] -= again * xu[k];
      yt[k] -= again * xt[k];
    }
    const double b = std::sqrt(std::max(dot(yu, yt, yu, yt), 0.0));
    alpha.push_back(a + again);
    beta.push_back(b);
    const int m = static_cast<int>(alpha.size());
    Eigen::VectorXd diagonal(m), off(std::max(m - 1, 1));
    for (int k = 0; k < m; ++k)
      diagonal[k] = alpha[k];
    for (int k = 0; k + 1 < m; ++k)
      off[k] = beta[k];
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tri;
    tri.computeFromTridiagonal(diagonal, off.head(m - 1), Eigen::ComputeEigenvectors);
    theta = tri.eigenvalues()[m - 1];
    residual = b * std::abs(tri.eigenvectors()(m - 1, m - 1));
    if (residual <= 1e-10 * std::abs(theta) || b <= 1e-300) break;
    pu.swap(xu);
    pt.swap(xt);
    for (std::size_t k = 0; k < n; ++k) {
      xu[k] = yu[k] / b;
      xt[k] = yt[k] / b;
    }
    previous_beta = b;
  }
  const double lambda = theta;
  const double top = lambda + residual;
  return top > 0.0 ? 2.0 / std::sqrt(top) : std::numeric_limits<double>::infinity();
}

Eigen::MatrixXd mass_weighted_stiffness(const State& s, const ContactLawVariant& law) {
  const std::size_t n = s.particles.size();
  const WeightedStiffness k(s, law);
  Eigen::MatrixXd d =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(6 * n), static_cast<Eigen::Index>(6 * n));
  std::vector<Vec3> u(n, Vec3::Zero()), t(n, Vec3::Zero()), au(n), at(n);
  for (std::size_t col = 0; col < 6 * n; ++col) {
    Vec3& unit = col % 6 < 3 ? u[col / 6] : t[col / 6];
    unit[static_cast<Eigen::Index>(col % 3)] = 1.0;
    k.apply(u, t, au, at);
    unit.setZero();
    for (std::size_t q = 0; q < n; ++q)
      for (int a = 0; a < 3; ++a) {
        d(static_cast<Eigen::Index>(6 * q + a), static_cast<Eigen::Index>(col)) = au[q][a];
        d(static_cast<Eigen::Index>(6 * q + 3 + a), static_cast<Eigen::Index>(col)) = at[q][a];
      }
  }
  return d;
}

double relaxation_time_step(const State& state, const ContactLawVariant& law, double scene_step,
                            double fraction) {
  // The estimate counts sphere–sphere contacts, not a wall's: with walls, the scene's step.
  if (!state.walls.empty()) return scene_step;
  const double larger = fraction * stiffness_time_step(state, law, 30);
  if (!std::isfinite(larger) || larger <= scene_step) return scene_step;
  constexpr double quantum = 32.0;
  return std::max(scene_step, scene_step * std::floor(quantum * larger / scene_step) / quantum);
}

double critical_time_step(const State& state, const ContactLawVariant& law, double time_step) {
  const double bound = gershgorin_time_step(state, law);
  if (bound >= time_step) return bound;
  return stiffness_time_step(state, law);
}

} // namespace granwave
