/* ----------------------------------------------------------------------
   WETLB - compute lb/spectrum: kinetic-energy spectrum of the fluid of fix lb/ibm
------------------------------------------------------------------------- */

#include "compute_lb_spectrum.h"

#include "fix_lb_ibm.h"
#include "spectrum.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using WETLB::LB::EnergySpectrum;

static const char *const kStyle = "Compute lb/spectrum";

namespace {
// pile-up share above which the compute warns by default: a smooth field keeps round-off in its last
// shell; BGK on its way to a divergence passes 0.01 a few hundred steps before it (lb_spectrum.py)
constexpr double kDefaultThreshold = 0.01;
// largest lattice transformed by default: 128^3 nodes, about 64 bytes each on the first rank
// (the gathered field twice and FFTW's arrays), 134 MB
constexpr double kDefaultMaxNodes = 128.0 * 128.0 * 128.0;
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
  if (3.0 * nodes > static_cast<double>(INT_MAX))
    error->all(FLERR,
               "{}: the lattice has {} nodes; the gather to one rank counts 3 values per node in "
               "an int, at most {} nodes",
               kStyle, static_cast<bigint>(nodes), INT_MAX / 3);
  if (nodes > max_nodes_)
    error->all(FLERR,
               "{}: the lattice has {} nodes, above max_nodes = {}: the field is gathered to one "
               "rank (about 64 bytes per node there) and transformed serially; raise max_nodes "
               "if that rank has the memory",
               kStyle, static_cast<bigint>(nodes), static_cast<bigint>(max_nodes_));

  if (comm->me == 0 && !spectrum_) {
    spectrum_ = std::make_unique<EnergySpectrum>(n_, length_);
    field_.assign(3 * spectrum_->nodes(), 0.0);
    gathered_.assign(3 * spectrum_->nodes(), 0.0);
    std::string msg = fmt::format(
        "{}: {} x {} x {} nodes gathered to rank 0, {} shells of width dk = {:.6g} up to "
        "k = {:.6g}",
        kStyle, n_[0], n_[1], n_[2], size_array_rows, dk_, (size_array_rows - 1) * dk_);
    std::string walls;
    for (int d = 0; d < 3; d++)
      if (!domain->periodicity[d]) walls += "xyz"[d];
    if (!walls.empty())
      msg += fmt::format(
          "\n  the box is not periodic along {}: transformed as if it were (a flow that differs "
          "at opposite walls jumps there, which puts energy at every wavenumber)",
          walls);
    utils::logmesg(lmp, msg + "\n");
  }
  std::vector<double> modes(size_array_rows, 0.0);
  if (spectrum_)
    for (int s = 0; s < size_array_rows; s++) modes[s] = static_cast<double>(spectrum_->modes(s));
  MPI_Bcast(modes.data(), size_array_rows, MPI_DOUBLE, 0, world);
  for (int s = 0; s < size_array_rows; s++) array[s][3] = modes[s];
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

// every rank's block of node velocities into field_ on the first rank, component-major, x fastest
void ComputeLbSpectrum::gather_field()
{
  const int *bn = fix_->block_n(), *bo = fix_->block_offset();
  std::vector<double> mine(3 * static_cast<std::size_t>(bn[0]) * bn[1] * bn[2]);
  std::size_t m = 0;
  for (int k = 0; k < bn[2]; k++)
    for (int j = 0; j < bn[1]; j++)
      for (int i = 0; i < bn[0]; i++, m += 3) fix_->node_velocity(i, j, k, &mine[m]);
  const int block[6] = {bo[0], bo[1], bo[2], bn[0], bn[1], bn[2]};
  std::vector<int> blocks(comm->me == 0 ? 6 * comm->nprocs : 0);
  MPI_Gather(block, 6, MPI_INT, blocks.data(), 6, MPI_INT, 0, world);
  std::vector<int> counts, displs;
  if (comm->me == 0) {
    counts.resize(comm->nprocs);
    displs.resize(comm->nprocs);
    int at = 0;
    for (int p = 0; p < comm->nprocs; p++) {
      counts[p] = 3 * blocks[6 * p + 3] * blocks[6 * p + 4] * blocks[6 * p + 5];
      displs[p] = at;
      at += counts[p];
    }
  }
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, gathered_.data(),
              counts.data(), displs.data(), MPI_DOUBLE, 0, world);
  if (comm->me != 0) return;
  const std::size_t nodes = spectrum_->nodes();
  for (int p = 0; p < comm->nprocs; p++) {
    const int *o = &blocks[6 * p], *b = &blocks[6 * p + 3];
    const double *v = gathered_.data() + displs[p];
    for (int k = 0; k < b[2]; k++)
      for (int j = 0; j < b[1]; j++)
        for (int i = 0; i < b[0]; i++, v += 3) {
          const std::size_t node = (o[0] + i) +
              static_cast<std::size_t>(n_[0]) *
                  ((o[1] + j) + static_cast<std::size_t>(n_[1]) * (o[2] + k));
          for (int c = 0; c < 3; c++) field_[c * nodes + node] = v[c];
        }
  }
}

void ComputeLbSpectrum::evaluate()
{
  if (evaluated_ == update->ntimestep) return;
  prepare();
  evaluated_ = update->ntimestep;
  gather_field();
  if (comm->me == 0) spectrum_->compute(field_.data(), energy_.data());
  MPI_Bcast(energy_.data(), size_array_rows, MPI_DOUBLE, 0, world);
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
  bytes += static_cast<double>(field_.size() + gathered_.size()) * sizeof(double);
  if (spectrum_) bytes += 2.0 * sizeof(double) * spectrum_->nodes();    // FFTW's arrays
  return bytes;
}
