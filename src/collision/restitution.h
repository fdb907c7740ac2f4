/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions and lattice-Boltzmann fluid for LAMMPS
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_COLLISION_RESTITUTION_H
#define WETLB_COLLISION_RESTITUTION_H

#include <string>

namespace WETLB {
namespace Collision {

  // Stokes number of an impact, Eq. 3 of the seed paper:
  //   St = m* C0 / (6 pi mu R*^2)
  // m* reduced mass, C0 > 0 normal approach velocity, R* reduced radius, mu dynamic viscosity.
  // For a wall m* and R* are the particle's own mass and radius (M = 0 limit).
  double stokes_number(double reduced_mass, double normal_approach_velocity, double reduced_radius,
                       double mu);

  // Stokes number from dimensionless groups, Eq. 4 of the seed paper:
  //   St = (1/9) Re U_n (rho_p/rho) (1 + R1/R2)^2 / (1 + m1/m2)
  // Re = rho U d1 / mu is the Reynolds number of particle 1 (diameter d1) at the velocity scale U,
  // U_n the normal approach velocity in units of U. radius_ratio = R1/R2, mass_ratio = m1/m2
  // (both 0 for a wall).
  double stokes_number_dimensionless(double reynolds, double normal_approach, double density_ratio,
                                     double radius_ratio, double mass_ratio);

  // 1/(1/a + 1/b), exact for b = +inf (a wall): the reduced mass and the reduced radius.
  double reduced(double a, double b);

  // Normal coefficient of restitution as a function of the impact Stokes number.
  class RestitutionLaw {
   public:
    enum class Kind {
      Linear,         // Eq. 2: e = e_dry (1 - St_c/St) for St > St_c, else 0
      Exponential,    // Legendre et al. 2006: e = e_dry exp(-k/St)
      Dry             // e = e_dry, independent of St
    };

    // Legendre, Zenit, Daniel & Guiraud 2006 (Chem. Eng. Sci. 61): e/e_dry = exp(-35/St)
    static constexpr double kLegendreExponent = 35.0;

    RestitutionLaw() = default;
    static RestitutionLaw linear(double critical_stokes);
    static RestitutionLaw exponential(double k = kLegendreExponent);
    static RestitutionLaw dry();

    // e(St) for a pair whose dry coefficient is e_dry; 0 for St <= 0
    double operator()(double e_dry, double stokes) const;

    Kind kind() const { return kind_; }
    double critical_stokes() const { return critical_stokes_; }
    double exponent() const { return exponent_; }
    std::string name() const;

   private:
    Kind kind_ = Kind::Linear;
    double critical_stokes_ = 0.0;           // St_c of Eq. 2
    double exponent_ = kLegendreExponent;    // k of the exponential law
  };

}    // namespace Collision
}    // namespace WETLB

#endif
