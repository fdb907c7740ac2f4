/* ----------------------------------------------------------------------
   WETLB - solid volume fraction of a lattice cell cut by a sphere (Kempe & Froehlich 2012).
   Compiled with -ffp-contract=off (CMakeLists.txt): the loop below is vectorized, and with the
   products contracted into fused multiply-adds the compiler may contract its vector body and its
   scalar remainder differently. A node must get the same bits wherever it falls in a call (the rows
   of a rank's block depend on the decomposition), so no contraction here.
------------------------------------------------------------------------- */

#include "ib_coupling.h"

#include <cmath>

namespace WETLB {
namespace IB {

  // Solid fraction of the cells of n nodes at offsets (dx[i], dy[i], dz[i]) from the centre:
  // the level-set estimate of Kempe & Froehlich (2012), sum_corners -phi H(-phi) / sum_corners
  // |phi| with phi = |corner - centre| - R; 1 (0) for a node farther than half the cell diagonal
  // inside (outside) the surface. Without branches, so that the compiler takes several nodes per
  // instruction (IEEE square roots and divisions lane by lane: the same bits as one by one).
  void solid_fractions(int n, const double *dx, const double *dy, const double *dz, double radius,
                       double *alpha)
  {
    const double lo = radius - kHalfDiagonal, hi = radius + kHalfDiagonal;
    for (int i = 0; i < n; i++) {
      const double d[3] = {dx[i], dy[i], dz[i]};
      const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      double inside = 0.0, total = 0.0;
      for (int c = 0; c < 8; c++) {
        const double x = -d[0] + ((c & 1) ? 0.5 : -0.5);
        const double y = -d[1] + ((c & 2) ? 0.5 : -0.5);
        const double z = -d[2] + ((c & 4) ? 0.5 : -0.5);
        const double phi = std::sqrt(x * x + y * y + z * z) - radius;
        inside -= phi < 0.0 ? phi : 0.0;    // x - 0 = x: as adding only the negative ones
        total += std::fabs(phi);
      }
      const double a = total > 0.0 ? inside / (total > 0.0 ? total : 1.0) : 0.5;
      alpha[i] = dist <= lo ? 1.0 : dist >= hi ? 0.0 : a;
    }
  }

  double solid_fraction(const double d[3], double radius)
  {
    double alpha;
    solid_fractions(1, d, d + 1, d + 2, radius, &alpha);
    return alpha;
  }

}    // namespace IB
}    // namespace WETLB
