/* -*- c++ -*- ----------------------------------------------------------
   WETLB - internal fix WET_STEREO_COLLIDE: what its two sources share
------------------------------------------------------------------------- */

#ifndef LMP_FIX_WET_STEREO_COLLIDE_DETAIL_H
#define LMP_FIX_WET_STEREO_COLLIDE_DETAIL_H

#include "contact_solver.h"

#include <vector>

namespace LAMMPS_NS {
namespace wet_stereo_detail {

// the records of a rank's contacts and of their bodies (all doubles; atom IDs are exact up to
// 2^53), gathered by every rank for the gathered solve
enum ContactField {
  C_TAG1,
  C_KEY2,
  C_NX,
  C_NY,
  C_NZ,
  C_GAP,
  C_RSTAR,
  C_EDRY,
  C_FRIC,
  C_MODEL,
  C_APPROACH,
  C_WARMX,
  C_WARMY,
  C_WARMZ,
  C_SIZE
};
enum BodyField { B_TAG, B_VX, B_VY, B_VZ, B_WX, B_WY, B_WZ, B_INVM, B_RAD, B_HEIGHT, B_SIZE };

// the solver's contact of record r between the bodies body1 and body2 (< 0: the wall); with the
// warm start of its record or none
inline WETLB::Collision::SolverContact
solver_contact(const double *r, int body1, int body2,
               const std::vector<WETLB::Collision::ImpactModel> &models, bool warm)
{
  using WETLB::Collision::Vec3;
  WETLB::Collision::SolverContact sc;
  sc.body1 = body1;
  sc.body2 = body2;
  sc.wall = WETLB::Collision::Body::wall();
  sc.contact = WETLB::Collision::Contact{Vec3(r[C_NX], r[C_NY], r[C_NZ]), r[C_RSTAR], r[C_EDRY],
                                         r[C_FRIC]};
  sc.gap = r[C_GAP];
  sc.model = models[static_cast<int>(r[C_MODEL])];
  sc.approach_velocity = r[C_APPROACH];
  if (warm) sc.warm_impulse = Vec3(r[C_WARMX], r[C_WARMY], r[C_WARMZ]);
  return sc;
}

}    // namespace wet_stereo_detail
}    // namespace LAMMPS_NS

#endif
