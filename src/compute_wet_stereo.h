/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions for LAMMPS
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(wet/stereo,ComputeWetStereo);
ComputeStyle(wet/stereo/atom,ComputeWetStereoAtom);
// clang-format on
#else

#ifndef LMP_COMPUTE_WET_STEREO_H
#define LMP_COMPUTE_WET_STEREO_H

#include "wetlb_host.h"

namespace LAMMPS_NS {

// Statistics of the wet stereomechanical impacts: a global vector for thermo and one local row per
// impact of the last step.
class ComputeWetStereo : public WetHostCompute {
 public:
  ComputeWetStereo(class LAMMPS *, int, char **);
  ~ComputeWetStereo() override;
  void init() override;
  void compute_vector() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  class FixWetStereoCollide *collide_;
  int nmax_;
};

// Per sphere, the velocity and angular velocity it moves with in the next step (the drift velocities
// v + dt/2 F/m and omega + dt/2 T/I, after the impulses when evaluated by thermo and dump output)
// and the impacts it took part in at the step. A style of its own rather than per-atom output of
// wet/stereo: compute reduce and fix ave/histo would take that over its local rows.
class ComputeWetStereoAtom : public WetHostCompute {
 public:
  static constexpr int kColumns = 7;

  ComputeWetStereoAtom(class LAMMPS *, int, char **);
  ~ComputeWetStereoAtom() override;
  void init() override;
  void compute_peratom() override;
  double memory_usage() override;

 private:
  class FixWetStereoCollide *collide_;
  int nmax_;
};

}    // namespace LAMMPS_NS

#endif
#endif
