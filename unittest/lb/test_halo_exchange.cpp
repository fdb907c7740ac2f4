// Unit tests of the halo exchange protocol (lb_coupling/lattice/halo_exchange.h), no LAMMPS, no MPI:
// what each block packs, receives, copies and fills, in which order, and which messages go under
// which tags, recorded on faces that carry the sender's name.

#include "halo_exchange.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

using namespace WETLB::LB;

namespace {
std::string face(const char *what, int dim, int side)
{
  return std::string(what) + " " + std::to_string(dim) + (side < 0 ? " -" : " +");
}

// Faces that log every call; a packed face holds the block's id, its dim and side
class Recorder : public HaloFaces {
 public:
  Recorder(int id, bool reverse) : id_(id), reverse_(reverse) {}
  HaloValue value_type() const override { return HaloValue::Double; }
  std::size_t face_values(int) const override { return 3; }
  void pack_face(int dim, int side, void *buffer) const override
  {
    double *v = static_cast<double *>(buffer);
    v[0] = id_;
    v[1] = dim;
    v[2] = side;
    calls.push_back(face("pack", dim, side));
  }
  void unpack_halo(int dim, int side, const void *buffer) override
  {
    const double *v = static_cast<const double *>(buffer);
    // what comes through the face on side left the sender through its opposite face
    EXPECT_EQ(v[1], dim) << "block " << id_;
    EXPECT_EQ(v[2], -side) << "block " << id_;
    calls.push_back(face("unpack", dim, side) + " from " + std::to_string(static_cast<int>(v[0])));
  }
  void copy_periodic(int dim) override { calls.push_back("copy " + std::to_string(dim)); }
  bool face_needed(int dim, int side) const override { return !unneeded[dim][side < 0 ? 0 : 1]; }
  void fill_wall(int dim, int side) override { calls.push_back(face("wall", dim, side)); }
  bool reverse() const override { return reverse_; }

  mutable std::vector<std::string> calls;
  bool unneeded[3][2] = {};

 private:
  int id_;
  bool reverse_;
};

// a LocalTransport that logs its phases
class LoggingTransport : public LocalTransport {
 public:
  using LocalTransport::LocalTransport;
  void deliver(int dim, int side, int tag, const std::vector<HaloMessage> &messages) override
  {
    phases.push_back(face("phase", dim, side) + " tag " + std::to_string(tag) + " messages " +
                     std::to_string(messages.size()));
    LocalTransport::deliver(dim, side, tag, messages);
  }
  std::vector<std::string> phases;
};

struct Blocks {
  std::vector<std::unique_ptr<HaloFaces>> faces;
  std::vector<HaloBuffers> buffers;
  Recorder &block(int b) { return static_cast<Recorder &>(*faces[b]); }
};

Blocks make_blocks(int blocks, bool reverse = false)
{
  Blocks run;
  for (int b = 0; b < blocks; b++) run.faces.push_back(std::make_unique<Recorder>(b, reverse));
  run.buffers.resize(blocks);
  return run;
}

using Calls = std::vector<std::string>;
}    // namespace

TEST(BlockNeighbours, WallsOnlyAtTheOuterFacesOfANonPeriodicDimension)
{
  const bool periodic[3] = {true, false, false};
  const int blocks[3] = {3, 3, 1};
  const int first[3] = {0, 0, 0}, middle[3] = {1, 1, 0}, last[3] = {2, 2, 0};
  const BlockNeighbours a = BlockNeighbours::of(periodic, blocks, first);
  const BlockNeighbours b = BlockNeighbours::of(periodic, blocks, middle);
  const BlockNeighbours c = BlockNeighbours::of(periodic, blocks, last);
  EXPECT_TRUE(a.lower[0] && a.upper[0] && c.lower[0] && c.upper[0]) << "periodic x";
  EXPECT_TRUE(!a.lower[1] && a.upper[1]) << "first along y";
  EXPECT_TRUE(b.lower[1] && b.upper[1]) << "middle along y";
  EXPECT_TRUE(c.lower[1] && !c.upper[1]) << "last along y";
  EXPECT_TRUE(a.alone[2] && !a.lower[2] && !a.upper[2]) << "alone along a wall-bounded z";
  EXPECT_FALSE(a.alone[0] || a.alone[1]);
}

