/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions for LAMMPS
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(wet/stereo,PairWetStereo);
// clang-format on
#else

#ifndef LMP_PAIR_WET_STEREO_H
#define LMP_PAIR_WET_STEREO_H

#include "wet_stereo_settings.h"
#include "wetlb_host.h"

#include <vector>

namespace LAMMPS_NS {

// Sphere-sphere collisions by the wet stereomechanical impact law. The pair style holds the
// coefficients and the neighbor list; it computes no force. The impulses are applied by the internal
// fix WET_STEREO_COLLIDE, which it creates.
class PairWetStereo : public WetHostPair {
 public:
  PairWetStereo(class LAMMPS *);
  ~PairWetStereo() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void *extract(const char *, int &) override;

  const WetStereoSettings &user_settings() const { return settings_; }
  const WETLB::Collision::ImpactModel &impact_model() const { return model_; }
  double e_dry(int itype, int jtype) const { return e_dry_[itype][jtype]; }
  // the largest radius of a type the neighbor cutoff covers in this run
  double max_radius(int itype) const { return maxrad_[itype]; }
  double friction(int itype, int jtype) const { return friction_[itype][jtype]; }

 protected:
  WetStereoSettings settings_;
  WETLB::Collision::ImpactModel model_;
  double **e_dry_, **friction_;
  double *maxrad_;    // largest radius of each type, for the neighbor cutoff (present atoms and
                      // those fix pour or fix deposit will insert)

  // pairs whose e_dry and f come from LIGGGHTS's material properties (pair_coeff I J), by
  // i * (ntypes + 1) + j; e_dry_ and friction_ hold kFromMaterial until a run resolves them
  std::vector<char> from_material_;
  static constexpr double kFromMaterial = -1.0;
  void resolve_material();

  void allocate();
};

}    // namespace LAMMPS_NS

#endif
#endif
