/* ----------------------------------------------------------------------
   WETLB - liggghts: Debian's LIGGGHTS library (3.8.0) with the collision styles registered
   (pair_style wet/stereo, fix wall/wet/stereo, compute wet/stereo, compute wet/stereo/atom).
   Takes LIGGGHTS's own command-line options (-in, -var, -log, -screen, -echo, ...).
   fix lb/ibm is LAMMPS-only (doc/pair_wet_stereo.rst, "LIGGGHTS").
------------------------------------------------------------------------- */

#include "compute_wet_stereo.h"
#include "fix_wall_wet_stereo.h"
#include "fix_wet_stereo_collide.h"
#include "input.h"
#include "pair_wet_stereo.h"
#include "wetlb_host.h"

#include <map>
#include <mpi.h>
#include <string>

using namespace LAMMPS_NS;

namespace {
// LIGGGHTS's Modify keeps fix_map and compute_map private (Force::pair_map is public). Modify's
// constructor fills them from style_fix.h / style_compute.h; a driver outside the library reaches
// them through a pointer to member named in an explicit instantiation, where the language does not
// check access ([temp.explicit]): no header is patched, nothing else of Modify is touched.
using FixCreator = Fix *(*) (LAMMPS *, int, char **);
using ComputeCreator = Compute *(*) (LAMMPS *, int, int, char **);
using FixMap = std::map<std::string, FixCreator> *Modify::*;
using ComputeMap = std::map<std::string, ComputeCreator> *Modify::*;

template <class Tag> struct Member {
  static typename Tag::type pointer;
};
template <class Tag> typename Tag::type Member<Tag>::pointer;
template <class Tag, typename Tag::type M> struct Bind {
  Bind() { Member<Tag>::pointer = M; }
  static Bind instance;
};
template <class Tag, typename Tag::type M> Bind<Tag, M> Bind<Tag, M>::instance;

struct FixMapTag {
  using type = FixMap;
};
struct ComputeMapTag {
  using type = ComputeMap;
};
template struct Bind<FixMapTag, &Modify::fix_map>;
template struct Bind<ComputeMapTag, &Modify::compute_map>;

template <class T> Pair *make_pair(LAMMPS *lmp)
{
  return new T(lmp);
}
template <class T> Fix *make_fix(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}
// LIGGGHTS passes an argument cursor; WetHostCompute supplies it
template <class T> Compute *make_compute(LAMMPS *lmp, int, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}

void register_styles(LAMMPS *lmp)
{
  (*lmp->force->pair_map)["wet/stereo"] = &make_pair<PairWetStereo>;
  auto &fixes = *(lmp->modify->*Member<FixMapTag>::pointer);
  fixes["wall/wet/stereo"] = &make_fix<FixWallWetStereo>;
  fixes[FixWetStereoCollide::kId] = &make_fix<FixWetStereoCollide>;
  auto &computes = *(lmp->modify->*Member<ComputeMapTag>::pointer);
  computes["wet/stereo"] = &make_compute<ComputeWetStereo>;
  computes["wet/stereo/atom"] = &make_compute<ComputeWetStereoAtom>;
}
}    // namespace

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  auto *lammps = new LAMMPS(argc, argv, MPI_COMM_WORLD);
  register_styles(lammps);
  lammps->input->file();
  delete lammps;
  MPI_Finalize();
  return 0;
}
