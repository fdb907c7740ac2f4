/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions and lattice-Boltzmann fluid for LAMMPS
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_COLLISION_CONTACT_SOLVER_H
#define WETLB_COLLISION_CONTACT_SOLVER_H

#include "stereo_impact.h"

#include <vector>

namespace WETLB {
namespace Collision {

  // How the impulse and the detection of one contact are computed.
  struct ImpactModel {
    RestitutionLaw law;            // e(St)
    double mu = 1.0;               // fluid dynamic viscosity in St (Eq. 3)
    double gap_threshold = 0.0;    // detection gap of Sec. 2.3 (one lattice spacing in a fluid)
    // gap below which the normal approach velocity is taken for St and e (the velocity before the
    // film, see stereomechanical_impact): 0, the velocity at the impact itself (Sec. 2.3); < 0,
    // -approach_gap times the smaller radius of the pair (for a wall, the sphere's)
    double approach_gap = 0.0;
    // rise after a rebounding impact, in diameters of the smaller sphere, over which the normal
    // relative motion of the pair is the law's (rebound_impulse); 0: none
    double rebound = 0.0;
  };

  // A contact between bodies[body1] and bodies[body2], or bodies[body1] and a wall (body2 < 0).
  struct SolverContact {
    int body1 = -1;
    int body2 = -1;      // < 0: the wall below
    Body wall;           // the wall, when body2 < 0
    Contact contact;     // normal from body 1 to body 2 (towards the wall), R*, e_dry, f
    double gap = 0.0;    // surface separation h0 of Sec. 2.3, negative when overlapping
    ImpactModel model;
    // normal approach velocity before the film (stereomechanical_impact's approach_velocity), for
    // the first impact of this contact in the solve; 0: none
    double approach_velocity = 0.0;
    // the impulse on body 2 this contact had from the resting-contact solve of the last step (its
    // normal and tangential parts; 0: none), from which that solve starts (warm start)
    Vec3 warm_impulse = Vec3::Zero();
  };

  // Sec. 2.3: a pair is corrected when it approaches (C0 > tolerance) and either its gap is below the
  // detection threshold or the first-order prediction of the gap at the next step, h0 - C0 dt, is
  // negative. Since |x1 - x2 + t (v1 - v2)| is convex in t, the true gap after a straight drift over dt is
  // never below that prediction, so a pair that passes this test cannot overlap at the next step.
  bool needs_correction(double gap, double normal_approach_velocity, double dt,
                        double gap_threshold, double velocity_tolerance = 0.0);

  // The rebound window. The measured e(St) (Eq. 2) is the ratio of the normal speeds before and
  // after contact as experiments time them: from a gap of one radius before (approach_gap) to the
  // first fraction of a diameter of rise after. A resolved fluid cannot follow that film: below a
  // kernel width its normal force on the pair is not the film's, and charged to the spheres it
  // takes the rebound a second time. Over the window the pair's normal relative velocity is
  // therefore the law's: each step the normal part of the fluid's relative acceleration is
  // undone by an impulse along n, equal and opposite on the two spheres (internal to the pair:
  // their total momentum keeps what the fluid gave them) and taken by the wall for a sphere-wall
  // contact (inv_mass2 = 0). a1, a2: the accelerations the fluid gave bodies 1 and 2 in this step
  // (velocity / time); n from body 1 to body 2. Returns the impulse on body 2 along n (body 1 gets
  // minus it), such that (v2 - v1) . n is what it was before the fluid's change dt (a2 - a1) . n.
  double rebound_impulse(double inv_mass1, double inv_mass2, const Vec3 &n, const Vec3 &a1,
                         const Vec3 &a2, double dt);

  struct ResolvedImpact {
    int contact = -1;    // index into the contact list
    Impact impact;
    double energy_loss = 0.0;    // kinetic energy removed by this impact (>= 0)
    bool shock = false;          // applied by the shock-propagation pass
  };

  struct SolveResult {
    std::vector<ResolvedImpact> impacts;    // in the order applied
    int sweeps = 0;                         // Gauss-Seidel passes over the contact list
    bool shock_propagation = false;         // whether the shock-propagation pass was needed
    int resting_sweeps = 0;                 // passes of the resting-contact solve (0: not needed)
    // per contact, the impulse on body 2 of the resting-contact solve (warm_impulse of the next
    // step); empty when it was not needed
    std::vector<Vec3> resting_impulse;
    int projections = 0;                    // levels whose velocities the pass projected (see below)
    int unresolved = 0;                     // contacts still needing correction at the end
    bool shock_needed = false;    // distributed: a contact is left for shock propagation
    double energy_dissipated = 0.0;
    bool converged() const { return unresolved == 0; }
  };

  // Relative tolerance on the normal approach velocity below which a contact counts as resting, so that
  // Gauss-Seidel sweeps over contacts with e = 0 end in a finite number of passes.
  constexpr double kRestingVelocityTolerance = 1e-10;

  // A rank's side of a solve distributed over ranks (SolverOptions::exchange). Each rank solves
  // the contacts it owns on the bodies they touch (its own atoms and copies of its neighbours'),
  // colour by colour: contacts of one colour share no body, so after each colour every body has
  // been changed by one contact at most, on one rank, and the copies are made current before the
  // next colour. The values that decide the course of the solve (whether a pass changed anything,
  // the largest change, the number of contacts approaching) are taken over all ranks. So every
  // contact sees the velocities it sees in the serial solve in the same order, and the bits are
  // those of the serial solve whatever the number of ranks.
  class Exchange {
   public:
    virtual ~Exchange() = default;
    // the contacts order[begin, end) (one colour) were applied: make every copy of the bodies
    // they touched current (the bodies in place)
    virtual void colour_done(std::vector<Body> &bodies, const std::vector<int> &order, int begin,
                             int end) = 0;
    virtual double max(double value) = 0;    // the largest over the ranks
    virtual long sum(long value) = 0;        // the sum over the ranks
  };

