/* -*- c++ -*- ----------------------------------------------------------
   WETLB - what the two D3Q19 grids (A/B FluidGridT, in-place AA FluidGridAA) share: the storage of
   one population grid, its node offsets, the face packing and periodic copy of the halo traffic,
   and the sweep of the row kernels with its operator dispatch. Pure physics: no LAMMPS or MPI
   header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_BLOCK_STORAGE_H
#define WETLB_LB_BLOCK_STORAGE_H

#include "fluid_block.h"

#include <type_traits>
#include <vector>

namespace WETLB {
namespace LB {

  // Storage: structure of arrays, slot s of node n at f[s * nodes() + n], nodes in node_index order
  // over the block including its halo (indices -1 .. n for each dimension). In single precision the
  // values are stored relative to their weights, f_s - w_s (values of the order of the deviations
  // from rest), which keeps about three more significant digits; the arithmetic is always in double
  // precision. What a slot holds is the grid's business: FluidGridT keeps population q in slot q,
  // FluidGridAA alternates between slot q and slot opposite(q) from step to step.
  template <typename Real> class BlockStorage : public FluidBlock {
   public:
    static constexpr double kShift = std::is_same<Real, float>::value ? 1.0 : 0.0;

    int size(int dim) const override { return n_[dim]; }
    std::size_t nodes() const override { return nodes_; }
    std::size_t bytes_per_value() const override { return sizeof(Real); }
    std::size_t interior_nodes() const { return static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]; }
    // node index of (i, j, k), each from -1 (lower halo) to n (upper halo)
    std::size_t index(int i, int j, int k) const { return node_index(n_, i, j, k); }
    // index offset of the node x - c_q
    long offset(int q) const { return offset_[q]; }
    // the values of slot s, nodes() of them (as stored: f - w_s in single precision)
    Real *slot_data(int s) { return f_.data() + s * nodes_; }
    const Real *slot_data(int s) const { return f_.data() + s * nodes_; }
    void *state() override { return f_.data(); }

    // every interior node at equilibrium with density rho and velocity u (set_equilibrium of the
    // node, the grid's)
    void set_equilibrium(double rho, const double u[3]) override;
    using FluidBlock::set_equilibrium;

    // Faces are exchanged in the order x, y, z (reversed for AA after its push step); a face of
    // dimension d spans the halos of the dimensions before d and the interior of those after it, so
    // that edges are filled by the later exchanges. Only the 5 populations that cross a face
    // travel: 5 values per node of a face.
    std::size_t face_values(int dim) const override;
    // one block periodic in dim: what pack_face gives the neighbour on each side goes to the
    // unpack_halo of the other side
    void copy_periodic(int dim) override;

   protected:
    BlockStorage(int nx, int ny, int nz);

    int n_[3];
    std::size_t nodes_;
    std::vector<Real> f_;
    std::vector<Real> halo_buffer_;    // one face, for copy_periodic
    long offset_[D3Q19::Q];            // index offset of the source node x - c_q

    // the interior layer and the halo layer of the face (dim, side)
    int interior_layer(int dim, int side) const { return side < 0 ? 0 : n_[dim] - 1; }
    int halo_layer(int dim, int side) const { return side < 0 ? -1 : n_[dim]; }
    // Copy the layer `layer` of dimension dim over the face range into the buffer (pack_layer) or
    // from it (unpack_layer): the 5 directions q with c_q[dim] == toward, from / into slot q, or
    // slot opposite(q) when opposite is set, face_values(dim) values.
    void pack_layer(int dim, int layer, int toward, bool opposite, void *buffer) const;
    void unpack_layer(int dim, int layer, int toward, bool opposite, const void *buffer);

    // One step of the row kernel OP over the interior rows (j, k): rows(row, src, dst) sets the
    // 19 source and destination pointers of the row that starts at node index row; the row's force
    // field is added when FIELD and the row is flagged. INPLACE: sources and destinations alias (AA).
    template <CollisionOperator OP, bool FIELD, bool INPLACE, class Rows>
    bool sweep(const CollisionParameters &p, const double force[3], double usq_limit, Rows &&rows);
    // kernel(op, field) with op a std::integral_constant of the operator p.op and field a
    // std::bool_constant of has_force_field(): the kernel instance of this step
    template <class Kernel> bool dispatch(const CollisionParameters &p, Kernel &&kernel) const;

   private:
    void face_range(int dim, int lo[3], int hi[3]) const;
  };

}    // namespace LB
}    // namespace WETLB

#endif
