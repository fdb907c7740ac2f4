/* ----------------------------------------------------------------------
   WETLB - fix lb/ibm: the immersed-boundary coupling of the group's spheres:
   the coupler, the loads with the virtual-mass scheme, gravity and buoyancy, the impulses
------------------------------------------------------------------------- */

#include "fix_lb_ibm.h"
#include "fix_lb_ibm_detail.h"
#include "retraction.h"
#include "stability_map.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "utils.h"
#include "wetlb_host.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mpi.h>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace LAMMPS_NS::LbIbmDetail;

// The communication cutoff. The coupling needs every sphere that acts on a rank's nodes as an
// owned or ghost atom: its markers' kernels reach R + support from the centre, the halo exchange of
// the velocity window is decided from spheres within R + support + halo of a face
// (Coupler::begin), and a jump's impulsive flow reaches impulse_reach R (potential) or R + shell
// (rigid); a block's nodes lie within one dx of its subdomain. The fix raises LAMMPS's ghost
// cutoff to that reach plus the neighbor skin (atoms move up to half the skin between
// reneighborings), and says so in the set-up report. Without spheres and without a pair style the
// cutoff would be 0, and Comm warns that atoms may get lost: then it sets what a pair style of
// touching spheres would have, the largest sphere diameter plus the skin (one dx plus the skin
// without spheres). The user's value comes back when the fix is deleted or redefined; the same
// for the bin size of the atom sort.
void FixLbIbm::release_ghost_cutoff()
{
  if (ghost_cutoff_ > 0.0 && comm->cutghostuser == ghost_cutoff_) comm->cutghostuser = user_cutoff_;
  if (sort_binsize_ > 0.0 && atom->userbinsize == sort_binsize_) atom->userbinsize = 0.0;
  ghost_cutoff_ = sort_binsize_ = 0.0;
}

// in lattice units, from the largest radius of the group (< 0 when the group is empty)
double FixLbIbm::coupling_reach() const
{
  double rmax = 0.0, all_rmax = 0.0;
  int any = 0, all_any = 0;
  if (atom->radius_flag)
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) {
        rmax = std::max(rmax, atom->radius[i]);
        any = 1;
      }
  MPI_Allreduce(&rmax, &all_rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&any, &all_any, 1, MPI_INT, MPI_MAX, world);
  if (!all_any) return -1.0;
  const double r = all_rmax / dx_;
  const int halo = ib_options_.kernel == WETLB::IB::DeltaKernel::Roma3 ? 2 : 3;
  double reach = r + WETLB::IB::kernel_support(ib_options_.kernel) + halo + 1.0;
  if (ib_options_.impulse_flow == WETLB::IB::ImpulseFlow::Potential)
    reach = std::max(reach, ib_options_.impulse_reach * r + 1.0);
  else if (ib_options_.impulse_flow == WETLB::IB::ImpulseFlow::Rigid)
    reach = std::max(reach, r + ib_options_.impulse_shell + 1.0);
  return reach + 1.0;    // the nodes of a block lie within one dx of its subdomain
}

void FixLbIbm::set_ghost_cutoff()
{
  release_ghost_cutoff();
  const double reach = coupling_reach();
  double needed = reach > 0.0 ? reach * dx_ + neighbor->skin : 0.0;
  if (!(force->pair && force->pair->cutforce > 0.0)) {
    double rmax = 0.0, all_rmax = 0.0;
    if (atom->radius_flag)
      for (int i = 0; i < atom->nlocal; i++) rmax = std::max(rmax, atom->radius[i]);
    MPI_Allreduce(&rmax, &all_rmax, 1, MPI_DOUBLE, MPI_MAX, world);
    const double touching = std::max(2.0 * all_rmax, dx_) + neighbor->skin;
    // nor has Atom a bin size for its spatial sort (it warns "No pairwise cutoff or binsize set"
    // and stops sorting): half that cutoff, what a pair style of touching spheres would give
    if (atom->userbinsize == 0.0 && atom->sortfreq > 0) {
      sort_binsize_ = 0.5 * touching;
      atom->userbinsize = sort_binsize_;
    }
    needed = std::max(needed, touching);
  }
  if (reach > 0.0 && comm->mode != Comm::SINGLE)
    error->all(FLERR,
               "{}: the coupled spheres need comm_modify mode single (their ghost cutoff is "
               "{:.4g}, the same for every type)",
               kStyle, needed);
  if (comm->mode != Comm::SINGLE || !(needed > comm->cutghostuser)) return;
  user_cutoff_ = comm->cutghostuser;
  ghost_cutoff_ = needed;
  comm->cutghostuser = ghost_cutoff_;
  if (reach > 0.0 && comm->me == 0)
    utils::logmesg(lmp,
                   "{}: ghost cutoff {:.4g} (the spheres act {:.4g} dx from their centres, plus "
                   "the neighbor skin {:.4g})\n",
                   kStyle, ghost_cutoff_, reach, neighbor->skin);
}