  // Options of resolve_contacts.
  struct SolverOptions {
    double dt = 0.0;                   // time step of the drift that follows (Sec. 2.3 prediction)
    int max_sweeps = 50;               // Gauss-Seidel passes at most
    double velocity_tolerance = -1;    // approach speeds <= this count as resting contact; < 0:
                                       // kRestingVelocityTolerance times the largest surface speed
    // Shock propagation (below) is used when heights is given. Then the passes stop as soon as no
    // contact approaches faster than resting_velocity (of the order of what the forces add in a few
    // steps), and the slow approaches left are resolved by the shock-propagation pass.
    const std::vector<double> *heights = nullptr;    // heights[b] = x_b . up
    Vec3 up = Vec3::UnitZ();                         // against the load (gravity)
    double resting_velocity = 0.0;
    // The resting-contact solve takes a contact whose gap is below this as closed: its normal
    // approach is held at 0, not allowed up to gap / dt. What the forces add in a few steps
    // (resting_velocity dt) is the scale: a pair that close would close the gap within those
    // steps anyway, and the targets gap / dt of such nearly touching contacts (1e-10 to 1e-3 m/s
    // in a bed, of the order of g dt) are not those of any rigid motion of the bodies, so that
    // the projected Gauss-Seidel passes cycle between them instead of converging: a resting bed
    // of 1000 spheres needed the 200 sweeps of the cap every step with gap / dt, 1 with this
    // (bench/bed_profile.py). 0: every gap above the detection threshold bounds the approach.
    double closed_gap = 0.0;
    int shock_sweeps = 4;    // plastic passes per level before it moves as one body
    // The order of the Gauss-Seidel passes and of the resting-contact solve: every contact once
    // (a permutation of the contact indices); null: the list order. The collision styles give
    // the colour order of the contacts' keys (contact_coloring.h: colored_order): contacts of one
    // colour share no body, so a pass is the same whatever order each colour's contacts take,
    // as when each rank applies its own contacts of the colour and the ranks then exchange the
    // velocities of the bodies they share.
    const std::vector<int> *order = nullptr;
    // A distributed solve: the colours' ends in order (ascending, the last the number of
    // contacts) and the exchange after each colour. Shock propagation, which needs the whole
    // network, is not run: SolveResult::shock_needed says the serial solve would have run it
    // (on the same result on every rank, so that the caller can solve that step gathered).
    const std::vector<int> *colour_ends = nullptr;
    Exchange *exchange = nullptr;
  };

  // Resolve all contacts by repeated impacts in the given (deterministic) order, Gauss-Seidel style:
  // each impact uses the velocities left by the ones before it, and passes repeat until no contact
  // needs correction or max_sweeps passes were made. Velocities in bodies are updated in place.
  //
  // With heights given, the passes apply the impact law to approaches faster than resting_velocity
  // only; the slower ones are resting contacts, resolved at once as one perfectly plastic impact with
  // Coulomb friction by projected Gauss-Seidel on accumulated impulses (resting_contacts in the
  // source: a sphere in a hollow ends at rest, not spinning). What that leaves approaching goes to
  // shock propagation, with frictionless plastic impacts.
  // Supported stacks (a bed resting on a floor under gravity) make these passes converge slowly: the
  // weight has to travel down the contact network one pass at a time. The shock-propagation pass
  // (Guendelman, Bridson & Fedkiw 2003, SIGGRAPH, Sec. 6) takes the bodies in levels in the order of
  // support; each level is resolved against the walls and the levels it rests on, which are held
  // fixed (infinite mass) and so stay resolved, with plastic impacts (e = 0). Bodies side by side
  // (joined by contacts within 30 degrees of horizontal) form one level; a contact steeper than
  // that holds the level of its upper body on the level of its lower one, and the levels are taken
  // in a topological order of that support graph (of the levels free to go, the lowest first),
  // levels that hold each other up through a cycle (its strongly connected components) merged
  // into one. (By the lowest height alone, a level reaching down beside another would come before
  // the one it rests on and, held fixed, press it into its supports.) A level still approaching after
  // shock_sweeps passes gets the velocities nearest to its own (in the metric of the masses) at
  // which no contact approaches, by an exact active-set projection started from the level moved
  // as one body (the frictionless plastic limit; spins kept). A level of more than 64 bodies, or
  // one whose projection fails, moves as one body with its spins set to 0. It ends with no contact
  // approaching faster than 1e-2 of the velocity tolerance, at the price of momentum given to the
  // walls instead of the lower bodies for the slow approaches it resolves.
  SolveResult resolve_contacts(std::vector<Body> &bodies,
                               const std::vector<SolverContact> &contacts,
                               const SolverOptions &options);

  // Gauss-Seidel passes only (no shock propagation)
  SolveResult resolve_contacts(std::vector<Body> &bodies,
                               const std::vector<SolverContact> &contacts, double dt,
                               int max_sweeps);

}    // namespace Collision
}    // namespace WETLB

#endif
