/* ----------------------------------------------------------------------
   WETLB - internal fix WET_STEREO_COLLIDE: detection (Sec. 2.3) and resolution of wet
   stereomechanical impacts, identical on any number of ranks
------------------------------------------------------------------------- */

#include "fix_wet_stereo_collide.h"
#include "fix_wet_stereo_collide_detail.h"

#include "contact_coloring.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_wall_wet_stereo.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "pair_wet_stereo.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <unordered_map>

using namespace LAMMPS_NS;
using namespace FixConst;
using WETLB::Collision::Body;
using WETLB::Collision::Contact;
using WETLB::Collision::kSphereInertiaFactor;
using WETLB::Collision::SolverContact;
using WETLB::Collision::Vec3;
using namespace LAMMPS_NS::wet_stereo_detail;

namespace {

// spheres overlapping by more than this fraction of the reduced radius at the start of a run are an
// error: the impact law needs separated surfaces
constexpr double kStartOverlapTolerance = 1e-6;

// Contacts closer than the detection gap plus kNearMargin * dt * v_max (v_max the largest surface
// speed of any sphere) join the resolution even if they do not need an impulse yet: an impact can at
// most double the speeds of the two spheres it involves, so these are the contacts that earlier
// impacts of the same step can activate. Resolving them together (e.g. the whole contact network of a
// resting bed) converges in far fewer sweeps than discovering them round by round.
constexpr double kNearMargin = 4.0;

// A contact approaching slower than the forces accelerate it in this many steps is resting: once
// only such contacts are left, they go to shock propagation instead of more Gauss-Seidel passes.
constexpr double kRestingSteps = 4.0;

// gather variable-length double buffers from all ranks onto all ranks
void allgather(MPI_Comm world, int nprocs, const std::vector<double> &mine,
               std::vector<double> &all)
{
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int total = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = total;
    total += counts[p];
  }
  all.resize(total);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                 world);
}
}    // namespace

FixWetStereoCollide::FixWetStereoCollide(LAMMPS *lmp, int narg, char **arg) :
    WetHostFix(lmp, narg, arg), pair_(nullptr), iterations_(WetStereoSettings::kDefaultIterations),
    nmax_(0), vdrift_(nullptr), wdrift_(nullptr), afluid_(nullptr), impacts_total_(0.0),
    energy_total_(0.0), unresolved_total_(0.0), max_overlap_total_(0.0), shock_total_(0.0),
    warned_unresolved_(0), velocity_tolerance_(0.0), resting_velocity_(0.0), up_axis_(2),
    up_sign_(1.0)
{
  vector_flag = 1;
  size_vector = NUM_OUTPUTS;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;    // set_arrays for atoms created during a run (fix pour, deposit)
  comm_forward = host::kVariableFixComm ? kCommValues : 9;
  comm_reverse = host::kVariableFixComm ? kCommValues : 0;
  for (double &s : step_) s = 0.0;
  grow_arrays(atom->nmax);
  atom->add_callback(0);    // Atom::GROW
  atom->add_callback(1);    // Atom::RESTART
}

FixWetStereoCollide::~FixWetStereoCollide()
{
  memory->destroy(vdrift_);
  memory->destroy(wdrift_);
  memory->destroy(afluid_);
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
}

void FixWetStereoCollide::ensure(LAMMPS *lmp)
{
  if (host::find_fix(lmp, kId) < 0) host::add_fix(lmp, host::format("{} all {}", kId, kId));
}

int FixWetStereoCollide::setmask()
{
  return INITIAL_INTEGRATE | END_OF_STEP;
}

namespace {
// LAMMPS fixes that change velocities at the end of a step: after the impulses they would undo the
// resolution (a rescaled velocity may approach again)
constexpr const char *kEndOfStepVelocityFixes[] = {
    "temp/berendsen", "temp/rescale",   "temp/csvr", "temp/csld",
    "momentum",       "momentum/chunk", "heat",      "ehex"};
}    // namespace

void FixWetStereoCollide::init()
{
  gathered_run_ = 0.0;
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    host::all(error, FLERR,
              "Wet stereomechanical collisions require atom attributes radius, rmass, omega "
              "and torque (atom style sphere)");
  if (utils::strmatch(update->integrate_style, "^respa"))
    host::all(error, FLERR, "Wet stereomechanical collisions do not support run_style respa");

  // The impulses make the velocities that the next step's drift, by fix nve/sphere's velocity
  // Verlet, must not close a contact with (drift_velocity): other integrators drift otherwise.
  // fix move prescribes the motion of its atoms (a sphere held on its approach): it is left to
  // the user to release them before they collide
  for (int i = 0; i < modify->nfix; i++) {
    Fix *fix = modify->fix[i];
    if (fix->time_integrate && strcmp(fix->style, "nve/sphere") != 0 &&
        strcmp(fix->style, "move") != 0)
      host::all(error, FLERR,
                "Wet stereomechanical collisions need fix nve/sphere as the time integrator: they "
                "resolve the impacts for its drift of the next step; fix {} (style {}) "
                "integrates otherwise (rigid bodies, thermostats and limited or other "
                "integrators are not supported)",
                fix->id, fix->style);
    // fix freeze zeroes a sphere's force, not the impulses' velocity change: a frozen sphere
    // would need the infinite mass of a wall in the impact law
    if (strcmp(fix->style, "freeze") == 0)
      host::all(error, FLERR,
                "Wet stereomechanical collisions do not support fix freeze (fix {}): an impact "
                "would move the frozen sphere; for a fixed plane use fix wall/wet/stereo",
                fix->id);
  }

  // This fix stays where the first wet style created it. Its end_of_step runs after every
  // post_force of the step, so the impulses see the complete force wherever it is; a fix that
  // changes velocities at the end of the step must come before it.
  const int me = host::find_fix(lmp, kId);
  const std::string where = host::format(
      "the wet stereomechanical impulses (fix {}, created by the first pair_style wet/stereo or "
      "fix wall/wet/stereo command)",
      kId);
  for (int i = me + 1; i < modify->nfix; i++) {
    if (!(modify->fmask[i] & END_OF_STEP)) continue;
    for (const char *style : kEndOfStepVelocityFixes)
      if (strcmp(modify->fix[i]->style, style) == 0)
        host::all(error, FLERR,
                  "Fix {} (style {}) changes velocities at the end of a step after {}: define it "
                  "before that command",
                  modify->fix[i]->id, style, where);
  }
  // The start of a run needs the complete force of the setup too: the impulses are resolved in
  // this fix's setup() if no fix after it adds a force (post_force), else at the start of the
  // first step, before any fix that integrates (initial_integrate) moves the atoms.
  int force_after = -1, integrator_before = -1;
  for (int i = me + 1; i < modify->nfix && force_after < 0; i++)
    if (modify->fmask[i] & POST_FORCE) force_after = i;
  for (int i = 0; i < me && integrator_before < 0; i++)
    if (modify->fmask[i] & INITIAL_INTEGRATE) integrator_before = i;
  if (integrator_before < 0)
    start_ = Start::FirstStep;
  else if (force_after < 0)
    start_ = Start::Setup;
  else
    host::all(error, FLERR,
              "Fix {} (style {}) adds forces after {}, and fix {} (style {}) moves the atoms "
              "before it: the impulses at the start of a run would miss that force. Define the "
              "first pair_style wet/stereo or fix wall/wet/stereo before fix {} or after fix {}",
              modify->fix[force_after]->id, modify->fix[force_after]->style, where,
              modify->fix[integrator_before]->id, modify->fix[integrator_before]->style,
              modify->fix[integrator_before]->id, modify->fix[force_after]->id);
  start_pending_ = false;
}

