/* -*- c++ -*- ----------------------------------------------------------
   WETLB - halfway bounce-back walls, moving in their plane, on the faces of a block of D3Q19
   nodes: what both grids call from fill_wall. Pure physics: no LAMMPS or MPI header.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_WALLS_H
#define WETLB_LB_WALLS_H

#include "block_storage.h"

namespace WETLB {
namespace LB {

  // The wall on the face (dim, side = -1 lower / +1 upper) moving with u_wall: for every direction q
  // pointing from the wall into the block (c_q[dim] == -side), 6 w_q rho_w c_q . u_wall is added to
  // the population bounced back. w_q = w_opposite(q), so the shifted storage of single precision
  // takes the same formula.

  // Into the wall's halo, covering the whole face with halos (call it after all exchanges): the
  // halo node g gets slot to(q) = slot from(q) of node g + c_q + the wall term, where to(q) = q and
  // from(q) = opposite(q), or the other way round when swapped. FluidGridT: f_q(g) = f*_{-q}(g + c_q)
  // (not swapped); FluidGridAA before its push step: f*_q(g) in slot -q from f*_{-q}(g + c_q) in
  // slot q (swapped).
  template <typename Real>
  void bounce_back_into_halo(BlockStorage<Real> &block, int dim, int side, const double u_wall[3],
                             double rho_wall, bool swapped);
  // Into the interior layer next to the wall (FluidGridAA after its push step): interior node x
  // gets slot q = slot opposite(q) of the wall's halo node x - c_q + the wall term,
  // f_q(x) = f*_{-q}(x) + 6 w_q rho_w c_q . u_wall with f*_{-q}(x) pushed into the wall.
  template <typename Real>
  void bounce_back_into_interior(BlockStorage<Real> &block, int dim, int side,
                                 const double u_wall[3], double rho_wall);

}    // namespace LB
}    // namespace WETLB

#endif
