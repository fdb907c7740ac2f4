/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: D3Q19 lattice-Boltzmann fluid on LAMMPS's domain decomposition
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fluid_grid_aa.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "finite_numeric.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mpi.h>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using WETLB::LB::CollisionOperator;
using WETLB::LB::CollisionParameters;
using WETLB::LB::D3Q19;
using WETLB::LB::FluidGrid;

static const char *const kStyle = "Fix lb/ibm";
// ID of the internal fix of pair_style wet/stereo and fix wall/wet/stereo that holds the velocity
// changes of their impulses (FixWetStereoCollide::kId)
static const char *const kCollisionFix = "WET_STEREO_COLLIDE";

namespace {
// a box length within this relative tolerance of a whole number of dx is accepted
constexpr double kWholeTolerance = 1e-9;
// the lattice Mach number |u| / c_s above which the run stops (compressibility errors ~ Ma^2)
constexpr double kMachLimit = 0.3;
constexpr double kPi = 3.14159265358979323846;
// relaxation times this close to 1/2 are stable only for smooth, slow flows
constexpr double kRiskyTau = 0.51;
const char *const kFaces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
// spheres below this diameter (in dx) are an error: the markers of a retracted surface would sit
// within one kernel width of the centre; below the warning diameter the drag error exceeds ~5 %
constexpr double kMinDiameter = 4.0;
constexpr double kWarnDiameter = 8.0;
// per sphere in the restart companion file: ID, 7 inner-fluid sums, 12 held loads, 6 accelerations,
// 6 velocity changes by impulses not yet seen by a lattice step
constexpr int kRestartValues = 32;
}    // namespace

