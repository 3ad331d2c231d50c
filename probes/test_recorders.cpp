// Recorders: the fast (non-uniform FFT) spatial modes against the direct sum and against
// single plane waves; layer velocities; the sampling interval from the Nyquist rule.
#include "probes/recorders.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <random>

namespace granwave::probes {
namespace {

constexpr double pi = std::numbers::pi;

struct Cloud {
  std::vector<double> z;
  std::vector<Vec3> v;
};

Cloud random_cloud(std::size_t n, double length, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.z.push_back(length * (1.2 * u(rng) - 0.1)); // some outside [0, L): periodic images
    c.v.push_back(Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
  }
  return c;
}

TEST(SpatialModes, DirectRecurrenceMatchesPolarPerMode) {
  const double L = 3e-3;
  const Cloud c = random_cloud(500, L, 1);
  const auto modes = spatial_modes_direct(c.z, c.v, L, 40);
  for (int n : {1, 7, 40}) {
    std::complex<double> ref = 0.0;
    for (std::size_t i = 0; i < c.z.size(); ++i)
      ref += c.v[i].y() * std::polar(1.0, -2 * pi * n * c.z[i] / L);
    // Recurrence rounding grows like n ε per term: ≲ 40 · 500 · 1e-16.
    EXPECT_NEAR(std::abs(modes[n - 1][1] - ref), 0.0, 1e-11) << n;
  }
}

TEST(SpatialModes, FastTransformMatchesDirectSum) {
  const double L = 1e-2;
  for (int n_max : {1, 13, 120}) {
    const Cloud c = random_cloud(3000, L, 2 + n_max);
    const auto direct = spatial_modes_direct(c.z, c.v, L, n_max);
    SpatialModeTransform fast(c.z, L, n_max);
    const auto modes = fast(c.v);
    double scale = 0.0; // Σ|v_i|: the size of the sum before cancellation
    for (const Vec3& v : c.v)
      scale += v.cwiseAbs().maxCoeff();
    double err = 0.0;
    for (int n = 0; n < n_max; ++n)
      for (int a = 0; a < 3; ++a)
        err = std::max(err, std::abs(modes[n][a] - direct[n][a]));
    // Default spread 8: ≈ 3e-10 of Σ|v_i| (Greengard–Lee: ~10^−spread); spread 12: ≈ 1e-13.
    EXPECT_LT(err / scale, 2e-9) << "n_max " << n_max;
    SpatialModeTransform fine(c.z, L, n_max, 12);
    const auto exact = fine(c.v);
    double err12 = 0.0;
    for (int n = 0; n < n_max; ++n)
      for (int a = 0; a < 3; ++a)
        err12 = std::max(err12, std::abs(exact[n][a] - direct[n][a]));
    EXPECT_LT(err12 / scale, 1e-11) << "n_max " << n_max;
  }
}

TEST(SpatialModes, PlaneWaveLandsInItsMode) {
  // v_z = cos(k_3 z) on a uniform grid: v_3 = N/2 exactly, other modes 0.
  const double L = 2e-3;
  const int N = 256;
  std::vector<double> z;
  std::vector<Vec3> v;
  for (int i = 0; i < N; ++i) {
    z.push_back(L * i / N);
    v.push_back(Vec3(0, 0, std::cos(2 * pi * 3 * z.back() / L)));
  }
  SpatialModeTransform fast(z, L, 8);
  const auto m = fast(v);
  // The default spread's ≈ 3e-10 of Σ|v_i| = Σ|cos| ≈ 2N/π ≈ 163: ≈ 5e-8 (measured 5.4e-8).
  for (int n = 1; n <= 8; ++n)
    EXPECT_NEAR(std::abs(m[n - 1][2]), n == 3 ? N / 2.0 : 0.0, 2e-7);
}

TEST(SpatialModes, FastTransformMatchesDirectSumAtColumnSize) {
  // An 11×RV column: ~55,000 particles, n_max ~ 100 modes (k up to π/d̄ over 190 d̄).
  const double L = 8.6e-3;
  const Cloud c = random_cloud(55000, L, 9);
  SpatialModeTransform fast(c.z, L, 100);
  const auto a = fast(c.v);
  const auto b = spatial_modes_direct(c.z, c.v, L, 100);
  // Sums of 55,000 terms in [−½, ½] (Σ|v_i| ≈ 2e4, |v_k| ~ √(N/12) ≈ 70): the default spread's
  // ≈ 3e-10 of Σ|v_i| is ≈ 7e-6 absolute, 1e-7 of a typical |v_k|; 4e-5 leaves a factor 5.
  for (std::size_t n = 0; n < 100; ++n)
    for (int ax = 0; ax < 3; ++ax)
      EXPECT_LT(std::abs(a[n][ax] - b[n][ax]), 4e-5) << n << " " << ax;
}

TEST(LayerRecorder, MassWeightedVelocities) {
  Particles p;
  p.add_sphere(Vec3(0, 0, 0.1), 0.05, 1000.0);
  p.add_sphere(Vec3(0, 0, 0.2), 0.10, 1000.0); // 8× the mass
  p.add_sphere(Vec3(0, 0, 1.5), 0.05, 1000.0);
  p.add_sphere(Vec3(0, 0, 9.0), 0.05, 1000.0); // outside both layers
  State s;
  s.particles = p;
  s.particles.velocity = {Vec3(9, 0, 0), Vec3(0, 0, 0), Vec3(0, 2, 0), Vec3(5, 5, 5)};
  LayerVelocityRecorder rec(s.particles, 0.0, 1.0, 2);
  rec.record(s);
  s.time = 1.0;
  rec.record(s);
  ASSERT_EQ(rec.samples.size(), 2u);
  EXPECT_NEAR(rec.samples[0][0].x(), 1.0, 1e-14); // 9·m/(9m)
  EXPECT_NEAR(rec.samples[0][1].y(), 2.0, 1e-14);
  EXPECT_EQ(rec.series(1, 1), (std::vector<double>{2.0, 2.0}));
  EXPECT_EQ(rec.time, (std::vector<double>{0.0, 1.0}));
}

TEST(Sampling, IntervalFromHighestFrequency) {
  EXPECT_EQ(sampling_interval_steps(1e6, 1e-9), 400); // 2.5 samples per μs period
  EXPECT_EQ(sampling_interval_steps(4e8, 1e-9), 1);
  EXPECT_THROW(sampling_interval_steps(6e8, 1e-9), std::invalid_argument); // above Nyquist
}

} // namespace
} // namespace granwave::probes
