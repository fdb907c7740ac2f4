/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions for LAMMPS
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(WET_STEREO_COLLIDE,FixWetStereoCollide);
// clang-format on
#else

#ifndef LMP_FIX_WET_STEREO_COLLIDE_H
#define LMP_FIX_WET_STEREO_COLLIDE_H

#include "contact_coloring.h"
#include "contact_solver.h"
#include "long_sum.h"
#include "wetlb_host.h"

#include <array>
#include <functional>
#include <map>
#include <unordered_map>
#include <vector>

namespace LAMMPS_NS {

// Internal fix, created by pair_style wet/stereo and fix wall/wet/stereo: at the end of every step it
// finds the sphere-sphere and sphere-wall contacts that need an impulse (Sec. 2.3) and resolves them
// by repeated impacts in the colour order of the contacts' keys (contact_coloring.h), each rank
// its own contacts with exchanges after each colour (fix_wet_stereo_collide_distributed.cpp), or
// gathered, every rank the whole network (resolve), with the same bits on any number of ranks.
// It stays where the first wet style created it; init() checks that the fixes
// around it leave the impulses the complete force of the step and of the setup (see there).
class FixWetStereoCollide : public WetHostFix {
 public:
  static constexpr const char *kId = "WET_STEREO_COLLIDE";

  // velocity and angular velocity changes (v, omega) that the impulses gave each sphere since a
  // consumer (fix lb/ibm) last took them: those of the atoms this rank owns (they move with the
  // atoms); empty without a fix lb/ibm
  std::map<tagint, std::array<double, 6>> impulse_jumps;

  // one row of local output per impact
  struct ImpactRow {
    double tag1, tag2;    // atom IDs; tag2 = 0 for a wall
    double stokes, restitution, regime, normal_impulse, tangential_impulse, approach_velocity;
    int mask1;    // group mask of atom 1 (owned by this rank)
  };
  static constexpr int kLocalColumns = 8;

  enum Output {
    IMPACTS_STEP = 0,
    IMPACTS_TOTAL,
    ENERGY_STEP,
    ENERGY_TOTAL,
    SWEEPS_STEP,
    ROUNDS_STEP,
    UNRESOLVED_STEP,
    UNRESOLVED_TOTAL,
    MAX_OVERLAP,
    MAX_OVERLAP_TOTAL,
    SHOCK_STEP,
    SHOCK_TOTAL,
    GATHERED_RUN,
    NUM_OUTPUTS
  };

  FixWetStereoCollide(class LAMMPS *, int, char **);
  ~FixWetStereoCollide() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  const std::vector<ImpactRow> &impacts() const { return rows_; }
  // impacts each owned atom (local index) took part in at the last resolution, and its step: valid
  // for the atoms of that step only (no exchange comes between a resolution and the output of its
  // step)
  const std::vector<int> &sphere_impacts() const { return sphere_impacts_; }
  bigint resolved_step() const { return resolved_step_; }

  // the velocities fix nve/sphere moves atom i with in the next step, v + dt/2 F/m, omega + dt/2 T/I
  static void drift_velocity(class LAMMPS *lmp, int i, double v[3], double omega[3]);

  // create the fix if it does not exist yet
  static void ensure(class LAMMPS *);

 protected:
  class PairWetStereo *pair_;
  std::vector<class FixWallWetStereo *> walls_;
  std::vector<WETLB::Collision::ImpactModel> models_;    // 0: pair, 1 + k: wall fix k
  int iterations_;

  int nmax_;
  double **vdrift_, **wdrift_;    // drift velocities v + dt/2 F/m and omega + dt/2 T/I
  double **afluid_;    // the fluid's acceleration of each atom in this step (F_fluid / m)

  double step_[NUM_OUTPUTS];
  double impacts_total_, energy_total_, unresolved_total_, max_overlap_total_, shock_total_;
  double gathered_run_ = 0.0;    // rounds solved gathered since the start of the run
  bigint warned_unresolved_;
  double velocity_tolerance_;    // approach speeds at or below it count as resting (this step)
  double resting_velocity_;      // slower approaches are left to shock propagation (this step)
  tagint worst_pair_[2];         // atoms of the largest overlap found (0: a wall)
  int up_axis_;                  // axis and sense of "up" (against the mean acceleration)
  double up_sign_;

  std::vector<ImpactRow> rows_;
  std::vector<int> sphere_impacts_;
  bigint resolved_step_ = -1;

