/* -*- c++ -*- ----------------------------------------------------------
   WETLB - keywords shared by pair_style wet/stereo and fix wall/wet/stereo
------------------------------------------------------------------------- */

#ifndef LMP_WET_STEREO_SETTINGS_H
#define LMP_WET_STEREO_SETTINGS_H

#include "contact_solver.h"
#include "wetlb_host.h"    // pointers.h, utils:: and the rest of the host layer

namespace LAMMPS_NS {

// Settings of the impact model as given in an input script; a field not given is taken from the
// pair style (for a wall) or from the defaults when the model is resolved.
struct WetStereoSettings {
  double mu = -1.0;                 // fluid dynamic viscosity (Eq. 3)
  bool mu_from_fluid = false;       // mu given as "fluid": that of fix lb/ibm
  double critical_stokes = -1.0;    // St_c of Eq. 2 (the context of the restitution law)
  double gap = -1.0;                // detection gap of Sec. 2.3 (distance units)
  int iterations = -1;              // Gauss-Seidel sweeps before shock propagation; cap on rounds
  // gap at which the approach velocity for St and e is taken (ImpactModel::approach_gap): 0 none
  // (the velocity at the impact), < 0 that many times the smaller radius, > 0 a distance;
  // kUnset if not given (then: one radius with a fix lb/ibm, none without)
  double approach = kUnset;
  // rise after a rebounding impact over which the normal relative motion is the law's
  // (ImpactModel::rebound), in diameters of the smaller sphere; 0 none; kUnset if not given
  // (then: 0.05 with a fix lb/ibm, none without)
  double rebound = kUnset;
  // the restitution keyword: the law's name (empty if not given) and its own coefficients, as the
  // law parsed them (St_c, the pair style's second argument, is critical_stokes above)
  WETLB::Collision::LawSpec law;

  static constexpr double kUnset = -1e300;

  static constexpr int kDefaultIterations = 50;
  static constexpr double kDefaultRebound = 0.05;

  // Parse one keyword at arg[iarg]; return the number of words used, 0 if the keyword is unknown.
  // allow_fluid: also accept mu and stc (the wall fix's way to set them without a pair style).
  int parse(LAMMPS *lmp, const char *style, int narg, char **arg, int iarg, bool allow_fluid);

  // Fields not set here are taken from fallback.
  WetStereoSettings merged(const WetStereoSettings &fallback) const;

  // The kernel's model; errors name the missing or invalid parameter. With a fix lb/ibm defined,
  // the detection gap defaults to its lattice spacing (seed paper, Sec. 2.3) and mu "fluid" is its
  // viscosity.
  WETLB::Collision::ImpactModel model(LAMMPS *lmp, const char *style) const;

  // restart files: the fields, then the law's name and its coefficients (a table's rows, not its
  // file name: a restart needs no file)
  void write(FILE *fp) const;
  void read(LAMMPS *lmp, FILE *fp);
};

}    // namespace LAMMPS_NS

#endif
