/* ----------------------------------------------------------------------
   WETLB - compute lb/spectrum: kinetic-energy spectrum of the fluid of fix lb/ibm
------------------------------------------------------------------------- */

#include "compute_lb_spectrum.h"

#include "fix_lb_ibm.h"
#include "spectrum_mpi.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace LAMMPS_NS;
using WETLB::LB::DistributedSpectrum;
using WETLB::LB::EnergySpectrum;

static const char *const kStyle = "Compute lb/spectrum";

namespace {
// pile-up share above which the compute warns by default: a smooth field keeps round-off in its last
// shell; BGK on its way to a divergence passes 0.01 a few hundred steps before it (lb_spectrum.py)
constexpr double kDefaultThreshold = 0.01;
// no limit on the lattice by default: each rank holds about 56 bytes per node of its block and
// slab (its block's velocities, the planes it receives, FFTW's slab)
constexpr double kDefaultMaxNodes = 1e300;
}    // namespace

// compute ID group lb/spectrum FIX-ID [pileup F|none] [max_nodes N]
ComputeLbSpectrum::ComputeLbSpectrum(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), fix_(nullptr), threshold_(kDefaultThreshold),
    max_nodes_(kDefaultMaxNodes), above_(false), prepared_(false), evaluated_(-1)
{
  if (narg < 4)
    error->all(FLERR,
               "Illegal compute lb/spectrum command: expected compute ID group lb/spectrum "
               "FIX-ID [keyword value ...]");
  fix_id_ = arg[3];
  int iarg = 4;
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "{}: keyword {} needs a value", kStyle, key);
    const char *value = arg[iarg + 1];
    if (strcmp(key, "pileup") == 0) {
      if (strcmp(value, "none") == 0) {
        threshold_ = 2.0;    // a share never exceeds 1
      } else {
        threshold_ = utils::numeric(FLERR, value, false, lmp);
        if (!(threshold_ > 0.0 && threshold_ <= 1.0))
          error->all(FLERR, "{}: pileup must be a share in (0, 1] or none (got {})", kStyle, value);
      }
    } else if (strcmp(key, "max_nodes") == 0) {
      max_nodes_ = utils::numeric(FLERR, value, false, lmp);
      if (!(max_nodes_ >= 1.0))
        error->all(FLERR, "{}: max_nodes must be >= 1 (got {})", kStyle, value);
    } else {
      error->all(FLERR, "{}: unknown keyword {}", kStyle, key);
    }
    iarg += 2;
  }

  // the number of shells (rows) must be known now, for fix ave/time: from the box and the fix's dx
  const int ifix = modify->find_fix(fix_id_);
  if (ifix < 0)
    error->all(FLERR, "{}: fix {} does not exist (define the fix lb/ibm before the compute)",
               kStyle, fix_id_);
  if (strcmp(modify->fix[ifix]->style, "lb/ibm") != 0)
    error->all(FLERR, "{}: fix {} is a fix {}, not a fix lb/ibm", kStyle, fix_id_,
               modify->fix[ifix]->style);
  const double dx = dynamic_cast<FixLbIbm *>(modify->fix[ifix])->lattice_spacing();
  for (int d = 0; d < 3; d++) {
    length_[d] = domain->prd[d];
    n_[d] = std::max(1, static_cast<int>(std::lround(length_[d] / dx)));
  }

  scalar_flag = 1;
  extscalar = 0;
  array_flag = 1;
  size_array_rows = EnergySpectrum::shell_count(n_, length_);
  size_array_cols = kColumns;
  extarray = 0;
  memory->create(array, size_array_rows, size_array_cols, "lb/spectrum:array");
  energy_.assign(size_array_rows, 0.0);
  dk_ = EnergySpectrum::shell_width(n_, length_);
  for (int s = 0; s < size_array_rows; s++) {
    for (int c = 0; c < size_array_cols; c++) array[s][c] = 0.0;
    array[s][0] = s * dk_;
  }
}

ComputeLbSpectrum::~ComputeLbSpectrum()
{
  memory->destroy(array);
}

void ComputeLbSpectrum::init()
{
  const int ifix = modify->find_fix(fix_id_);
  if (ifix < 0 || strcmp(modify->fix[ifix]->style, "lb/ibm") != 0)
    error->all(FLERR, "{}: fix lb/ibm {} does not exist any more", kStyle, fix_id_);
  fix_ = dynamic_cast<FixLbIbm *>(modify->fix[ifix]);
  evaluated_ = -1;
  above_ = false;
  prepared_ = false;
  spectrum_.reset();    // the blocks may differ in this run (balance, a new lattice)
}

// LAMMPS initializes the computes before the fixes: the fix builds its lattice after init()
void ComputeLbSpectrum::setup()
{
  prepare();
}

