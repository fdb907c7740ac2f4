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

// the velocity window of the coupling, halo() layers, in the order x, y, z like the populations; a
// face no stencil reads this step (Coupler::face_needed, decided alike by both neighbours) is not
// sent
void FixLbIbm::exchange_window()
{
  for (int d = 0; d < 3; d++) {
    const bool periodic = domain->periodicity[d];
    const bool lower_needed = coupler_->face_needed(d, -1);
    const bool upper_needed = coupler_->face_needed(d, +1);
    if (comm->procgrid[d] == 1) {
      if (periodic && lower_needed) coupler_->copy_periodic(d);
      continue;
    }
    const bool lower_edge = !periodic && comm->myloc[d] == 0;
    const bool upper_edge = !periodic && comm->myloc[d] == comm->procgrid[d] - 1;
    const int lower = lower_edge || !lower_needed ? MPI_PROC_NULL : comm->procneigh[d][0];
    const int upper = upper_edge || !upper_needed ? MPI_PROC_NULL : comm->procneigh[d][1];
    if (lower == MPI_PROC_NULL && upper == MPI_PROC_NULL) continue;
    const int n = static_cast<int>(coupler_->face_values(d));
    window_send_.resize(n);
    window_recv_.resize(n);
    if (upper != MPI_PROC_NULL) coupler_->pack_face(d, +1, window_send_.data());
    MPI_Sendrecv(window_send_.data(), n, MPI_DOUBLE, upper, 2, window_recv_.data(), n, MPI_DOUBLE,
                 lower, 2, world, MPI_STATUS_IGNORE);
    if (lower != MPI_PROC_NULL) coupler_->unpack_halo(d, -1, window_recv_.data());
    if (lower != MPI_PROC_NULL) coupler_->pack_face(d, -1, window_send_.data());
    MPI_Sendrecv(window_send_.data(), n, MPI_DOUBLE, lower, 3, window_recv_.data(), n, MPI_DOUBLE,
                 upper, 3, world, MPI_STATUS_IGNORE);
    if (upper != MPI_PROC_NULL) coupler_->unpack_halo(d, +1, window_recv_.data());
  }
}

// Exchange faces in the order x, y, z (a face spans the halos of the dimensions before it, so
// edges arrive with the later exchanges), then fill the halos of the walls. In reverse (AA after
// its push step: the halos go back into the neighbours' interiors) the order is z, y, x.
void FixLbIbm::exchange_halos()
{
  const bool reverse = grid_->reverse_exchange();
  for (int step = 0; step < 3; step++) {
    const int d = reverse ? 2 - step : step;
    const bool periodic = domain->periodicity[d];
    if (comm->procgrid[d] == 1) {
      if (periodic) grid_->copy_periodic(d);
      continue;
    }
    const bool lower_edge = !periodic && comm->myloc[d] == 0;
    const bool upper_edge = !periodic && comm->myloc[d] == comm->procgrid[d] - 1;
    const int lower = lower_edge ? MPI_PROC_NULL : comm->procneigh[d][0];
    const int upper = upper_edge ? MPI_PROC_NULL : comm->procneigh[d][1];
    const std::size_t n = grid_->face_values(d) * grid_->bytes_per_value();
    send_.resize(n);
    recv_.resize(n);
    std::vector<char> &send = send_, &recv = recv_;
    // upward: my upper layer to the upper neighbour's lower halo
    grid_->pack_face(d, +1, send.data());
    MPI_Sendrecv(send.data(), static_cast<int>(n), MPI_BYTE, upper, 0, recv.data(),
                 static_cast<int>(n), MPI_BYTE, lower, 0, world, MPI_STATUS_IGNORE);
    if (!lower_edge) grid_->unpack_halo(d, -1, recv.data());
    // downward
    grid_->pack_face(d, -1, send.data());
    MPI_Sendrecv(send.data(), static_cast<int>(n), MPI_BYTE, lower, 1, recv.data(),
                 static_cast<int>(n), MPI_BYTE, upper, 1, world, MPI_STATUS_IGNORE);
    if (!upper_edge) grid_->unpack_halo(d, +1, recv.data());
  }
  for (int d = 0; d < 3; d++) {
    if (domain->periodicity[d]) continue;
    if (comm->myloc[d] == 0) grid_->fill_wall(d, -1, wall_lb_[d][0]);
    if (comm->myloc[d] == comm->procgrid[d] - 1) grid_->fill_wall(d, +1, wall_lb_[d][1]);
  }
}
