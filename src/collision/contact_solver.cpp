/* ----------------------------------------------------------------------
   WETLB - repeated resolution of simultaneous contacts (seed paper Sec. 2.3)
------------------------------------------------------------------------- */

#include "contact_solver.h"

#include <algorithm>

namespace WETLB {
namespace Collision {

bool needs_correction(double gap, double normal_approach_velocity, double dt, double gap_threshold,
                      double velocity_tolerance)
{
  if (!(normal_approach_velocity > velocity_tolerance)) return false;
  return gap < gap_threshold || gap - normal_approach_velocity * dt < 0.0;
}

namespace {
double velocity_scale(const std::vector<Body> &bodies, const std::vector<SolverContact> &contacts)
{
  double scale = 0.0;
  for (const Body &b : bodies) scale = std::max(scale, b.v.norm() + b.radius * b.omega.norm());
  for (const SolverContact &c : contacts)
    if (c.body2 < 0) scale = std::max(scale, c.wall.v.norm());
  return scale;
}
}    // namespace

SolveResult resolve_contacts(std::vector<Body> &bodies, const std::vector<SolverContact> &contacts,
                             double dt, int max_sweeps)
{
  SolveResult result;
  const double tolerance = kRestingVelocityTolerance * velocity_scale(bodies, contacts);
  Body wall;

  auto active = [&](const SolverContact &c, const Body &b1, const Body &b2) {
    const double c0 = contact_velocity(b1, b2, c.contact.normal).dot(c.contact.normal);
    return needs_correction(c.gap, c0, dt, c.model.gap_threshold, tolerance);
  };

  bool any = true;
  while (any && result.sweeps < max_sweeps) {
    any = false;
    ++result.sweeps;
    for (int k = 0; k < static_cast<int>(contacts.size()); ++k) {
      const SolverContact &c = contacts[k];
      Body &b1 = bodies[c.body1];
      Body &b2 = c.body2 >= 0 ? bodies[c.body2] : (wall = c.wall);
      if (!active(c, b1, b2)) continue;
      const double energy_before = b1.kinetic_energy() + b2.kinetic_energy();
      ResolvedImpact r;
      r.contact = k;
      r.impact = stereomechanical_impact(b1, b2, c.contact, c.model.law, c.model.mu);
      apply_impulse(b1, b2, c.contact.normal, r.impact.impulse);
      r.energy_loss = energy_before - (b1.kinetic_energy() + b2.kinetic_energy());
      result.energy_dissipated += r.energy_loss;
      result.impacts.push_back(r);
      any = true;
    }
  }
  if (any) {
    for (const SolverContact &c : contacts) {
      const Body &b1 = bodies[c.body1];
      const Body &b2 = c.body2 >= 0 ? bodies[c.body2] : c.wall;
      if (active(c, b1, b2)) ++result.unresolved;
    }
  }
  return result;
}

}    // namespace Collision
}    // namespace WETLB
