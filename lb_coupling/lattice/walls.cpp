/* ----------------------------------------------------------------------
   WETLB - halfway bounce-back walls on the faces of a block of D3Q19 nodes
------------------------------------------------------------------------- */

#include "walls.h"

namespace WETLB {
namespace LB {

  namespace {
    // 6 w_q rho_w c_q . u_wall
    double wall_term(int q, const double u_wall[3], double rho_wall)
    {
      const int *c = D3Q19::c[q];
      return 6.0 * D3Q19::w[q] * rho_wall * (c[0] * u_wall[0] + c[1] * u_wall[1] + c[2] * u_wall[2]);
    }
  }    // namespace

  template <typename Real>
  void bounce_back_into_halo(BlockStorage<Real> &block, int dim, int side, const double u_wall[3],
                             double rho_wall, bool swapped)
  {
    const int n[3] = {block.size(0), block.size(1), block.size(2)};
    int lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      lo[d] = -1;
      hi[d] = n[d] + 1;
    }
    lo[dim] = side < 0 ? -1 : n[dim];    // the wall's halo
    hi[dim] = lo[dim] + 1;
    for (int q = 0; q < D3Q19::Q; q++) {
      const int *c = D3Q19::c[q];
      if (c[dim] != -side) continue;    // only directions pointing from the wall into the block
      const int opp = D3Q19::opposite[q];
      const double moving = wall_term(q, u_wall, rho_wall);
      Real *to = block.slot_data(swapped ? opp : q);
      const Real *from = block.slot_data(swapped ? q : opp);
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) {
            const int x = i + c[0], y = j + c[1], z = k + c[2];
            if (x < -1 || x > n[0] || y < -1 || y > n[1] || z < -1 || z > n[2]) continue;
            to[block.index(i, j, k)] = static_cast<Real>(from[block.index(x, y, z)] + moving);
          }
    }
  }

  template <typename Real>
  void bounce_back_into_interior(BlockStorage<Real> &block, int dim, int side,
                                 const double u_wall[3], double rho_wall)
  {
    const int n[3] = {block.size(0), block.size(1), block.size(2)};
    int lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      lo[d] = 0;
      hi[d] = n[d];
    }
    lo[dim] = side < 0 ? 0 : n[dim] - 1;    // the interior layer next to the wall
    hi[dim] = lo[dim] + 1;
    for (int q = 0; q < D3Q19::Q; q++) {
      const int *c = D3Q19::c[q];
      if (c[dim] != -side) continue;    // only directions pointing from the wall into the block
      const int opp = D3Q19::opposite[q];
      const double moving = wall_term(q, u_wall, rho_wall);
      Real *fq = block.slot_data(q);
      const Real *fo = block.slot_data(opp);
      const long from = block.offset(q);
      for (int k = lo[2]; k < hi[2]; k++)
        for (int j = lo[1]; j < hi[1]; j++)
          for (int i = lo[0]; i < hi[0]; i++) {
            const std::size_t x = block.index(i, j, k);
            fq[x] = static_cast<Real>(fo[x + from] + moving);
          }
    }
  }

  template void bounce_back_into_halo<double>(BlockStorage<double> &, int, int, const double[3],
                                              double, bool);
  template void bounce_back_into_halo<float>(BlockStorage<float> &, int, int, const double[3],
                                             double, bool);
  template void bounce_back_into_interior<double>(BlockStorage<double> &, int, int,
                                                  const double[3], double);
  template void bounce_back_into_interior<float>(BlockStorage<float> &, int, int, const double[3],
                                                 double);

}    // namespace LB
}    // namespace WETLB
