/* ----------------------------------------------------------------------
   WETLB - compute wet/stereo: impact statistics and per-impact local data
------------------------------------------------------------------------- */

#include "compute_wet_stereo.h"

#include "atom.h"
#include "error.h"
#include "fix_wet_stereo_collide.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "stereo_impact.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeWetStereo::ComputeWetStereo(LAMMPS *lmp, int narg, char **arg) :
    WetHostCompute(lmp, narg, arg), collide_(nullptr), nmax_(0)
{
  if (narg != 3)
    host::all(error, FLERR,
              "Illegal compute wet/stereo command: expected compute ID group wet/stereo");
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
    host::all(error, FLERR,
              "Compute wet/stereo requires pair_style wet/stereo or fix wall/wet/stereo");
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

/* ---------------------------------------------------------------------- */

ComputeWetStereoAtom::ComputeWetStereoAtom(LAMMPS *lmp, int narg, char **arg) :
    WetHostCompute(lmp, narg, arg), collide_(nullptr), nmax_(0)
{
  if (narg != 3)
    host::all(error, FLERR,
              "Illegal compute wet/stereo/atom command: expected compute ID group wet/stereo/atom");
  peratom_flag = 1;
  size_peratom_cols = kColumns;
}

ComputeWetStereoAtom::~ComputeWetStereoAtom()
{
  memory->destroy(array_atom);
}

void ComputeWetStereoAtom::init()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    host::all(error, FLERR,
              "Compute wet/stereo/atom requires atom attributes radius, rmass, omega and torque "
              "(atom style sphere)");
  const int ifix = modify->find_fix(FixWetStereoCollide::kId);
  if (ifix < 0)
    host::all(error, FLERR,
              "Compute wet/stereo/atom requires pair_style wet/stereo or fix wall/wet/stereo");
  collide_ = dynamic_cast<FixWetStereoCollide *>(modify->fix[ifix]);
}

// The drift velocities with fix nve/sphere's arithmetic, so that they are bitwise those its next
// initial_integrate moves the spheres with (x(t + 2 dt) = x(t + dt) + dt v_drift).
void ComputeWetStereoAtom::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  if (atom->nmax > nmax_) {
    memory->destroy(array_atom);
    nmax_ = atom->nmax;
    memory->create(array_atom, nmax_, kColumns, "wet/stereo/atom:array_atom");
  }
  const int nlocal = atom->nlocal;
  int *mask = atom->mask;
  // the impacts of this step's resolution; none yet if the impulses of the step are still to come
  const auto &impacts = collide_->sphere_impacts();
  const bool current =
      collide_->resolved_step() == update->ntimestep && static_cast<int>(impacts.size()) == nlocal;
  for (int i = 0; i < nlocal; i++) {
    double *row = array_atom[i];
    if (!(mask[i] & groupbit)) {
      for (int c = 0; c < kColumns; c++) row[c] = 0.0;
      continue;
    }
    FixWetStereoCollide::drift_velocity(lmp, i, row, row + 3);
    row[6] = current ? impacts[i] : 0.0;
  }
}

double ComputeWetStereoAtom::memory_usage()
{
  return static_cast<double>(nmax_) * kColumns * sizeof(double);
}
