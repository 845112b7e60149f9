#include "config/gravity.hpp"

#include <cmath>
#include <numbers>

namespace tr::config {

double somigliana_gravity_mps2(double latitude_deg, double height_m) {
  // WGS84 defining and derived constants (TR8350.2 Tables 3.1–3.3).
  constexpr double a = 6378137.0;                   // semi-major axis [m]
  constexpr double f = 1 / 298.257223563;           // flattening
  constexpr double m = 0.00344978650684;            // ω²a²b/GM
  constexpr double gamma_e = 9.7803253359;          // normal gravity at the equator [m/s²]
  constexpr double k = 0.00193185265241;            // (bγp − aγe)/(aγe)
  constexpr double e2 = 0.00669437999013;           // first eccentricity squared
  const double s2 = std::pow(std::sin(latitude_deg * std::numbers::pi / 180), 2);
  const double gamma = gamma_e * (1 + k * s2) / std::sqrt(1 - e2 * s2);      // eq. 4-1, on the ellipsoid
  const double h = height_m;
  return gamma * (1 - 2 / a * (1 + f + m - 2 * f * s2) * h + 3 / (a * a) * h * h);  // eq. 4-3
}

}  // namespace tr::config
