/* -*- c++ -*- ----------------------------------------------------------
   WETLB - a block of D3Q19 lattice nodes with one halo layer, two population grids (A/B), fused
   pull stream-collide. Pure physics: no LAMMPS or MPI header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_FLUID_GRID_H
#define WETLB_LB_FLUID_GRID_H

#include "block_storage.h"
#include "fluid_block.h"

#include <vector>

namespace WETLB {
namespace LB {

  // Storage as BlockStorage, population q of node n in slot q, f[q * nodes() + n]. Two grids: the
  // kernel pulls post-collision populations from the current grid (f_q(x, t+1) = f*_q(x - c_q, t)),
  // collides, and writes the next grid; then they swap. 2 x 19 values per node.
  template <typename Real> class FluidGridT : public BlockStorage<Real> {
    using Base = BlockStorage<Real>;
    using Base::f_;
    using Base::n_;
    using Base::nodes_;
    using Base::offset_;

   public:
    using Base::index;
    using Base::kShift;
    using Base::set_equilibrium;

    FluidGridT(int nx, int ny, int nz);

    // population q of a node (current grid)
    double f(int q, std::size_t node) const { return f_[q * nodes_ + node] + kShift * D3Q19::w[q]; }
    void set_f(int q, std::size_t node, double value)
    {
      f_[q * nodes_ + node] = static_cast<Real>(value - kShift * D3Q19::w[q]);
    }
    std::size_t memory_bytes() const override;
    void incoming_moments(int i, int j, int k, double &rho, double mom[3]) const override;
    void incoming_moments_span(int i0, int i1, int j, int k, double *rho,
                               double *mom) const override;
    void prefetch_incoming_span(int i0, int i1, int j, int k) const override;
    void shift_incoming(int i, int j, int k, const double du[3]) override;

    // interior node (i, j, k) at equilibrium with density rho and velocity u
    void set_equilibrium(int i, int j, int k, double rho, const double u[3]) override;

    // one lattice step: pull-stream from the current grid (halo filled) and collide into the next,
    // then swap. force: a uniform body force density (lattice units), per node.
    // Returns false if a node's |u|^2 exceeded usq_limit or was NaN (checked in the kernel at no
    // extra memory traffic).
    bool stream_collide(const CollisionParameters &p, const double force[3],
                        double usq_limit = INFINITY) override;

    // density and velocity of an interior node at the last step (the current grid holds post-collision
    // populations; force is the body force of that step)
    void node_moments(int i, int j, int k, const double force[3], double &rho,
                      double u[3]) const override;
    double node_density(int i, int j, int k) const override;

    // Halo of the current grid (face ranges and order as BlockStorage): pack_face packs the
    // interior layer at (dim, side) with the directions leaving through it (c[dim] == side),
    // unpack_halo fills the halo at (dim, side) with those entering through it (c[dim] == -side).
    void pack_face(int dim, int side, void *buffer) const override;
    void unpack_halo(int dim, int side, const void *buffer) override;
    // Halfway bounce-back on the face (dim, side = -1 lower / +1 upper), wall moving with u_wall:
    // the halo node g gets f_q(g) = f*_{-q}(g + c_q) + 6 w_q rho_w c_q . u_wall for the directions
    // that point into the block (bounce_back_into_halo). Call after all exchanges: it covers the
    // whole face with halos.
    void fill_wall(int dim, int side, const double u_wall[3], double rho_wall = 1.0) override;

   private:
    std::vector<Real> next_;

    template <CollisionOperator OP, bool FIELD>
    bool kernel(const CollisionParameters &p, const double force[3], double usq_limit);
  };

  using FluidGrid = FluidGridT<double>;
  using FluidGridSingle = FluidGridT<float>;

}    // namespace LB
}    // namespace WETLB

#endif