// Collect the pair and wall models here rather than in init(): fix wall/wet/stereo may be defined
// after this fix and so be initialised after it. A run of no steps changes no velocity: the
// impulses only keep the next step's drift from closing a contact.
void FixWetStereoCollide::setup(int /*vflag*/)
{
  pair_ = dynamic_cast<PairWetStereo *>(force->pair_match("wet/stereo", 1));
  walls_.clear();
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "wall/wet/stereo") == 0)
      walls_.push_back(dynamic_cast<FixWallWetStereo *>(modify->fix[i]));

  models_.assign(1, WETLB::Collision::ImpactModel());
  int iterations = -1;
  if (pair_) {
    models_[0] = pair_->impact_model();
    iterations = std::max(iterations, pair_->user_settings().iterations);
  }
  for (auto wall : walls_) {
    models_.push_back(wall->impact_model());
    iterations = std::max(iterations, wall->user_settings().iterations);
  }
  iterations_ = iterations > 0 ? iterations : WetStereoSettings::kDefaultIterations;
  drop_history_of_renumbered_atoms();
  track_approach_ = false;
  for (const auto &m : models_) track_approach_ |= m.approach_gap != 0.0;
  if (!track_approach_)
    for (int i = 0; i < atom->nlocal; i++) {
      for (History &h : history_[i]) h.has_approach = false;
      prune_history(i);
    }
  // the velocity jumps are kept only for a fluid that takes them every lattice step: without one
  // the map would hold an entry for every sphere that ever had an impulse, for the whole run
  const int ifluid = host::find_fix_by_style_prefix(lmp, "lb/ibm");
  record_jumps_ = ifluid >= 0;
  if (!record_jumps_) impulse_jumps.clear();
  // distributed where the host's communication allows it; WETLB_GATHERED=1 in the environment
  // solves gathered always (the reference of the tests)
  // (rank 0's environment for all); and with comm_style brick only: CommTiled sends each
  // neighbour a message even where a fix has nothing to send
  const char *gathered = getenv("WETLB_GATHERED");
  int distributed = host::kVariableFixComm && host::brick_comm(lmp) &&
      !(gathered && strcmp(gathered, "1") == 0);
  MPI_Bcast(&distributed, 1, MPI_INT, 0, world);
  distributed_ = distributed != 0;
  bool window = false;
  for (const auto &m : models_) window |= m.rebound > 0.0;
  ifluid_ = window ? ifluid : -1;
  if (ifluid_ < 0)
    for (int i = 0; i < atom->nlocal; i++) {
      for (History &h : history_[i]) h.has_window = false;
      prune_history(i);
    }
  if (comm->me == 0) {
    auto describe = [](const WETLB::Collision::ImpactModel &m) {
      return host::format("restitution {}, mu = {}, detection gap = {}", m.law.describe(), m.mu,
                          m.gap_threshold);
    };
    std::string msg = "Wet stereomechanical collisions:";
    if (pair_) msg += "\n  pair_style wet/stereo: " + describe(models_[0]);
    for (std::size_t k = 0; k < walls_.size(); k++)
      msg +=
          host::format("\n  fix {} wall/wet/stereo: {}", walls_[k]->id, describe(models_[1 + k]));
    utils::logmesg(lmp, msg + "\n");
  }

  if (update->nsteps == 0) return;
  if (start_ == Start::Setup)
    resolve(true, update->ntimestep);
  else
    start_pending_ = true;
}

// the impulses of the start of the run, with the complete force of the setup, before the atoms move
void FixWetStereoCollide::initial_integrate(int /*vflag*/)
{
  if (!start_pending_) return;
  start_pending_ = false;
  resolve(true, update->ntimestep - 1);
}

void FixWetStereoCollide::end_of_step()
{
  resolve(false, update->ntimestep);
}

void FixWetStereoCollide::grow_drift_arrays()
{
  if (atom->nmax > nmax_) {
    nmax_ = atom->nmax;
    memory->destroy(vdrift_);
    memory->destroy(wdrift_);
    memory->destroy(afluid_);
    memory->create(vdrift_, nmax_, 3, "wet/stereo:vdrift");
    memory->create(wdrift_, nmax_, 3, "wet/stereo:wdrift");
    memory->create(afluid_, nmax_, 3, "wet/stereo:afluid");
  }
}

// Every candidate contact of this rank's atoms: the pairs of the pair style's neighbor list, each
// once (from the owner of the lower atom ID), then the planes of each wall fix in the order they
// were defined. visit(i, j, key2, n, gap, model) with j < 0 for a wall, key2 the second body's key
// in the contact records (its atom ID, or -(1 + 8 k + p) for plane p of wall fix k, so that walls
// sort before the pairs of the same atom), n the unit normal from atom i to the second body, gap
// the surface separation h0 of Sec. 2.3, model the index into models_.
template <class Visit> void FixWetStereoCollide::for_each_contact(Visit &&visit)
{
  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int *mask = atom->mask;
  if (pair_ && pair_->list) {
    NeighList *list = pair_->list;
    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      const int *jlist = list->firstneigh[i];
      for (int jj = 0; jj < list->numneigh[i]; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        if (tag[i] >= tag[j]) continue;    // each pair once, from the owner of the lower ID
        const Vec3 d(x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]);
        const double dist = d.norm();
        visit(i, j, static_cast<double>(tag[j]), Vec3(d / dist), dist - (radius[i] + radius[j]), 0);
      }
    }
  }
  for (int k = 0; k < static_cast<int>(walls_.size()); k++) {
    const FixWallWetStereo *wall = walls_[k];
    const auto &planes = wall->planes();
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(mask[i] & wall->groupbit)) continue;
      for (int p = 0; p < static_cast<int>(planes.size()); p++) {
        const auto &plane = planes[p];
        // normal from the sphere to the wall; gap = distance to the plane minus R (Sec. 2.3)
        Vec3 n = Vec3::Zero();
        n[plane.dim] = plane.side;
        const double gap = plane.side * (plane.position - x[i][plane.dim]) - radius[i];
        visit(i, -1, -(1.0 + 8.0 * k + p), n, gap, 1 + k);
      }
    }
  }
}