// fix ID group lb/ibm rho_f mu dx [keyword value ...]
FixLbIbm::FixLbIbm(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nevery_(1), op_(CollisionOperator::TRT), magic_(WETLB::LB::kMagicTRT),
    umax_(0.0), check_every_(1000), vtk_every_(0), shear_wave_(0.0), single_precision_(false),
    streaming_aa_(true), lattice_steps_(0), mass0_(0.0), diagnostics_step_(-1), buoyancy_(true),
    virtual_mass_(2.0), coupling_time_(0.0), lattice_time_(0.0), pass_time_(0.0), hydro_nmax_(0),
    hydro_(nullptr), coupling_steps_(0), marker_passes_(0)
{
  if (narg < 6)
    error->all(FLERR, "Illegal fix lb/ibm command: expected rho_f mu dx [keyword value ...]");
  rho_f_ = WetlbInput::finite_numeric(FLERR, arg[3], lmp);
  mu_ = WetlbInput::finite_numeric(FLERR, arg[4], lmp);
  dx_ = WetlbInput::finite_numeric(FLERR, arg[5], lmp);
  if (rho_f_ <= 0.0)
    error->all(FLERR, "{}: rho_f (fluid density) must be > 0 (got {})", kStyle, rho_f_);
  if (mu_ <= 0.0) error->all(FLERR, "{}: mu (dynamic viscosity) must be > 0 (got {})", kStyle, mu_);
  if (dx_ <= 0.0) error->all(FLERR, "{}: dx (lattice spacing) must be > 0 (got {})", kStyle, dx_);
  for (double &b : body_force_) b = 0.0;
  for (auto &dim : wall_velocity_)
    for (auto &side : dim)
      for (double &v : side) v = 0.0;

  int iarg = 6;
  auto need = [&](int n) {
    if (iarg + n >= narg)
      error->all(FLERR, "{}: keyword {} needs {} value(s)", kStyle, arg[iarg], n);
  };
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (strcmp(key, "nevery") == 0) {
      need(1);
      nevery_ = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nevery_ < 1) error->all(FLERR, "{}: nevery must be >= 1 (got {})", kStyle, nevery_);
      iarg += 2;
    } else if (strcmp(key, "operator") == 0) {
      need(1);
      const char *name = arg[iarg + 1];
      if (strcmp(name, "trt") == 0)
        op_ = CollisionOperator::TRT;
      else if (strcmp(name, "bgk") == 0)
        op_ = CollisionOperator::BGK;
      else if (strcmp(name, "regularized") == 0)
        op_ = CollisionOperator::Regularized;
      else
        error->all(FLERR, "{}: operator must be trt, bgk or regularized (got {})", kStyle, name);
      iarg += 2;
    } else if (strcmp(key, "magic") == 0) {
      need(1);
      magic_ = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (magic_ <= 0.0) error->all(FLERR, "{}: magic must be > 0 (got {})", kStyle, magic_);
      iarg += 2;
    } else if (strcmp(key, "bodyforce") == 0) {
      need(3);
      for (int d = 0; d < 3; d++)
        body_force_[d] = WetlbInput::finite_numeric(FLERR, arg[iarg + 1 + d], lmp);
      iarg += 4;
    } else if (strcmp(key, "wall_velocity") == 0) {
      need(4);
      int face = -1;
      for (int k = 0; k < 6; k++)
        if (strcmp(arg[iarg + 1], kFaces[k]) == 0) face = k;
      if (face < 0)
        error->all(FLERR, "{}: wall_velocity face must be xlo, xhi, ylo, yhi, zlo or zhi (got {})",
                   kStyle, arg[iarg + 1]);
      for (int d = 0; d < 3; d++)
        wall_velocity_[face / 2][face % 2][d] =
            WetlbInput::finite_numeric(FLERR, arg[iarg + 2 + d], lmp);
      if (wall_velocity_[face / 2][face % 2][face / 2] != 0.0)
        error->all(FLERR, "{}: a wall can only move in its own plane ({} has a normal velocity)",
                   kStyle, kFaces[face]);
      iarg += 5;
    } else if (strcmp(key, "umax") == 0) {
      need(1);
      umax_ = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (umax_ < 0.0) error->all(FLERR, "{}: umax must be >= 0 (got {})", kStyle, umax_);
      iarg += 2;
    } else if (strcmp(key, "check") == 0) {
      need(1);
      check_every_ = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (check_every_ < 1)
        error->all(FLERR, "{}: check must be >= 1 (got {})", kStyle, check_every_);
      iarg += 2;
    } else if (strcmp(key, "vtk") == 0) {
      need(2);
      vtk_every_ = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      vtk_prefix_ = arg[iarg + 2];
      if (vtk_every_ < 1) error->all(FLERR, "{}: vtk N must be >= 1 (got {})", kStyle, vtk_every_);
      iarg += 3;
    } else if (strcmp(key, "initial") == 0) {
      need(2);
      if (strcmp(arg[iarg + 1], "shear_wave") != 0)
        error->all(FLERR, "{}: initial must be followed by shear_wave U (got {})", kStyle,
                   arg[iarg + 1]);
      shear_wave_ = WetlbInput::finite_numeric(FLERR, arg[iarg + 2], lmp);
      iarg += 3;
    } else if (strcmp(key, "precision") == 0) {
      need(1);
      if (strcmp(arg[iarg + 1], "double") == 0)
        single_precision_ = false;
      else if (strcmp(arg[iarg + 1], "single") == 0)
        single_precision_ = true;
      else
        error->all(FLERR, "{}: precision must be double or single (got {})", kStyle, arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(key, "kernel") == 0) {
      need(1);
      if (strcmp(arg[iarg + 1], "roma3") == 0)
        ib_options_.kernel = WETLB::IB::DeltaKernel::Roma3;
      else if (strcmp(arg[iarg + 1], "peskin4") == 0)
        ib_options_.kernel = WETLB::IB::DeltaKernel::Peskin4;
      else
        error->all(FLERR, "{}: kernel must be roma3 or peskin4 (got {})", kStyle, arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(key, "iterations") == 0) {
      need(1);
      ib_options_.iterations = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (ib_options_.iterations < 1)
        error->all(FLERR, "{}: iterations must be >= 1 (got {})", kStyle, ib_options_.iterations);
      iarg += 2;
    } else if (strcmp(key, "retraction") == 0) {
      need(1);
      ib_options_.retraction = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (ib_options_.retraction < 0.0 || ib_options_.retraction > 1.0)
        error->all(FLERR, "{}: retraction (in dx) must be in [0, 1] (got {})", kStyle,
                   ib_options_.retraction);
      iarg += 2;
    } else if (strcmp(key, "impulse_flow") == 0) {
      need(1);
      const char *kind = arg[iarg + 1];
      if (strcmp(kind, "potential") == 0)
        ib_options_.impulse_flow = WETLB::IB::ImpulseFlow::Potential;
      else if (strcmp(kind, "rigid") == 0)
        ib_options_.impulse_flow = WETLB::IB::ImpulseFlow::Rigid;
      else if (strcmp(kind, "forced") == 0)
        ib_options_.impulse_flow = WETLB::IB::ImpulseFlow::Forced;
      else
        error->all(FLERR, "{}: impulse_flow must be potential, rigid or forced (got {})", kStyle,
                   kind);
      iarg += 2;
    } else if (strcmp(key, "impulse_reach") == 0) {
      need(1);
      ib_options_.impulse_reach = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (ib_options_.impulse_reach < 1.0 || ib_options_.impulse_reach > 10.0)
        error->all(FLERR, "{}: impulse_reach (in sphere radii) must be in [1, 10] (got {})",
                   kStyle, ib_options_.impulse_reach);
      iarg += 2;
    } else if (strcmp(key, "impulse_min") == 0) {
      need(1);
      impulse_min_ = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (impulse_min_ < 0.0)
        error->all(FLERR, "{}: impulse_min must be >= 0 (got {})", kStyle, impulse_min_);
      iarg += 2;
    } else if (strcmp(key, "impulse_shell") == 0) {
      need(1);
      ib_options_.impulse_shell = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (ib_options_.impulse_shell < 0.0 || ib_options_.impulse_shell > 3.0)
        error->all(FLERR, "{}: impulse_shell (in dx) must be in [0, 3] (got {})", kStyle,
                   ib_options_.impulse_shell);
      iarg += 2;
    } else if (strcmp(key, "virtual_mass") == 0) {
      need(1);
      virtual_mass_ = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (virtual_mass_ < 0.0)
        error->all(FLERR, "{}: virtual_mass must be >= 0 (got {})", kStyle, virtual_mass_);
      iarg += 2;
    } else if (strcmp(key, "buoyancy") == 0) {
      need(1);
      if (strcmp(arg[iarg + 1], "yes") == 0)
        buoyancy_ = true;
      else if (strcmp(arg[iarg + 1], "no") == 0)
        buoyancy_ = false;
      else
        error->all(FLERR, "{}: buoyancy must be yes or no (got {})", kStyle, arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(key, "streaming") == 0) {
      need(1);
      if (strcmp(arg[iarg + 1], "aa") == 0)
        streaming_aa_ = true;
      else if (strcmp(arg[iarg + 1], "ab") == 0)
        streaming_aa_ = false;
      else
        error->all(FLERR, "{}: streaming must be aa or ab (got {})", kStyle, arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(key, "read_fluid") == 0) {
      need(1);
      read_fluid_ = arg[iarg + 1];
      iarg += 2;
    } else {
      error->all(FLERR, "{}: unknown keyword {}", kStyle, key);
    }
  }

  vector_flag = 1;
  size_vector = 7;
  global_freq = 1;
  extvector = 0;
  restart_file = 1;
  // per atom: the hydrodynamic force and torque on each sphere of the group (zero for the others)
  peratom_flag = 1;
  size_peratom_cols = 6;
  peratom_freq = 1;
  for (double &d : diagnostics_) d = 0.0;
}

FixLbIbm::~FixLbIbm()
{
  memory->destroy(hydro_);
  if (ghost_cutoff_ > 0.0 && comm->cutghostuser == ghost_cutoff_) comm->cutghostuser = 0.0;
}

int FixLbIbm::setmask()
{
  return POST_FORCE;
}

void FixLbIbm::init()
{
  if (domain->triclinic) error->all(FLERR, "{} requires an orthogonal (not triclinic) box", kStyle);
  if (comm->style != 0) error->all(FLERR, "{} requires comm_style brick", kStyle);
  if (comm->layout == Comm::LAYOUT_TILED)
    error->all(FLERR, "{} requires a brick decomposition", kStyle);

  // a whole number of nodes along each box length
  for (int d = 0; d < 3; d++) {
    const double length = domain->prd[d];
    const double n = length / dx_;
    const double whole = std::round(n);
    if (whole < 1.0 || std::fabs(n - whole) > kWholeTolerance * n) {
      const double below = std::max(1.0, std::floor(n)) * dx_, above = std::ceil(n) * dx_;
      error->all(FLERR,
                 "{}: the box length along {} ({}) is not a whole number of dx = {}; the "
                 "nearest valid lengths are {} and {}",
                 kStyle, "xyz"[d], length, dx_, below, above);
    }
    global_n_[d] = static_cast<int>(whole);
  }

  // lattice units: dt_lb = nevery dt, nu_lb = nu dt_lb / dx^2, tau = 3 nu_lb + 1/2
  dt_lb_ = nevery_ * update->dt;
  const double nu = mu_ / rho_f_;
  const double nu_lb = nu * dt_lb_ / (dx_ * dx_);
  tau_ = nu_lb / D3Q19::cs2 + 0.5;
  if (!(tau_ > 0.5) || !std::isfinite(tau_))
    error->all(FLERR,
               "{}: relaxation time tau = {} must be > 1/2 (nu_lb = {}); increase the time "
               "step or nevery, or decrease dx",
               kStyle, tau_, nu_lb);
  params_ = CollisionParameters::make(op_, tau_, magic_);
  velocity_scale_ = dx_ / dt_lb_;    // LAMMPS velocity per lattice velocity
  force_scale_ = dt_lb_ * dt_lb_ / (rho_f_ * dx_) * force->ftm2v;    // force/volume -> lattice
  for (int d = 0; d < 3; d++) force_lb_[d] = body_force_[d] * force_scale_;
  for (int d = 0; d < 3; d++)
    for (int s = 0; s < 2; s++)
      for (int c = 0; c < 3; c++) wall_lb_[d][s][c] = wall_velocity_[d][s][c] / velocity_scale_;

  if (comm->me == 0) {
    std::string msg = fmt::format(
        "{}: D3Q19 lattice {} x {} x {} nodes, dx = {}, dt_lb = {} ({} MD step(s)), operator {}\n"
        "  tau = {:.6g}, lattice viscosity nu_lb = {:.6g}",
        kStyle, global_n_[0], global_n_[1], global_n_[2], dx_, dt_lb_, nevery_,
        WETLB::LB::operator_name(op_), tau_, nu_lb);
    if (op_ == CollisionOperator::TRT)
      msg += fmt::format(", tau_minus = {:.6g} (magic {})", 1.0 / params_.omega_minus, magic_);
    const int grids = streaming_aa_ ? 1 : 2, bytes = single_precision_ ? 4 : 8;
    msg += fmt::format("\n  streaming {}: {} x 19 {} values per node ({} bytes)",
                       streaming_aa_ ? "aa" : "ab", grids, single_precision_ ? "single" : "double",
                       grids * D3Q19::Q * bytes);
    if (umax_ > 0.0)
      msg += fmt::format("\n  lattice Mach number of umax = {}: {:.4g}", umax_,
                         umax_ / velocity_scale_ / std::sqrt(D3Q19::cs2));
    utils::logmesg(lmp, msg + "\n");
    if (tau_ < kRiskyTau)
      error->warning(FLERR,
                     "{}: tau = {:.4g} is close to 1/2: stable only for smooth flows; "
                     "consider operator regularized or a finer lattice",
                     kStyle, tau_);
    if (umax_ > 0.0 && umax_ / velocity_scale_ / std::sqrt(D3Q19::cs2) > 0.1)
      error->warning(FLERR,
                     "{}: lattice Mach number of umax above 0.1: compressibility errors grow as "
                     "Ma^2; reduce dt_lb (the time step times nevery)",
                     kStyle);
  }
  if (!grid_) {
    build_lattice();
  } else {
    for (int d = 0; d < 3; d++)
      if (grid_built_n_[d] != global_n_[d])
        error->all(FLERR,
                   "{}: the box changed since the lattice was built ({} x {} x {} nodes, "
                   "now {} x {} x {}); define the fix again",
                   kStyle, grid_built_n_[0], grid_built_n_[1], grid_built_n_[2], global_n_[0],
                   global_n_[1], global_n_[2]);
  }

  // the spheres of the group, coupled by the immersed boundary
  gravity_.clear();
  for (int i = 0; i < modify->nfix; i++)
    if (utils::strmatch(modify->fix[i]->style, "^gravity")) gravity_.push_back(modify->fix[i]);
  if (group->count(igroup) > 0 || !pending_inner_.empty()) make_coupler();
  set_ghost_cutoff();
}

// Without a pair style (and a comm_modify cutoff) LAMMPS's communication cutoff is 0, and Comm warns
// that no ghost atoms are made and atoms may get lost. This fix needs no ghost atoms (the coupling
// gathers the owned spheres on every rank), and atoms still migrate to the neighbouring subdomains
// when LAMMPS reneighbors. It sets the cutoff a pair style of touching spheres would have: the largest
// sphere diameter plus the neighbor skin (one dx plus the skin without spheres). Its value is taken
// back when a pair style or the user sets a cutoff, and when the fix is deleted.
void FixLbIbm::set_ghost_cutoff()
{
  if (ghost_cutoff_ > 0.0 && comm->cutghostuser == ghost_cutoff_) comm->cutghostuser = 0.0;
  ghost_cutoff_ = 0.0;
  if (comm->mode != Comm::SINGLE || comm->cutghostuser > 0.0) return;
  if (force->pair && force->pair->cutforce > 0.0) return;
  double rmax = 0.0, all_rmax = 0.0;
  if (atom->radius_flag)
    for (int i = 0; i < atom->nlocal; i++) rmax = std::max(rmax, atom->radius[i]);
  MPI_Allreduce(&rmax, &all_rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  ghost_cutoff_ = std::max(2.0 * all_rmax, dx_) + neighbor->skin;
  comm->cutghostuser = ghost_cutoff_;
}

void FixLbIbm::make_coupler()
{
  if (!atom->sphere_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "{}: the spheres of group {} need atom_style sphere (radius, rmass, omega, "
               "torque); use an empty group for the fluid alone",
               kStyle, group->names[igroup]);
  double rmin = INFINITY, rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      rmin = std::min(rmin, atom->radius[i]);
      rmax = std::max(rmax, atom->radius[i]);
    }
  double all_min, all_max;
  MPI_Allreduce(&rmin, &all_min, 1, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&rmax, &all_max, 1, MPI_DOUBLE, MPI_MAX, world);
  if (std::isfinite(all_min) && 2.0 * all_min < kMinDiameter * dx_)
    error->all(FLERR,
               "{}: a sphere of diameter {} is {:.3g} dx across; the immersed boundary needs at "
               "least {} dx (use a finer lattice)",
               kStyle, 2.0 * all_min, 2.0 * all_min / dx_, kMinDiameter);
  if (std::isfinite(all_min) && 2.0 * all_min < kWarnDiameter * dx_ && comm->me == 0)
    error->warning(FLERR,
                   "{}: the smallest sphere is {:.3g} dx across; below {} dx the drag error "
                   "of the immersed boundary grows beyond a few percent",
                   kStyle, 2.0 * all_min / dx_, kWarnDiameter);
  if (coupler_) return;
  const int halo = ib_options_.kernel == WETLB::IB::DeltaKernel::Roma3 ? 2 : 3;
  int thin = 0, any_thin = 0;
  for (int d = 0; d < 3; d++)
    if (local_n_[d] < halo) thin = 1;
  MPI_Allreduce(&thin, &any_thin, 1, MPI_INT, MPI_MAX, world);
  if (any_thin)
    error->all(FLERR,
               "{}: the immersed boundary needs at least {} lattice nodes per processor along "
               "each dimension; use fewer processors or a finer lattice",
               kStyle, halo);
  const bool periodic[3] = {domain->periodicity[0] != 0, domain->periodicity[1] != 0,
                            domain->periodicity[2] != 0};
  // jumps smaller than 2 % of umax (or 1e-3 in lattice units without umax) are the plastic
  // impulses of resting contact: no impulsive flow for them
  ib_options_.impulse_min = impulse_min_ >= 0.0 ? impulse_min_ / velocity_scale_
      : (umax_ > 0.0 ? 0.02 * umax_ / velocity_scale_ : 1e-3);
  coupler_ = std::make_unique<WETLB::IB::Coupler>(global_n_, periodic, offset_, local_n_,
                                                  ib_options_);
  if (!pending_inner_.empty()) coupler_->previous_inner() = pending_inner_;
  pending_inner_.clear();
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "{}: immersed boundary on the spheres of group {}: kernel {}, {} direct-forcing "
                   "pass(es), markers retracted by {} dx, virtual mass C_v = {}, impulse flow {}, "
                   "buoyancy {}; sphere diameters {:.4g} to {:.4g} dx\n",
                   kStyle, group->names[igroup],
                   ib_options_.kernel == WETLB::IB::DeltaKernel::Roma3 ? "roma3" : "peskin4",
                   ib_options_.iterations, ib_options_.retraction, virtual_mass_,
                   ib_options_.impulse_flow == WETLB::IB::ImpulseFlow::Potential
                       ? fmt::format("potential (out to {} R)", ib_options_.impulse_reach)
                       : (ib_options_.impulse_flow == WETLB::IB::ImpulseFlow::Rigid ? "rigid"
                                                                                  : "forced"),
                   buoyancy_ ? (gravity_.empty() ? "on (no fix gravity)" : "on") : "off",
                   2.0 * all_min / dx_, 2.0 * all_max / dx_);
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

// time spent in the fluid and in the coupling during the run, on rank 0
void FixLbIbm::post_run()
{
  if (comm->me == 0 && lattice_time_ > 0.0)
    utils::logmesg(lmp,
                   "{}: {:.4g} s in lattice steps, of which {:.4g} s in the immersed-boundary "
                   "coupling ({} lattice steps, rank 0)\n",
                   kStyle, lattice_time_, coupling_time_, coupling_steps_);
  if (comm->me == 0 && marker_passes_ > 0)
    utils::logmesg(lmp,
                   "{}: {:.4g} s in {} marker passes of the direct forcing (interpolation and "
                   "spreading, rank 0): {:.4g} us per marker per pass\n",
                   kStyle, pass_time_, marker_passes_, 1e6 * pass_time_ / marker_passes_);
  lattice_time_ = coupling_time_ = pass_time_ = 0.0;
  coupling_steps_ = marker_passes_ = 0;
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

// the velocity window of the coupling, halo() layers, in the order x, y, z like the populations
void FixLbIbm::exchange_window()
{
  for (int d = 0; d < 3; d++) {
    const bool periodic = domain->periodicity[d];
    if (comm->procgrid[d] == 1) {
      if (periodic) coupler_->copy_periodic(d);
      continue;
    }
    const bool lower_edge = !periodic && comm->myloc[d] == 0;
    const bool upper_edge = !periodic && comm->myloc[d] == comm->procgrid[d] - 1;
    const int lower = lower_edge ? MPI_PROC_NULL : comm->procneigh[d][0];
    const int upper = upper_edge ? MPI_PROC_NULL : comm->procneigh[d][1];
    const int n = static_cast<int>(coupler_->face_values(d));
    window_send_.resize(n);
    window_recv_.resize(n);
    coupler_->pack_face(d, +1, window_send_.data());
    MPI_Sendrecv(window_send_.data(), n, MPI_DOUBLE, upper, 2, window_recv_.data(), n, MPI_DOUBLE,
                 lower, 2, world, MPI_STATUS_IGNORE);
    if (!lower_edge) coupler_->unpack_halo(d, -1, window_recv_.data());
    coupler_->pack_face(d, -1, window_send_.data());
    MPI_Sendrecv(window_send_.data(), n, MPI_DOUBLE, lower, 3, window_recv_.data(), n, MPI_DOUBLE,
                 upper, 3, world, MPI_STATUS_IGNORE);
    if (!upper_edge) coupler_->unpack_halo(d, +1, window_recv_.data());
  }
}

// One lattice step of the immersed boundary (see WETLB::IB::Coupler): the force field of this step
// and the loads of every sphere, reduced exactly so that they are the same bits on any number of
// ranks. Loads are converted to LAMMPS units and held until the next lattice step.
void FixLbIbm::couple()
{
  const double start = MPI_Wtime();
  gather_spheres();
  // the velocity changes the collision law's impulses made since the last lattice step (lattice
  // units), taken from its internal fix (every rank holds them all)
  std::map<tagint, std::array<double, 6>> taken;
  taken.swap(pending_jumps_);
  if (auto *collision_source = collision_jumps()) {
    auto &source = *collision_source;
    for (const auto &entry : source) {
      std::array<double, 6> &t = taken[entry.first];
      for (int d = 0; d < 6; d++) t[d] += entry.second[d];
    }
    source.clear();
  }
  std::vector<double> jumps(6 * spheres_.size(), 0.0);
  for (std::size_t s = 0; s < spheres_.size(); s++) {
    auto found = taken.find(spheres_[s].tag);
    if (found == taken.end()) continue;
    for (int d = 0; d < 3; d++) {
      jumps[6 * s + d] = found->second[d] / velocity_scale_;
      jumps[6 * s + 3 + d] = found->second[3 + d] * dt_lb_;
    }
  }
  coupler_->begin(spheres_, *grid_, force_lb_);
  coupler_->impulse_flow(jumps, *grid_);
  for (int it = 0; it < ib_options_.iterations; it++) {
    exchange_window();
    const double pass_start = MPI_Wtime();
    coupler_->iterate(*grid_);
    pass_time_ += MPI_Wtime() - pass_start;
    marker_passes_ += static_cast<bigint>(coupler_->markers());
  }
  coupler_->accumulate();
  auto &sums = coupler_->sums();
  constexpr int L = WETLB::IB::ExactSum::kLimbs;
  limbs_.resize(L * sums.size());
  limbs_sum_.resize(limbs_.size());
  for (std::size_t k = 0; k < sums.size(); k++) sums[k].to_limbs(&limbs_[L * k]);
  MPI_Allreduce(limbs_.data(), limbs_sum_.data(), static_cast<int>(limbs_.size()), MPI_INT64_T,
                MPI_SUM, world);
  for (std::size_t k = 0; k < sums.size(); k++)
    sums[k] = WETLB::IB::ExactSum::from_limbs(&limbs_sum_[L * k]);
  std::vector<double> hforce, htorque;
  coupler_->loads(hforce, htorque, &jumps);
  // lattice force (density x cell volume) to LAMMPS force; torque has one more length dx
  const double fscale = dx_ * dx_ * dx_ / force_scale_, tscale = fscale * dx_;
  // The equation of motion with the virtual-mass stabilization (see apply_loads), run for every
  // sphere on every rank so that its state follows the sphere wherever it migrates.
  loads_.clear();
  const double volume_factor = 4.0 / 3.0 * kPi;
  for (std::size_t s = 0; s < spheres_.size(); s++) {
    const WETLB::IB::Sphere &sp = spheres_[s];
    const double r = sp.radius * dx_, m = sphere_mass_[s];
    const double displaced = rho_f_ * volume_factor * r * r * r;
    const double mv = virtual_mass_ * displaced, inertia = 0.4 * m * r * r,
                 inertia_v = 0.4 * mv * r * r;
    double weight[3], buoyancy[3];
    gravity_on(sphere_mask_[s], m, displaced, weight, buoyancy);
    std::array<double, 12> &l = loads_[sp.tag];
    std::array<double, 6> &a = acceleration_[sp.tag];    // zero for a new sphere
    for (int d = 0; d < 3; d++) {
      l[d] = hforce[3 * s + d] * fscale;
      l[3 + d] = htorque[3 * s + d] * tscale;
      // (m + m_v) a^n = F_hyd + F_g + m_v a^(n-1), in force units (a in velocity / time)
      a[d] = ((l[d] + weight[d] + buoyancy[d]) * force->ftm2v + mv * a[d]) / (m + mv);
      a[3 + d] = (l[3 + d] * force->ftm2v + inertia_v * a[3 + d]) / (inertia + inertia_v);
      // what the integrator must receive on top of the weight fix gravity adds
      l[6 + d] = m * a[d] / force->ftm2v - weight[d];
      l[9 + d] = inertia * a[3 + d] / force->ftm2v;
    }
  }
  coupling_time_ += MPI_Wtime() - start;
  coupling_steps_++;
}

// weight m g and buoyancy -rho_f V g of the fix gravity commands acting on a sphere of this mask
void FixLbIbm::gravity_on(int mask, double mass, double displaced, double weight[3],
                          double buoyancy[3]) const
{
  for (int d = 0; d < 3; d++) weight[d] = buoyancy[d] = 0.0;
  for (Fix *g : gravity_) {
    if (!(mask & g->groupbit)) continue;
    int dim = 0;
    const double *gvec = static_cast<const double *>(g->extract("gvec", dim));
    if (!gvec) continue;
    for (int d = 0; d < 3; d++) {
      weight[d] += mass * gvec[d];
      if (buoyancy_) buoyancy[d] -= displaced * gvec[d];
    }
  }
}

// The loads held from the last lattice step. Explicit coupling is unstable for light spheres: in
// one lattice step the direct forcing drags along a kernel-wide fluid shell whose inertia can exceed
// the sphere's (for rotation already at density ratio ~2 with d = 8 dx). The virtual-mass scheme of
// Schwarz, Kempe & Froehlich (2015, J. Comput. Phys. 281) adds m_v dU/dt to both sides of the
// equation of motion, the right one lagged by a lattice step:
//   (m + m_v) a^n = F_hyd^n + F_g + m_v a^(n-1),    m_v = C_v rho_f V,
// and likewise for rotation with I_v = C_v (2/5) rho_f V R^2; F_g is the weight and buoyancy. The
// lagged term is the acceleration the scheme gave at the previous lattice step (not a difference of
// velocities, which would take the impulses of the collision law for a hydrodynamic acceleration and
// make spheres rebound from a perfectly inelastic impact). Steady motion and constant accelerations
// are exact. The integrator receives m a^n - m g on top of fix gravity's m g; other forces on the
// sphere (none in the paper's scenes) act as they are.
void FixLbIbm::apply_loads()
{
  if (atom->nmax > hydro_nmax_) {
    hydro_nmax_ = atom->nmax;
    memory->destroy(hydro_);
    memory->create(hydro_, hydro_nmax_, 6, "lb/ibm:hydro");
    array_atom = hydro_;
  }
  for (int i = 0; i < atom->nlocal; i++)
    for (int c = 0; c < 6; c++) hydro_[i][c] = 0.0;
  if (!coupler_) return;
  const double volume_factor = 4.0 / 3.0 * kPi;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    auto found = loads_.find(atom->tag[i]);
    if (found == loads_.end()) {
      // no lattice step yet: buoyancy alone
      const double r = atom->radius[i];
      double weight[3], buoyancy[3];
      gravity_on(atom->mask[i], atom->rmass[i], rho_f_ * volume_factor * r * r * r, weight,
                 buoyancy);
      for (int d = 0; d < 3; d++) atom->f[i][d] += buoyancy[d];
      continue;
    }
    const std::array<double, 12> &l = found->second;
    for (int c = 0; c < 6; c++) hydro_[i][c] = l[c];
    for (int d = 0; d < 3; d++) {
      atom->f[i][d] += l[6 + d];
      atom->torque[i][d] += l[9 + d];
    }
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

// density and velocity of an interior node after the last step, with the force of that step
void FixLbIbm::node_state(int i, int j, int k, double &rho, double u[3]) const
{
  if (!grid_->has_force_field()) {
    grid_->node_moments(i, j, k, force_lb_, rho, u);
    return;
  }
  const std::size_t n = grid_->field_index(i, j, k);
  const double f[3] = {force_lb_[0] + grid_->force_field(0)[n],
                       force_lb_[1] + grid_->force_field(1)[n],
                       force_lb_[2] + grid_->force_field(2)[n]};
  grid_->node_moments(i, j, k, f, rho, u);
}

double FixLbIbm::local_mass() const
{
  double m = 0.0;
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++) m += grid_->node_density(i, j, k);
  return m;
}

// NaN or Mach number above the limit: stop with the step and the node
void FixLbIbm::check_state()
{
  struct {
    double value;
    int rank;
  } mine = {0.0, comm->me}, worst;
  int where[3] = {0, 0, 0};
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++) {
        double rho, u[3];
        node_state(i, j, k, rho, u);
        double mach = std::sqrt((u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) / D3Q19::cs2);
        if (!std::isfinite(mach) || !std::isfinite(rho)) mach = INFINITY;
        if (mach > mine.value) {
          mine.value = mach;
          where[0] = i + offset_[0];
          where[1] = j + offset_[1];
          where[2] = k + offset_[2];
        }
      }
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (worst.value > kMachLimit) {
    MPI_Bcast(where, 3, MPI_INT, worst.rank, world);
    const double x[3] = {domain->boxlo[0] + (where[0] + 0.5) * dx_,
                         domain->boxlo[1] + (where[1] + 0.5) * dx_,
                         domain->boxlo[2] + (where[2] + 0.5) * dx_};
    error->all(FLERR,
               "{}: {} at step {} in node ({}, {}, {}) at ({}, {}, {}); reduce the "
               "velocities, the time step or the body force",
               kStyle,
               std::isfinite(worst.value)
                   ? fmt::format("lattice Mach number {:.3g} above {}", worst.value, kMachLimit)
                   : std::string("NaN in the fluid"),
               update->ntimestep, where[0], where[1], where[2], x[0], x[1], x[2]);
  }
}

void FixLbIbm::compute_diagnostics()
{
  if (diagnostics_step_ == update->ntimestep) return;
  diagnostics_step_ = update->ntimestep;
  double sums[5] = {0, 0, 0, 0, 0}, umax = 0.0;    // mass, momentum, kinetic energy
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++) {
        double rho, u[3];
        node_state(i, j, k, rho, u);
        sums[0] += rho;
        for (int d = 0; d < 3; d++) sums[1 + d] += rho * u[d];
        const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        sums[4] += 0.5 * rho * uu;
        umax = std::max(umax, uu);
      }
  double total[5], umax_all;
  MPI_Allreduce(sums, total, 5, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&umax, &umax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  // lattice density 1 is rho_f; a node is a cell of volume dx^3
  const double cell_mass = rho_f_ * dx_ * dx_ * dx_;
  diagnostics_[0] = total[0] / mass0_ - 1.0;
  for (int d = 0; d < 3; d++) diagnostics_[1 + d] = cell_mass * total[1 + d] * velocity_scale_;
  diagnostics_[4] = cell_mass * total[4] * velocity_scale_ * velocity_scale_ * force->mvv2e;
  diagnostics_[5] = std::sqrt(umax_all) * velocity_scale_;
  diagnostics_[6] = std::sqrt(umax_all / D3Q19::cs2);
}

double FixLbIbm::compute_vector(int n)
{
  compute_diagnostics();
  return diagnostics_[n];
}

// "dx": the lattice spacing, "viscosity": the dynamic viscosity mu (distance and viscosity units,
// scalars); read by pair_style wet/stereo and fix wall/wet/stereo for the detection gap and mu fluid
void *FixLbIbm::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "dx") == 0) return &dx_;
  if (strcmp(name, "viscosity") == 0) return &mu_;
  return nullptr;
}

