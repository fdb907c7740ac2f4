/* -*- c++ -*- ----------------------------------------------------------
   WETLB - a block of D3Q19 lattice nodes with one halo layer and one population grid, streamed in
   place by the AA pattern. Pure physics: no LAMMPS or MPI header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_FLUID_GRID_AA_H
#define WETLB_LB_FLUID_GRID_AA_H

#include "fluid_grid.h"

namespace WETLB {
namespace LB {

  // The AA pattern (Bailey et al. 2009): one grid of 19 values per node, updated in place, the
  // layout alternating from step to step. Storage, halo and precision as BlockStorage (structure of
  // arrays, slot s of node n at f[s * nodes() + n], f - w_s in single precision); what the slots hold
  // depends on the parity, the number of steps taken mod 2:
  //   parity 0: slot opposite(q) of node x holds the post-collision population f*_q(x). The next step
  //     ("odd", push) reads f_q(x) = f*_q(x - c_q) from slot opposite(q) of node x - c_q, collides and
  //     writes f*_q(x) to slot q of node x + c_q;
  //   parity 1: slot q of node x holds the streamed population f_q(x) = f*_q(x - c_q), which the next
  //     step ("even", in place) reads, collides and writes back as f*_q(x) to slot opposite(q) of x.
  // In both steps each location is read and then written by the same node, so the update is in place
  // and its nodes are independent. A cell update moves 19 values in and 19 out, with no second grid
  // to write-allocate. The collision is that of FluidGridT (same kernels), so the two schemes give
  // the same populations bitwise.
  // Halos: before the odd step the populations leaving a block must be in the neighbour's halo (a
  // forward exchange, as for A/B: pack the interior layer, unpack into the halo, walls fill the
  // halo); the odd step then pushes the populations leaving the block into its own halo, which go
  // back into the neighbour's interior (a reverse exchange: pack the halo layer, unpack into the
  // interior layer, dimensions z, y, x, then the walls bounce the populations pushed into them back
  // into the interior nodes). The even step needs no halo. Starting at parity 0, a pair of steps
  // costs one forward and one reverse exchange, each of the size of one A/B exchange.
  template <typename Real> class FluidGridAA : public BlockStorage<Real> {
    using Base = BlockStorage<Real>;
    using Base::f_;
    using Base::n_;
    using Base::nodes_;
    using Base::offset_;

   public:
    using Base::index;
    using Base::kShift;
    using Base::set_equilibrium;

    FluidGridAA(int nx, int ny, int nz);

    // the stored value of slot s of a node (weight added back in single precision)
    double slot(int s, std::size_t node) const
    {
      return f_[s * nodes_ + node] + kShift * D3Q19::w[s];
    }
    void set_slot(int s, std::size_t node, double value)
    {
      f_[s * nodes_ + node] = static_cast<Real>(value - kShift * D3Q19::w[s]);
    }
    // post-collision population q of interior node (i, j, k) at the last step: what FluidGridT::f
    // holds at that node (at parity 1 it sits in a neighbour, maybe a halo node)
    double post_collision(int q, int i, int j, int k) const
    {
      return slot(post_slot(q), post_node(q, index(i, j, k)));
    }
    void set_post_collision(int q, int i, int j, int k, double value)
    {
      set_slot(post_slot(q), post_node(q, index(i, j, k)), value);
    }
    std::size_t memory_bytes() const override;

    const char *streaming() const override { return "aa"; }
    bool exchange_before_step() const override { return parity_ == 0; }
    bool exchange_after_step() const override { return parity_ == 1; }
    bool reverse_exchange() const override { return parity_ == 1; }
    int parity() const override { return parity_; }
    void set_parity(int parity) override { parity_ = parity & 1; }

    // every interior node at equilibrium (its post-collision populations). At parity 1 these are
    // pushed into the neighbours: a reverse exchange must follow in a decomposed or periodic block.
    void set_equilibrium(int i, int j, int k, double rho, const double u[3]) override;

    bool stream_collide(const CollisionParameters &p, const double force[3],
                        double usq_limit = INFINITY) override;
    void node_moments(int i, int j, int k, const double force[3], double &rho,
                      double u[3]) const override;
    double node_density(int i, int j, int k) const override;
    void incoming_moments(int i, int j, int k, double &rho, double mom[3]) const override;
    void shift_incoming(int i, int j, int k, const double du[3]) override;
    void incoming_moments_span(int i0, int i1, int j, int k, double *rho,
                               double *mom) const override;
    void prefetch_incoming_span(int i0, int i1, int j, int k) const override;

    // Parity 0, forward: pack_face packs the interior layer at (dim, side) with the directions
    // leaving through it, unpack_halo fills the halo at (dim, side) with those entering, fill_wall
    // fills the wall's halo by halfway bounce-back (as FluidGridT). Parity 1, reverse: pack_face packs
    // the halo layer at (dim, side) with the directions pushed into it (leaving through the face),
    // unpack_halo stores them into the interior layer at (dim, side) (entering through it), and
    // fill_wall gives the interior nodes next to the wall the populations they pushed into it,
    // reversed: f_q(x) = f*_{-q}(x) + 6 w_q rho_w c_q . u_wall (walls.h). The face ranges are
    // those of BlockStorage, the order of the dimensions is reversed.
    void pack_face(int dim, int side, void *buffer) const override;
    void unpack_halo(int dim, int side, const void *buffer) override;
    void fill_wall(int dim, int side, const double u_wall[3], double rho_wall = 1.0) override;

   private:
    int parity_ = 0;

    // where f*_q(x) and f_q(x) (the streamed population) are stored at the current parity
    int post_slot(int q) const { return parity_ == 0 ? D3Q19::opposite[q] : q; }
    std::size_t post_node(int q, std::size_t n) const
    {
      return parity_ == 0 ? n : static_cast<std::size_t>(static_cast<long>(n) - offset_[q]);
    }
    int incoming_slot(int q) const { return parity_ == 0 ? D3Q19::opposite[q] : q; }
    std::size_t incoming_node(int q, std::size_t n) const
    {
      return parity_ == 0 ? static_cast<std::size_t>(static_cast<long>(n) + offset_[q]) : n;
    }
    template <CollisionOperator OP, bool FIELD, bool PUSH>
    bool kernel(const CollisionParameters &p, const double force[3], double usq_limit);
  };

  using FluidGridAADouble = FluidGridAA<double>;
  using FluidGridAASingle = FluidGridAA<float>;

}    // namespace LB
}    // namespace WETLB

#endif