// normal approach velocity C0 of atom i and atom j (a wall if j < 0) from the drift velocities
double FixWetStereoCollide::approach_velocity(int i, int j, const Vec3 &n) const
{
  auto body_of = [&](int a) {
    return Body::sphere(Vec3(vdrift_[a][0], vdrift_[a][1], vdrift_[a][2]),
                        Vec3(wdrift_[a][0], wdrift_[a][1], wdrift_[a][2]), atom->rmass[a],
                        atom->radius[a]);
  };
  const Body bj = j >= 0 ? body_of(j) : Body::wall();
  return WETLB::Collision::contact_velocity(body_of(i), bj, n).dot(n);
}

// Append the contacts of this rank's atoms that need an impulse (Sec. 2.3) or are within near_margin
// of the detection gap, with the states of the atoms involved. A pair is reported by the owner of its
// lower atom ID only. Returns the number of contacts that need an impulse; max_overlap gets the
// largest overlap relative to R* over all candidate pairs.
int FixWetStereoCollide::find_contacts(double near_margin, std::vector<double> &contacts,
                                       std::vector<double> &bodies, double &max_overlap,
                                       std::vector<int> &partners)
{
  const double dt = update->dt;
  double **x = atom->x;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  tagint *tag = atom->tag;
  int *type = atom->type;
  int active = 0;

  auto push_body = [&](int i) {
    const double rec[B_SIZE] = {static_cast<double>(tag[i]),
                                vdrift_[i][0],
                                vdrift_[i][1],
                                vdrift_[i][2],
                                wdrift_[i][0],
                                wdrift_[i][1],
                                wdrift_[i][2],
                                1.0 / rmass[i],
                                radius[i],
                                up_sign_ * x[i][up_axis_]};
    bodies.insert(bodies.end(), rec, rec + B_SIZE);
  };

  for_each_contact([&](int i, int j, double key2, const Vec3 &n, double gap, int model) {
    const double rstar = j >= 0 ? WETLB::Collision::reduced(radius[i], radius[j]) : radius[i];
    if (-gap / rstar > max_overlap) {
      max_overlap = -gap / rstar;
      worst_pair_[0] = tag[i];
      worst_pair_[1] = j >= 0 ? tag[j] : 0;
    }
    const double gap_threshold = models_[model].gap_threshold;
    const bool needs = WETLB::Collision::needs_correction(gap, approach_velocity(i, j, n), dt,
                                                          gap_threshold, velocity_tolerance_);
    active += needs;
    if (!needs && gap >= gap_threshold + near_margin) return;
    const double tag1 = static_cast<double>(tag[i]);
    const History *h = find_history(i, key2);
    const double approach = h && h->has_approach ? h->approach : 0.0;
    const std::array<double, 3> warm = h && h->has_warm ? h->warm : std::array<double, 3>{};
    const FixWallWetStereo *wall = j >= 0 ? nullptr : walls_[model - 1];
    const double e_dry = wall ? wall->e_dry() : pair_->e_dry(type[i], type[j]);
    const double friction = wall ? wall->friction() : pair_->friction(type[i], type[j]);
    const double rec[C_SIZE] = {tag1,     key2,  n.x(),   n.y(),    n.z(),
                                gap,      rstar, e_dry,   friction, static_cast<double>(model),
                                approach, warm[0], warm[1], warm[2]};
    contacts.insert(contacts.end(), rec, rec + C_SIZE);
    partners.push_back(j);
    push_body(i);
    if (j >= 0) push_body(j);
  });
  return active;
}

// v + dt/2 F/m and omega + dt/2 T/I of atom i with fix nve/sphere's arithmetic, so that they are
// bitwise what its next initial_integrate moves the atom with
void FixWetStereoCollide::drift_velocity(LAMMPS *lmp, int i, double v[3], double omega[3])
{
  Atom *atom = lmp->atom;
  const double dtf = 0.5 * lmp->update->dt * lmp->force->ftm2v;
  const double dtfrotate = dtf / kSphereInertiaFactor;
  const double dtfm = dtf / atom->rmass[i];
  const double dtirotate = dtfrotate / (atom->radius[i] * atom->radius[i] * atom->rmass[i]);
  for (int d = 0; d < 3; d++) {
    v[d] = atom->v[i][d] + dtfm * atom->f[i][d];
    omega[d] = atom->omega[i][d] + dtirotate * atom->torque[i][d];
  }
}

double FixWetStereoCollide::approach_gap(const WETLB::Collision::ImpactModel &model, double r1,
                                         double r2) const
{
  return model.approach_gap < 0.0 ? -model.approach_gap * std::min(r1, r2) : model.approach_gap;
}

// Follow the normal approach velocity of the pairs within their approach gap (History): the owner
// of each pair's atom 1 sees it among the candidates of find_contacts (from the drift velocities
// before this step's impulses) and keeps the velocity the pair had when it first came within the
// gap approaching; a pair no longer seen there (separated beyond the gap) is forgotten.
void FixWetStereoCollide::track_approaches()
{
  double *radius = atom->radius;
  const int nlocal = atom->nlocal;
  std::vector<std::vector<char>> seen(nlocal);
  for (int i = 0; i < nlocal; i++) seen[i].assign(history_[i].size(), 0);
  std::vector<std::pair<int, std::pair<double, double>>> fresh;    // atom 1, (key, velocity)
  for_each_contact([&](int i, int j, double key2, const Vec3 &n, double gap, int model) {
    if (models_[model].approach_gap == 0.0 ||
        gap >= approach_gap(models_[model], radius[i], j >= 0 ? radius[j] : radius[i]))
      return;
    for (std::size_t e = 0; e < history_[i].size(); e++)
      if (history_[i][e].key2 == key2 && history_[i][e].has_approach) {
        seen[i][e] = 1;
        return;
      }
    const double velocity = approach_velocity(i, j, n);
    if (velocity > 0.0) fresh.push_back({i, {key2, velocity}});
  });
  for (int i = 0; i < nlocal; i++)
    for (std::size_t e = 0; e < history_[i].size(); e++)
      if (!seen[i][e]) history_[i][e].has_approach = false;
  for (const auto &f : fresh) {
    History &h = history(f.first, f.second.first);
    h.has_approach = true;
    h.approach = f.second.second;
  }
  for (int i = 0; i < nlocal; i++) prune_history(i);
}

// the fluid's acceleration of each local atom in this step, from fix lb/ibm's "fluid_force"
// (zero without a rebound window or before the fluid has given any)
void FixWetStereoCollide::fluid_accelerations()
{
  const int nlocal = atom->nlocal;
  double **fluid = nullptr;
  if (ifluid_ >= 0) {
    int dim = -1;
    fluid = static_cast<double **>(modify->fix[ifluid_]->extract("fluid_force", dim));
    if (fluid && dim != 2)
      host::all(error, FLERR, "Fix {} does not provide its fluid_force", modify->fix[ifluid_]->id);
  }
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < 3; d++)
      afluid_[i][d] = fluid ? fluid[i][d] * force->ftm2v / atom->rmass[i] : 0.0;
}

