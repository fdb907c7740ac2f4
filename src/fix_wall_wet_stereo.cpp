/* ----------------------------------------------------------------------
   WETLB - fix wall/wet/stereo: sphere-wall wet stereomechanical impacts
   (seed paper Sec. 2.3, M = 0)
------------------------------------------------------------------------- */

#include "fix_wall_wet_stereo.h"

#include "domain.h"
#include "error.h"
#include "finite_numeric.h"
#include "fix_wet_stereo_collide.h"
#include "force.h"
#include "pair_wet_stereo.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const kStyle = "Fix wall/wet/stereo";

// fix ID group wall/wet/stereo e_dry f wallstyle lo hi [wallstyle lo hi ...] [keyword value ...]
FixWallWetStereo::FixWallWetStereo(LAMMPS *lmp, int narg, char **arg) : WetHostFix(lmp, narg, arg)
{
  if (narg < 8)
    host::all(error, FLERR,
              "Illegal fix wall/wet/stereo command: expected e_dry f wallstyle lo hi "
              "[wallstyle lo hi ...] [keyword value ...]");
  e_dry_ = WetlbInput::finite_numeric(FLERR, arg[3], lmp);
  friction_ = WetlbInput::finite_numeric(FLERR, arg[4], lmp);
  if (e_dry_ < 0.0 || e_dry_ > 1.0)
    host::all(error, FLERR, "{}: e_dry (dry restitution) must be between 0 and 1 (got {})", kStyle,
              e_dry_);
  if (friction_ < 0.0)
    host::all(error, FLERR, "{}: f (friction coefficient) must be >= 0 (got {})", kStyle,
              friction_);

  int iarg = 5;
  while (iarg < narg) {
    const char *word = arg[iarg];
    int dim = -1;
    if (strcmp(word, "xplane") == 0) dim = 0;
    if (strcmp(word, "yplane") == 0) dim = 1;
    if (strcmp(word, "zplane") == 0) dim = 2;
    if (dim >= 0) {
      if (iarg + 2 >= narg)
        host::all(error, FLERR, "{}: {} needs lo and hi (a position or NULL)", kStyle, word);
      for (int k = 0; k < 2; k++) {
        const char *value = arg[iarg + 1 + k];
        if (strcmp(value, "NULL") == 0) continue;
        const double position = WetlbInput::finite_numeric(FLERR, value, lmp);
        planes_.push_back(Plane{dim, k == 0 ? -1 : 1, position});
      }
      iarg += 3;
      continue;
    }
    const int used = settings_.parse(lmp, kStyle, narg, arg, iarg, true);
    if (used == 0) host::all(error, FLERR, "{}: unknown keyword {}", kStyle, word);
    iarg += used;
  }
  if (planes_.empty())
    host::all(error, FLERR, "{}: no wall given (all positions are NULL)", kStyle);
}

int FixWallWetStereo::setmask()
{
  return 0;    // the walls are applied by WET_STEREO_COLLIDE
}

void FixWallWetStereo::post_constructor()
{
  FixWetStereoCollide::ensure(lmp);
}

void FixWallWetStereo::init()
{
  static const char *const names[3] = {"xplane", "yplane", "zplane"};
  for (const Plane &p : planes_) {
    if (domain->periodicity[p.dim])
      host::all(error, FLERR, "{}: cannot use {} along the periodic {} dimension", kStyle,
                names[p.dim], "xyz"[p.dim]);
    const double lo = domain->boxlo[p.dim], hi = domain->boxhi[p.dim];
    const double tol = 1e-12 * (hi - lo);
    if (p.position < lo - tol || p.position > hi + tol)
      host::all(error, FLERR, "{}: {} wall at {} is outside the box ({} to {})", kStyle,
                names[p.dim], p.position, lo, hi);
  }
  for (const Plane &a : planes_)
    for (const Plane &b : planes_)
      if (a.dim == b.dim && a.side < 0 && b.side > 0 && a.position >= b.position)
        host::all(error, FLERR, "{}: {} lo ({}) must be below hi ({})", kStyle, names[a.dim],
                  a.position, b.position);

  WetStereoSettings fallback;
  auto pair = dynamic_cast<PairWetStereo *>(force->pair_match("wet/stereo", 1));
  if (pair) fallback = pair->user_settings();
  model_ = settings_.merged(fallback).model(lmp, kStyle);
}
