/* ----------------------------------------------------------------------
   WETLB - pair_style wet/stereo: sphere-sphere wet stereomechanical impacts
   (seed paper Secs. 2.1-2.3)
------------------------------------------------------------------------- */

#include "pair_wet_stereo.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "finite_numeric.h"
#include "fix_wet_stereo_collide.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_request.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static const char *const kStyle = "Pair style wet/stereo";

PairWetStereo::PairWetStereo(LAMMPS *lmp) :
    WetHostPair(lmp), e_dry_(nullptr), friction_(nullptr), maxrad_(nullptr)
{
  single_enable = 0;
  restartinfo = 1;
  no_virial_fdotr_compute = 1;    // impulses, not forces: no virial contribution
}

PairWetStereo::~PairWetStereo()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(e_dry_);
    memory->destroy(friction_);
    delete[] maxrad_;
  }
}

void PairWetStereo::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(e_dry_, n + 1, n + 1, "pair:e_dry");
  memory->create(friction_, n + 1, n + 1, "pair:friction");
  maxrad_ = new double[n + 1];
}

// The impulses are applied by FixWetStereoCollide at the end of the step; no force here.
void PairWetStereo::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
}

// pair_style wet/stereo mu St_c [keyword value ...]
void PairWetStereo::settings(int narg, char **arg)
{
  // the fix that resolves the impulses takes the place of this command in the fix list (as the
  // granular pair styles place their history fix); after read_restart, whose fix states come after
  // the pair style's, init_style creates it
  FixWetStereoCollide::ensure(lmp);

  if (narg < 2)
    host::all(error, FLERR,
              "Illegal pair_style wet/stereo command: expected mu St_c [keyword value ...]");
  WetStereoSettings s;
  if (strcmp(arg[0], "fluid") == 0)
    s.mu_from_fluid = true;
  else
    s.mu = WetlbInput::finite_numeric(FLERR, arg[0], lmp);
  if (!s.mu_from_fluid && s.mu <= 0.0)
    host::all(error, FLERR, "{}: mu (fluid dynamic viscosity) must be > 0 (got {})", kStyle, s.mu);
  s.critical_stokes = WetlbInput::finite_numeric(FLERR, arg[1], lmp);
  if (s.critical_stokes < 0.0)
    host::all(error, FLERR, "{}: St_c (critical Stokes number) must be >= 0 (got {})", kStyle,
              s.critical_stokes);
  int iarg = 2;
  while (iarg < narg) {
    const int used = s.parse(lmp, kStyle, narg, arg, iarg, false);
    if (used == 0) host::all(error, FLERR, "{}: unknown keyword {}", kStyle, arg[iarg]);
    iarg += used;
  }
  settings_ = s;
}

// pair_coeff I J e_dry f; on LIGGGHTS also pair_coeff I J, e_dry and f then from its material
// properties (fix property/global coefficientRestitution / coefficientFriction peratomtypepair)
void PairWetStereo::coeff(int narg, char **arg)
{
  const bool from_material = narg == 2 && host::kMaterialProperties;
  if (narg != 4 && !from_material)
    host::all(error, FLERR,
              host::kMaterialProperties
                  ? "Incorrect args for pair coefficients: expected I J [e_dry f]"
                  : "Incorrect args for pair coefficients: expected I J e_dry f");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double e = from_material ? kFromMaterial : WetlbInput::finite_numeric(FLERR, arg[2], lmp);
  const double f = from_material ? kFromMaterial : WetlbInput::finite_numeric(FLERR, arg[3], lmp);
  // (from the material properties: checked when a run resolves them, resolve_material)
  if (!from_material && (e < 0.0 || e > 1.0))
    host::all(error, FLERR, "{}: e_dry (dry restitution) must be between 0 and 1 (got {})", kStyle,
              e);
  if (!from_material && f < 0.0)
    host::all(error, FLERR, "{}: f (friction coefficient) must be >= 0 (got {})", kStyle, f);

  int count = 0;
  const int n = atom->ntypes;
  if (host::kMaterialProperties && static_cast<int>(from_material_.size()) != (n + 1) * (n + 1))
    from_material_.assign((n + 1) * (n + 1), 0);
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      e_dry_[i][j] = e;
      friction_[i][j] = f;
      setflag[i][j] = 1;
      if (host::kMaterialProperties) from_material_[i * (n + 1) + j] = from_material ? 1 : 0;
      count++;
    }
  if (count == 0) host::all(error, FLERR, "Incorrect args for pair coefficients");
}

