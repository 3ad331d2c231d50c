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
    const int i = s.contacts.i[c];
    const int j = s.contacts.j[c];
    const int dof[2] = {i, j};
    double scale[12];
    for (int b = 0; b < 2; ++b) {
      for (int a = 0; a < 3; ++a) {
        scale[6 * b + a] = 1.0 / std::sqrt(p.mass[dof[b]]);
        scale[6 * b + 3 + a] = 1.0 / std::sqrt(p.inertia[dof[b]]);
      }
    }
    // Columns of the 12×12 block from unit vectors.
    for (int col = 0; col < 12; ++col) {
      Vec3 x[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
      x[col / 3][col % 3] = 1.0;
      Vec3 y[4];
      k.apply(x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]);
      for (int r = 0; r < 12; ++r) {
        const double v = std::abs(y[r / 3][r % 3]) * scale[r] * scale[col];
        const int particle = dof[r / 6];
        if (p.motion[particle] == Motion::kinematic) continue;
        row[6 * particle + r % 6] += v;
      }
    }
  }
  double omega2 = 0.0;
  for (double v : row)
    omega2 = std::max(omega2, v);
  return omega2 > 0.0 ? 2.0 / std::sqrt(omega2) : std::numeric_limits<double>::infinity();
}

double stiffness_time_step(const State& s, const ContactLawVariant& law, int iterations) {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  const MomentStiffness m = moment_stiffness(law);
  const ContactElastic elastic = contact_elastic(s, law);
  std::vector<ContactStiffness> springs;
  std::vector<std::pair<int, int>> ends;
  for (std::size_t c = 0; c < s.contacts.size(); ++c) {
    if (s.contacts.overlap[c] <= 0.0 && !s.neighbors.fixed)
      continue; // bonded: a spring at δ ≤ 0 too
    springs.push_back(stiffness_of(s, c, elastic, m));
    ends.emplace_back(s.contacts.i[c], s.contacts.j[c]);
  }
  if (springs.empty()) return std::numeric_limits<double>::infinity();
  // x holds mass-weighted coordinates (√m u, √I θ); kinematic particles are held (x = 0).
  std::vector<Vec3> xu(n), xt(n), yu(n), yt(n);
  std::vector<double> su(n), st(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool held = p.motion[k] == Motion::kinematic;
    su[k] = held ? 0.0 : 1.0 / std::sqrt(p.mass[k]);
    st[k] = held ? 0.0 : 1.0 / std::sqrt(p.inertia[k]);
    // Deterministic start vector with components on every mode.
    const double a = 0.7548776662466927 * static_cast<double>(k + 1);
    xu[k] = Vec3(std::sin(a), std::cos(1.3 * a), std::sin(2.1 * a + 0.5)) * su[k];
    xt[k] = Vec3(std::cos(0.9 * a), std::sin(1.7 * a + 0.3), std::cos(2.9 * a)) * st[k];
  }
  auto normalise = [&](std::vector<Vec3>& u, std::vector<Vec3>& t) {
    double norm2 = 0.0;
    for (std::size_t k = 0; k < n; ++k)
      norm2 += u[k].squaredNorm() + t[k].squaredNorm();
    const double inv = norm2 > 0.0 ? 1.0 / std::sqrt(norm2) : 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      u[k] *= inv;
      t[k] *= inv;
    }
  };
  normalise(xu, xt);
  auto apply = [&](const std::vector<Vec3>& u, const std::vector<Vec3>& t, std::vector<Vec3>& au,
                   std::vector<Vec3>& at) {
    for (std::size_t k = 0; k < n; ++k) {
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
  };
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

double relaxation_time_step(const State& state, const ContactLawVariant& law, double scene_step,
                            double fraction) {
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
