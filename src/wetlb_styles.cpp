/* ----------------------------------------------------------------------
   WETLB - the table of styles
------------------------------------------------------------------------- */

#include "wetlb_styles.h"

#include "compute_lb_spectrum.h"
#include "compute_wet_stereo.h"
#include "fix_lb_ibm.h"
#include "fix_wall_wet_stereo.h"
#include "fix_wet_stereo_collide.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "pair_wet_stereo.h"

using namespace LAMMPS_NS;

namespace {
template <class T> void *make_pair(LAMMPS *lmp)
{
  return new T(lmp);
}
template <class T> void *make_other(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
}    // namespace

namespace WETLB {

const std::vector<StyleEntry> &styles()
{
  static const std::vector<StyleEntry> table = {
      {StyleKind::Pair, "wet/stereo", "wet stereomechanical sphere-sphere impacts",
       &make_pair<PairWetStereo>, nullptr},
      {StyleKind::Fix, "wall/wet/stereo", "wet stereomechanical sphere-wall impacts", nullptr,
       &make_other<FixWallWetStereo>},
      {StyleKind::Fix, FixWetStereoCollide::kId, "internal: resolves wet stereomechanical impacts",
       nullptr, &make_other<FixWetStereoCollide>},
      {StyleKind::Fix, "lb/ibm", "D3Q19 lattice-Boltzmann fluid", nullptr, &make_other<FixLbIbm>},
      {StyleKind::Compute, "wet/stereo", "statistics of wet stereomechanical impacts", nullptr,
       &make_other<ComputeWetStereo>},
      {StyleKind::Compute, "wet/stereo/atom",
       "per sphere: the velocities of the next drift and the impacts of the step", nullptr,
       &make_other<ComputeWetStereoAtom>},
      {StyleKind::Compute, "lb/spectrum",
       "kinetic-energy spectrum E(k) of the fluid of a fix lb/ibm (FFTW)", nullptr,
       &make_other<ComputeLbSpectrum>},
  };
  return table;
}

const char *kind_name(StyleKind kind)
{
  switch (kind) {
    case StyleKind::Pair:
      return "pair";
    case StyleKind::Fix:
      return "fix";
    case StyleKind::Compute:
      return "compute";
  }
  return "unknown";
}

void register_styles(LAMMPS *lmp)
{
  for (const StyleEntry &s : styles()) {
    switch (s.kind) {
      case StyleKind::Pair:
        (*lmp->force->pair_map)[s.name] = reinterpret_cast<Force::PairCreator>(s.create_pair);
        break;
      case StyleKind::Fix:
        (*lmp->modify->fix_map)[s.name] = reinterpret_cast<Modify::FixCreator>(s.create_other);
        break;
      case StyleKind::Compute:
        (*lmp->modify->compute_map)[s.name] =
            reinterpret_cast<Modify::ComputeCreator>(s.create_other);
        break;
    }
  }
}

}    // namespace WETLB
