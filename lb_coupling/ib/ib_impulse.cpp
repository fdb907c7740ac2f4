/* ----------------------------------------------------------------------
   WETLB - immersed-boundary coupling: the impulsive flow of the collision law's velocity jumps
   (Coupler::impulse_flow), set into the streamed populations and the velocity window before the
   direct forcing, and what it puts into the inner integrals of the spheres.
------------------------------------------------------------------------- */

#include "ib_coupling.h"
#include "ib_coupling_detail.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace WETLB {
namespace IB {

  using detail::cross;

  namespace {
    // the impulsive potential flow of a sphere of radius R whose velocity jumped by dv, at offset d
    // from its centre (r clamped to R inside): (R^3 / 2 r^3) (3 (dv . e_r) e_r - dv)
    void add_dipole(const double d[3], const double dv[3], double radius, double du[3])
    {
      const double r2 = std::max(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], radius * radius);
      const double r = std::sqrt(r2);
      const double scale = 0.5 * radius * radius * radius / (r2 * r);
      const double dvr = (dv[0] * d[0] + dv[1] * d[1] + dv[2] * d[2]) / r2;
      for (int e = 0; e < 3; e++) du[e] += scale * (3.0 * dvr * d[e] - dv[e]);
    }
  }    // namespace

  // node - centre of sphere s for the node at global g, nearest image (global frame: the same bits
  // on any rank)
  void Coupler::offset(const Sphere &s, const long g[3], double d[3]) const
  {
    for (int e = 0; e < 3; e++) {
      d[e] = (g[e] + 0.5) - s.x[e];
      if (periodic_[e]) d[e] -= global_[e] * std::round(d[e] / global_[e]);
    }
  }

  // the flow outside a sphere whose velocity jumped by dv (the dipole of the body radius R +
  // shell and its images in the walls within reach), at offset d from the centre
  void Coupler::impulse_velocity(const Sphere &s, const double d[3], const double dv[3],
                                 double du[3]) const
  {
    for (int e = 0; e < 3; e++) du[e] = 0.0;
    if (options_.impulse_flow != ImpulseFlow::Potential) return;
    const double body = s.radius + options_.impulse_shell;
    add_dipole(d, dv, body, du);
    // images in the walls within reach: the dipole mirrored at the plane, its moment with the
    // normal component reversed, so that the flow through the wall vanishes
    const double reach = options_.impulse_reach * s.radius;
    for (int e = 0; e < 3; e++) {
      if (periodic_[e]) continue;
      for (int side = 0; side < 2; side++) {
        const double wall = side == 0 ? 0.0 : static_cast<double>(global_[e]);
        if (std::fabs(s.x[e] - wall) >= reach) continue;
        double di[3] = {d[0], d[1], d[2]}, dvi[3] = {dv[0], dv[1], dv[2]};
        di[e] = d[e] + 2.0 * (s.x[e] - wall);
        dvi[e] = -dv[e];
        add_dipole(di, dvi, body, du);
      }
    }
  }

  bool Coupler::flows(const Sphere &s, const double *jump) const
  {
    if (options_.impulse_flow == ImpulseFlow::Forced) return false;
    const double dv = std::sqrt(jump[0] * jump[0] + jump[1] * jump[1] + jump[2] * jump[2]);
    const double dw = std::sqrt(jump[3] * jump[3] + jump[4] * jump[4] + jump[5] * jump[5]);
    return dv + s.radius * dw >= options_.impulse_min && dv + s.radius * dw > 0.0;
  }

  void Coupler::impulse_flow(const std::vector<double> &jumps, LB::FluidBlock &grid)
  {
    if (options_.impulse_flow == ImpulseFlow::Forced) return;
    const double shell = options_.impulse_shell;
    for (std::size_t s = 0; s < spheres_.size(); s++) {
      const double *jump = &jumps[6 * s];
      if (!flows(spheres_[s], jump)) continue;
      const Sphere &sp = spheres_[s];
      const double body = sp.radius + shell;
      const double reach = options_.impulse_flow == ImpulseFlow::Potential
          ? std::max(options_.impulse_reach * sp.radius, body + kHalfDiagonal)
          : body + kHalfDiagonal;
      // the spheres whose body (radius + shell) a node within reach may be in: their fluid moves
      // with them, not with this sphere's flow
      std::vector<std::size_t> near;
      for (std::size_t t = 0; t < spheres_.size(); t++) {
        double d[3], r2 = 0.0;
        for (int e = 0; e < 3; e++) {
          d[e] = spheres_[t].x[e] - sp.x[e];
          if (periodic_[e]) d[e] -= global_[e] * std::round(d[e] / global_[e]);
          r2 += d[e] * d[e];
        }
        const double limit = reach + spheres_[t].radius + shell + kHalfDiagonal;
        if (r2 < limit * limit) near.push_back(t);
      }
      // the local nodes within reach: (global index, local index) per dimension, one image each
      std::vector<std::pair<long, int>> nodes[3];
      for (int d = 0; d < 3; d++) {
        const long N = global_[d];
        long a = static_cast<long>(std::floor(sp.x[d] - reach - 0.5));
        long b = static_cast<long>(std::ceil(sp.x[d] + reach - 0.5));
        if (periodic_[d])
          b = std::min(b, a + N - 1);
        else
          a = std::max(a, 0L), b = std::min(b, N - 1);
        for (long g = a; g <= b; g++) {
          const int l = own_index(d, g);
          if (l >= 0) nodes[d].emplace_back(g, l);
        }
      }
      std::vector<double> alpha(near.size()), inner(near.size());
      for (const auto &z : nodes[2])
        for (const auto &y : nodes[1])
          for (const auto &x : nodes[0]) {
            const long g[3] = {x.first, y.first, z.first};
            double d[3];
            offset(sp, g, d);
            const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if (r2 > reach * reach) continue;
            // du = alpha_s (dV + dOmega x d) + (1 - sum_t alpha_t) (flow outside), alpha_t the
            // fraction of the node's cell in the body of sphere t (radius + shell)
            double own = 0.0, taken = 0.0;
            for (std::size_t c = 0; c < near.size(); c++) {
              const Sphere &st = spheres_[near[c]];
              double dt[3], minus[3];
              offset(st, g, dt);
              for (int e = 0; e < 3; e++) minus[e] = -dt[e];
              alpha[c] = solid_fraction(minus, st.radius + shell);
              inner[c] = alpha[c] > 0.0 ? solid_fraction(minus, st.radius) : 0.0;
              taken += alpha[c];
              if (near[c] == s) own = alpha[c];
            }
            const double free = std::max(0.0, 1.0 - taken);
            double du[3], rigid[3];
            cross(jump + 3, d, rigid);
            for (int e = 0; e < 3; e++) rigid[e] += jump[e];
            impulse_velocity(sp, d, jump, du);
            for (int e = 0; e < 3; e++) du[e] = own * rigid[e] + free * du[e];
            if (du[0] == 0.0 && du[1] == 0.0 && du[2] == 0.0) continue;
            grid.shift_incoming(x.second, y.second, z.second, du);
            // the window (read by the markers and the inner sums) moves with the populations
            // (outside the balls begin loaded it is not read)
            double *record = &window_[kRecord * windex(x.second, y.second, z.second)];
            for (int e = 0; e < 3; e++) record[kU + e] += du[e];
            // what this changes in the inner integrals of the spheres the node is in
            const double rho = record[kRho];
            const double mom[3] = {rho * du[0], rho * du[1], rho * du[2]};
            for (std::size_t c = 0; c < near.size(); c++) {
              if (inner[c] == 0.0) continue;
              double dt[3], l[3];
              offset(spheres_[near[c]], g, dt);
              cross(dt, mom, l);
              ExactSum *sum = &sums_[kSums * near[c]];
              for (int e = 0; e < 3; e++) {
                sum[kJumpMomentum + e].add(inner[c] * mom[e]);
                sum[kJumpAngular + e].add(inner[c] * l[e]);
              }
            }
          }
    }
  }

}    // namespace IB
}    // namespace WETLB
