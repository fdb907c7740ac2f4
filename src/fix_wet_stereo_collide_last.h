/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions for LAMMPS
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(WET_STEREO_COLLIDE_LAST,FixWetStereoCollideLast);
// clang-format on
#else

#ifndef LMP_FIX_WET_STEREO_COLLIDE_LAST_H
#define LMP_FIX_WET_STEREO_COLLIDE_LAST_H

#include "wetlb_host.h"

namespace LAMMPS_NS {

// Internal fix that runs the impulses of fix WET_STEREO_COLLIDE, at the start of a run (setup) and
// at the end of every step, after every other fix: the impulses must see the complete force of the
// step (fix gravity, the fluid's post_force, ...), and end-of-step fixes the velocities before them.
// It holds no state, so it can be re-created at the end of the fix list whenever fixes were defined
// after it; WET_STEREO_COLLIDE itself (counters, restart state, impulses not yet taken by the fluid)
// never moves. Modify's arrays are only changed through add_fix, delete_fix and replace_fix, at
// times when no other object holds a fix index that this could invalidate.
class FixWetStereoCollideLast : public WetHostFix {
 public:
  static constexpr const char *kId = "WET_STEREO_COLLIDE_LAST";

  FixWetStereoCollideLast(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;

  // Before Modify::init (pair_style wet/stereo's init_style, inside Force::init): make this fix the
  // last one, deleting an earlier instance and the retired ones of keep_last(), as unfix and fix
  // would between two commands.
  static void place_last(class LAMMPS *);

  // Inside Modify::init's loop over the fixes' init() (from WET_STEREO_COLLIDE's init), when
  // computes and fixes initialised before may already hold fix indices: make this fix the last one
  // by appending only. An instance that is no longer last is replaced in its slot by a FixDummy
  // (Modify::replace_fix), so no index moves; place_last() removes such retired instances.
  static void keep_last(class LAMMPS *);

 protected:
  class FixWetStereoCollide *collide_;
};

}    // namespace LAMMPS_NS

#endif
#endif