// the velocity changes by the impulses of the wet collision styles not yet taken by a lattice step,
// held by their internal fix WET_STEREO_COLLIDE (Fix::extract "impulse_jumps"); nullptr without it
std::map<tagint, std::array<double, 6>> *FixLbIbm::collision_jumps() const
{
  const int icollide = modify->find_fix(kCollisionFix);
  if (icollide < 0) return nullptr;
  int dim = -1;
  void *jumps = modify->fix[icollide]->extract("impulse_jumps", dim);
  if (!jumps || dim != 0)
    error->all(FLERR, "{}: fix {} does not provide its impulse_jumps", kStyle, kCollisionFix);
  return static_cast<std::map<tagint, std::array<double, 6>> *>(jumps);
}

// VTK XML image data: one piece per rank (.vti) and a .pvti that ParaView opens. A lattice node is a
// VTK cell (the nodes sit at cell centres), so the values are cell data and the image's points are
// the cell corners, from boxlo with spacing dx; velocity and density in LAMMPS units.
void FixLbIbm::write_vtk()
{
  const std::string base = fmt::format("{}.{}", vtk_prefix_, update->ntimestep);
  const double *origin = domain->boxlo;
  auto extent = [&](const int lo[3], const int n[3]) {    // in points: n cells need n + 1
    return fmt::format("{} {} {} {} {} {}", lo[0], lo[0] + n[0], lo[1], lo[1] + n[1], lo[2],
                       lo[2] + n[2]);
  };
  const std::string piece = fmt::format("{}.{}.vti", base, comm->me);
  FILE *fp = fopen(piece.c_str(), "w");
  if (!fp) error->one(FLERR, "{}: cannot open {} for writing", kStyle, piece);
  const std::string ext = extent(offset_, local_n_);
  fmt::print(fp,
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" "
             "byte_order=\"LittleEndian\">\n<ImageData WholeExtent=\"{}\" Origin=\"{} {} {}\" "
             "Spacing=\"{} {} {}\">\n<Piece Extent=\"{}\">\n<CellData Scalars=\"density\" "
             "Vectors=\"velocity\">\n",
             ext, origin[0], origin[1], origin[2], dx_, dx_, dx_, ext);
  std::vector<double> rho_v, vel;
  for (int k = 0; k < local_n_[2]; k++)
    for (int j = 0; j < local_n_[1]; j++)
      for (int i = 0; i < local_n_[0]; i++) {
        double rho, u[3];
        node_state(i, j, k, rho, u);
        rho_v.push_back(rho * rho_f_);
        for (int d = 0; d < 3; d++) vel.push_back(u[d] * velocity_scale_);
      }
  fmt::print(fp, "<DataArray type=\"Float64\" Name=\"density\" format=\"ascii\">\n");
  for (double r : rho_v) fmt::print(fp, "{:.17g}\n", r);
  fmt::print(fp,
             "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" "
             "NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (std::size_t m = 0; m < vel.size(); m += 3)
    fmt::print(fp, "{:.17g} {:.17g} {:.17g}\n", vel[m], vel[m + 1], vel[m + 2]);
  fmt::print(fp, "</DataArray>\n</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n");
  fclose(fp);

  // the .pvti lists every piece with its extent
  std::vector<int> all(6 * comm->nprocs), mine(6);
  for (int d = 0; d < 3; d++) {
    mine[d] = offset_[d];
    mine[3 + d] = local_n_[d];
  }
  MPI_Gather(mine.data(), 6, MPI_INT, all.data(), 6, MPI_INT, 0, world);
  if (comm->me == 0) {
    const std::string name = base + ".pvti";
    FILE *fp = fopen(name.c_str(), "w");
    if (!fp) error->one(FLERR, "{}: cannot open {} for writing", kStyle, name);
    const int zero[3] = {0, 0, 0};
    fmt::print(fp,
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"PImageData\" version=\"0.1\" "
               "byte_order=\"LittleEndian\">\n<PImageData WholeExtent=\"{}\" GhostLevel=\"0\" "
               "Origin=\"{} {} {}\" Spacing=\"{} {} {}\">\n<PCellData Scalars=\"density\" "
               "Vectors=\"velocity\">\n<PDataArray type=\"Float64\" Name=\"density\"/>\n"
               "<PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>\n"
               "</PCellData>\n",
               extent(zero, global_n_), origin[0], origin[1], origin[2], dx_, dx_, dx_);
    for (int p = 0; p < comm->nprocs; p++) {
      const std::string file = fmt::format("{}.{}.vti", base, p);
      const std::size_t slash = file.find_last_of('/');
      fmt::print(fp, "<Piece Extent=\"{}\" Source=\"{}\"/>\n", extent(&all[6 * p], &all[6 * p + 3]),
                 slash == std::string::npos ? file : file.substr(slash + 1));
    }
    fmt::print(fp, "</PImageData>\n</VTKFile>\n");
    fclose(fp);
  }
}

// Restart: every rank writes its populations to FILE.lb.ID.RANK next to the restart file; fix
// lb/ibm ... read_fluid FILE reads them back (same number of ranks and processor grid).
void FixLbIbm::write_restart_file(const char *file)
{
  const std::string name = fmt::format("{}.lb.{}.{}", file, id, comm->me);
  FILE *fp = fopen(name.c_str(), "wb");
  if (!fp) error->one(FLERR, "{}: cannot open {} for writing", kStyle, name);
  // the lattice, the bytes per value, the streaming (1 for AA) and the parity of the AA layout
  const int bytes = static_cast<int>(grid_->bytes_per_value()), aa = streaming_aa_ ? 1 : 0;
  const int header[10] = {comm->nprocs, global_n_[0], global_n_[1], global_n_[2], local_n_[0],
                          local_n_[1],  local_n_[2],  bytes,        aa,           grid_->parity()};
  fwrite(header, sizeof(int), 10, fp);
  fwrite(&lattice_steps_, sizeof(bigint), 1, fp);
  fwrite(&mass0_, sizeof(double), 1, fp);
  fwrite(grid_->state(), grid_->bytes_per_value(), D3Q19::Q * grid_->nodes(), fp);
  // the coupling: the force field of the last step (the diagnostics need it) and, per sphere, the
  // inner-fluid integrals and the held loads
  const int has_field = grid_->has_force_field() ? 1 : 0;
  fwrite(&has_field, sizeof(int), 1, fp);
  if (has_field)
    for (int c = 0; c < 3; c++) fwrite(grid_->force_field(c), sizeof(double), grid_->nodes(), fp);
  std::vector<double> spheres;
  if (coupler_)
    for (const auto &entry : coupler_->previous_inner()) {
      spheres.push_back(static_cast<double>(entry.first));
      for (double v : entry.second) spheres.push_back(v);
      auto held = loads_.find(entry.first);
      for (int d = 0; d < 12; d++) spheres.push_back(held == loads_.end() ? 0.0 : held->second[d]);
      auto a = acceleration_.find(entry.first);
      for (int d = 0; d < 6; d++) spheres.push_back(a == acceleration_.end() ? 0.0 : a->second[d]);
      // impulses not yet seen by a lattice step
      const std::array<double, 6> none{};
      const std::array<double, 6> *jump = &none;
      if (auto *collision_source = collision_jumps()) {
        auto &source = *collision_source;
        auto found = source.find(entry.first);
        if (found != source.end()) jump = &found->second;
      }
      for (int d = 0; d < 6; d++) spheres.push_back((*jump)[d]);
    }
  const int nspheres = static_cast<int>(spheres.size() / kRestartValues);
  fwrite(&nspheres, sizeof(int), 1, fp);
  fwrite(spheres.data(), sizeof(double), spheres.size(), fp);
  fclose(fp);
}

void FixLbIbm::read_fluid_state()
{
  const std::string name = fmt::format("{}.lb.{}.{}", read_fluid_, id, comm->me);
  FILE *fp = fopen(name.c_str(), "rb");
  int ok = fp ? 1 : 0, all_ok = 0;
  MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, world);
  if (!all_ok) {
    if (fp) fclose(fp);
    error->all(FLERR,
               "{}: cannot read the fluid state {}.lb.{}.<rank> (written by write_restart "
               "with the same fix ID and number of ranks)",
               kStyle, read_fluid_, id);
  }
  int header[10];
  utils::sfread(FLERR, header, sizeof(int), 10, fp, name.c_str(), error);
  const int bytes = static_cast<int>(grid_->bytes_per_value()), aa = streaming_aa_ ? 1 : 0;
  const int expected[9] = {comm->nprocs, global_n_[0], global_n_[1],
                           global_n_[2], local_n_[0],  local_n_[1],
                           local_n_[2],  bytes,        aa};
  int match = std::equal(header, header + 9, expected) ? 1 : 0, all_match = 0;
  MPI_Allreduce(&match, &all_match, 1, MPI_INT, MPI_MIN, world);
  if (!all_match) {
    fclose(fp);
    error->all(FLERR,
               "{}: the fluid state in {} was written for another lattice or processor "
               "grid, precision or streaming",
               kStyle, name);
  }
  bigint steps;
  double mass0;
  utils::sfread(FLERR, &steps, sizeof(bigint), 1, fp, name.c_str(), error);
  utils::sfread(FLERR, &mass0, sizeof(double), 1, fp, name.c_str(), error);
  utils::sfread(FLERR, grid_->state(), grid_->bytes_per_value(), D3Q19::Q * grid_->nodes(), fp,
                name.c_str(), error);
  int has_field = 0, nspheres = 0;
  utils::sfread(FLERR, &has_field, sizeof(int), 1, fp, name.c_str(), error);
  if (has_field) {
    grid_->enable_force_field();
    for (int c = 0; c < 3; c++)
      utils::sfread(FLERR, grid_->force_field(c), sizeof(double), grid_->nodes(), fp, name.c_str(),
                    error);
  }
  utils::sfread(FLERR, &nspheres, sizeof(int), 1, fp, name.c_str(), error);
  std::vector<double> spheres(kRestartValues * static_cast<std::size_t>(nspheres));
  utils::sfread(FLERR, spheres.data(), sizeof(double), spheres.size(), fp, name.c_str(), error);
  fclose(fp);
  pending_inner_.clear();
  loads_.clear();
  acceleration_.clear();
  pending_jumps_.clear();
  for (int s = 0; s < nspheres; s++) {
    const double *v = &spheres[kRestartValues * s];
    const tagint tag = static_cast<tagint>(v[0]);
    pending_inner_[tag] = std::vector<double>(v + 1, v + 8);
    std::array<double, 12> &held = loads_[tag];
    for (int d = 0; d < 12; d++) held[d] = v[8 + d];
    std::array<double, 6> &a = acceleration_[tag];
    for (int d = 0; d < 6; d++) a[d] = v[20 + d];
    bool any = false;
    for (int d = 0; d < 6; d++) any |= v[26 + d] != 0.0;
    if (any) {
      std::array<double, 6> &jump = pending_jumps_[tag];
      for (int d = 0; d < 6; d++) jump[d] = v[26 + d];
    }
  }
  grid_->set_parity(header[9]);    // AA: where the layout is in its cycle
  lattice_steps_ = steps;
  mass0_ = mass0;
}

double FixLbIbm::memory_usage()
{
  // the block's populations and its force field (memory_bytes counts both), and the coupler's
  // velocity window and markers
  double bytes = grid_ ? static_cast<double>(grid_->memory_bytes()) : 0.0;
  if (coupler_) bytes += static_cast<double>(coupler_->memory_bytes());
  return bytes;
}