void FixLbIbm::make_coupler()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "{}: the spheres of group {} need atom_style sphere (radius, rmass, omega, "
               "torque); use an empty group for the fluid alone",
               kStyle, group->names[igroup]);
  // smallest and largest radius and density ratio rho_p / rho_f of the group
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) {
      const double r = atom->radius[i];
      const double ratio = r > 0.0 ? atom->rmass[i] / (rho_f_ * 4.0 / 3.0 * kPi * r * r * r) : 0.0;
      lo[0] = std::min(lo[0], r);
      hi[0] = std::max(hi[0], r);
      lo[1] = std::min(lo[1], ratio);
      hi[1] = std::max(hi[1], ratio);
    }
  double all_lo[2], all_hi[2];
  MPI_Allreduce(lo, all_lo, 2, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(hi, all_hi, 2, MPI_DOUBLE, MPI_MAX, world);
  const double all_min = all_lo[0], all_max = all_hi[0];
  ratio_min_ = all_lo[1];
  ratio_max_ = all_hi[1];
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
  if (coupler_) {
    // the markers stay where the first run put them
    if (retraction_calibrated_ && tau_ != calibrated_tau_ && comm->me == 0)
      error->warning(FLERR,
                     "{}: retraction calibrated keeps the retraction of tau = {:.6g}, the first "
                     "run's; tau is now {:.6g} (define the fix again to recalibrate)",
                     kStyle, calibrated_tau_, tau_);
    return;
  }
  coupling_map_note();
  if (retraction_calibrated_) {
    calibrate_retraction();
    const double r_min = all_min / dx_;
    if (!retraction_given_ && std::isfinite(all_min) &&
        r_min - ib_options_.retraction_of(r_min) < kMinShellRadius) {
      // the default on spheres too coarse for the calibrated shell: 0.3 dx, as before the
      // calibration (far below its measured diameters, 7.9-15.9 dx, anyway)
      if (comm->me == 0)
        error->warning(FLERR,
                       "{}: the smallest sphere ({:.3g} dx across) is too coarse for the "
                       "calibrated retraction ({:.3g} dx would leave its markers {:.3g} dx from "
                       "the centre, below {} dx): the default retraction is 0.3 dx here{}",
                       kStyle, 2.0 * r_min, ib_options_.retraction_of(r_min),
                       r_min - ib_options_.retraction_of(r_min), kMinShellRadius,
                       reynolds_ >= 0.0 ? " (the reynolds keyword has no effect)" : "");
      retraction_calibrated_ = false;
      retraction_default_reason_ = "spheres too coarse for the calibrated one";
      ib_options_.retraction = 0.3;
      ib_options_.retraction_slope = 0.0;
      ib_options_.reynolds = ib_options_.reynolds_per_diameter = 0.0;
    } else {
      calibration_warnings(2.0 * all_min / dx_, 2.0 * all_max / dx_);
    }
  }
  // the markers across the centre at least a kernel width (3 dx) apart, as for the smallest sphere
  // with the default retraction
  const double shell = all_min / dx_ - ib_options_.retraction_of(all_min / dx_);
  if (std::isfinite(all_min) && shell < kMinShellRadius)
    error->all(FLERR,
               "{}: the markers of the smallest sphere (diameter {:.3g} dx) retracted by {:.3g} "
               "dx lie on a shell of radius {:.3g} dx, below {} dx: use a finer lattice or a "
               "smaller retraction",
               kStyle, 2.0 * all_min / dx_, ib_options_.retraction_of(all_min / dx_), shell,
               kMinShellRadius);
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
  double window = 1.0;
  for (int d = 0; d < 3; d++) window *= local_n_[d] + 2 * halo;
  int large = window > static_cast<double>(WETLB::IB::Coupler::max_window_nodes()), any_large = 0;
  MPI_Allreduce(&large, &any_large, 1, MPI_INT, MPI_MAX, world);
  if (any_large)
    error->all(FLERR,
               "{}: the immersed boundary takes at most {} lattice nodes per processor (halo "
               "included); use more processors",
               kStyle, WETLB::IB::Coupler::max_window_nodes());
  const bool periodic[3] = {domain->periodicity[0] != 0, domain->periodicity[1] != 0,
                            domain->periodicity[2] != 0};
  // jumps smaller than 2 % of umax (or 1e-3 in lattice units without umax) are the plastic
  // impulses of resting contact: no impulsive flow for them
  ib_options_.impulse_min = impulse_min_ >= 0.0
      ? impulse_min_ / velocity_scale_
      : (umax_ > 0.0 ? 0.02 * umax_ / velocity_scale_ : 1e-3);
  coupler_ =
      std::make_unique<WETLB::IB::Coupler>(global_n_, periodic, offset_, local_n_, ib_options_);
  std::string cv;
  if (virtual_mass_ >= 0.0)
    cv = fmt::format("{}", virtual_mass_);
  else if (default_virtual_mass(ratio_min_) == default_virtual_mass(ratio_max_))
    cv = fmt::format("{:.4g} (from the density ratio)", default_virtual_mass(ratio_min_));
  else
    cv = fmt::format("{:.4g} to {:.4g} (from the density ratios)", default_virtual_mass(ratio_max_),
                     default_virtual_mass(ratio_min_));
  if (comm->me == 0)
    utils::logmesg(
        lmp,
        "{}: immersed boundary on the spheres of group {}: kernel {}, {} direct-forcing "
        "pass(es), markers retracted by {}, virtual mass C_v = {}, impulse flow {}, "
        "buoyancy {}; sphere diameters {:.4g} to {:.4g} dx, density ratios {:.4g} to "
        "{:.4g}\n",
        kStyle, group->names[igroup],
        ib_options_.kernel == WETLB::IB::DeltaKernel::Roma3 ? "roma3" : "peskin4",
        ib_options_.iterations, retraction_note(all_min / dx_, all_max / dx_), cv,
        ib_options_.impulse_flow == WETLB::IB::ImpulseFlow::Potential
            ? fmt::format("potential (out to {} R)", ib_options_.impulse_reach)
            : (ib_options_.impulse_flow == WETLB::IB::ImpulseFlow::Rigid ? "rigid" : "forced"),
        buoyancy_ ? (gravity_.empty() ? "on (no fix gravity)" : "on") : "off", 2.0 * all_min / dx_,
        2.0 * all_max / dx_, ratio_min_, ratio_max_);
}

