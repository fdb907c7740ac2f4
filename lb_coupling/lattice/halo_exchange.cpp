/* ----------------------------------------------------------------------
   WETLB - the halo exchange of blocks of a box (see halo_exchange.h)
------------------------------------------------------------------------- */

#include "halo_exchange.h"

#include "fluid_block.h"

#include <cstring>
#include <stdexcept>
#include <string>

namespace WETLB {
namespace LB {

  BlockNeighbours BlockNeighbours::of(const bool periodic[3], const int blocks[3],
                                      const int position[3])
  {
    BlockNeighbours b;
    for (int d = 0; d < 3; d++) {
      b.periodic[d] = periodic[d];
      b.alone[d] = blocks[d] == 1;
      b.lower[d] = periodic[d] || position[d] > 0;
      b.upper[d] = periodic[d] || position[d] < blocks[d] - 1;
    }
    return b;
  }

  std::size_t value_bytes(HaloValue type)
  {
    return type == HaloValue::Byte ? 1 : sizeof(double);
  }

  std::size_t PopulationHalo::face_values(int dim) const
  {
    return grid_.face_values(dim) * grid_.bytes_per_value();
  }
  void PopulationHalo::pack_face(int dim, int side, void *buffer) const
  {
    grid_.pack_face(dim, side, buffer);
  }
  void PopulationHalo::unpack_halo(int dim, int side, const void *buffer)
  {
    grid_.unpack_halo(dim, side, buffer);
  }
  void PopulationHalo::copy_periodic(int dim)
  {
    grid_.copy_periodic(dim);
  }
  void PopulationHalo::fill_wall(int dim, int side)
  {
    grid_.fill_wall(dim, side, u_wall_[dim][side < 0 ? 0 : 1]);
  }
  bool PopulationHalo::reverse() const
  {
    return grid_.reverse_exchange();
  }

  void exchange_halos(HaloBlock *blocks, std::size_t count, int tag, HaloTransport &transport)
  {
    if (count == 0) return;
    const bool reverse = blocks[0].faces->reverse();
    for (std::size_t b = 1; b < count; b++)
      if (blocks[b].faces->reverse() != reverse)
        throw std::logic_error(
            "exchange_halos: the blocks disagree on the order of the dimensions");
    std::vector<HaloMessage> messages;
    std::vector<std::size_t> senders;    // the block of each message
    for (int step = 0; step < 3; step++) {
      const int d = reverse ? 2 - step : step;
      for (std::size_t b = 0; b < count; b++) {
        const BlockNeighbours &where = blocks[b].neighbours;
        if (where.alone[d] && where.periodic[d] && blocks[b].faces->face_needed(d, -1))
          blocks[b].faces->copy_periodic(d);
      }
      // up (side +1), then down
      for (int side = +1; side >= -1; side -= 2) {
        messages.clear();
        senders.clear();
        for (std::size_t b = 0; b < count; b++) {
          const BlockNeighbours &where = blocks[b].neighbours;
          HaloFaces &faces = *blocks[b].faces;
          if (where.alone[d]) continue;
          const bool to = where.neighbour(d, side) && faces.face_needed(d, side);
          const bool from = where.neighbour(d, -side) && faces.face_needed(d, -side);
          if (!to && !from) continue;
          const std::size_t values = faces.face_values(d);
          const std::size_t words =
              (values * value_bytes(faces.value_type()) + sizeof(double) - 1) / sizeof(double);
          HaloBuffers &buffers = *blocks[b].buffers;
          buffers.send.resize(words);
          buffers.recv.resize(words);
          if (to) faces.pack_face(d, side, buffers.send.data());
          messages.push_back({blocks[b].id, buffers.send.data(), buffers.recv.data(), to, from,
                              values, faces.value_type()});
          senders.push_back(b);
        }
        if (messages.empty()) continue;
        transport.deliver(d, side, side > 0 ? tag : tag + 1, messages);
        for (std::size_t m = 0; m < messages.size(); m++)
          if (messages[m].receives)
            blocks[senders[m]].faces->unpack_halo(d, -side, messages[m].recv);
      }
    }
    for (std::size_t b = 0; b < count; b++)
      for (int d = 0; d < 3; d++)
        for (int side : {-1, +1})
          if (!blocks[b].neighbours.neighbour(d, side)) blocks[b].faces->fill_wall(d, side);
  }

  LocalTransport::LocalTransport(const int blocks[3], const bool periodic[3])
  {
    for (int d = 0; d < 3; d++) {
      if (blocks[d] < 1) throw std::invalid_argument("LocalTransport: every count must be >= 1");
      n_[d] = blocks[d];
      periodic_[d] = periodic[d];
    }
  }

  int LocalTransport::block(const int position[3]) const
  {
    return position[0] + n_[0] * (position[1] + n_[1] * position[2]);
  }

  void LocalTransport::position(int block, int position[3]) const
  {
    position[0] = block % n_[0];
    position[1] = block / n_[0] % n_[1];
    position[2] = block / (n_[0] * n_[1]);
  }

  BlockNeighbours LocalTransport::neighbours(int block) const
  {
    int p[3];
    position(block, p);
    return BlockNeighbours::of(periodic_, n_, p);
  }

  int LocalTransport::neighbour(int block, int dim, int side) const
  {
    int p[3];
    position(block, p);
    p[dim] += side;
    if (p[dim] < 0 || p[dim] >= n_[dim]) {
      if (!periodic_[dim]) return -1;
      p[dim] = (p[dim] + n_[dim]) % n_[dim];
    }
    return this->block(p);
  }

  void LocalTransport::exchange(const std::vector<std::unique_ptr<HaloFaces>> &faces,
                                std::vector<HaloBuffers> &buffers, int tag)
  {
    if (faces.size() != static_cast<std::size_t>(blocks()) || buffers.size() != faces.size())
      throw std::invalid_argument("LocalTransport: one face set and one buffer pair per block");
    std::vector<HaloBlock> halo;
    for (int b = 0; b < blocks(); b++)
      halo.push_back({faces[b].get(), neighbours(b), &buffers[b], b});
    exchange_halos(halo.data(), halo.size(), tag, *this);
  }

  void LocalTransport::deliver(int dim, int side, int /*tag*/,
                               const std::vector<HaloMessage> &messages)
  {
    const auto fail = [&](const std::string &what, int block) {
      throw std::logic_error("LocalTransport: block " + std::to_string(block) + " along " +
                             std::to_string(dim) + " side " + std::to_string(side) + ": " + what);
    };
    std::vector<int> index(blocks(), -1);    // message of each block
    for (std::size_t m = 0; m < messages.size(); m++) {
      const int b = messages[m].block;
      if (b < 0 || b >= blocks() || index[b] >= 0) fail("not a block, or twice in a phase", b);
      index[b] = static_cast<int>(m);
    }
    std::vector<char> received(messages.size(), 0);
    for (const HaloMessage &m : messages) {
      if (!m.sends) continue;
      const int to = neighbour(m.block, dim, side);
      if (to < 0 || index[to] < 0 || !messages[index[to]].receives)
        fail("sends to a block that receives nothing", m.block);
      const HaloMessage &r = messages[index[to]];
      if (r.values != m.values || r.type != m.type)
        fail("sends another size than received", m.block);
      std::memcpy(r.recv, m.send, m.values * value_bytes(m.type));
      received[index[to]] = 1;
    }
    for (std::size_t m = 0; m < messages.size(); m++)
      if (messages[m].receives && !received[m])
        fail("receives what nobody sends", messages[m].block);
  }

}    // namespace LB
}    // namespace WETLB
