/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: MPI traffic of the lattice: the population halos, the
   coupling's velocity window and the gathering of the group's spheres
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"

#include <algorithm>
#include <mpi.h>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

// every owned sphere of the group, from every rank, ordered by atom ID: the coupling sees the same
// list on every rank (the exact positions of the owners, not ghost images)
void FixLbIbm::gather_spheres()
{
  constexpr int kValues = 13;
  std::vector<double> mine;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    mine.push_back(static_cast<double>(atom->tag[i]));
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
      mine.push_back((x - domain->boxlo[d]) / dx_);
    }
    for (int d = 0; d < 3; d++) mine.push_back(atom->v[i][d] / velocity_scale_);
    for (int d = 0; d < 3; d++) mine.push_back(atom->omega[i][d] * dt_lb_);
    mine.push_back(atom->radius[i] / dx_);
    mine.push_back(atom->rmass[i]);
    mine.push_back(static_cast<double>(atom->mask[i]));
  }
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < comm->nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(displs.back() + counts.back());
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, world);
  // in atom-ID order
  const std::size_t n = all.size() / kValues;
  std::vector<std::size_t> order(n);
  for (std::size_t s = 0; s < n; s++) order[s] = s;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return all[kValues * a] < all[kValues * b]; });
  spheres_.resize(n);
  sphere_mass_.resize(n);
  sphere_mask_.resize(n);
  for (std::size_t s = 0; s < n; s++) {
    const double *v = &all[kValues * order[s]];
    WETLB::IB::Sphere &sp = spheres_[s];
    sp.tag = static_cast<long>(v[0]);
    for (int d = 0; d < 3; d++) {
      sp.x[d] = v[1 + d];
      sp.v[d] = v[4 + d];
      sp.omega[d] = v[7 + d];
    }
    sp.radius = v[10];
    sphere_mass_[s] = v[11];
    sphere_mask_[s] = static_cast<int>(v[12]);
  }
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
