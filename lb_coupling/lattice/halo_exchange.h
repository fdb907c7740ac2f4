/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the halo exchange of blocks of a box cut along x, y and z: which faces go where, in which
   order, and what the box's periodic dimensions and walls add. One protocol for the populations of
   a FluidBlock and the immersed boundary's velocity window, run by fix lb/ibm over MPI (one block
   per rank) and by the unit tests over several blocks in memory. Pure: no LAMMPS or MPI header.
------------------------------------------------------------------------- */

#ifndef WETLB_LB_HALO_EXCHANGE_H
#define WETLB_LB_HALO_EXCHANGE_H

#include <cstddef>
#include <memory>
#include <vector>

namespace WETLB {
namespace LB {

  class FluidBlock;

  // Where a block sits in the box along each dimension. lower / upper: whether a block lies across
  // the lower / upper face (another one, or this one when it spans a periodic dimension alone);
  // where none does, the face is a wall of the box.
  struct BlockNeighbours {
    bool periodic[3];
    bool alone[3];    // the only block along the dimension (a periodic one is its own neighbour)
    bool lower[3], upper[3];

    // block position[d] of blocks[d] along each dimension (LAMMPS: comm->myloc, comm->procgrid)
    static BlockNeighbours of(const bool periodic[3], const int blocks[3], const int position[3]);
    bool neighbour(int dim, int side) const { return side < 0 ? lower[dim] : upper[dim]; }
  };

  // Unit of the values of a face: what MPI sends them as
  enum class HaloValue { Byte, Double };
  std::size_t value_bytes(HaloValue type);

  // What the protocol needs of one kind of halo on a block. pack_face(dim, side) packs what the
  // neighbour across (dim, side) needs, unpack_halo(dim, side) stores what comes from it,
  // face_values(dim) values each; copy_periodic(dim) does both for a block alone along a periodic
  // dimension; fill_wall(dim, side) fills the face of a wall of the box (after all faces are in).
  // A face that face_needed says is not read this step is neither sent nor received; both
  // neighbours must decide the same for it.
  class HaloFaces {
   public:
    virtual ~HaloFaces() = default;
    virtual HaloValue value_type() const = 0;
    virtual std::size_t face_values(int dim) const = 0;
    virtual void pack_face(int dim, int side, void *buffer) const = 0;
    virtual void unpack_halo(int dim, int side, const void *buffer) = 0;
    virtual void copy_periodic(int dim) = 0;
    virtual bool face_needed(int /*dim*/, int /*side*/) const { return true; }
    virtual void fill_wall(int /*dim*/, int /*side*/) {}
    // the dimensions in the order z, y, x instead of x, y, z (FluidBlock::reverse_exchange)
    virtual bool reverse() const { return false; }
  };

  // The populations of a FluidBlock, the walls of the box moving with u_wall[dim][side < 0 ? 0 : 1]
  // (lattice units); sent as bytes in the block's precision.
  class PopulationHalo : public HaloFaces {
   public:
    PopulationHalo(FluidBlock &grid, const double (&u_wall)[3][2][3]) : grid_(grid), u_wall_(u_wall)
    {
    }
    HaloValue value_type() const override { return HaloValue::Byte; }
    std::size_t face_values(int dim) const override;
    void pack_face(int dim, int side, void *buffer) const override;
    void unpack_halo(int dim, int side, const void *buffer) override;
    void copy_periodic(int dim) override;
    void fill_wall(int dim, int side) override;
    bool reverse() const override;

   private:
    FluidBlock &grid_;
    const double (&u_wall_)[3][2][3];
  };

  // The buffers of a block's messages, kept between exchanges (doubles: aligned for any value)
  struct HaloBuffers {
    std::vector<double> send, recv;
  };

  // One block's part in an exchange: its faces, its place, its buffers, and its name for the
  // transport (the block index of a LocalTransport; unused by MPI, one block per rank).
  struct HaloBlock {
    HaloFaces *faces;
    BlockNeighbours neighbours;
    HaloBuffers *buffers;
    int id;
  };

  // One block's message of a phase of the exchange: if sends, send (values values) to the
  // neighbour across (dim, side); if receives, receive into recv from the neighbour across
  // (dim, -side). Both buffers are there either way.
  struct HaloMessage {
    int block;    // HaloBlock::id
    const void *send;
    void *recv;
    bool sends, receives;
    std::size_t values;
    HaloValue type;
  };

  // Carries the messages of one phase: the faces of every listed block go towards side along dim,
  // under tag. Each message is one blocking send-receive pair of its block (MPI_Sendrecv); a
  // transport that holds several blocks delivers the phase of all of them at once.
  class HaloTransport {
   public:
    virtual ~HaloTransport() = default;
    virtual void deliver(int dim, int side, int tag, const std::vector<HaloMessage> &messages) = 0;
  };

  // The exchange. Per dimension in the order x, y, z (z, y, x when the faces say reverse: a face
  // spans the halos of the dimensions before it, so edges arrive with the later exchanges): a block
  // alone along a periodic dimension copies its faces (if face_needed(dim, -1)); the others send
  // pack_face(dim, +1) up, under tag, and unpack what comes from below with unpack_halo(dim, -1),
  // then send pack_face(dim, -1) down, under tag + 1, into unpack_halo(dim, +1), only across faces
  // with a neighbour that are needed. Last, fill_wall on every face of the box's walls. The blocks
  // go through each phase together (they must agree on reverse); with one block per process the
  // phases are the MPI messages of that block, in order.
  void exchange_halos(HaloBlock *blocks, std::size_t count, int tag, HaloTransport &transport);

  // Several blocks of one box in memory, blocks[0] x blocks[1] x blocks[2] of them numbered x
  // fastest, the box periodic along some dimensions: the transport of the unit tests. It checks that
  // every message is received by the neighbour it is sent to, with as many values, and throws
  // std::logic_error otherwise (where MPI would hang or truncate).
  class LocalTransport : public HaloTransport {
   public:
    LocalTransport(const int blocks[3], const bool periodic[3]);
    int blocks() const { return n_[0] * n_[1] * n_[2]; }
    int block(const int position[3]) const;
    void position(int block, int position[3]) const;
    BlockNeighbours neighbours(int block) const;
    // the block across (dim, side) of block, -1 at a wall
    int neighbour(int block, int dim, int side) const;
    // exchange_halos of all the blocks, faces[b] and buffers[b] of block b
    void exchange(const std::vector<std::unique_ptr<HaloFaces>> &faces,
                  std::vector<HaloBuffers> &buffers, int tag);
    void deliver(int dim, int side, int tag, const std::vector<HaloMessage> &messages) override;

   private:
    int n_[3];
    bool periodic_[3];
  };

}    // namespace LB
}    // namespace WETLB

#endif
