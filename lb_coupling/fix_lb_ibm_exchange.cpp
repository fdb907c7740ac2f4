/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: MPI traffic of the lattice and the spheres: the population halos, the
   coupling's velocity window, the spheres' values to their ghosts and the partial sums back to
   their owners, and the per-atom arrays that migrate with the atoms
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "memory.h"
#include "wetlb_host.h"

#include <algorithm>
#include <cstdint>
#include <mpi.h>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

// The spheres of the group this rank holds, owned and ghost (the ghost cutoff covers every sphere
// that acts on the block: set_ghost_cutoff), one entry per atom ID (a periodic box may give an atom
// several ghost images; the coupler makes its own), in order of ID, with the owner's values of
// ghost_: a sphere's markers and loads are then the same bits on every rank that holds it.
void FixLbIbm::gather_spheres()
{
  const int nall = atom->nlocal + atom->nghost;
  std::vector<std::pair<tagint, int>> held;
  for (int i = 0; i < nall; i++)
    if (atom->mask[i] & groupbit) held.emplace_back(atom->tag[i], i);
  std::sort(held.begin(), held.end());
  held.erase(std::unique(held.begin(), held.end(),
                         [](const std::pair<tagint, int> &a, const std::pair<tagint, int> &b) {
                           return a.first == b.first;
                         }),
             held.end());
  spheres_.resize(held.size());
  sphere_atom_.resize(held.size());
  for (std::size_t s = 0; s < held.size(); s++) {
    const int i = held[s].second;
    WETLB::IB::Sphere &sp = spheres_[s];
    sp.tag = static_cast<long>(held[s].first);
    for (int d = 0; d < 3; d++) {
      sp.x[d] = ghost_[i][G_X + d];
      sp.v[d] = ghost_[i][G_V + d];
      sp.omega[d] = ghost_[i][G_OMEGA + d];
    }
    sp.radius = atom->radius[i] / dx_;
    sphere_atom_[s] = i;
  }
}

// ghost_ of the owned atoms (jumps: the impulses' velocity changes since the last lattice step,
// LAMMPS units, by atom ID), then to their ghosts
void FixLbIbm::forward_spheres(const std::map<tagint, std::array<double, 6>> *jumps)
{
  for (int i = 0; i < atom->nlocal; i++) {
    double *g = ghost_[i];
    if (!(atom->mask[i] & groupbit)) {
      for (int c = 0; c < kGhostValues; c++) g[c] = 0.0;
      continue;
    }
    for (int d = 0; d < 3; d++) {
      // the image in the box, wrapped exactly as Domain::pbc() does (and as write_restart saves
      // it): between reneighborings an owned atom may sit just outside a periodic box, and the
      // markers must not depend on which of the two representations the run has
      double x = atom->x[i][d];
      if (domain->periodicity[d]) {
        if (x < domain->boxlo[d]) x += domain->prd[d];
        if (x >= domain->boxhi[d]) {
          x -= domain->prd[d];
          x = std::max(x, domain->boxlo[d]);
        }
      }
      g[G_X + d] = (x - domain->boxlo[d]) / dx_;
      g[G_V + d] = atom->v[i][d] / velocity_scale_;
      g[G_OMEGA + d] = atom->omega[i][d] * dt_lb_;
    }
    // a restart's pending changes, then the collision law's since
    double jump[6];
    for (int c = 0; c < 6; c++) jump[c] = state_[i][S_JUMP + c];
    if (jumps) {
      auto found = jumps->find(atom->tag[i]);
      if (found != jumps->end())
        for (int c = 0; c < 6; c++) jump[c] += found->second[c];
    }
    for (int d = 0; d < 3; d++) {
      g[G_JUMP + d] = jump[d] / velocity_scale_;
      g[G_JUMP + 3 + d] = jump[3 + d] * dt_lb_;
    }
    for (int c = 0; c < 6; c++) state_[i][S_JUMP + c] = 0.0;
  }
  host::forward_comm(lmp, this);
}

int FixLbIbm::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  for (int k = 0; k < n; k++)
    for (int c = 0; c < kGhostValues; c++) buf[m++] = ghost_[list[k]][c];
  return m;
}

void FixLbIbm::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int c = 0; c < kGhostValues; c++) ghost_[i][c] = buf[m++];
}

// the partial exact sums (int64 limbs) of ghosts, added to their owner's: integers, so the
// complete sums are the same bits in any order and on any number of ranks
int FixLbIbm::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int c = 0; c < comm_reverse; c++) buf[m++] = limbs_[i][c];
  return m;
}

void FixLbIbm::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int k = 0; k < n; k++) {
    double *l = limbs_[list[k]];
    for (int c = 0; c < comm_reverse; c++, m++)
      l[c] = ubuf(static_cast<std::int64_t>(ubuf(l[c]).i + ubuf(buf[m]).i)).d;
  }
}