// The set-up report's verdict of the stability map (doc/stability.md) on the group's spheres: with
// TRT at tau - 1/2 <= kCouplingUnstableTau one sphere diverged when r + C_v (density ratio plus its
// virtual-mass coefficient) was below WETLB::LB::coupling_threshold(d / dx); BGK and the
// regularized operator kept every measured sphere stable at Ma 0.1, as did TRT at tau - 1/2 = 1.
void FixLbIbm::coupling_map_note()
{
  if (op_ != CollisionOperator::TRT) return;
  struct {
    double margin;
    int rank;
  } mine = {INFINITY, comm->me}, worst;
  double which[3] = {0.0, 0.0, 0.0};    // density ratio, diameter in dx, C_v of the worst sphere
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double r = atom->radius[i];
    const double ratio = atom->rmass[i] / (rho_f_ * 4.0 / 3.0 * kPi * r * r * r);
    const double cv = virtual_mass_ >= 0.0 ? virtual_mass_ : default_virtual_mass(ratio);
    const double margin = ratio + cv - WETLB::LB::coupling_threshold(2.0 * r / dx_);
    if (margin < mine.margin) {
      mine.margin = margin;
      which[0] = ratio;
      which[1] = 2.0 * r / dx_;
      which[2] = cv;
    }
  }
  MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  if (!(worst.margin < 0.0)) return;
  MPI_Bcast(which, 3, MPI_DOUBLE, worst.rank, world);
  const double threshold = WETLB::LB::coupling_threshold(which[1]);
  if (comm->me != 0) return;
  if (tau_ - 0.5 <= kCouplingUnstableTau)
    error->warning(FLERR,
                   "{}: stability map (doc/stability.md): with operator trt at tau - 1/2 = {:.3g} "
                   "a sphere of density ratio {:.3g}, d = {:.3g} dx and C_v = {:.3g} has r + C_v = "
                   "{:.3g}, below the {:.3g} measured stable at that diameter: use operator "
                   "regularized or bgk (stable in every measured sphere case), virtual_mass {:.3g} "
                   "or a finer lattice",
                   kStyle, tau_ - 0.5, which[0], which[1], which[2], which[0] + which[2], threshold,
                   threshold - which[0]);
  else if (tau_ - 0.5 < WETLB::LB::kCouplingStableTau)
    utils::logmesg(lmp,
                   "{}: stability map (doc/stability.md): a sphere of density ratio {:.3g}, d = "
                   "{:.3g} dx has r + C_v = {:.3g}, below the {:.3g} TRT needed at tau - 1/2 <= "
                   "{:g}; this tau was not measured\n",
                   kStyle, which[0], which[1], which[0] + which[2], threshold,
                   kCouplingUnstableTau);
}

