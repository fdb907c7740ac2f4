/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: the keywords of the command and the lattice units (init)
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"
#include "stability_map.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "finite_numeric.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

// fix ID group lb/ibm rho_f mu dx [keyword value ...]
FixLbIbm::FixLbIbm(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nevery_(1), op_(CollisionOperator::TRT), magic_(WETLB::LB::kMagicTRT),
    umax_(0.0), check_every_(1000), vtk_every_(0), shear_wave_(0.0), single_precision_(false),
    streaming_aa_(true), lattice_steps_(0), mass0_(0.0), diagnostics_step_(-1), buoyancy_(true),
    virtual_mass_(-1.0), coupling_time_(0.0), lattice_time_(0.0), pass_time_(0.0), hydro_nmax_(0),
    hydro_(nullptr), fluid_force_(nullptr), coupling_steps_(0), marker_passes_(0)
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
    } else if (strcmp(key, "vtk_precision") == 0) {
      need(1);
      if (strcmp(arg[iarg + 1], "float") == 0)
        vtk_double_ = false;
      else if (strcmp(arg[iarg + 1], "double") == 0)
        vtk_double_ = true;
      else
        error->all(FLERR, "{}: vtk_precision must be float or double (got {})", kStyle,
                   arg[iarg + 1]);
      iarg += 2;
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
      retraction_given_ = true;
      retraction_calibrated_ = strcmp(arg[iarg + 1], "calibrated") == 0;
      if (!retraction_calibrated_)
        ib_options_.retraction = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      ib_options_.retraction_slope = 0.0;
      if (!retraction_calibrated_ && (ib_options_.retraction < 0.0 || ib_options_.retraction > 2.0))
        error->all(FLERR, "{}: retraction must be calibrated or in [0, 2] dx (got {})", kStyle,
                   ib_options_.retraction);
      iarg += 2;
    } else if (strcmp(key, "reynolds") == 0) {
      need(1);
      reynolds_ = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
      if (reynolds_ < 0.0)
        error->all(FLERR, "{}: reynolds must be >= 0 (got {})", kStyle, reynolds_);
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
        error->all(FLERR, "{}: impulse_reach (in sphere radii) must be in [1, 10] (got {})", kStyle,
                   ib_options_.impulse_reach);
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
      // auto: by density ratio (default_virtual_mass), stored as a negative value
      if (strcmp(arg[iarg + 1], "auto") == 0) {
        virtual_mass_ = -1.0;
      } else {
        virtual_mass_ = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
        if (virtual_mass_ < 0.0)
          error->all(FLERR, "{}: virtual_mass must be >= 0 or auto (got {})", kStyle,
                     virtual_mass_);
      }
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
  // the default retraction: calibrated where the calibration was measured (operators trt and
  // regularized, kernel roma3, 2 direct-forcing passes), where it is closer to Zick & Homsy and
  // to the settling spheres' references than 0.3 dx (doc/validation.md); 0.3 dx elsewhere
  if (!retraction_given_)
    retraction_calibrated_ = WETLB::IB::calibrated_retraction(op_, 1.0).available &&
        ib_options_.kernel == WETLB::IB::DeltaKernel::Roma3 && ib_options_.iterations == 2;
  if (reynolds_ >= 0.0 && !retraction_calibrated_)
    error->all(FLERR,
               "{}: reynolds chooses the blend of retraction calibrated; it needs "
               "retraction calibrated ({})",
               kStyle,
               retraction_given_ ? "the retraction is given in dx"
                                 : "the default is 0.3 dx with this operator, kernel or number "
                                   "of passes");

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
  // the coupling's per-atom state (migrates, restarts, zero for created atoms) and its traffic
  restart_peratom = 1;
  create_attribute = 1;
  comm_forward = kGhostValues;
  comm_reverse = WETLB::IB::kSums * WETLB::IB::ExactSum::kLimbs;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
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
    if (umax_ > 0.0) {
      msg += fmt::format("\n  lattice Mach number of umax = {}: {:.4g}", umax_,
                         umax_ / velocity_scale_ / std::sqrt(D3Q19::cs2));
      // umax dx / nu = 3 u_lb / (tau - 1/2): the grid Reynolds number the operator must survive
      msg += fmt::format(", grid Reynolds number {:.3g}",
                         umax_ / velocity_scale_ / (D3Q19::cs2 * (tau_ - 0.5)));
    }
    if (tau_ < kRiskyTau && op_ == CollisionOperator::Regularized)
      msg += "\n  tau close to 1/2 with the regularized operator: stable in the measured scenes "
             "(doc/scenes.md: grid Reynolds numbers up to 54, the 64-sphere scene)";
    std::string map_warning;
    if (umax_ > 0.0) map_warning = taylor_green_map_note(msg);
    utils::logmesg(lmp, msg + "\n");
    if (!map_warning.empty()) error->warning(FLERR, map_warning);
    if (tau_ < kRiskyTau && op_ != CollisionOperator::Regularized)
      error->warning(FLERR,
                     "{}: tau = {:.4g} is close to 1/2: stable only for smooth flows; "
                     "consider operator regularized or bgk, or a finer lattice; {}",
                     kStyle, tau_, time_step_advice());
    if (umax_ > 0.0 && umax_ / velocity_scale_ / std::sqrt(D3Q19::cs2) > 0.1)
      error->warning(FLERR,
                     "{}: lattice Mach number of umax above 0.1: compressibility errors grow as "
                     "Ma^2; reduce dt_lb (the time step times nevery); {}",
                     kStyle, time_step_advice());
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
  if (group->count(igroup) > 0) make_coupler();
  set_ghost_cutoff();
}