// The rebound window (see WETLB::Collision::rebound_impulse): every pair within its window gets the
// impulse along n that undoes the normal part of this step's fluid acceleration of the pair. The
// owner of atom 1, which keeps the window (History), reports each such pair (gap, the gap at which
// the window ends, n, impulse, separation speed, inverse masses); every rank applies the reports in
// the order of (atom ID, key) to the drift velocities of its atoms and keeps the velocity jumps for
// the fluid (every rank holds them all). A window ends when the gap reaches its end, the pair stops
// separating, or it is no longer a candidate contact. any_window: whether any rank has a window.
void FixWetStereoCollide::rebound_window(bool any_window)
{
  if (!any_window) return;
  enum {
    R_TAG1,
    R_KEY2,
    R_TAG2,
    R_GAP,
    R_END,
    R_NX,
    R_NY,
    R_NZ,
    R_IMPULSE,
    R_SEPARATION,
    R_INVM1,
    R_INVM2,
    R_ATOM1,
    R_ATOM2,
    R_SIZE
  };
  const double dt = update->dt;
  double *rmass = atom->rmass;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  std::vector<std::vector<char>> reported(nlocal);
  for (int i = 0; i < nlocal; i++) reported[i].assign(history_[i].size(), 0);
  std::vector<double> mine, all;
  for_each_contact([&](int i, int j, double key2, const Vec3 &n, double gap, int) {
    std::size_t e = 0;
    while (e < history_[i].size() && !(history_[i][e].key2 == key2 && history_[i][e].has_window))
      e++;
    if (e == history_[i].size()) return;
    reported[i][e] = 1;
    const double inv1 = 1.0 / rmass[i], inv2 = j >= 0 ? 1.0 / rmass[j] : 0.0;
    const Vec3 a1(afluid_[i][0], afluid_[i][1], afluid_[i][2]);
    const Vec3 a2 = j >= 0 ? Vec3(afluid_[j][0], afluid_[j][1], afluid_[j][2]) : Vec3::Zero();
    const double rec[R_SIZE] = {static_cast<double>(tag[i]),
                                key2,
                                j >= 0 ? static_cast<double>(tag[j]) : 0.0,
                                gap,
                                history_[i][e].window_end,
                                n.x(),
                                n.y(),
                                n.z(),
                                WETLB::Collision::rebound_impulse(inv1, inv2, n, a1, a2, dt),
                                -approach_velocity(i, j, n),
                                inv1,
                                inv2,
                                static_cast<double>(i),
                                static_cast<double>(j)};
    mine.insert(mine.end(), rec, rec + R_SIZE);
  });
  // a window whose pair is no longer a candidate ends
  for (int i = 0; i < nlocal; i++)
    for (std::size_t e = 0; e < history_[i].size(); e++)
      if (!reported[i][e]) history_[i][e].has_window = false;
  // each contact's report once (the first for_each_contact gave), in key order
  std::map<std::pair<double, double>, const double *> reports;
  for (std::size_t r = 0; r < mine.size(); r += R_SIZE)
    reports.emplace(std::make_pair(mine[r + R_TAG1], mine[r + R_KEY2]), &mine[r]);
  std::unordered_map<tagint, int> owned;
  for (int i = 0; i < nlocal; i++) owned[tag[i]] = i;
  // the window's impulse on each body goes to the body's owner (a ghost's through the reverse
  // communication), which adds them in the order of the contacts' keys: the same sums on any
  // number of ranks
  const int nall = nlocal + atom->nghost;
  kicks_.resize(nall);
  for (int a = 0; a < nall; a++) kicks_[a].clear();
  for (const auto &entry : reports) {
    const double *r = entry.second;
    if (r[R_GAP] >= r[R_END] || !(r[R_SEPARATION] > 0.0)) {
      if (History *h = owned_history(owned, r[R_TAG1], r[R_KEY2], false)) h->has_window = false;
      continue;
    }
    const double p = r[R_IMPULSE];
    if (p == 0.0) continue;
    const Vec3 n(r[R_NX], r[R_NY], r[R_NZ]);
    auto give = [&](int a, double scale) {
      const auto own = owned.find(tag[a]);
      if (own != owned.end()) a = own->second;
      const Vec3 dv = scale * p * n;
      kicks_[a].push_back({r[R_TAG1], r[R_KEY2], dv[0], dv[1], dv[2]});
    };
    give(static_cast<int>(r[R_ATOM1]), -r[R_INVM1]);
    if (r[R_TAG2] > 0.0) give(static_cast<int>(r[R_ATOM2]), r[R_INVM2]);
  }
  exchange(CommMode::Kicks, true);
  check_overflow();
  for (int i = 0; i < nlocal; i++) {
    auto &list = kicks_[i];
    std::sort(list.begin(), list.end(), [](const Kick &x, const Kick &y) {
      return x[0] != y[0] ? x[0] < y[0] : x[1] < y[1];
    });
    for (const Kick &k : list) {
      for (int d = 0; d < 3; d++) vdrift_[i][d] += k[2 + d];
      if (record_jumps_) {
        const double change[6] = {k[2], k[3], k[4], 0.0, 0.0, 0.0};
        record_jump(tag[i], change);
      }
    }
  }
  for (int i = 0; i < nlocal; i++) prune_history(i);
}

// After a round of impacts: a rebounding impact (the law gave e > 0, not a plastic impact of shock
// propagation) opens the pair's rebound window, from its gap at the impact over the model's rise
// in diameters of the smaller sphere.
void FixWetStereoCollide::open_rebound_windows(
    const std::vector<WETLB::Collision::ResolvedImpact> &impacts,
    const std::unordered_map<tagint, int> &owned,
    const std::function<const double *(int)> &record_of,
    const std::function<double(double)> &radius_of)
{
  if (ifluid_ < 0) return;
  for (const auto &impact : impacts) {
    const double *r = record_of(impact.contact);
    const double rise = models_[static_cast<int>(r[C_MODEL])].rebound;
    if (impact.shock || !(impact.impact.restitution > 0.0) || !(rise > 0.0)) continue;
    History *h = owned_history(owned, r[C_TAG1], r[C_KEY2], true);
    if (!h) continue;    // kept by the owner of atom 1
    double radius = radius_of(r[C_TAG1]);
    if (r[C_KEY2] > 0.0) radius = std::min(radius, radius_of(r[C_KEY2]));
    h->has_window = true;
    h->window_end = r[C_GAP] + rise * 2.0 * radius;
  }
}

// the options of this step's solve: pass order, heights for shock propagation
WETLB::Collision::SolverOptions FixWetStereoCollide::solver_options(
    const std::vector<int> &order, const std::vector<double> &heights) const
{
  WETLB::Collision::SolverOptions options;
  options.order = &order;
  options.dt = update->dt;
  options.max_sweeps = iterations_;
  options.velocity_tolerance = velocity_tolerance_;
  options.heights = &heights;
  options.resting_velocity = resting_velocity_;
  options.closed_gap = resting_velocity_ * update->dt;
  return options;
}

