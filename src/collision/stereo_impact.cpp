/* ----------------------------------------------------------------------
   WETLB - stereomechanical impact of two spheres or a sphere and a wall
   (seed paper Sec. 2.2, Eqs. 5-58)
------------------------------------------------------------------------- */

#include "stereo_impact.h"

#include <algorithm>
#include <cmath>

namespace WETLB {
namespace Collision {

  namespace {
    // the 2/7 of Eqs. 21-22 and 24: (1/m1 + 1/m2) (1 + R^2 m/I) = (7/2)/m* for solid spheres (Eq. 18)
    constexpr double kStickingImpulseFactor = 2.0 / 7.0;
  }    // namespace

  Body Body::sphere(const Vec3 &v, const Vec3 &omega, double mass, double radius)
  {
    Body b;
    b.v = v;
    b.omega = omega;
    b.inv_mass = 1.0 / mass;
    b.radius = radius;
    return b;
  }

  Body Body::wall(const Vec3 &v)
  {
    Body b;
    b.v = v;
    return b;
  }

  double Body::kinetic_energy() const
  {
    if (is_wall()) return 0.0;
    const double mass = 1.0 / inv_mass;
    const double inertia = kSphereInertiaFactor * mass * radius * radius;
    return 0.5 * mass * v.squaredNorm() + 0.5 * inertia * omega.squaredNorm();
  }

  Vec3 contact_velocity(const Body &b1, const Body &b2, const Vec3 &n)
  {
    // Eq. 17: contact point of body 1 at +R1 n, of body 2 at -R2 n from their centres
    return b1.v - b2.v + (b1.radius * b1.omega + b2.radius * b2.omega).cross(n);
  }

  Impact stereomechanical_impact(const Body &b1, const Body &b2, const Contact &contact,
                                 const RestitutionLaw &law, double mu, double approach_velocity)
  {
    Impact out;
    const Vec3 &n = contact.normal;
    const Vec3 g = contact_velocity(b1, b2, n);
    const double c0 = g.dot(n);    // compression velocity C0
    out.normal_approach_velocity = c0;
    const Vec3 slip = g - c0 * n;    // S0 (cos theta0, sin theta0, 0) in the local frame
    const double s0 = slip.norm();
    out.slip_speed = s0;
    if (!(c0 > 0.0)) return out;    // separating or resting: untouched

    const double reduced_mass = 1.0 / (b1.inv_mass + b2.inv_mass);               // m1 m2/(m1 + m2)
    const bool reference = approach_velocity > c0;
    const double ca = reference ? approach_velocity : c0;
    out.stokes = stokes_number(reduced_mass, ca, contact.reduced_radius, mu);    // Eq. 3
    out.restitution = law(contact.e_dry, out.stokes);                            // Eq. 2
    out.reference_velocity = reference ? ca : 0.0;
    out.applied_restitution =
        reference ? std::min(1.0, out.restitution * ca / c0) : out.restitution;
    const double e = out.applied_restitution;

    // Eqs. 26, 31, 44: normal impulse at the termination of the impact, AK' = m* C0 (1 + e)
    const double normal_impulse = reduced_mass * c0 * (1.0 + e);
    // Eq. 24: AG, the tangential impulse that stops the slip
    const double sticking_impulse = kStickingImpulseFactor * reduced_mass * s0;
    // Eq. 27: f >= tan(gamma) = AG/AK' means friction can stop the slip (sticking)
    const double sliding_impulse = contact.friction * normal_impulse;
    Vec3 tangential = Vec3::Zero();
    if (sliding_impulse >= sticking_impulse) {
      out.regime = Regime::Sticking;
      tangential = kStickingImpulseFactor * reduced_mass * slip;    // Eqs. 29-30
    } else {
      out.regime = Regime::Sliding;
      tangential = (sliding_impulse / s0) * slip;    // Eqs. 45-46 (s0 > 0 here)
    }
    out.impulse = normal_impulse * n + tangential;
    out.normal_impulse = normal_impulse;
    out.tangential_impulse = tangential.norm();
    return out;
  }

  void apply_impulse(Body &b1, Body &b2, const Vec3 &n, const Vec3 &impulse)
  {
    // Eqs. 5-16: angular impulse of -P at +R1 n on body 1 and of +P at -R2 n on body 2;
    // I = (2/5) m R^2, so R/I = 5/(2 m R)
    const Vec3 n_cross_p = n.cross(impulse);
    if (!b1.is_wall()) {
      b1.v -= b1.inv_mass * impulse;
      b1.omega -= (b1.inv_mass / (kSphereInertiaFactor * b1.radius)) * n_cross_p;
    }
    if (!b2.is_wall()) {
      b2.v += b2.inv_mass * impulse;
      b2.omega -= (b2.inv_mass / (kSphereInertiaFactor * b2.radius)) * n_cross_p;
    }
  }

}    // namespace Collision
}    // namespace WETLB
