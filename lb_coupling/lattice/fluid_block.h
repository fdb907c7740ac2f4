/* -*- c++ -*- ----------------------------------------------------------
   WETLB - what the LAMMPS fix and the immersed boundary see of a block of D3Q19 lattice nodes with
   one halo layer (FluidBlock), the node layout its grids share, and the per-node force field of the
   immersed boundary. Pure physics: no LAMMPS or MPI header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_FLUID_BLOCK_H
#define WETLB_LB_FLUID_BLOCK_H

#include "collision.h"

#include <cmath>
#include <cstddef>
#include <vector>

namespace WETLB {
namespace LB {

  // Index of node (i, j, k), each from -1 (lower halo) to n[d] (upper halo), in a block of
  // n[0] x n[1] x n[2] interior nodes with one halo layer: x fastest, halo included. The layout of
  // the populations of both grids, of the force field, and of the coupling's view of it.
  inline std::size_t node_index(const int n[3], int i, int j, int k)
  {
    return (static_cast<std::size_t>(k + 1) * (n[1] + 2) + (j + 1)) * (n[0] + 2) + (i + 1);
  }

  // Per-node force density (lattice units) of the immersed boundary, added to the uniform force of
  // a step: three arrays of one value per node (node_index layout, halo included), allocated (zero)
  // by enable, and a flag per row (j, k) at j + ny k saying the row has forced nodes.
  class ForceField {
   public:
    void enable(std::size_t nodes, std::size_t rows)
    {
      if (enabled()) return;
      for (auto &c : field_) c.assign(nodes, 0.0);
      rows_.assign(rows, 0);
    }
    bool enabled() const { return !field_[0].empty(); }
    double *component(int c) { return field_[c].data(); }
    const double *component(int c) const { return field_[c].data(); }
    unsigned char *rows() { return rows_.data(); }
    const unsigned char *rows() const { return rows_.data(); }
    std::size_t bytes() const { return 3 * sizeof(double) * field_[0].size() + rows_.size(); }

   private:
    std::vector<double> field_[3];
    std::vector<unsigned char> rows_;
  };

  // What the LAMMPS fix needs of a block, whatever the storage precision: calls per step, per face or
  // per node of a diagnostic, never in the inner loop.
  class FluidBlock {
   public:
    virtual ~FluidBlock() = default;

    // Per-node force density (lattice units) added to the uniform force of stream_collide, for the
    // immersed boundary: three arrays of nodes() values in the block's node layout, allocated (zero)
    // by enable_force_field, and a flag per row (j, k) at j + size(1) k saying the row has forced
    // nodes. Rows without the flag take the uniform-force path of the kernel, so a sparse force
    // costs memory traffic only where it acts. The caller zeroes what it set.
    // The field is a ForceField, which the block holds and its kernels read.
    void enable_force_field()
    {
      field_.enable(nodes(), static_cast<std::size_t>(size(1)) * size(2));
    }
    bool has_force_field() const { return field_.enabled(); }
    double *force_field(int c) { return field_.component(c); }
    const double *force_field(int c) const { return field_.component(c); }
    unsigned char *forced_rows() { return field_.rows(); }
    const unsigned char *forced_rows() const { return field_.rows(); }
    // index of interior or halo node (i, j, k), each from -1 to size: x fastest, halo included
    std::size_t field_index(int i, int j, int k) const
    {
      const int n[3] = {size(0), size(1), size(2)};
      return node_index(n, i, j, k);
    }

    virtual int size(int dim) const = 0;
    virtual std::size_t nodes() const = 0;              // including the halo
    virtual std::size_t bytes_per_value() const = 0;    // 8 (double) or 4 (single)
    virtual void set_equilibrium(double rho, const double u[3]) = 0;
    virtual void set_equilibrium(int i, int j, int k, double rho, const double u[3]) = 0;
    virtual bool stream_collide(const CollisionParameters &p, const double force[3],
                                double usq_limit = INFINITY) = 0;
    virtual void node_moments(int i, int j, int k, const double force[3], double &rho,
                              double u[3]) const = 0;
    virtual double node_density(int i, int j, int k) const = 0;
    virtual std::size_t face_values(int dim) const = 0;
    virtual void pack_face(int dim, int side, void *buffer) const = 0;
    virtual void unpack_halo(int dim, int side, const void *buffer) = 0;
    virtual void copy_periodic(int dim) = 0;
    virtual void fill_wall(int dim, int side, const double u_wall[3], double rho_wall = 1.0) = 0;
    virtual void *state() = 0;    // the current grid, 19 x nodes() values, for restart files
    // Density and momentum sum_q f_q, sum_q c_q f_q of the populations that the next stream_collide
    // will collide at interior node (i, j, k), before any force: the streamed populations. Needs the
    // halos and walls of that step filled.
    virtual void incoming_moments(int i, int j, int k, double &rho, double mom[3]) const = 0;
    // Give the streamed populations of interior node (i, j, k) the velocity change du at fixed
    // density: f_q += f_eq(rho, u + du) - f_eq(rho, u) with rho, u = sum c_q f_q / rho those of
    // the incoming populations (their non-equilibrium part is kept). The next collision sees the
    // momentum rho du more; mass and the other nodes are untouched. For the immersed boundary's
    // impulsive flow (IB::Coupler::impulse_flow).
    virtual void shift_incoming(int i, int j, int k, const double du[3]) = 0;
    // the same along the row (j, k) for i0 <= i < i1, into rho[i - i0] and mom[3 (i - i0) + d]
    virtual void incoming_moments_span(int i0, int i1, int j, int k, double *rho,
                                       double *mom) const
    {
      for (int i = i0; i < i1; i++) incoming_moments(i, j, k, rho[i - i0], mom + 3 * (i - i0));
    }

    // a hint that incoming_moments_span(i0, i1, j, k, ...) follows soon: the grids prefetch the
    // cache lines of the row's incoming populations (the spans of the immersed boundary are short
    // rows of 19 streams each, whose loads otherwise wait on memory one row after the other)
    virtual void prefetch_incoming_span(int /*i0*/, int /*i1*/, int /*j*/, int /*k*/) const {}

    // Streaming scheme: "ab" (FluidGridT, two grids) or "aa" (FluidGridAA, one grid in place).
    // The halo traffic around stream_collide is carried out by pack_face / unpack_halo /
    // copy_periodic / fill_wall, which do what the block's current state calls for:
    // exchange_before_step() says whether they must run before the next stream_collide,
    // exchange_after_step() whether they must run after the one just taken (the caller checks both
    // around every step); reverse_exchange() whether they now run in reverse, from the halo into the
    // neighbour's interior with the dimensions in the order z, y, x and the walls last, rather than
    // forward, from the interior into the neighbour's halo in the order x, y, z and the walls last.
    // A/B: forward before every step. Either way, pack_face(dim, side) packs what the neighbour on
    // side needs and unpack_halo(dim, side) stores what comes from the neighbour on side, face_values
    // values each.
    virtual const char *streaming() const { return "ab"; }
    virtual bool exchange_before_step() const { return true; }
    virtual bool exchange_after_step() const { return false; }
    virtual bool reverse_exchange() const { return false; }
    // where the storage is in its cycle: steps taken mod 2 for AA, 0 for A/B; saved with state() in
    // restart files and given back with set_parity before the state is read into state()
    virtual int parity() const { return 0; }
    virtual void set_parity(int) {}
    // populations and force field
    virtual std::size_t memory_bytes() const = 0;

   protected:
    ForceField field_;
    std::size_t field_bytes() const { return field_.bytes(); }
  };

  // f_eq(rho, u + du) - f_eq(rho, u) for direction q (second-order equilibrium)
  inline double equilibrium_shift(int q, double rho, const double u[3], const double du[3])
  {
    const double cu = D3Q19::c[q][0] * u[0] + D3Q19::c[q][1] * u[1] + D3Q19::c[q][2] * u[2];
    const double cd = D3Q19::c[q][0] * du[0] + D3Q19::c[q][1] * du[1] + D3Q19::c[q][2] * du[2];
    const double ud = u[0] * du[0] + u[1] * du[1] + u[2] * du[2];
    const double dd = du[0] * du[0] + du[1] * du[1] + du[2] * du[2];
    return D3Q19::w[q] * rho * (3.0 * cd + 4.5 * (2.0 * cu * cd + cd * cd) - 1.5 * (2.0 * ud + dd));
  }

}    // namespace LB
}    // namespace WETLB

#endif
