/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions for LAMMPS
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(wet/stereo,ComputeWetStereo);
// clang-format on
#else

#ifndef LMP_COMPUTE_WET_STEREO_H
#define LMP_COMPUTE_WET_STEREO_H

#include "compute.h"

namespace LAMMPS_NS {

// Statistics of the wet stereomechanical impacts: a global vector for thermo and one local row per
// impact of the last step.
class ComputeWetStereo : public Compute {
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

}    // namespace LAMMPS_NS

#endif
#endif
