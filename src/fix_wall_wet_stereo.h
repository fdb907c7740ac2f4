/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions for LAMMPS
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/wet/stereo,FixWallWetStereo);
// clang-format on
#else

#ifndef LMP_FIX_WALL_WET_STEREO_H
#define LMP_FIX_WALL_WET_STEREO_H

#include "wet_stereo_settings.h"
#include "wetlb_host.h"

namespace LAMMPS_NS {

// Flat walls for the wet stereomechanical impact law: the M = 0 limit of Sec. 2.3. This fix only
// describes the walls; the impulses are applied by the internal fix WET_STEREO_COLLIDE.
class FixWallWetStereo : public WetHostFix {
 public:
  struct Plane {
    int dim;            // 0, 1, 2 for xplane, yplane, zplane
    int side;           // -1: the lower wall (particles above it), +1: the upper wall
    double position;    // coordinate of the plane (distance units)
  };

  FixWallWetStereo(class LAMMPS *, int, char **);
  int setmask() override;
  void post_constructor() override;
  void init() override;

  const std::vector<Plane> &planes() const { return planes_; }
  const WETLB::Collision::ImpactModel &impact_model() const { return model_; }
  const WetStereoSettings &user_settings() const { return settings_; }
  double e_dry() const { return e_dry_; }
  double friction() const { return friction_; }

 protected:
  std::vector<Plane> planes_;
  double e_dry_, friction_;
  WetStereoSettings settings_;
  WETLB::Collision::ImpactModel model_;
};

}    // namespace LAMMPS_NS

#endif
#endif
