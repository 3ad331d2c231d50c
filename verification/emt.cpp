// Hertzian effective medium theory (verification_formulas §2); sources in emt.hpp.
#include "verification/emt.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace granwave::verification {
namespace {
constexpr double pi = std::numbers::pi;
}

EmtModuli hertz_mindlin_emt(double g, double nu, double porosity, double z, double p) {
  const double s = 1.0 - porosity;
  EmtModuli m;
  m.bulk = std::cbrt(z * z * s * s * g * g * p / (18.0 * pi * pi * (1.0 - nu) * (1.0 - nu)));
  m.shear_rough = hertz_mindlin_shear(g, nu, porosity, z, p, 1.0);
  m.shear_smooth = hertz_mindlin_shear(g, nu, porosity, z, p, 0.0);
  return m;
}

double hertz_mindlin_shear(double g, double nu, double porosity, double z, double p, double f) {
  const double s = 1.0 - porosity;
  return (2.0 + 3.0 * f - nu * (1.0 + 3.0 * f)) / (5.0 * (2.0 - nu)) *
         std::cbrt(3.0 * z * z * s * s * g * g * p / (2.0 * pi * pi * (1.0 - nu) * (1.0 - nu)));
}

EmtModuli walton_emt(double g, double nu, double porosity, double z, double p) {
  const double lame = 2.0 * g * nu / (1.0 - 2.0 * nu);
  const double a = (1.0 / (4.0 * pi)) * (1.0 / g - 1.0 / (g + lame));
  const double b = (1.0 / (4.0 * pi)) * (1.0 / g + 1.0 / (g + lame));
  const double s = 1.0 - porosity;
  EmtModuli m;
  m.bulk = std::cbrt(3.0 * s * s * z * z * p / (std::pow(pi, 4) * b * b)) / 6.0;
  m.shear_rough = 0.6 * m.bulk * (5.0 * b + a) / (2.0 * b + a);
  m.shear_smooth = 0.6 * m.bulk;
  return m;
}

EmtModuli digby_emt(double g, double nu, double porosity, double z, double p, double bonded_ratio) {
  const double s = 1.0 - porosity;
  const double rhs = 3.0 * pi * (1.0 - nu) * p / (2.0 * z * s * g);
  const double lin = 1.5 * bonded_ratio * bonded_ratio;
  // x³ + lin·x − rhs = 0 is increasing in x ≥ 0: Newton from the bonded-free root.
  double x = std::cbrt(rhs);
  for (int k = 0; k < 100; ++k) {
    const double step = (x * x * x + lin * x - rhs) / (3.0 * x * x + lin);
    x -= step;
    if (std::abs(step) <= 1e-16 * x) break;
  }
  const double b = std::sqrt(x * x + bonded_ratio * bonded_ratio); // b/R
  const double sn = 4.0 * g * b / (1.0 - nu);                      // S_n/R
  const double st = 8.0 * g * bonded_ratio / (2.0 - nu);           // S_τ/R
  EmtModuli m;
  m.bulk = z * s * sn / (12.0 * pi);
  m.shear_rough = z * s * (sn + 1.5 * st) / (20.0 * pi);
  m.shear_smooth = 0.6 * m.bulk;
  return m;
}

EmtModuli makse_emt(double g, double nu, double solid_fraction, double z, double p) {
  const double kn = 4.0 * g / (1.0 - nu);
  const double kt = 8.0 * g / (2.0 - nu);
  const double common = std::pow(solid_fraction * z, 2.0 / 3.0) * std::cbrt(6.0 * pi * p / kn);
  EmtModuli m;
  m.bulk = kn / (12.0 * pi) * common;
  m.shear_rough = (kn + 1.5 * kt) / (20.0 * pi) * common;
  m.shear_smooth = kn / (20.0 * pi) * common;
  return m;
}

EmtModuli contact_emt(double kn, double kt, double solid_fraction, double z, double radius) {
  const double c = solid_fraction * z / (pi * radius);
  return {c * kn / 6.0, c * (2.0 * kn + 3.0 * kt) / 20.0, c * 2.0 * kn / 20.0};
}

double emt_mean_contact_force(double p, double solid_fraction, double z, double radius) {
  return 4.0 * pi * radius * radius * p / (solid_fraction * z);
}

double emt_overlap(double e, double nu, double p, double solid_fraction, double z, double radius) {
  return radius *
         std::pow(6.0 * std::sqrt(2.0) * pi * (1.0 - nu * nu) * p / (solid_fraction * z * e),
                  2.0 / 3.0);
}

} // namespace granwave::verification