void FixWetStereoCollide::resolve(bool check_overlap, bigint step)
{
  for (double &s : step_) s = 0.0;
  rows_.clear();
  resolved_step_ = step;
  sphere_impacts_.assign(atom->nlocal, 0);
  if (!pair_ && walls_.empty()) return;

  grow_drift_arrays();
  const int nlocal = atom->nlocal;
  double **v = atom->v;
  double **omega = atom->omega;
  double **f = atom->f;
  double *rmass = atom->rmass;
  double *radius = atom->radius;
  tagint *tag = atom->tag;

  // drift velocities: what fix nve/sphere will move the atoms with in the next step
  for (int i = 0; i < nlocal; i++) drift_velocity(lmp, i, vdrift_[i], wdrift_[i]);
  std::vector<double> v0(3 * nlocal), w0(3 * nlocal);
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < 3; d++) {
      v0[3 * i + d] = vdrift_[i][d];
      w0[3 * i + d] = wdrift_[i][d];
    }

  double vmax_local = 0.0, vmax = 0.0;
  for (int i = 0; i < nlocal; i++) {
    const double vi = sqrt(vdrift_[i][0] * vdrift_[i][0] + vdrift_[i][1] * vdrift_[i][1] +
                           vdrift_[i][2] * vdrift_[i][2]);
    const double wi = sqrt(wdrift_[i][0] * wdrift_[i][0] + wdrift_[i][1] * wdrift_[i][1] +
                           wdrift_[i][2] * wdrift_[i][2]);
    vmax_local = MAX(vmax_local, vi + radius[i] * wi);
  }

  // "up" for shock propagation: against the largest component of the mean acceleration (gravity);
  // an axis, not a direction, so that the order of heights is exact on any number of ranks
  // and the resting speed: what the forces add to an approach in kRestingSteps steps
  double acc_local[4] = {0.0, 0.0, 0.0, 0.0}, acc[4];
  for (int i = 0; i < nlocal; i++) {
    for (int d = 0; d < 3; d++) acc_local[d] += f[i][d] / rmass[i];
    acc_local[3] = MAX(acc_local[3],
                       sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]) / rmass[i]);
  }
  // and the spheres against the radius the pair style's neighbor cutoff covers (fix adapt of
  // the diameter, an inserting fix with larger spheres than it announced): the ratio's maximum
  // and whether any rank keeps a rebound window
  double most[4] = {acc_local[3], 0.0, 0.0, vmax_local}, most_all[4];
  if (pair_)
    for (int i = 0; i < nlocal; i++)
      most[1] = MAX(most[1], radius[i] / pair_->max_radius(atom->type[i]));
  if (ifluid_ >= 0)
    for (int i = 0; i < nlocal; i++)
      for (const History &h : history_[i]) most[2] = MAX(most[2], h.has_window ? 1.0 : 0.0);
  MPI_Allreduce(acc_local, acc, 3, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(most, most_all, 4, MPI_DOUBLE, MPI_MAX, world);
  const bool any_window = most_all[2] > 0.0;
  vmax = most_all[3];
  // The scale of the step's speeds: the fastest surface speed, or what the forces add in a step if
  // that is more (a bed at rest at the start of a run that continues the last: its impulses are in
  // the velocities, and relative to their round-off every contact would approach). One resting
  // tolerance for the whole step, in detection and resolution alike.
  const double scale = std::max(vmax, update->dt * force->ftm2v * most_all[0]);
  const double near_margin = kNearMargin * update->dt * scale;
  velocity_tolerance_ = WETLB::Collision::kRestingVelocityTolerance * scale;
  acc[3] = most_all[0];
  if (most_all[1] > 1.0)
    host::all(error, FLERR,
              "Wet stereomechanical collisions: at step {} a sphere's radius is {:.6g} times the "
              "largest of its type at the start of the run, which the neighbor cutoff of "
              "pair_style wet/stereo covers; its contacts could be missed. A diameter that grows "
              "(fix adapt) needs a new run after the change",
              update->ntimestep, most_all[1]);
  resting_velocity_ = kRestingSteps * update->dt * force->ftm2v * acc[3];
  up_axis_ = 2;
  up_sign_ = 1.0;
  if (fabs(acc[0]) > 0.0 || fabs(acc[1]) > 0.0 || fabs(acc[2]) > 0.0) {
    int d = 0;
    for (int k = 1; k < 3; k++)
      if (fabs(acc[k]) > fabs(acc[d])) d = k;
    up_axis_ = d;
    up_sign_ = acc[d] < 0.0 ? 1.0 : -1.0;
  }

  fluid_accelerations();
  if (track_approach_ || any_window) host::forward_comm(lmp, this);
  if (track_approach_) track_approaches();
  // the windows take each step's fluid force once: not again at the start of a run, whose step
  // the end of the last one (or the run before a restart file) has already seen
  if (!check_overlap) rebound_window(any_window);

  std::unordered_map<tagint, int> owned;    // atom ID -> local index, built when first needed
  std::vector<double> my_contacts, my_bodies, all_contacts, all_bodies;
  std::vector<int> my_partners;
  double max_overlap = -INFINITY;

  for (int round = 1;; round++) {
    host::forward_comm(lmp, this);
    my_contacts.clear();
    my_bodies.clear();
    my_partners.clear();
    double overlap = -INFINITY;
    const int nfound = find_contacts(near_margin, my_contacts, my_bodies, overlap, my_partners);
    if (round == 1) {
      struct {
        double value;
        int rank;
      } mine = {overlap, comm->me}, worst;
      MPI_Allreduce(&mine, &worst, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
      max_overlap = worst.value;
      if (check_overlap && max_overlap > kStartOverlapTolerance) {
        tagint pair[2] = {worst_pair_[0], worst_pair_[1]};
        MPI_Bcast(pair, 2, MPI_LMP_TAGINT, worst.rank, world);
        const std::string what = pair[1] > 0
            ? host::format("atoms {} and {} overlap", pair[0], pair[1])
            : host::format("atom {} crosses a wall of fix wall/wet/stereo", pair[0]);
        host::all(error, FLERR,
                  "Wet stereomechanical collisions: {} by {:.3g} of the reduced radius at "
                  "the start of the run; the impact law needs separated surfaces (remove the "
                  "overlap, e.g. with delete_atoms overlap, or move the wall)",
                  what, max_overlap);
      }
    }
    int ntotal = 0;
    MPI_Allreduce(&nfound, &ntotal, 1, MPI_INT, MPI_SUM, world);
    // the resting impulses of the last step are in the contact records now; this step's replace
    // them. At the start of a run that continues the last one (the impulses of its last step are
    // in the velocities: nothing to resolve) they stay for its first step, as in one long run.
    if (round == 1 && (ntotal > 0 || !check_overlap))
      for (int i = 0; i < nlocal; i++)
        for (History &h : history_[i]) h.has_warm = false;
    if (ntotal == 0) break;
    if (round > iterations_) {
      step_[UNRESOLVED_STEP] += ntotal;
      break;
    }
    step_[ROUNDS_STEP] = round;
    if (owned.empty())
      for (int i = 0; i < nlocal; i++) owned[tag[i]] = i;

    // distributed unless the last round needed the shock-propagation pass (a landing, which
    // would solve each round twice): then gathered until a round solves without it. Either
    // gives the serial solve's bits, so the choice changes nothing but the cost.
    if (distributed_ && !shock_last_) {
      bool more = false;
      if (distributed_round(my_contacts, my_partners, round, owned, more)) {
        if (!more) break;
        continue;
      }
    }

    gathered_run_ += 1.0;
    allgather(world, comm->nprocs, my_contacts, all_contacts);
    allgather(world, comm->nprocs, my_bodies, all_bodies);

    // the same global problem on every rank: bodies in order of atom ID, contacts by (ID, key)
    std::map<tagint, int> index;
    for (size_t b = 0; b < all_bodies.size(); b += B_SIZE)
      index.emplace(static_cast<tagint>(all_bodies[b + B_TAG]), static_cast<int>(b));
    Vec3 up = Vec3::Zero();
    up[up_axis_] = up_sign_;
    std::vector<Body> bodies;
    std::vector<double> heights;
    std::vector<tagint> body_tag;
    std::map<tagint, int> slot;
    for (const auto &entry : index) {
      const double *r = &all_bodies[entry.second];
      Body b;
      b.v = Vec3(r[B_VX], r[B_VY], r[B_VZ]);
      b.omega = Vec3(r[B_WX], r[B_WY], r[B_WZ]);
      b.inv_mass = r[B_INVM];
      b.radius = r[B_RAD];
      slot[entry.first] = static_cast<int>(bodies.size());
      bodies.push_back(b);
      heights.push_back(r[B_HEIGHT]);
      body_tag.push_back(entry.first);
    }
    const int ncontacts = static_cast<int>(all_contacts.size() / C_SIZE);
    std::vector<int> order(ncontacts);
    for (int c = 0; c < ncontacts; c++) order[c] = c;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const double *ra = &all_contacts[a * C_SIZE], *rb = &all_contacts[b * C_SIZE];
      if (ra[C_TAG1] != rb[C_TAG1]) return ra[C_TAG1] < rb[C_TAG1];
      return ra[C_KEY2] < rb[C_KEY2];
    });
    std::vector<SolverContact> contacts(ncontacts);
    for (int c = 0; c < ncontacts; c++) {
      const double *r = &all_contacts[order[c] * C_SIZE];
      contacts[c] = solver_contact(r, slot[static_cast<tagint>(r[C_TAG1])],
                                   r[C_KEY2] > 0.0 ? slot[static_cast<tagint>(r[C_KEY2])] : -1,
                                   models_, round == 1);
    }

    // the passes in the colour order of the contacts' keys (contact_coloring.h), which does not
    // depend on how the bodies are distributed over the ranks
    std::vector<WETLB::Collision::ContactKey> keys(ncontacts);
    std::vector<std::array<int, 2>> ends(ncontacts);
    for (int c = 0; c < ncontacts; c++) {
      const double *r = &all_contacts[order[c] * C_SIZE];
      keys[c] = {static_cast<std::int64_t>(r[C_TAG1]), static_cast<std::int64_t>(r[C_KEY2])};
      ends[c] = {contacts[c].body1, contacts[c].body2};
    }
    const std::vector<int> pass_order = WETLB::Collision::colored_order(
        WETLB::Collision::color_contacts(keys, ends, static_cast<int>(bodies.size())), keys);

    WETLB::Collision::SolverOptions options = solver_options(pass_order, heights);
    options.up = up;
    const auto result = WETLB::Collision::resolve_contacts(bodies, contacts, options);
    step_[IMPACTS_STEP] += result.impacts.size();
    step_[SHOCK_STEP] += result.shock_propagation;
    shock_last_ = result.shock_propagation;
    step_[SWEEPS_STEP] += result.sweeps + result.resting_sweeps;

    // the resting impulses of this step, summed over its rounds, kept by the owner of atom 1
    for (std::size_t c = 0; c < result.resting_impulse.size(); c++) {
      const Vec3 &p = result.resting_impulse[c];
      if (p.isZero(0.0)) continue;
      const double *r = &all_contacts[order[c] * C_SIZE];
      History *h = owned_history(owned, r[C_TAG1], r[C_KEY2], true);
      if (!h) continue;
      if (!h->has_warm) h->warm = {0.0, 0.0, 0.0};
      h->has_warm = true;
      for (int d = 0; d < 3; d++) h->warm[d] += p[d];
    }
    open_rebound_windows(
        result.impacts, owned, [&](int c) { return &all_contacts[order[c] * C_SIZE]; },
        [&](double t) { return all_bodies[index.at(static_cast<tagint>(t)) + B_RAD]; });

    // a pair that had its impact approaches anew from the velocity it has then
    for (const auto &impact : result.impacts) {
      const double *r = &all_contacts[order[impact.contact] * C_SIZE];
      if (History *h = owned_history(owned, r[C_TAG1], r[C_KEY2], false)) h->has_approach = false;
    }
    for (const auto &impact : result.impacts) {
      const double *r = &all_contacts[order[impact.contact] * C_SIZE];
      if (r[C_KEY2] > 0.0) {
        const auto other = owned.find(static_cast<tagint>(r[C_KEY2]));
        if (other != owned.end()) sphere_impacts_[other->second]++;
      }
      const auto it = owned.find(static_cast<tagint>(r[C_TAG1]));
      if (it == owned.end()) continue;    // reported by the owner of atom 1
      sphere_impacts_[it->second]++;
      const auto &imp = impact.impact;
      rows_.push_back(ImpactRow{
          r[C_TAG1], r[C_KEY2] > 0.0 ? r[C_KEY2] : 0.0, imp.stokes, imp.restitution,
          static_cast<double>(imp.regime), imp.normal_impulse, imp.tangential_impulse,
          imp.reference_velocity > 0.0 ? imp.reference_velocity : imp.normal_approach_velocity,
          atom->mask[it->second]});
    }
    WETLB::Collision::LongSum energy;    // as the distributed solve sums it (reduce_energy)
    for (size_t b = 0; b < bodies.size(); b++) {
      const double *r = &all_bodies[index[body_tag[b]]];
      const double change[6] = {bodies[b].v[0] - r[B_VX],     bodies[b].v[1] - r[B_VY],
                                bodies[b].v[2] - r[B_VZ],     bodies[b].omega[0] - r[B_WX],
                                bodies[b].omega[1] - r[B_WY], bodies[b].omega[2] - r[B_WZ]};
      const auto it = owned.find(body_tag[b]);
      if (it == owned.end()) continue;
      Body start;
      start.v = Vec3(r[B_VX], r[B_VY], r[B_VZ]);
      start.omega = Vec3(r[B_WX], r[B_WY], r[B_WZ]);
      start.inv_mass = r[B_INVM];
      start.radius = r[B_RAD];
      if (start.v != bodies[b].v || start.omega != bodies[b].omega)
        energy.add(start.kinetic_energy() - bodies[b].kinetic_energy());
      if (record_jumps_) record_jump(body_tag[b], change);
      const int i = it->second;
      for (int d = 0; d < 3; d++) {
        vdrift_[i][d] = bodies[b].v[d];
        wdrift_[i][d] = bodies[b].omega[d];
      }
    }
    std::int64_t none = 0;
    step_[ENERGY_STEP] += reduce_energy(energy, none) * force->mvv2e;
    if (result.impacts.empty()) break;    // only resting contacts within tolerance were left
  }

  int most_entries = 0;
  for (int i = 0; i < nlocal; i++) {
    prune_history(i);
    most_entries = std::max(most_entries, static_cast<int>(history_[i].size()));
  }
  host::exchange_size(this, kHistoryHeader + kHistoryValues * most_entries + kJumpValues);

  // the impulses change v and omega by as much as they changed the drift velocities
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < 3; d++) {
      v[i][d] += vdrift_[i][d] - v0[3 * i + d];
      omega[i][d] += wdrift_[i][d] - w0[3 * i + d];
    }

  step_[MAX_OVERLAP] = std::max(0.0, max_overlap);
  impacts_total_ += step_[IMPACTS_STEP];
  energy_total_ += step_[ENERGY_STEP];
  unresolved_total_ += step_[UNRESOLVED_STEP];
  shock_total_ += step_[SHOCK_STEP];
  max_overlap_total_ = std::max(max_overlap_total_, step_[MAX_OVERLAP]);
  if (step_[UNRESOLVED_STEP] > 0 && comm->me == 0) {
    const auto total = static_cast<bigint>(unresolved_total_);
    if (total >= 2 * warned_unresolved_ || warned_unresolved_ == 0) {
      host::warning(error, FLERR,
                    "Wet stereomechanical collisions: {} contact(s) still approaching after "
                    "{} iterations at step {} ({} so far); raise the iterations keyword",
                    static_cast<bigint>(step_[UNRESOLVED_STEP]), iterations_, update->ntimestep,
                    total);
      warned_unresolved_ = std::max<bigint>(1, total);
    }
  }
}

