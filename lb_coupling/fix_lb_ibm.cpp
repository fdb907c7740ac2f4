/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: D3Q19 lattice-Boltzmann fluid on LAMMPS's domain decomposition
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fluid_grid_aa.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using WETLB::LB::CollisionOperator;
using WETLB::LB::CollisionParameters;
using WETLB::LB::D3Q19;
using WETLB::LB::FluidGrid;

static const char *const kStyle = "Fix lb/ibm";

namespace {
// a box length within this relative tolerance of a whole number of dx is accepted
constexpr double kWholeTolerance = 1e-9;
// the lattice Mach number |u| / c_s above which the run stops (compressibility errors ~ Ma^2)
constexpr double kMachLimit = 0.3;
constexpr double kPi = 3.14159265358979323846;
// relaxation times this close to 1/2 are stable only for smooth, slow flows
constexpr double kRiskyTau = 0.51;
const char *const kFaces[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
}    // namespace

// fix ID group lb/ibm rho_f mu dx [keyword value ...]
FixLbIbm::FixLbIbm(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nevery_(1), op_(CollisionOperator::TRT), magic_(WETLB::LB::kMagicTRT),
    umax_(0.0), check_every_(1000), vtk_every_(0), shear_wave_(0.0), single_precision_(false),
    streaming_aa_(true), lattice_steps_(0), mass0_(0.0), diagnostics_step_(-1)
{
  if (narg < 6)
    error->all(FLERR, "Illegal fix lb/ibm command: expected rho_f mu dx [keyword value ...]");
  rho_f_ = utils::numeric(FLERR, arg[3], false, lmp);
  mu_ = utils::numeric(FLERR, arg[4], false, lmp);
  dx_ = utils::numeric(FLERR, arg[5], false, lmp);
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
      magic_ = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (magic_ <= 0.0) error->all(FLERR, "{}: magic must be > 0 (got {})", kStyle, magic_);
      iarg += 2;
    } else if (strcmp(key, "bodyforce") == 0) {
      need(3);
      for (int d = 0; d < 3; d++)
        body_force_[d] = utils::numeric(FLERR, arg[iarg + 1 + d], false, lmp);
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
            utils::numeric(FLERR, arg[iarg + 2 + d], false, lmp);
      if (wall_velocity_[face / 2][face % 2][face / 2] != 0.0)
        error->all(FLERR, "{}: a wall can only move in its own plane ({} has a normal velocity)",
                   kStyle, kFaces[face]);
      iarg += 5;
    } else if (strcmp(key, "umax") == 0) {
      need(1);
      umax_ = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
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
      shear_wave_ = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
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
  for (double &d : diagnostics_) d = 0.0;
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
                     "{}: lattice Mach number of umax above 0.1: compressibility errors "
                     "~Ma^2; use a smaller time step or larger nevery is not the remedy, a smaller "
                     "dt_lb is",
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
}

void FixLbIbm::post_force(int /*vflag*/)
{
  if (update->ntimestep % nevery_) return;
  // the kernel flags a NaN or a Mach number above the limit at every step; the scan that finds the
  // node runs then, or every check steps
  const int flagged = lattice_step() ? 0 : 1;
  int any = 0;
  MPI_Allreduce(&flagged, &any, 1, MPI_INT, MPI_MAX, world);
  if (any || lattice_steps_ % check_every_ == 0) check_state();
  if (vtk_every_ > 0 && lattice_steps_ % vtk_every_ == 0) write_vtk();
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
  if (grid_->exchange_before_step()) exchange_halos();
  const double usq_limit = kMachLimit * kMachLimit * D3Q19::cs2;
  const bool ok = grid_->stream_collide(params_, force_lb_, usq_limit);
  if (grid_->exchange_after_step()) exchange_halos();
  lattice_steps_++;
  return ok;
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
        grid_->node_moments(i, j, k, force_lb_, rho, u);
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
        grid_->node_moments(i, j, k, force_lb_, rho, u);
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
        grid_->node_moments(i, j, k, force_lb_, rho, u);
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
  fclose(fp);
  grid_->set_parity(header[9]);    // AA: where the layout is in its cycle
  lattice_steps_ = steps;
  mass0_ = mass0;
}

double FixLbIbm::memory_usage()
{
  return grid_ ? static_cast<double>(grid_->memory_bytes()) : 0.0;
}