// One lattice step of the immersed boundary (see WETLB::IB::Coupler) on the spheres this rank holds
// (owned and ghost): the force field of this step, and each sphere's exact sums added up on its
// owner, so that the loads are the same bits on any number of ranks. Loads are converted to LAMMPS
// units and held (per atom) until the next lattice step.
void FixLbIbm::couple()
{
  const double start = MPI_Wtime();
  // the owners' positions, velocities and impulses' changes to their ghosts; the changes the
  // collision law's impulses made since the last lattice step are taken from its internal fix
  // (each rank holds those of its own atoms)
  auto *collision = collision_jumps();
  forward_spheres(collision);
  if (collision) collision->clear();
  gather_spheres();
  std::vector<double> jumps(6 * spheres_.size());
  for (std::size_t s = 0; s < spheres_.size(); s++)
    for (int c = 0; c < 6; c++) jumps[6 * s + c] = ghost_[sphere_atom_[s]][G_JUMP + c];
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
  // each held sphere's partial sums to its owner (reverse communication of the ghosts)
  constexpr int L = WETLB::IB::ExactSum::kLimbs;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++)
    for (int c = 0; c < comm_reverse; c++) limbs_[i][c] = ubuf(static_cast<std::int64_t>(0)).d;
  auto &sums = coupler_->sums();
  std::int64_t limbs[L];
  for (std::size_t s = 0; s < spheres_.size(); s++)
    for (int k = 0; k < WETLB::IB::kSums; k++) {
      sums[WETLB::IB::kSums * s + k].to_limbs(limbs);
      for (int l = 0; l < L; l++) limbs_[sphere_atom_[s]][L * k + l] = ubuf(limbs[l]).d;
    }
  host::reverse_comm(lmp, this);

  // The loads of each owned sphere, and its equation of motion with the virtual-mass
  // stabilization (see apply_loads). Lattice force (density x cell volume) to LAMMPS force; torque
  // has one more length dx.
  const double fscale = dx_ * dx_ * dx_ / force_scale_, tscale = fscale * dx_;
  const double volume_factor = 4.0 / 3.0 * kPi;
  WETLB::IB::ExactSum complete[WETLB::IB::kSums];
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    double *st = state_[i];
    for (int k = 0; k < WETLB::IB::kSums; k++) {
      for (int l = 0; l < L; l++) limbs[l] = ubuf(limbs_[i][L * k + l]).i;
      complete[k] = WETLB::IB::ExactSum::from_limbs(limbs);
    }
    double hforce[3], htorque[3], inner[WETLB::IB::kInnerValues];
    WETLB::IB::sphere_load(complete, st[S_HAS_INNER] != 0.0 ? &st[S_INNER] : nullptr, hforce,
                           htorque, inner);
    for (int e = 0; e < WETLB::IB::kInnerValues; e++) st[S_INNER + e] = inner[e];
    st[S_HAS_INNER] = 1.0;
    const double r = atom->radius[i], m = atom->rmass[i];
    const double displaced = rho_f_ * volume_factor * r * r * r;
    const double cv = virtual_mass_ >= 0.0 ? virtual_mass_ : default_virtual_mass(m / displaced);
    const double mv = cv * displaced, inertia = 0.4 * m * r * r, inertia_v = 0.4 * mv * r * r;
    double weight[3], buoyancy[3];
    gravity_on(atom->mask[i], m, displaced, weight, buoyancy);
    double *l = &st[S_LOADS], *a = &st[S_ACCELERATION];    // a: zero for a new sphere
    for (int d = 0; d < 3; d++) {
      l[d] = hforce[d] * fscale;
      l[3 + d] = htorque[d] * tscale;
      // (m + m_v) a^n = F_hyd + F_g + m_v a^(n-1), in force units (a in velocity / time)
      a[d] = ((l[d] + weight[d] + buoyancy[d]) * force->ftm2v + mv * a[d]) / (m + mv);
      a[3 + d] = (l[3 + d] * force->ftm2v + inertia_v * a[3 + d]) / (inertia + inertia_v);
      // what the integrator must receive on top of the weight fix gravity adds
      l[6 + d] = m * a[d] / force->ftm2v - weight[d];
      l[9 + d] = inertia * a[3 + d] / force->ftm2v;
    }
    st[S_HAS_LOADS] = 1.0;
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
    memory->destroy(fluid_force_);
    memory->create(fluid_force_, hydro_nmax_, 3, "lb/ibm:fluid_force");
  }
  for (int i = 0; i < atom->nlocal; i++) {
    for (int c = 0; c < 6; c++) hydro_[i][c] = 0.0;
    for (int d = 0; d < 3; d++) fluid_force_[i][d] = 0.0;
  }
  if (!coupler_) return;
  const double volume_factor = 4.0 / 3.0 * kPi;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double r = atom->radius[i];
    double weight[3], buoyancy[3];
    gravity_on(atom->mask[i], atom->rmass[i], rho_f_ * volume_factor * r * r * r, weight, buoyancy);
    if (state_[i][S_HAS_LOADS] == 0.0) {
      // no lattice step yet: buoyancy alone
      for (int d = 0; d < 3; d++) atom->f[i][d] += buoyancy[d];
      continue;
    }
    const double *l = &state_[i][S_LOADS];
    for (int c = 0; c < 6; c++) hydro_[i][c] = l[c];
    for (int d = 0; d < 3; d++) {
      fluid_force_[i][d] = l[6 + d] - buoyancy[d];
      atom->f[i][d] += l[6 + d];
      atom->torque[i][d] += l[9 + d];
    }
  }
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