  // The history of each contact, kept by its body 1 (the atom of the lower ID of a pair, the atom of
  // a wall contact), whose owner finds and reports the contact: it moves with the atom between
  // ranks and is saved with it in restart files, so that a run continues the same on any number
  // of ranks. key2 is the second body's key as in the contact records.
  struct History {
    double key2 = 0.0;
    // the normal approach velocity of the pair when its gap fell below the approach gap of its
    // model, while it stays within it and has not had an impact since
    // (stereomechanical_impact's approach_velocity)
    bool has_approach = false;
    double approach = 0.0;
    // the rebound window (ImpactModel::rebound, WETLB::Collision::rebound_impulse) of a pair that
    // rebounded from an impact: the gap at which it ends
    bool has_window = false;
    double window_end = 0.0;
    // the impulse on body 2 of the resting contact in the last step, from which the next step's
    // resting-contact solve starts (SolverContact::warm_impulse)
    bool has_warm = false;
    std::array<double, 3> warm = {0.0, 0.0, 0.0};
    bool empty() const { return !has_approach && !has_window && !has_warm; }
  };
  static constexpr int kHistoryValues = 7;    // per entry in exchange and restart buffers
  static constexpr int kHistoryHeader = 2;    // before the entries: their count, the owner's ID
  std::vector<std::vector<History>> history_;    // per local atom
  // per local atom, its atom ID at the last setup or end of a run (0: created since, within a run
  // or between runs): the keys of the entries are atom IDs, which delete_atoms compress yes and
  // reset_atoms id change between runs (checked in setup)
  std::vector<double> history_owner_;
  void drop_history_of_renumbered_atoms();
  const History *find_history(int i, double key2) const;
  History &history(int i, double key2);    // found or added
  // the entry (tag1, key2) where this rank owns atom tag1 (else nullptr): found, or added if add
  History *owned_history(const std::unordered_map<tagint, int> &owned, double tag1, double key2,
                         bool add);
  void prune_history(int i);               // entries that hold nothing removed
  int pack_history(int i, double *buf) const;
  int unpack_history(int i, const double *buf, bool with_owner = true);
  bool track_approach_ = false;
  bool record_jumps_ = false;    // a fix lb/ibm is defined (set at the start of each run)
  int ifluid_ = -1;    // the fix lb/ibm whose "fluid_force" the window undoes (-1: none)
  void fluid_accelerations();
  void rebound_window(bool any_window);
  // record_of(contact index of the impacts): its contact record; radius_of(atom ID)
  void open_rebound_windows(const std::vector<WETLB::Collision::ResolvedImpact> &impacts,
                            const std::unordered_map<tagint, int> &owned,
                            const std::function<const double *(int)> &record_of,
                            const std::function<double(double)> &radius_of);
  void record_jump(tagint t, const double change[6]);
  static constexpr int kJumpValues = 7;    // in exchange buffers: a flag, the jump
  double approach_gap(const WETLB::Collision::ImpactModel &model, double r1, double r2) const;
  void track_approaches();
  template <class Visit> void for_each_contact(Visit &&visit);
  double approach_velocity(int i, int j, const WETLB::Collision::Vec3 &n) const;

  // where the impulses of the start of a run are resolved (init())
  enum class Start { Setup, FirstStep };
  Start start_ = Start::Setup;
  bool start_pending_ = false;    // FirstStep: the first step's initial_integrate resolves

  // the impulses for the drift from the state of step `step` (check_overlap: at a run's start)
  void resolve(bool check_overlap, bigint step);
  WETLB::Collision::SolverOptions solver_options(const std::vector<int> &order,
                                                 const std::vector<double> &heights) const;
  // partners: the local index of each contact's second atom (-1: a wall)
  int find_contacts(double near_margin, std::vector<double> &contacts, std::vector<double> &bodies,
                    double &max_overlap, std::vector<int> &partners);

  // The distributed solve (fix_wet_stereo_collide_distributed.cpp): each rank solves the contacts
  // it found, on its atoms and the ghosts they touch, exchanging with its neighbours only. One
  // round of the resolution (the contacts records, their partners); false if it needs the
  // shock-propagation pass, which only the gathered solve runs (the round is then solved again
  // gathered, from the same records). more: whether the round applied any impact.
  bool distributed_ = false;
  bool shock_last_ = false;    // the last gathered round ran the shock-propagation pass
  bool distributed_round(const std::vector<double> &records, const std::vector<int> &partners,
                         int round, const std::unordered_map<tagint, int> &owned, bool &more);
  // the colours of the round's contacts (Jones-Plassmann rounds over the contacts of each atom)
  int color_distributed(const std::vector<WETLB::Collision::ContactKey> &keys,
                        const std::vector<int> &atom1, const std::vector<int> &atom2,
                        std::vector<int> &colors);
  // what pack/unpack_forward/reverse_comm carry
  enum class CommMode { Drift, Sync, Incident, Colours, Counts, Kicks };
  CommMode comm_mode_ = CommMode::Drift;
  void exchange(CommMode mode, bool reverse);
  void check_overflow();
  double reduce_energy(WETLB::Collision::LongSum &sum, std::int64_t &count);
  // per local atom (owned and ghost): changed in the current exchange, and the list of those
  std::vector<char> touched_;
  std::vector<int> touched_list_;
  void touch(int i);
  void take_velocity(int i, const double *buf, int &m);
  void take_state(int i, const WETLB::Collision::ColoringState &state);
  // per local atom: the contacts on it (their keys and colours), the colours newly known in this
  // round, the impacts to add to its owner's count
  std::vector<std::vector<WETLB::Collision::ColoringState>> incident_, fresh_;
  std::vector<double> counts_;
  // per local atom: the rebound windows' velocity changes for it (tag1, key2 of the contact, dv)
  using Kick = std::array<double, 5>;
  std::vector<std::vector<Kick>> kicks_;
  // values an atom in the fix's messages at most (comm_forward, comm_reverse): 9 for the drift
  // velocities and fluid accelerations; the distributed solve's messages are of variable
  // length, with up to this many values an atom on average over a message
  static constexpr int kCommValues = 50;
  bool comm_overflow_ = false;    // a message of the distributed solve did not fit
  // the last colouring: this rank's contact keys in key order, their colours, the colours in all
  std::vector<WETLB::Collision::ContactKey> colored_keys_;
  std::vector<int> colored_colors_;
  int ncolors_ = 0;
  friend class RankExchange;
  void grow_drift_arrays();
};

}    // namespace LAMMPS_NS

#endif
#endif