// the lattice against the rows, the size limit, the transform's plan on the first rank
void ComputeLbSpectrum::prepare()
{
  if (prepared_) return;
  if (!fix_ || !fix_->lattice_built())
    error->all(FLERR, "{}: fix {} has not built its lattice yet (evaluate the compute in a run)",
               kStyle, fix_id_);
  const int *n = fix_->lattice_n();
  for (int d = 0; d < 3; d++)
    if (n[d] != n_[d] || domain->prd[d] != length_[d])
      error->all(FLERR,
                 "{}: the lattice of fix {} is {} x {} x {} nodes in a box of {} x {} x {}, not "
                 "the {} x {} x {} in {} x {} x {} the compute was defined for; define it again",
                 kStyle, fix_id_, n[0], n[1], n[2], domain->prd[0], domain->prd[1], domain->prd[2],
                 n_[0], n_[1], n_[2], length_[0], length_[1], length_[2]);
  const double nodes = static_cast<double>(n_[0]) * n_[1] * n_[2];
  if (nodes > max_nodes_)
    error->all(FLERR, "{}: the lattice has {} nodes, above max_nodes = {}", kStyle,
               static_cast<bigint>(nodes), static_cast<bigint>(max_nodes_));

  if (!spectrum_) {
    const int *bn = fix_->block_n(), *bo = fix_->block_offset();
    try {
      spectrum_ = std::make_unique<DistributedSpectrum>(n_, length_, bo, bn, world);
    } catch (const std::exception &e) {
      error->all(FLERR, "{}: {}", kStyle, e.what());
    }
    field_.assign(3 * static_cast<std::size_t>(bn[0]) * bn[1] * bn[2], 0.0);
    const int slabs = n_[2] < comm->nprocs ? n_[2] : comm->nprocs;
    std::string msg = fmt::format(
        "{}: {} x {} x {} nodes transformed in slabs of z planes on {} of {} ranks (FFTW MPI), "
        "{} shells of width dk = {:.6g} up to k = {:.6g}",
        kStyle, n_[0], n_[1], n_[2], slabs, comm->nprocs, size_array_rows, dk_,
        (size_array_rows - 1) * dk_);
    std::string walls;
    for (int d = 0; d < 3; d++)
      if (!domain->periodicity[d]) walls += "xyz"[d];
    if (!walls.empty())
      msg += fmt::format(
          "\n  the box is not periodic along {}: transformed as if it were (a flow that differs "
          "at opposite walls jumps there, which puts energy at every wavenumber)",
          walls);
    if (comm->me == 0) utils::logmesg(lmp, msg + "\n");
  }
  for (int s = 0; s < size_array_rows; s++) array[s][3] = static_cast<double>(spectrum_->modes(s));
  prepared_ = true;
}
double ComputeLbSpectrum::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  evaluate();
  return scalar;
}

void ComputeLbSpectrum::compute_array()
{
  invoked_array = update->ntimestep;
  evaluate();
}

// this rank's block of node velocities, 3 components per node, x fastest
void ComputeLbSpectrum::fill_field()
{
  const int *bn = fix_->block_n();
  std::size_t m = 0;
  for (int k = 0; k < bn[2]; k++)
    for (int j = 0; j < bn[1]; j++)
      for (int i = 0; i < bn[0]; i++, m += 3) fix_->node_velocity(i, j, k, &field_[m]);
}

void ComputeLbSpectrum::evaluate()
{
  if (evaluated_ == update->ntimestep) return;
  prepare();
  evaluated_ = update->ntimestep;
  fill_field();
  spectrum_->compute(field_.data(), energy_.data());
  for (int s = 0; s < size_array_rows; s++) {
    array[s][1] = energy_[s];
    array[s][2] = energy_[s] / dk_;
  }
  scalar = EnergySpectrum::last_shell_share(energy_.data(), size_array_rows);

  const bool above = scalar > threshold_;
  if (above && !above_ && comm->me == 0)
    error->warning(FLERR,
                   "{} {}: {:.3g} of the fluctuating kinetic energy is in the last shell "
                   "(k = {:.4g}) at step {}, above pileup = {}: grid-scale pile-up; the flow is "
                   "under-resolved or the collision becoming unstable",
                   kStyle, id, scalar, array[size_array_rows - 1][0], update->ntimestep,
                   threshold_);
  above_ = above;
}

double ComputeLbSpectrum::memory_usage()
{
  double bytes = static_cast<double>(size_array_rows) * size_array_cols * sizeof(double);
  bytes += static_cast<double>(field_.size()) * sizeof(double);
  if (spectrum_) bytes += static_cast<double>(spectrum_->bytes());
  return bytes;
}
