/* ----------------------------------------------------------------------
   WETLB - Lagrangian markers on a sphere
------------------------------------------------------------------------- */

#include "markers.h"

#include <cmath>

namespace WETLB {
namespace IB {

  namespace {
    constexpr double kPi = 3.14159265358979323846;
  }

  int marker_count(double radius, double dx, double retraction)
  {
    const double r = radius - retraction;
    const int n = static_cast<int>(std::lround(4.0 * kPi * r * r / (dx * dx)));
    return n < 1 ? 1 : n;
  }

  std::vector<Point> unit_sphere_markers(int n)
  {
    std::vector<Point> points(n);
    const double golden = kPi * (3.0 - std::sqrt(5.0));    // golden angle
    for (int k = 0; k < n; k++) {
      const double z = 1.0 - (2.0 * k + 1.0) / n;    // equal-area bands
      const double rho = std::sqrt(1.0 - z * z);
      const double theta = golden * k;
      points[k] = {rho * std::cos(theta), rho * std::sin(theta), z};
    }
    return points;
  }

}    // namespace IB
}    // namespace WETLB
