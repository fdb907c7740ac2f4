/* ----------------------------------------------------------------------
   WETLB - immersed-boundary coupling: the inner-fluid sums (momentum, angular momentum and
   volume of the fluid inside each sphere, by solid fraction) and the force and torque of a
   sphere from its reduced sums with the inner-fluid correction (sphere_load, Coupler::loads).
------------------------------------------------------------------------- */

#include "ib_coupling.h"
#include "ib_coupling_detail.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace WETLB {
namespace IB {

  using detail::cross;
  using detail::kInnerMargin;

  // the nodes of box b's row (j, k) within the ball of radius ball around its centre (all of the
  // row if the box has no centre): the nodes whose cells a sphere may cut, for inner_sums
  bool Coupler::ball_range(const Box &b, double ball, int j, int k, int &i0, int &i1)
  {
    i0 = b.lo[0], i1 = b.hi[0];
    const bool whole =
        !(std::isfinite(b.centre[0]) && std::isfinite(b.centre[1]) && std::isfinite(b.centre[2]));
    if (!whole) {
      const double dy = j + 0.5 - b.centre[1], dz = k + 0.5 - b.centre[2];
      const double left = ball * ball - dy * dy - dz * dz;
      if (left < 0.0) return false;
      const double half = std::sqrt(left);
      i0 = std::max(i0, static_cast<int>(std::floor(b.centre[0] - half - 0.5)));
      i1 = std::min(i1, static_cast<int>(std::ceil(b.centre[0] + half - 0.5)) + 1);
    }
    return i0 < i1;
  }

  // The inner-fluid sums of rows rows_[list[0]] .. rows_[list[n - 1]], each of its own sphere,
  // over the nodes with alpha > 0: integer sums, the same bits in any order and grouping of the
  // rows. The nodes off the run of whole ones (alpha = 1) of all the rows get their fractions in
  // one call, so that it takes several per instruction.
  void Coupler::inner_sums(const std::size_t *list, std::size_t n)
  {
    inner_spans_.clear();
    span_dx_.clear();
    span_whole_.clear();
    for (auto &v : shell_) v.clear();
    for (std::size_t q = 0; q < n; q++) {
      const Row &r = rows_[list[q]];
      const Box &b = boxes_[r.box];
      const Sphere &sp = spheres_[b.sphere];
      InnerSpan span{0, 0, span_dx_.size(), 0.0, 0.0};
      int i1;
      if (ball_range(b, sp.radius + kHalfDiagonal + kInnerMargin, r.j, r.k, span.i0, i1)) {
        span.count = i1 - span.i0;
        // centre - node, nearest image, in y and z for the row
        double dyz[2];
        for (int e = 1; e < 3; e++) {
          dyz[e - 1] = sp.x[e] - ((e == 1 ? lo_[1] + r.j : lo_[2] + r.k) + 0.5);
          if (periodic_[e]) dyz[e - 1] -= global_[e] * std::round(dyz[e - 1] / global_[e]);
        }
        span.dy = dyz[0], span.dz = dyz[1];
        // nodes surely farther than half a cell diagonal inside the surface have alpha = 1 (what
        // solid_fraction returns for them; the margin covers the rounding of its distance): no
        // corner distances, and their volume terms counted, then added as one exact integer term
        const double deep = sp.radius - kHalfDiagonal;
        const double deep2 = deep > 0.0 ? deep * deep * (1.0 - 1e-12) : -1.0;
        const double dyz2 = dyz[0] * dyz[0] + dyz[1] * dyz[1];
        // (x - N round(x / N) is x itself where |x| < N / 2: round gives 0; the test leaves a
        // margin for the rounding of the quotient)
        const double half_period = 0.49 * global_[0];
        for (int i = 0; i < span.count; i++) {
          double dx = sp.x[0] - ((lo_[0] + span.i0 + i) + 0.5);
          if (periodic_[0] && !(std::fabs(dx) < half_period))
            dx -= global_[0] * std::round(dx / global_[0]);
          span_dx_.push_back(dx);
          const bool whole = dx * dx + dyz2 <= deep2;
          span_whole_.push_back(whole);
          if (!whole) {
            shell_[0].push_back(dx);
            shell_[1].push_back(dyz[0]);
            shell_[2].push_back(dyz[1]);
          }
        }
      }
      inner_spans_.push_back(span);
    }
    // the fractions of the shell nodes, one call per run of rows of one sphere (its radius)
    shell_[3].resize(shell_[0].size());
    for (std::size_t q = 0, k = 0; q < n;) {
      const int sphere = boxes_[rows_[list[q]].box].sphere;
      const std::size_t first = k;
      for (; q < n && boxes_[rows_[list[q]].box].sphere == sphere; q++) {
        const InnerSpan &span = inner_spans_[q];
        for (int i = 0; i < span.count; i++) k += !span_whole_[span.node + i];
      }
      solid_fractions(static_cast<int>(k - first), &shell_[0][first], &shell_[1][first],
                      &shell_[2][first], spheres_[sphere].radius, &shell_[3][first]);
    }
    const double *alpha_shell = shell_[3].data();
    for (std::size_t q = 0; q < n; q++) {
      const InnerSpan &span = inner_spans_[q];
      if (span.count == 0) continue;
      const Row &r = rows_[list[q]];
      const int sphere = boxes_[r.box].sphere;
      // the sums in locals (kept in registers), added to the sphere's at the end
      ExactSum acc[7];
      long inside = 0;
      const double *record = &window_[kRecord * windex(span.i0, r.j, r.k)];
      for (int i = 0; i < span.count; i++, record += kRecord) {
        const double d[3] = {span_dx_[span.node + i], span.dy, span.dz};
        const bool whole = span_whole_[span.node + i] != 0;
        const double alpha = whole ? 1.0 : *alpha_shell++;
        if (alpha == 0.0) continue;
        const double rho = record[kRho];
        const double mom[3] = {rho * record[kU], rho * record[kU + 1], rho * record[kU + 2]};
        const double rr[3] = {-d[0], -d[1], -d[2]};
        double l[3];
        cross(rr, mom, l);
        for (int e = 0; e < 3; e++) {
          acc[e].add(alpha * mom[e]);
          acc[3 + e].add(alpha * l[e]);
        }
        if (whole)
          inside++;
        else
          acc[6].add(alpha);
      }
      if (inside > 0) acc[6].add(static_cast<double>(inside));
      ExactSum *sum = &sums_[kSums * sphere];
      for (int e = 0; e < 7; e++) sum[kInnerMomentum + e] += acc[e];
    }
  }