// The set-up report's verdict of the Taylor-Green stability map (doc/stability.md) on this run's
// The MD time steps (with this nevery and dx) at which tau >= kRiskyTau and, with umax, the lattice
// Mach number of umax <= 0.1: tau - 1/2 = nu dt_lb / (cs^2 dx^2), Ma = umax dt_lb / (cs dx).
std::string FixLbIbm::time_step_advice() const
{
  const double nu = (tau_ - 0.5) * D3Q19::cs2 * dx_ * dx_ / dt_lb_;    // kinematic viscosity
  const double shortest = (kRiskyTau - 0.5) * D3Q19::cs2 * dx_ * dx_ / nu / nevery_;
  if (umax_ <= 0.0)
    return fmt::format("a time step of at least {:.4g} gives tau {} (this one: {:.4g})", shortest,
                       kRiskyTau, update->dt);
  const double longest = 0.1 * std::sqrt(D3Q19::cs2) * dx_ / umax_ / nevery_;
  if (shortest > longest)
    return fmt::format("no time step gives both tau >= {} (at least {:.4g}) and a Mach number of "
                       "umax <= 0.1 (at most {:.4g}) at dx = {}: use a finer lattice or the "
                       "regularized operator",
                       kRiskyTau, shortest, longest, dx_);
  return fmt::format("a time step between {:.4g} (tau {}) and {:.4g} (Mach number 0.1 at umax = "
                     "{}) fits (this one: {:.4g})",
                     shortest, kRiskyTau, longest, umax_, update->dt);
}

// operator, tau and grid Reynolds number of umax: a note appended to msg, or the text of a warning
// (returned) when the run lies in the measured unstable region or below the map
std::string FixLbIbm::taylor_green_map_note(std::string &msg) const
{
  using WETLB::LB::MapVerdict;
  const double mach = umax_ / velocity_scale_ / std::sqrt(D3Q19::cs2);
  const double grid_re = umax_ / velocity_scale_ / (D3Q19::cs2 * (tau_ - 0.5));
  const auto look = WETLB::LB::taylor_green_lookup(op_, tau_ - 0.5, mach);
  const std::string name = WETLB::LB::operator_name(op_);
  if (look.verdict == MapVerdict::Stable) {
    msg +=
        fmt::format("\n  stability map (doc/stability.md): {} kept a Taylor-Green vortex "
                    "stable at tau - 1/2 = {:g} up to lattice Mach number {:g}; this run "
                    "(tau - 1/2 = {:.3g}, Mach {:.3g}) is inside the measured stable region",
                    name, look.row.tau_minus_half, look.row.largest_stable_mach, tau_ - 0.5, mach);
    return "";
  }
  if (look.verdict == MapVerdict::Between) {
    msg += fmt::format("\n  stability map (doc/stability.md): this tau and Mach number were not "
                       "measured ({} at tau - 1/2 = {:g}: stable up to Mach {:g}{})",
                       name, look.row.tau_minus_half, look.row.largest_stable_mach,
                       std::isfinite(look.row.smallest_unstable_mach)
                           ? fmt::format(", diverged from {:g}", look.row.smallest_unstable_mach)
                           : std::string());
    return "";
  }
  if (look.verdict == MapVerdict::Outside)
    return fmt::format("{}: stability map (doc/stability.md): tau - 1/2 = {:.3g} is below the "
                       "measured range (from {:g})",
                       kStyle, tau_ - 0.5, look.row.tau_minus_half);
  std::string others;
  for (auto other :
       {CollisionOperator::TRT, CollisionOperator::BGK, CollisionOperator::Regularized})
    if (other != op_ &&
        WETLB::LB::taylor_green_lookup(other, tau_ - 0.5, mach).verdict == MapVerdict::Stable)
      others += fmt::format("{}{}", others.empty() ? "" : " or ", WETLB::LB::operator_name(other));
  return fmt::format("{}: stability map (doc/stability.md): operator {} diverged in a "
                     "Taylor-Green vortex at tau - 1/2 = {:g} from lattice Mach number {:g}; this "
                     "run (tau - 1/2 = {:.3g}, Mach {:.3g}, grid Reynolds number {:.3g} of umax) "
                     "is in the measured unstable region: {}",
                     kStyle, name, look.row.tau_minus_half, look.row.smallest_unstable_mach,
                     tau_ - 0.5, mach, grid_re,
                     others.empty() ? std::string("use a larger tau (time step) or a finer lattice")
                                    : "operator " + others + " was stable there");
}