void PairWetStereo::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    host::all(error, FLERR,
              "{} requires atom attributes radius, rmass, omega and torque (atom style sphere)",
              kStyle);

  model_ = settings_.model(lmp, kStyle);
  if (host::kMaterialProperties) resolve_material();

  // full list: each rank sees every neighbor of its own atoms, and the pair is kept by the owner
  // of the lower atom ID, so every pair is found exactly once whatever the newton setting
  host::request_full_list(lmp, this, instance_me);

  // largest radius of each type, for the cutoff
  const int ntypes = atom->ntypes;
  double *local = new double[ntypes + 1];
  for (int i = 0; i <= ntypes; i++) local[i] = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = MAX(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(local, maxrad_, ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
  delete[] local;
  // and of the spheres an inserting fix will add during the run (their largest radius per type,
  // as LAMMPS's granular pair styles take it): a box that starts empty gets its cutoff from them
  for (int k = 0; k < modify->nfix; k++) {
    if (!utils::strmatch(modify->fix[k]->style, "^pour") &&
        !utils::strmatch(modify->fix[k]->style, "^deposit"))
      continue;
    for (int t = 1; t <= ntypes; t++) {
      int itype = t;
      const auto *inserted = static_cast<const double *>(modify->fix[k]->extract("radius", itype));
      if (inserted) maxrad_[t] = MAX(maxrad_[t], *inserted);
    }
  }

  // the candidates come from the neighbor list: a list kept longer than one step without a check
  // can miss the pairs that close in between (an overlap, which compute wet/stereo reports)
  if ((neighbor->delay > 0 || neighbor->every > 1) && comm->me == 0)
    host::warning(error, FLERR,
                  "{}: the neighbor lists are rebuilt every {} steps after a delay of {}: a "
                  "contact that closes before the next build can be missed (an overlap); use "
                  "neigh_modify delay 0 every 1 check yes",
                  kStyle, neighbor->every, neighbor->delay);

  // appended if missing (a pair style from a restart file): Force::init comes before Modify::init,
  // so the fix is initialised with the others and takes its state from the restart file
  FixWetStereoCollide::ensure(lmp);
}

// e_dry and f of the pairs given without them (pair_coeff I J, LIGGGHTS): from fix property/global
// coefficientRestitution and coefficientFriction, every run (the fixes may have changed)
void PairWetStereo::resolve_material()
{
  const int n = atom->ntypes;
  if (static_cast<int>(from_material_.size()) != (n + 1) * (n + 1)) {
    // from a restart file written before any run: the markers themselves
    from_material_.assign((n + 1) * (n + 1), 0);
    for (int i = 1; i <= n; i++)
      for (int j = i; j <= n; j++)
        if (setflag[i][j] && e_dry_[i][j] == kFromMaterial) from_material_[i * (n + 1) + j] = 1;
  }
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      if (!setflag[i][j] || !from_material_[i * (n + 1) + j]) continue;
      double e = 0.0, f = 0.0;
      if (!host::material_coefficient(lmp, "coefficientRestitution", i, j, e, kStyle) ||
          !host::material_coefficient(lmp, "coefficientFriction", i, j, f, kStyle))
        host::all(error, FLERR,
                  "{}: pair_coeff {} {} gives no e_dry and f, and there is no fix property/global "
                  "coefficientRestitution and coefficientFriction peratomtypepair {} to take "
                  "them from",
                  kStyle, i, j, n);
      if (e < 0.0 || e > 1.0)
        host::all(error, FLERR,
                  "{}: e_dry (dry restitution, coefficientRestitution) must be between 0 and 1 "
                  "(got {})",
                  kStyle, e);
      if (f < 0.0)
        host::all(error, FLERR,
                  "{}: f (friction coefficient, coefficientFriction) must be >= 0 (got {})", kStyle,
                  f);
      e_dry_[i][j] = e;
      friction_[i][j] = f;
    }
}

double PairWetStereo::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    // mixing: geometric means, so that a frictionless or perfectly plastic type stays so
    e_dry_[i][j] = sqrt(e_dry_[i][i] * e_dry_[j][j]);
    friction_[i][j] = sqrt(friction_[i][i] * friction_[j][j]);
  }
  e_dry_[j][i] = e_dry_[i][j];
  friction_[j][i] = friction_[i][j];
  // pairs are candidates once their surfaces are within the detection gap; the neighbor skin
  // covers the motion of one step (the predicted-overlap test of Sec. 2.3). Pairs within the
  // approach gap are followed for their approach velocity, and those within their rebound window
  // (which ends a rise of rebound diameters above the detection gap) for the window.
  const double approach = model_.approach_gap < 0.0
      ? -model_.approach_gap * MIN(maxrad_[i], maxrad_[j])
      : model_.approach_gap;
  const double window = model_.gap_threshold + 2.0 * model_.rebound * MIN(maxrad_[i], maxrad_[j]);
  return maxrad_[i] + maxrad_[j] + MAX(window, approach);
}

void PairWetStereo::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&e_dry_[i][j], sizeof(double), 1, fp);
        fwrite(&friction_[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairWetStereo::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &e_dry_[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &friction_[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&e_dry_[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&friction_[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

void PairWetStereo::write_restart_settings(FILE *fp)
{
  settings_.write(fp);
}

void PairWetStereo::read_restart_settings(FILE *fp)
{
  settings_.read(lmp, fp);
}

void *PairWetStereo::extract(const char *name, int &dim)
{
  dim = 2;
  if (strcmp(name, "e_dry") == 0) return (void *) e_dry_;
  if (strcmp(name, "friction") == 0) return (void *) friction_;
  return nullptr;
}
