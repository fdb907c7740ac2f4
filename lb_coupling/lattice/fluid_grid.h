/* -*- c++ -*- ----------------------------------------------------------
   WETLB - a block of D3Q19 lattice nodes with one halo layer, two population grids (A/B), fused
   pull stream-collide. Pure physics: no LAMMPS or MPI header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_FLUID_GRID_H
#define WETLB_LB_FLUID_GRID_H

#include "collision.h"

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace WETLB {
namespace LB {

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
    void enable_force_field();
    bool has_force_field() const { return !field_[0].empty(); }
    double *force_field(int c) { return field_[c].data(); }
    const double *force_field(int c) const { return field_[c].data(); }
    unsigned char *forced_rows() { return rows_.data(); }
    const unsigned char *forced_rows() const { return rows_.data(); }
    // index of interior or halo node (i, j, k), each from -1 to size: x fastest, halo included
    std::size_t field_index(int i, int j, int k) const
    {
      return (static_cast<std::size_t>(k + 1) * (size(1) + 2) + (j + 1)) * (size(0) + 2) + (i + 1);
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
    std::vector<double> field_[3];
    std::vector<unsigned char> rows_;
    std::size_t field_bytes() const { return 3 * sizeof(double) * field_[0].size() + rows_.size(); }
  };

  // Storage: structure of arrays, population q of node n at f[q * nodes() + n], nodes in x-fastest
  // order over the block including its halo (indices -1 .. n for each dimension). Two grids: the
  // kernel pulls post-collision populations from the current grid (f_q(x, t+1) = f*_q(x - c_q, t)),
  // collides, and writes the next grid; then they swap. 2 x 19 values per node. In single precision
  // the populations are stored relative to their weights, f_q - w_q (values of the order of the
  // deviations from rest), which keeps about three more significant digits; the arithmetic is always
  // in double precision.
  template <typename Real> class FluidGridT : public FluidBlock {
   public:
    static constexpr double kShift = std::is_same<Real, float>::value ? 1.0 : 0.0;

    FluidGridT(int nx, int ny, int nz);

    int size(int dim) const override { return n_[dim]; }
    std::size_t nodes() const override { return nodes_; }
    std::size_t bytes_per_value() const override { return sizeof(Real); }
    std::size_t interior_nodes() const { return static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]; }
    // node index of (i, j, k), each from -1 (lower halo) to n (upper halo)
    std::size_t index(int i, int j, int k) const
    {
      return (static_cast<std::size_t>(k + 1) * (n_[1] + 2) + (j + 1)) * (n_[0] + 2) + (i + 1);
    }
    // population q of a node (current grid)
    double f(int q, std::size_t node) const { return f_[q * nodes_ + node] + kShift * D3Q19::w[q]; }
    void set_f(int q, std::size_t node, double value)
    {
      f_[q * nodes_ + node] = static_cast<Real>(value - kShift * D3Q19::w[q]);
    }
    void *state() override { return f_.data(); }
    std::size_t memory_bytes() const override;
    void incoming_moments(int i, int j, int k, double &rho, double mom[3]) const override;
    void incoming_moments_span(int i0, int i1, int j, int k, double *rho,
                               double *mom) const override;
    void shift_incoming(int i, int j, int k, const double du[3]) override;

    // every interior node at equilibrium with density rho and velocity u
    void set_equilibrium(double rho, const double u[3]) override;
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

    // Halo of the current grid. Faces are exchanged in the order x, y, z; a face of dimension d spans
    // the halos of the dimensions before d and the interior of those after it, so that edges are
    // filled by the later exchanges. Only the 5 populations that cross a face travel: pack_face packs
    // the interior layer at (dim, side) with the directions leaving through it (c[dim] == side),
    // unpack_halo fills the halo at (dim, side) with those entering through it (c[dim] == -side).
    std::size_t face_values(int dim) const override;    // values in one face (5 per node)
    void pack_face(int dim, int side, void *buffer) const override;
    void unpack_halo(int dim, int side, const void *buffer) override;
    void copy_periodic(int dim) override;    // one block periodic in dim
    // Halfway bounce-back on the face (dim, side = -1 lower / +1 upper), wall moving with u_wall:
    // the halo node g gets f_q(g) = f*_{-q}(g + c_q) + 6 w_q rho_w c_q . u_wall for the directions
    // that point into the block. Call after all exchanges: it covers the whole face with halos.
    void fill_wall(int dim, int side, const double u_wall[3], double rho_wall = 1.0) override;

   private:
    int n_[3];
    std::size_t nodes_;
    std::vector<Real> f_, next_;
    std::vector<Real> halo_buffer_;    // one face, for copy_periodic
    long offset_[D3Q19::Q];            // index offset of the source node x - c_q

    void face_range(int dim, int lo[3], int hi[3]) const;
    template <CollisionOperator OP, bool FIELD>
    bool kernel(const CollisionParameters &p, const double force[3], double usq_limit);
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

  using FluidGrid = FluidGridT<double>;
  using FluidGridSingle = FluidGridT<float>;

}    // namespace LB
}    // namespace WETLB

#endif