// Two blocks along x between walls, periodic y and z: block 0 sends its upper face up, block 1 its
// lower face down, each block copies y and z, then fills its outer wall; the messages go under tag
// and tag + 1, up first
TEST(HaloExchange, TwoBlocksBetweenWallsSendUpThenDownThenCopyThenFillTheOuterWalls)
{
  const int parts[3] = {2, 1, 1};
  const bool periodic[3] = {false, true, true};
  LoggingTransport transport(parts, periodic);
  Blocks run = make_blocks(2);
  transport.exchange(run.faces, run.buffers, 4);
  EXPECT_EQ(run.block(0).calls,
            (Calls{"pack 0 +", "unpack 0 + from 1", "copy 1", "copy 2", "wall 0 -"}));
  EXPECT_EQ(run.block(1).calls,
            (Calls{"unpack 0 - from 0", "pack 0 -", "copy 1", "copy 2", "wall 0 +"}));
  EXPECT_EQ(transport.phases, (Calls{"phase 0 + tag 4 messages 2", "phase 0 - tag 5 messages 2"}));
}

// In reverse (AA after its push step) the dimensions go z, y, x, and the walls still come last
TEST(HaloExchange, ReverseGoesZYXWithTheWallsLast)
{
  const int parts[3] = {1, 2, 1};
  const bool periodic[3] = {true, true, false};
  LoggingTransport transport(parts, periodic);
  Blocks run = make_blocks(2, true);
  transport.exchange(run.faces, run.buffers, 0);
  EXPECT_EQ(run.block(0).calls,
            (Calls{"pack 1 +", "unpack 1 - from 1", "pack 1 -", "unpack 1 + from 1", "copy 0",
                   "wall 2 -", "wall 2 +"}));
  EXPECT_EQ(transport.phases, (Calls{"phase 1 + tag 0 messages 2", "phase 1 - tag 1 messages 2"}));
  Blocks mixed = make_blocks(2);
  mixed.faces[1] = std::make_unique<Recorder>(1, true);
  EXPECT_THROW(transport.exchange(mixed.faces, mixed.buffers, 0), std::logic_error);
}

// Three blocks along a periodic x: each talks to two different blocks. A face no stencil reads
// (face_needed false on both sides of the plane between blocks 0 and 1) carries nothing either way.
TEST(HaloExchange, AFaceNotNeededIsNeitherSentNorReceived)
{
  const int parts[3] = {3, 1, 1};
  const bool periodic[3] = {true, true, true};
  LoggingTransport transport(parts, periodic);
  Blocks all = make_blocks(3);
  transport.exchange(all.faces, all.buffers, 2);
  EXPECT_EQ(all.block(1).calls,
            (Calls{"pack 0 +", "unpack 0 - from 0", "pack 0 -", "unpack 0 + from 2", "copy 1",
                   "copy 2"}));

  Blocks some = make_blocks(3);
  some.block(0).unneeded[0][1] = true;
  some.block(1).unneeded[0][0] = true;
  transport.phases.clear();
  transport.exchange(some.faces, some.buffers, 2);
  EXPECT_EQ(some.block(0).calls, (Calls{"unpack 0 - from 2", "pack 0 -", "copy 1", "copy 2"}));
  EXPECT_EQ(some.block(1).calls, (Calls{"pack 0 +", "unpack 0 + from 2", "copy 1", "copy 2"}));
  EXPECT_EQ(some.block(2).calls,
            (Calls{"pack 0 +", "unpack 0 - from 1", "pack 0 -", "unpack 0 + from 0", "copy 1",
                   "copy 2"}));

  // a block alone along a periodic dimension copies it only if its lower face is needed
  Blocks alone = make_blocks(3);
  alone.block(2).unneeded[1][0] = true;
  transport.exchange(alone.faces, alone.buffers, 2);
  EXPECT_EQ(alone.block(2).calls.size(), 5u);
  EXPECT_EQ(alone.block(2).calls.back(), "copy 2");
}

// The neighbours disagree on a face: MPI would hang or drop the message, the in-memory transport
// throws
TEST(HaloExchange, NeighboursThatDisagreeOnAFaceAreAnError)
{
  const int parts[3] = {2, 1, 1};
  const bool periodic[3] = {false, true, true};
  LocalTransport transport(parts, periodic);
  Blocks run = make_blocks(2);
  run.block(1).unneeded[0][0] = true;    // block 0 still sends up
  EXPECT_THROW(transport.exchange(run.faces, run.buffers, 0), std::logic_error);
}