// the last resolution's figures; the totals as they stand (restored from a restart file before the
// first resolution of a run)
double FixWetStereoCollide::compute_vector(int n)
{
  switch (n) {
    case IMPACTS_TOTAL:
      return impacts_total_;
    case ENERGY_TOTAL:
      return energy_total_;
    case UNRESOLVED_TOTAL:
      return unresolved_total_;
    case MAX_OVERLAP_TOTAL:
      return max_overlap_total_;
    case SHOCK_TOTAL:
      return shock_total_;
    case GATHERED_RUN:
      return gathered_run_;
    default:
      return step_[n];
  }
}

// The global restart data: kRestartLayout, then the totals. The contact history is saved with the
// atoms (pack_restart). Files of earlier layouts held it here, every rank's: the totals (the first
// of them >= 0: no layout value), then the approach velocities: count, (atom ID, key, velocity)
// each; the open rebound windows: count, (atom ID, key, gap at which it ends) each; and with
// layout -2 the resting impulses of the last step: count, (atom ID, key, impulse x, y, z) each.
static constexpr double kRestartLayout = -3.0;

void FixWetStereoCollide::write_restart(FILE *fp)
{
  const double list[] = {kRestartLayout, impacts_total_,     energy_total_,
                         unresolved_total_, max_overlap_total_, shock_total_};
  if (comm->me == 0) {
    int size = static_cast<int>(sizeof(list));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), sizeof(list) / sizeof(double), fp);
  }
}