// per-atom arrays: state_ migrates and restarts with its atom; ghost_ and limbs_ cover the ghosts
void FixLbIbm::grow_arrays(int nmax)
{
  memory->grow(state_, nmax, kAtomState, "lb/ibm:state");
  memory->grow(ghost_, nmax, kGhostValues, "lb/ibm:ghost");
  memory->grow(limbs_, nmax, comm_reverse, "lb/ibm:limbs");
  for (int i = nmax_; i < nmax; i++) set_arrays(i);
  nmax_ = nmax;
}

void FixLbIbm::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int c = 0; c < kAtomState; c++) state_[j][c] = state_[i][c];
}

void FixLbIbm::set_arrays(int i)
{
  for (int c = 0; c < kAtomState; c++) state_[i][c] = 0.0;
}

int FixLbIbm::pack_exchange(int i, double *buf)
{
  for (int c = 0; c < kAtomState; c++) buf[c] = state_[i][c];
  return kAtomState;
}

int FixLbIbm::unpack_exchange(int nlocal, double *buf)
{
  for (int c = 0; c < kAtomState; c++) state_[nlocal][c] = buf[c];
  return kAtomState;
}

// in LAMMPS's restart file: the state, the collision law's changes not yet seen by a lattice step
// added to the pending ones (the collision fix does not save them)
int FixLbIbm::pack_restart(int i, double *buf)
{
  buf[0] = kAtomState + 1;
  for (int c = 0; c < kAtomState; c++) buf[1 + c] = state_[i][c];
  if (auto *jumps = collision_jumps()) {
    auto found = jumps->find(atom->tag[i]);
    if (found != jumps->end())
      for (int c = 0; c < 6; c++) buf[1 + S_JUMP + c] += found->second[c];
  }
  return kAtomState + 1;
}

void FixLbIbm::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int c = 0; c < kAtomState; c++) state_[nlocal][c] = extra[nlocal][m++];
}

int FixLbIbm::size_restart(int /*nlocal*/)
{
  return kAtomState + 1;
}

int FixLbIbm::maxsize_restart()
{
  return kAtomState + 1;
}

namespace {
// The messages of fix lb/ibm's halo exchanges: MPI_Sendrecv of the one block of this rank with the
// neighbours of the processor grid, MPI_PROC_NULL where the block sends or receives nothing.
class MpiHaloTransport : public WETLB::LB::HaloTransport {
 public:
  MpiHaloTransport(const Comm &comm, MPI_Comm world) : comm_(comm), world_(world) {}
  void deliver(int dim, int side, int tag,
               const std::vector<WETLB::LB::HaloMessage> &messages) override
  {
    const int to = side > 0 ? 1 : 0;
    for (const WETLB::LB::HaloMessage &m : messages) {
      const MPI_Datatype type = m.type == WETLB::LB::HaloValue::Byte ? MPI_BYTE : MPI_DOUBLE;
      const int n = static_cast<int>(m.values);
      MPI_Sendrecv(m.send, n, type, m.sends ? comm_.procneigh[dim][to] : MPI_PROC_NULL, tag, m.recv,
                   n, type, m.receives ? comm_.procneigh[dim][1 - to] : MPI_PROC_NULL, tag, world_,
                   MPI_STATUS_IGNORE);
    }
  }

 private:
  const Comm &comm_;
  MPI_Comm world_;
};

// message tags of the populations (this and the next) and of the velocity window
constexpr int kPopulationTag = 0;
constexpr int kWindowTag = 2;
}    // namespace

// this rank's block in the processor grid
WETLB::LB::BlockNeighbours FixLbIbm::block_neighbours() const
{
  bool periodic[3];
  for (int d = 0; d < 3; d++) periodic[d] = domain->periodicity[d];
  return WETLB::LB::BlockNeighbours::of(periodic, comm->procgrid, comm->myloc);
}

// the velocity window of the coupling, halo() layers (WETLB::LB::exchange_halos): only the faces
// some stencil reads this step (Coupler::face_needed, decided alike by both neighbours)
void FixLbIbm::exchange_window()
{
  WETLB::IB::WindowHalo faces(*coupler_);
  WETLB::LB::HaloBlock block{&faces, block_neighbours(), &window_buffers_, comm->me};
  MpiHaloTransport transport(*comm, world);
  WETLB::LB::exchange_halos(&block, 1, kWindowTag, transport);
}

// the population halos and the walls (WETLB::LB::exchange_halos), forward or in reverse as the
// grid's state calls for
void FixLbIbm::exchange_halos()
{
  WETLB::LB::PopulationHalo faces(*grid_, wall_lb_);
  WETLB::LB::HaloBlock block{&faces, block_neighbours(), &halo_buffers_, comm->me};
  MpiHaloTransport transport(*comm, world);
  WETLB::LB::exchange_halos(&block, 1, kPopulationTag, transport);
}
