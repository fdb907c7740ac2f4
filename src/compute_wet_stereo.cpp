/* ----------------------------------------------------------------------
   WETLB - compute wet/stereo: impact statistics and per-impact local data
------------------------------------------------------------------------- */

#include "compute_wet_stereo.h"

#include "error.h"
#include "fix_wet_stereo_collide.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeWetStereo::ComputeWetStereo(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), collide_(nullptr), nmax_(0)
{
  if (narg != 3)
    error->all(FLERR, "Illegal compute wet/stereo command: expected compute ID group wet/stereo");
  vector_flag = 1;
  size_vector = FixWetStereoCollide::NUM_OUTPUTS;
  extvector = 0;
  local_flag = 1;
  size_local_rows = 0;
  size_local_cols = FixWetStereoCollide::kLocalColumns;
  vector = new double[size_vector];
  for (int i = 0; i < size_vector; i++) vector[i] = 0.0;
}

ComputeWetStereo::~ComputeWetStereo()
{
  delete[] vector;
  memory->destroy(array_local);
}

void ComputeWetStereo::init()
{
  const int ifix = modify->find_fix(FixWetStereoCollide::kId);
  if (ifix < 0)
    error->all(FLERR, "Compute wet/stereo requires pair_style wet/stereo or fix wall/wet/stereo");
  collide_ = dynamic_cast<FixWetStereoCollide *>(modify->fix[ifix]);
}

void ComputeWetStereo::compute_vector()
{
  invoked_vector = update->ntimestep;
  for (int i = 0; i < size_vector; i++) vector[i] = collide_->compute_vector(i);
}

void ComputeWetStereo::compute_local()
{
  invoked_local = update->ntimestep;
  const auto &rows = collide_->impacts();
  // rows of impacts whose first atom (lower ID, owned here) is in the group
  std::vector<const FixWetStereoCollide::ImpactRow *> mine;
  for (const auto &row : rows)
    if (row.mask1 & groupbit) mine.push_back(&row);
  if (static_cast<int>(mine.size()) > nmax_) {
    nmax_ = static_cast<int>(mine.size());
    memory->destroy(array_local);
    memory->create(array_local, nmax_, size_local_cols, "wet/stereo:array_local");
  }
  size_local_rows = static_cast<int>(mine.size());
  for (int r = 0; r < size_local_rows; r++) {
    const auto *row = mine[r];
    const double values[FixWetStereoCollide::kLocalColumns] = {row->tag1,
                                                               row->tag2,
                                                               row->stokes,
                                                               row->restitution,
                                                               row->regime,
                                                               row->normal_impulse,
                                                               row->tangential_impulse,
                                                               row->approach_velocity};
    for (int c = 0; c < size_local_cols; c++) array_local[r][c] = values[c];
  }
}

double ComputeWetStereo::memory_usage()
{
  return static_cast<double>(nmax_) * size_local_cols * sizeof(double);
}
