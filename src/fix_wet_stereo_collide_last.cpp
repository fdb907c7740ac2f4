/* ----------------------------------------------------------------------
   WETLB - internal fix WET_STEREO_COLLIDE_LAST: runs WET_STEREO_COLLIDE after every other fix
------------------------------------------------------------------------- */

#include "fix_wet_stereo_collide_last.h"

#include "error.h"
#include "fix_wet_stereo_collide.h"
#include "modify.h"

#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
// IDs of instances retired by keep_last() (FixDummy in their old slots)
const char *const kRetiredPrefix = "WET_STEREO_COLLIDE_LAST_RETIRED_";
}    // namespace

FixWetStereoCollideLast::FixWetStereoCollideLast(LAMMPS *lmp, int narg, char **arg) :
    WetHostFix(lmp, narg, arg), collide_(nullptr)
{
}

int FixWetStereoCollideLast::setmask()
{
  return END_OF_STEP;
}

void FixWetStereoCollideLast::init()
{
  const int icollide = host::find_fix(lmp, FixWetStereoCollide::kId);
  if (icollide < 0)
    host::all(error, FLERR,
              "Internal fix {} without fix {}: it was deleted; define pair_style wet/stereo or "
              "fix wall/wet/stereo again",
              id, FixWetStereoCollide::kId);
  collide_ = dynamic_cast<FixWetStereoCollide *>(modify->fix[icollide]);
}

void FixWetStereoCollideLast::setup(int /*vflag*/)
{
  // A fix appended to the list after this one's init (by another fix's init) would run after the
  // impulses; that is an error rather than a silent change of order.
  if (modify->fix[modify->nfix - 1] != this)
    host::all(error, FLERR,
              "Internal fix {} is not the last fix: fix {} (style {}) was created after it during "
              "the initialisation of the run",
              id, modify->fix[modify->nfix - 1]->id, modify->fix[modify->nfix - 1]->style);
  collide_->start_run();
}

void FixWetStereoCollideLast::end_of_step()
{
  collide_->end_of_step();
}

void FixWetStereoCollideLast::place_last(LAMMPS *lmp)
{
  Modify *modify = lmp->modify;
  for (int i = modify->nfix - 1; i >= 0; i--)
    if (utils::strmatch(modify->fix[i]->id, std::string("^") + kRetiredPrefix))
      host::delete_fix(lmp, i);
  const int me = host::find_fix(lmp, kId);
  if (me >= 0 && me == modify->nfix - 1) return;
  if (me >= 0) host::delete_fix(lmp, me);
  host::add_fix(lmp, host::format("{} all {}", kId, kId));
}

void FixWetStereoCollideLast::keep_last(LAMMPS *lmp)
{
  Modify *modify = lmp->modify;
  const int me = host::find_fix(lmp, kId);
  if (me >= 0 && me == modify->nfix - 1) return;
  if (host::kFixListsBeforeInit)
    host::all(lmp->error, FLERR,
              "Internal fix {} is not the last fix and {} cannot move it during the "
              "initialisation of a run: define pair_style wet/stereo (which places it before "
              "the fixes are initialised) or define fix wall/wet/stereo after every other fix",
              kId, host::kName);
  if (me >= 0) {
    int n = 1;
    while (host::find_fix(lmp, kRetiredPrefix + std::to_string(n)) >= 0) n++;
    host::replace_fix(lmp, kId, host::format("{}{} all DUMMY", kRetiredPrefix, n));
  }
  // appended: Modify::init's loop, which reads nfix anew, initialises it, and the per-stage lists it
  // builds afterwards include it
  host::add_fix(lmp, host::format("{} all {}", kId, kId));
}