/* ----------------------------------------------------------------------
   retraction calibrated: r_d = r_inf + c dx / d at this run's tau and operator (ib/retraction.h,
   measured by bench/calibrate_radius.py); an ERROR where nothing was measured, a warning outside
   the measured range
------------------------------------------------------------------------- */

void FixLbIbm::calibrate_retraction()
{
  const WETLB::IB::CalibratedRetraction fit = WETLB::IB::calibrated_retraction(op_, tau_);
  if (!fit.available)
    error->all(FLERR,
               "{}: retraction calibrated is measured for the operators trt and regularized "
               "only (operator {}); give the retraction in dx",
               kStyle, WETLB::LB::operator_name(op_));
  ib_options_.retraction = fit.r_inf;
  ib_options_.retraction_slope = fit.c;
  // the sphere Reynolds number: above Stokes flow the calibrated retraction is blended towards
  // the inertial retraction (ib/retraction.h). The reynolds keyword's (one for every sphere),
  // else that of umax (the set-up report's largest expected speed) for each sphere's diameter;
  // with neither, the Stokes fit as measured
  ib_options_.reynolds = reynolds_ >= 0.0 ? reynolds_ : 0.0;
  ib_options_.reynolds_per_diameter = reynolds_ < 0.0 && umax_ > 0.0 ? umax_ * dx_ * rho_f_ / mu_
                                                                     : 0.0;
  calibrated_tau_ = tau_;
}

