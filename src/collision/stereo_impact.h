/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions and lattice-Boltzmann fluid for LAMMPS
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_COLLISION_STEREO_IMPACT_H
#define WETLB_COLLISION_STEREO_IMPACT_H

#include "restitution.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace WETLB {
namespace Collision {

  using Vec3 = Eigen::Vector3d;

  // Moment of inertia of a solid sphere, I = (2/5) m R^2 (seed paper Eqs. 8-16)
  constexpr double kSphereInertiaFactor = 0.4;

  // State of one body at the instant of impact.
  // A wall is a body with inv_mass = 0 (the M = 0 limit of Sec. 2.3), zero spin and zero radius:
  // its surface moves with v.
  struct Body {
    Vec3 v = Vec3::Zero();        // translational velocity
    Vec3 omega = Vec3::Zero();    // angular velocity
    double inv_mass = 0.0;        // 1/m, 0 for a wall
    double radius = 0.0;          // R, the lever arm from the centre to the contact point

    static Body sphere(const Vec3 &v, const Vec3 &omega, double mass, double radius);
    static Body wall(const Vec3 &v = Vec3::Zero());
    bool is_wall() const { return inv_mass == 0.0; }
    double kinetic_energy() const;
  };

  // Geometry and material of one contact.
  struct Contact {
    Vec3 normal;    // unit z axis of the local frame: line of centres from body 1 to body 2
    double reduced_radius;    // R* = R1 R2/(R1 + R2); R1 for a wall (Eq. 3)
    double e_dry;             // dry coefficient of normal restitution, 0 <= e_dry <= 1
    double friction;          // Coulomb friction coefficient f >= 0
  };

  enum class Regime {
    Separating = 0,    // C0 <= 0: no impact, velocities untouched
    Sticking = 1,      // f >= tan(gamma): slip stops during the impact (Eqs. 29-43)
    Sliding = 2        // f < tan(gamma): slip persists, friction at its limit (Eqs. 44-58)
  };

  struct Impact {
    Vec3 impulse = Vec3::Zero();            // P, acting on body 2; body 1 receives -P (Eqs. 5-16)
    double normal_approach_velocity = 0;    // C0 of Eq. 17, > 0 when the bodies approach
    double slip_speed = 0;                  // S0 of Eq. 17
    double stokes = 0;                      // St of Eq. 3
    double restitution = 0;                 // e from the restitution law
    double reference_velocity = 0;          // C_a > C0 the law was applied to (0: C0 itself)
    double applied_restitution = 0;         // e C_a / C0, the ratio of the impulse (= e if C_a = 0)
    double normal_impulse = 0;              // P . n = m* C0 (1 + e)
    double tangential_impulse = 0;          // |P - (P . n) n|
    Regime regime = Regime::Separating;
  };

  // Relative velocity of body 1 with respect to body 2 at the contact point (Eq. 17 in vector form):
  //   g = v1 - v2 + (R1 omega1 + R2 omega2) x n
  // Its component along n is C0; the rest is the sliding velocity S0 (cos theta0, sin theta0).
  Vec3 contact_velocity(const Body &b1, const Body &b2, const Vec3 &n);

  // The impulse of the stereomechanical impact of Sec. 2.2.
  // In the local frame (z = n, x along the initial slip), Eqs. 29-31 (sticking) or 44-46 (sliding):
  //   P_z = m* C0 (1 + e)                                 (Eqs. 31, 44)
  //   sticking, f >= tan(gamma) = 2 S0 / (7 C0 (1+e)):    P_t = (2/7) m* S0 t0   (Eqs. 27, 29-30)
  //   sliding otherwise:                                  P_t = f P_z t0         (Eqs. 45-46)
  // with t0 the unit initial slip direction and m* = m1 m2/(m1 + m2) (m1 for a wall). The choice is
  // written as P_t = min((2/7) m* S0, f P_z) t0, which is continuous at f = tan(gamma) and finite for
  // head-on (S0 = 0) and grazing (C0 -> 0+) impacts. Separating pairs (C0 <= 0) get no impulse.
  // mu is the fluid's dynamic viscosity for St (Eq. 3); law turns St into e (Eq. 2 and variants).
  //
  // approach_velocity: the normal approach velocity C_a the pair had before the fluid film between
  // the surfaces slowed it (in a resolved fluid: when the gap fell below the approach gap). The
  // measured e(St) of a wet impact (Joseph et al. 2001, Gondret et al. 2002, Legendre et al. 2006,
  // the seed's Eq. 2) is the ratio of the rebound to that velocity and already contains what the
  // film took during the approach; if C_a > C0, St comes from C_a and the impact restores
  // e(St(C_a)) C_a: Eqs. 26-58 with the restitution e' = min(1, e C_a / C0). 0 (the default) or
  // C_a <= C0: C0 itself, as in Sec. 2.3.
  Impact stereomechanical_impact(const Body &b1, const Body &b2, const Contact &contact,
                                 const RestitutionLaw &law, double mu,
                                 double approach_velocity = 0.0);

  // Apply the impulse P (on body 2, -P on body 1) at the contact point: Eqs. 5-16 in vector form,
  //   dv1 = -P/m1, domega1 = -(R1 n x P)/I1, dv2 = P/m2, domega2 = -(R2 n x P)/I2.
  // Equivalent to the closed forms Eqs. 32-43 and 47-58.
  void apply_impulse(Body &b1, Body &b2, const Vec3 &n, const Vec3 &impulse);

}    // namespace Collision
}    // namespace WETLB

#endif