void FixWetStereoCollide::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  const double layout = list[0] < 0.0 ? list[0] : 0.0;
  if (layout < 0.0) list++;
  impacts_total_ = list[0];
  energy_total_ = list[1];
  unresolved_total_ = list[2];
  max_overlap_total_ = list[3];
  shock_total_ = list[4];
  if (layout == kRestartLayout) return;
  // an earlier layout: each entry goes to the history of its atom 1, where this rank owns it
  std::unordered_map<tagint, int> owned;
  for (int i = 0; i < atom->nlocal; i++) owned[atom->tag[i]] = i;
  auto entry = [&](double tag1, double key2) { return owned_history(owned, tag1, key2, true); };
  const auto count = static_cast<std::size_t>(list[5]);
  for (std::size_t k = 0; k < count; k++)
    if (History *h = entry(list[6 + 3 * k], list[7 + 3 * k])) {
      h->has_approach = true;
      h->approach = list[8 + 3 * k];
    }
  const double *windows = list + 6 + 3 * count;
  const auto nwindows = static_cast<std::size_t>(windows[0]);
  for (std::size_t k = 0; k < nwindows; k++)
    if (History *h = entry(windows[1 + 3 * k], windows[2 + 3 * k])) {
      h->has_window = true;
      h->window_end = windows[3 + 3 * k];
    }
  if (layout != -2.0) return;
  const double *resting = windows + 1 + 3 * nwindows;
  const auto nresting = static_cast<std::size_t>(resting[0]);
  for (std::size_t k = 0; k < nresting; k++) {
    const double *e = resting + 1 + 5 * k;
    if (History *h = entry(e[0], e[1])) {
      h->has_warm = true;
      h->warm = {e[2], e[3], e[4]};
    }
  }
}

// ---- the contact history, per atom (History)

const FixWetStereoCollide::History *FixWetStereoCollide::find_history(int i, double key2) const
{
  for (const History &h : history_[i])
    if (h.key2 == key2) return &h;
  return nullptr;
}

FixWetStereoCollide::History &FixWetStereoCollide::history(int i, double key2)
{
  for (History &h : history_[i])
    if (h.key2 == key2) return h;
  history_[i].emplace_back();
  history_[i].back().key2 = key2;
  return history_[i].back();
}

FixWetStereoCollide::History *FixWetStereoCollide::owned_history(
    const std::unordered_map<tagint, int> &owned, double tag1, double key2, bool add)
{
  const auto it = owned.find(static_cast<tagint>(tag1));
  if (it == owned.end()) return nullptr;
  if (add) return &history(it->second, key2);
  for (History &h : history_[it->second])
    if (h.key2 == key2) return &h;
  return nullptr;
}

void FixWetStereoCollide::prune_history(int i)
{
  auto &list = history_[i];
  list.erase(std::remove_if(list.begin(), list.end(), [](const History &h) { return h.empty(); }),
             list.end());
}

