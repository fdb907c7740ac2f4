/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: D3Q19 lattice-Boltzmann fluid on LAMMPS's domain decomposition;
   this file: the fix's life cycle, the lattice set-up and the lattice step
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"
#include "fluid_grid_aa.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

FixLbIbm::~FixLbIbm()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(state_);
  memory->destroy(ghost_);
  memory->destroy(limbs_);
  memory->destroy(hydro_);
  memory->destroy(fluid_force_);
  release_ghost_cutoff();
}

int FixLbIbm::setmask()
{
  return POST_FORCE;
}

// nodes whose centres boxlo + (i + 1/2) dx lie in [sublo, subhi)
void FixLbIbm::build_lattice()
{
  for (int d = 0; d < 3; d++) grid_built_n_[d] = global_n_[d];
  for (int d = 0; d < 3; d++) {
    auto first = [&](double x) {
      return static_cast<int>(std::ceil((x - domain->boxlo[d]) / dx_ - 0.5));
    };
    const int lo = comm->myloc[d] == 0 ? 0 : first(domain->sublo[d]);
    const int hi = comm->myloc[d] == comm->procgrid[d] - 1 ? global_n_[d] : first(domain->subhi[d]);
    offset_[d] = lo;
    local_n_[d] = hi - lo;
  }
  int empty = (local_n_[0] < 1 || local_n_[1] < 1 || local_n_[2] < 1) ? 1 : 0, any = 0;
  MPI_Allreduce(&empty, &any, 1, MPI_INT, MPI_MAX, world);
  if (any)
    error->all(FLERR,
               "{}: a processor owns no lattice node: the lattice ({} x {} x {}) is too "
               "coarse for the processor grid ({} x {} x {})",
               kStyle, global_n_[0], global_n_[1], global_n_[2], comm->procgrid[0],
               comm->procgrid[1], comm->procgrid[2]);
  const int *n = local_n_;
  if (streaming_aa_ && single_precision_)
    grid_ = std::make_unique<WETLB::LB::FluidGridAA<float>>(n[0], n[1], n[2]);
  else if (streaming_aa_)
    grid_ = std::make_unique<WETLB::LB::FluidGridAA<double>>(n[0], n[1], n[2]);
  else if (single_precision_)
    grid_ = std::make_unique<WETLB::LB::FluidGridSingle>(n[0], n[1], n[2]);
  else
    grid_ = std::make_unique<FluidGrid>(n[0], n[1], n[2]);
  // fluid at rest: the grid holds post-collision populations, whose momentum includes half of the
  // step's force (see FluidGrid::node_moments)
  const double rest[3] = {0.5 * force_lb_[0], 0.5 * force_lb_[1], 0.5 * force_lb_[2]};
  grid_->set_equilibrium(1.0, rest);
  if (shear_wave_ != 0.0) {
    const double k = 2.0 * kPi / global_n_[0];
    for (int kk = 0; kk < local_n_[2]; kk++)
      for (int j = 0; j < local_n_[1]; j++)
        for (int i = 0; i < local_n_[0]; i++) {
          const double u[3] = {
              rest[0],
              rest[1] + shear_wave_ / velocity_scale_ * std::sin(k * (offset_[0] + i + 0.5)),
              rest[2]};
          grid_->set_equilibrium(i, j, kk, 1.0, u);
        }
  }
  lattice_steps_ = 0;
  const double mine = local_mass();
  MPI_Allreduce(&mine, &mass0_, 1, MPI_DOUBLE, MPI_SUM, world);
  if (!read_fluid_.empty()) read_fluid_state();
}

void FixLbIbm::setup(int /*vflag*/)
{
  diagnostics_step_ = -1;
  apply_loads();    // the loads held from the last lattice step (none at the start)
}

void FixLbIbm::post_force(int /*vflag*/)
{
  if (update->ntimestep % nevery_ == 0) {
    // the kernel flags a NaN or a Mach number above the limit at every step; the scan that finds
    // the node runs then, or every check steps
    const int flagged = lattice_step() ? 0 : 1;
    int any = 0;
    MPI_Allreduce(&flagged, &any, 1, MPI_INT, MPI_MAX, world);
    if (any || lattice_steps_ % check_every_ == 0) check_state();
    if (vtk_every_ > 0 && lattice_steps_ % vtk_every_ == 0) write_vtk();
  }
  apply_loads();
}

bool FixLbIbm::lattice_step()
{
  const double start = MPI_Wtime();
  if (grid_->exchange_before_step()) exchange_halos();
  if (coupler_) couple();
  const double usq_limit = kMachLimit * kMachLimit * D3Q19::cs2;
  const bool ok = grid_->stream_collide(params_, force_lb_, usq_limit);
  if (grid_->exchange_after_step()) exchange_halos();
  lattice_steps_++;
  lattice_time_ += MPI_Wtime() - start;
  return ok;
}

// "dx": the lattice spacing, "viscosity": the dynamic viscosity mu (distance and viscosity units,
// scalars); read by pair_style wet/stereo and fix wall/wet/stereo for the detection gap and mu fluid.
// "fluid_force" (dim 2): per local atom, the force the fluid gave it in this step beyond its weight
// and the buoyancy (force units, 3 columns), valid from post_force to the end of the step; read by
// the collision styles' rebound window.
void *FixLbIbm::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "dx") == 0) return &dx_;
  if (strcmp(name, "viscosity") == 0) return &mu_;
  if (strcmp(name, "fluid_force") == 0) {
    dim = 2;
    return fluid_force_;
  }
  return nullptr;
}

double FixLbIbm::memory_usage()
{
  // the block's populations and its force field (memory_bytes counts both), the coupler's
  // velocity window and markers
  double bytes = grid_ ? static_cast<double>(grid_->memory_bytes()) : 0.0;
  if (coupler_) bytes += static_cast<double>(coupler_->memory_bytes());
  // the per-atom state, the forwarded values and the partial sums
  bytes += static_cast<double>(nmax_) * (kAtomState + kGhostValues + comm_reverse) * sizeof(double);
  return bytes;
}