  void sphere_load(const ExactSum *sums, const double *previous, double force[3], double torque[3],
                   double inner[kInnerValues])
  {
    for (int e = 0; e < kInnerValues; e++) inner[e] = sums[kInnerMomentum + e].value();
    double old[6];
    for (int e = 0; e < 6; e++) old[e] = previous ? previous[e] : inner[e];
    if (previous) {
      // what impulse_flow put into this sphere's inner fluid (its own jump, or a neighbour's
      // flow reaching into its cells) is not a hydrodynamic force
      for (int d = 0; d < 3; d++) {
        old[d] += sums[kJumpMomentum + d].value();
        old[3 + d] += sums[kJumpAngular + d].value();
      }
    }
    for (int d = 0; d < 3; d++) {
      force[d] = sums[kMarkerForce + d].value() + (inner[d] - old[d]);
      torque[d] = sums[kMarkerTorque + d].value() + (inner[3 + d] - old[3 + d]);
    }
  }

  void Coupler::loads(std::vector<double> &force, std::vector<double> &torque)
  {
    const std::size_t ns = spheres_.size();
    force.assign(3 * ns, 0.0);
    torque.assign(3 * ns, 0.0);
    for (std::size_t s = 0; s < ns; s++) {
      auto prev = previous_.find(spheres_[s].tag);
      std::vector<double> inner(kInnerValues);
      sphere_load(&sums_[kSums * s], prev == previous_.end() ? nullptr : prev->second.data(),
                  &force[3 * s], &torque[3 * s], inner.data());
      previous_[spheres_[s].tag] = inner;
    }
  }

}    // namespace IB
}    // namespace WETLB