// the calibrated retraction's warnings: where it was not measured, and without a Reynolds number
void FixLbIbm::calibration_warnings(double d_min, double d_max)
{
  if (comm->me != 0) return;
  if (!WETLB::IB::calibrated_retraction(op_, tau_).in_range)
    error->warning(FLERR,
                   "{}: retraction calibrated: tau = {:.4g} is outside the measured taus of "
                   "operator {}; using the nearest measured one",
                   kStyle, tau_, WETLB::LB::operator_name(op_));
  if (std::isfinite(d_min) &&
      (d_min < WETLB::IB::kCalibratedMinDiameter || d_max > WETLB::IB::kCalibratedMaxDiameter))
    error->warning(FLERR,
                   "{}: retraction calibrated: sphere diameters {:.3g} to {:.3g} dx, measured "
                   "for {} to {} dx; extrapolated in dx / d",
                   kStyle, d_min, d_max, WETLB::IB::kCalibratedMinDiameter,
                   WETLB::IB::kCalibratedMaxDiameter);
  if (std::isfinite(d_min) && reynolds_ < 0.0 && !(umax_ > 0.0))
    error->warning(FLERR,
                   "{}: retraction calibrated{} without umax or reynolds: the Stokes-flow fit "
                   "for every sphere, which settles spheres 6-8 % fast above Re 200; give umax "
                   "or the spheres' Reynolds number (reynolds)",
                   kStyle, retraction_given_ ? "" : " (the default)");
  if (ib_options_.kernel != WETLB::IB::DeltaKernel::Roma3 || ib_options_.iterations != 2)
    error->warning(FLERR,
                   "{}: retraction calibrated is measured with kernel roma3 and 2 direct-forcing "
                   "passes; with one pass the array's drag is 5-11 % below Zick & Homsy's "
                   "(doc/speed_vs_error.md)",
                   kStyle);
}

// the retraction as the set-up report states it (radii in dx)
std::string FixLbIbm::retraction_note(double r_min, double r_max) const
{
  if (!retraction_calibrated_)
    return retraction_given_ ? fmt::format("{} dx", ib_options_.retraction)
                             : fmt::format("{} dx (the default: {})", ib_options_.retraction,
                                           retraction_default_reason_);
  const std::string fit =
      fmt::format("r_d = {:.4f} + {:.4f} dx/d ({}calibrated at tau {:.4g}", ib_options_.retraction,
                  ib_options_.retraction_slope, retraction_given_ ? "" : "the default: ", tau_);
  // blended by the sphere Reynolds number: the weight of the Stokes fit for each end
  const double re_lo = ib_options_.reynolds + ib_options_.reynolds_per_diameter * 2.0 * r_min,
               re_hi = ib_options_.reynolds + ib_options_.reynolds_per_diameter * 2.0 * r_max;
  if (!(re_hi > 0.0))
    return fmt::format("{}: {:.3f} to {:.3f} dx)", fit, ib_options_.retraction_of(r_max),
                       ib_options_.retraction_of(r_min));
  return fmt::format("{}), blended towards {:.3f} to {:.3f} dx (the inertial retraction, {} dx "
                     "from d = {} dx) by the sphere Reynolds number ({} {:.4g} to {:.4g}: weight "
                     "{:.3f} to {:.3f}): {:.3f} to {:.3f} dx",
                     fit, WETLB::IB::inertial_retraction(2.0 * r_max),
                     WETLB::IB::inertial_retraction(2.0 * r_min), WETLB::IB::kInertialRetraction,
                     WETLB::IB::kInertialResolvedDiameter,
                     reynolds_ >= 0.0 ? "reynolds keyword" : "of umax", re_lo, re_hi,
                     WETLB::IB::stokes_weight(re_lo), WETLB::IB::stokes_weight(re_hi),
                     ib_options_.retraction_of(r_max), ib_options_.retraction_of(r_min));
}