// Each atom's ID at the end of a run (IDs do not change within one), so that atoms inserted during
// a run (fix pour, fix deposit) are noted too
void FixWetStereoCollide::post_run()
{
  for (int i = 0; i < atom->nlocal; i++) history_owner_[i] = static_cast<double>(atom->tag[i]);
}

// The entries are keyed by atom IDs: if any ID was reassigned since the last setup or run
// (delete_atoms compress yes, reset_atoms id), the keys name other atoms, so every rank drops the
// whole history (a warm start, an approach velocity or a rebound window applied to another pair
// would be wrong physics; dropping them only loses the approach velocity of a pair closing in at
// that moment, which then counts from its next approach). Any atom's ID counts, not only those of
// the atoms that keep entries: the keys name partners. An atom created between runs (0) has no
// entries, and no entry names it unless it took the ID of a deleted atom whose partner still holds
// that atom's entry (not detected).
void FixWetStereoCollide::drop_history_of_renumbered_atoms()
{
  int renumbered = 0, any = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const double id = static_cast<double>(atom->tag[i]);
    if (history_owner_[i] != 0.0 && history_owner_[i] != id) renumbered = 1;
    history_owner_[i] = id;
  }
  MPI_Allreduce(&renumbered, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;
  for (int i = 0; i < atom->nlocal; i++) history_[i].clear();
  impulse_jumps.clear();    // keyed by atom ID too: a fluid would give a jump to another sphere
  if (comm->me == 0)
    error->warning(FLERR,
                   "wet/stereo: atom IDs changed since the contact history was recorded "
                   "(delete_atoms compress yes, reset_atoms id); the history (approach "
                   "velocities, rebound windows, warm starts) is dropped");
}

// count, the owner's atom ID, then kHistoryValues per entry: key, flags (1 approach, 2 window,
// 4 warm), approach, window end, warm impulse
int FixWetStereoCollide::pack_history(int i, double *buf) const
{
  int m = 0;
  buf[m++] = static_cast<double>(history_[i].size());
  buf[m++] = history_owner_[i];
  for (const History &h : history_[i]) {
    buf[m++] = h.key2;
    buf[m++] = (h.has_approach ? 1 : 0) + (h.has_window ? 2 : 0) + (h.has_warm ? 4 : 0);
    buf[m++] = h.approach;
    buf[m++] = h.window_end;
    for (int d = 0; d < 3; d++) buf[m++] = h.warm[d];
  }
  return m;
}

int FixWetStereoCollide::unpack_history(int i, const double *buf, bool with_owner)
{
  int m = 0;
  const int n = static_cast<int>(buf[m++]);
  history_owner_[i] = with_owner ? buf[m++] : static_cast<double>(atom->tag[i]);
  history_[i].assign(n, History());
  for (History &h : history_[i]) {
    h.key2 = buf[m++];
    const int flags = static_cast<int>(buf[m++]);
    h.has_approach = flags & 1;
    h.has_window = flags & 2;
    h.has_warm = flags & 4;
    h.approach = buf[m++];
    h.window_end = buf[m++];
    for (int d = 0; d < 3; d++) h.warm[d] = buf[m++];
  }
  return m;
}

void FixWetStereoCollide::grow_arrays(int nmax)
{
  history_.resize(nmax);
  history_owner_.resize(nmax, 0.0);
}

void FixWetStereoCollide::copy_arrays(int i, int j, int /*delflag*/)
{
  history_[j] = history_[i];
  history_owner_[j] = history_owner_[i];
}

void FixWetStereoCollide::set_arrays(int i)
{
  history_[i].clear();
  history_owner_[i] = 0.0;
}

// the history and the velocity jumps the fluid has not taken yet (impulse_jumps) go with the atom
int FixWetStereoCollide::pack_exchange(int i, double *buf)
{
  int m = pack_history(i, buf);
  const auto jump = impulse_jumps.find(atom->tag[i]);
  buf[m++] = jump != impulse_jumps.end() ? 1.0 : 0.0;
  for (int d = 0; d < 6; d++) buf[m++] = jump != impulse_jumps.end() ? jump->second[d] : 0.0;
  if (jump != impulse_jumps.end()) impulse_jumps.erase(jump);
  return m;
}

int FixWetStereoCollide::unpack_exchange(int nlocal, double *buf)
{
  int m = unpack_history(nlocal, buf);
  if (buf[m++] != 0.0) record_jump(atom->tag[nlocal], &buf[m]);
  return m + 6;
}

// a velocity jump (v, omega) of an owned atom for the fluid
void FixWetStereoCollide::record_jump(tagint t, const double change[6])
{
  if (change[0] == 0.0 && change[1] == 0.0 && change[2] == 0.0 && change[3] == 0.0 &&
      change[4] == 0.0 && change[5] == 0.0)
    return;
  auto inserted = impulse_jumps.emplace(t, std::array<double, 6>{});
  for (int d = 0; d < 6; d++) inserted.first->second[d] += change[d];
}

int FixWetStereoCollide::pack_restart(int i, double *buf)
{
  buf[0] = 1 + pack_history(i, buf + 1);
  return static_cast<int>(buf[0]);
}

void FixWetStereoCollide::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  // the layout of files written before the owner's ID was saved: 2 + kHistoryValues n values
  const int size = static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m + 1]);
  unpack_history(nlocal, &extra[nlocal][m + 1], size != 2 + kHistoryValues * n);
}

int FixWetStereoCollide::size_restart(int nlocal)
{
  return 1 + kHistoryHeader + kHistoryValues * static_cast<int>(history_[nlocal].size());
}

// the largest size_restart of any atom on any rank (called on every rank by write_restart)
int FixWetStereoCollide::maxsize_restart()
{
  int most = 1 + kHistoryHeader, most_all = 1 + kHistoryHeader;
  for (int i = 0; i < atom->nlocal; i++) most = std::max(most, size_restart(i));
  MPI_Allreduce(&most, &most_all, 1, MPI_INT, MPI_MAX, world);
  return most_all;
}

double FixWetStereoCollide::memory_usage()
{
  // a map node: the key and value beside the tree's three pointers and colour
  constexpr double kJumpNode = sizeof(tagint) + sizeof(std::array<double, 6>) + 4 * sizeof(void *);
  double history = static_cast<double>(history_.capacity()) *
      (sizeof(std::vector<History>) + sizeof(double));
  for (const auto &list : history_) history += static_cast<double>(list.capacity()) * sizeof(History);
  return 9.0 * nmax_ * sizeof(double) + kJumpNode * static_cast<double>(impulse_jumps.size()) +
      history;
}

// "impulse_jumps": &impulse_jumps, a std::map<tagint, std::array<double, 6>> (dim 0), for fix
// lb/ibm, which takes the velocity changes out of it
void *FixWetStereoCollide::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "impulse_jumps") == 0) return &impulse_jumps;
  return nullptr;
}
