/* ----------------------------------------------------------------------
   WETLB - restitution laws and the impact Stokes number (seed paper Eqs. 2-4)
------------------------------------------------------------------------- */

#include "restitution.h"

#include <cmath>

namespace WETLB {
namespace Collision {

  namespace {
    constexpr double kPi = 3.14159265358979323846;
  }

  double stokes_number(double reduced_mass, double normal_approach_velocity, double reduced_radius,
                       double mu)
  {
    // Eq. 3
    return reduced_mass * normal_approach_velocity /
        (6.0 * kPi * mu * reduced_radius * reduced_radius);
  }

  double stokes_number_dimensionless(double reynolds, double normal_approach, double density_ratio,
                                     double radius_ratio, double mass_ratio)
  {
    // Eq. 4
    const double radius_factor = (1.0 + radius_ratio) * (1.0 + radius_ratio);
    return reynolds * normal_approach * density_ratio * radius_factor / (9.0 * (1.0 + mass_ratio));
  }

  double reduced(double a, double b)
  {
    return 1.0 / (1.0 / a + 1.0 / b);
  }

  RestitutionLaw RestitutionLaw::linear(double critical_stokes)
  {
    RestitutionLaw law;
    law.kind_ = Kind::Linear;
    law.critical_stokes_ = critical_stokes;
    return law;
  }

  RestitutionLaw RestitutionLaw::exponential(double k)
  {
    RestitutionLaw law;
    law.kind_ = Kind::Exponential;
    law.exponent_ = k;
    return law;
  }

  RestitutionLaw RestitutionLaw::dry()
  {
    RestitutionLaw law;
    law.kind_ = Kind::Dry;
    return law;
  }

  double RestitutionLaw::operator()(double e_dry, double stokes) const
  {
    switch (kind_) {
      case Kind::Linear:
        // Eq. 2; St <= St_c (including St = St_c = 0) gives no rebound
        if (stokes <= critical_stokes_ || stokes <= 0.0) return 0.0;
        return e_dry * (1.0 - critical_stokes_ / stokes);
      case Kind::Exponential:
        if (stokes <= 0.0) return 0.0;
        return e_dry * std::exp(-exponent_ / stokes);
      case Kind::Dry:
        return e_dry;
    }
    return e_dry;
  }

  std::string RestitutionLaw::name() const
  {
    switch (kind_) {
      case Kind::Linear:
        return "linear";
      case Kind::Exponential:
        return "exponential";
      case Kind::Dry:
        return "dry";
    }
    return "unknown";
  }

}    // namespace Collision
}    // namespace WETLB
