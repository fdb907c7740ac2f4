/* ----------------------------------------------------------------------
   WETLB - block of D3Q19 nodes: fused pull stream-collide, halos, walls
------------------------------------------------------------------------- */

#include "fluid_grid.h"

#include <utility>

namespace WETLB {
namespace LB {

FluidGrid::FluidGrid(int nx, int ny, int nz) : n_{nx, ny, nz}
{
  nodes_ = static_cast<std::size_t>(nx + 2) * (ny + 2) * (nz + 2);
  f_.assign(D3Q19::Q * nodes_, 0.0);
  next_.assign(D3Q19::Q * nodes_, 0.0);
  const long sx = 1, sy = nx + 2, sz = static_cast<long>(nx + 2) * (ny + 2);
  for (int q = 0; q < D3Q19::Q; q++)
    offset_[q] = -(D3Q19::c[q][0] * sx + D3Q19::c[q][1] * sy + D3Q19::c[q][2] * sz);
}

void FluidGrid::set_equilibrium(double rho, const double u[3])
{
  for (int k = 0; k < n_[2]; k++)
    for (int j = 0; j < n_[1]; j++)
      for (int i = 0; i < n_[0]; i++) set_equilibrium(i, j, k, rho, u);
}

void FluidGrid::set_equilibrium(int i, int j, int k, double rho, const double u[3])
{
  const std::size_t n = index(i, j, k);
  for (int q = 0; q < D3Q19::Q; q++) f_[q * nodes_ + n] = equilibrium(q, rho, u);
}

template <CollisionOperator OP>
void FluidGrid::kernel(const CollisionParameters &p, const double force[3])
{
  constexpr int Q = D3Q19::Q;
  const double *__restrict src = f_.data();
  double *__restrict dst = next_.data();
  const std::size_t stride = nodes_;
  for (int k = 0; k < n_[2]; k++)
    for (int j = 0; j < n_[1]; j++) {
      const std::size_t row = index(0, j, k);
      for (int i = 0; i < n_[0]; i++) {
        const std::size_t node = row + i;
        double fl[Q];
        for (int q = 0; q < Q; q++) fl[q] = src[q * stride + node + offset_[q]];
        double rho, u[3];
        collide<OP>(fl, force, p, rho, u);
        for (int q = 0; q < Q; q++) dst[q * stride + node] = fl[q];
      }
    }
}

void FluidGrid::stream_collide(const CollisionParameters &p, const double force[3])
{
  switch (p.op) {
    case CollisionOperator::BGK:
      kernel<CollisionOperator::BGK>(p, force);
      break;
    case CollisionOperator::TRT:
      kernel<CollisionOperator::TRT>(p, force);
      break;
    case CollisionOperator::Regularized:
      kernel<CollisionOperator::Regularized>(p, force);
      break;
  }
  std::swap(f_, next_);
}

void FluidGrid::node_moments(int i, int j, int k, const double force[3], double &rho,
                             double u[3]) const
{
  double fl[D3Q19::Q];
  const std::size_t n = index(i, j, k);
  for (int q = 0; q < D3Q19::Q; q++) fl[q] = f_[q * nodes_ + n];
  // the grid holds post-collision populations, whose momentum already has the force of the step:
  // sum f* c = sum f c + F, so the velocity of the step is (sum f* c - F/2) / rho
  const double minus_force[3] = {-force[0], -force[1], -force[2]};
  moments(fl, minus_force, rho, u);
}

void FluidGrid::face_range(int dim, int lo[3], int hi[3]) const
{
  for (int d = 0; d < 3; d++) {
    lo[d] = d < dim ? -1 : 0;
    hi[d] = d < dim ? n_[d] + 1 : n_[d];    // exclusive
  }
}

std::size_t FluidGrid::face_values(int dim) const
{
  int lo[3], hi[3];
  face_range(dim, lo, hi);
  std::size_t count = D3Q19::Q;
  for (int d = 0; d < 3; d++)
    if (d != dim) count *= hi[d] - lo[d];
  return count;
}

void FluidGrid::pack_face(int dim, int side, double *buffer) const
{
  int lo[3], hi[3];
  face_range(dim, lo, hi);
  lo[dim] = side < 0 ? 0 : n_[dim] - 1;
  hi[dim] = lo[dim] + 1;
  std::size_t m = 0;
  for (int q = 0; q < D3Q19::Q; q++)
    for (int k = lo[2]; k < hi[2]; k++)
      for (int j = lo[1]; j < hi[1]; j++)
        for (int i = lo[0]; i < hi[0]; i++) buffer[m++] = f_[q * nodes_ + index(i, j, k)];
}

void FluidGrid::unpack_halo(int dim, int side, const double *buffer)
{
  int lo[3], hi[3];
  face_range(dim, lo, hi);
  lo[dim] = side < 0 ? -1 : n_[dim];
  hi[dim] = lo[dim] + 1;
  std::size_t m = 0;
  for (int q = 0; q < D3Q19::Q; q++)
    for (int k = lo[2]; k < hi[2]; k++)
      for (int j = lo[1]; j < hi[1]; j++)
        for (int i = lo[0]; i < hi[0]; i++) f_[q * nodes_ + index(i, j, k)] = buffer[m++];
}

void FluidGrid::copy_periodic(int dim)
{
  std::vector<double> buffer(face_values(dim));
  pack_face(dim, +1, buffer.data());    // the upper interior layer is the lower halo's image
  unpack_halo(dim, -1, buffer.data());
  pack_face(dim, -1, buffer.data());
  unpack_halo(dim, +1, buffer.data());
}

void FluidGrid::fill_wall(int dim, int side, const double u_wall[3], double rho_wall)
{
  int lo[3], hi[3];
  for (int d = 0; d < 3; d++) {
    lo[d] = -1;
    hi[d] = n_[d] + 1;
  }
  lo[dim] = side < 0 ? -1 : n_[dim];
  hi[dim] = lo[dim] + 1;
  for (int q = 0; q < D3Q19::Q; q++) {
    const int *c = D3Q19::c[q];
    if (c[dim] != -side) continue;    // only directions pointing from the wall into the block
    const int opp = D3Q19::opposite[q];
    const double moving = 6.0 * D3Q19::w[q] * rho_wall *
        (c[0] * u_wall[0] + c[1] * u_wall[1] + c[2] * u_wall[2]);
    for (int k = lo[2]; k < hi[2]; k++)
      for (int j = lo[1]; j < hi[1]; j++)
        for (int i = lo[0]; i < hi[0]; i++) {
          const int x = i + c[0], y = j + c[1], z = k + c[2];
          if (x < -1 || x > n_[0] || y < -1 || y > n_[1] || z < -1 || z > n_[2]) continue;
          f_[q * nodes_ + index(i, j, k)] = f_[opp * nodes_ + index(x, y, z)] + moving;
        }
  }
}

}    // namespace LB
}    // namespace WETLB
