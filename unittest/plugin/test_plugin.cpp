// The plugin library registers every WETLB style through the LAMMPS plugin ABI (lammpsplugin_init),
// the way "plugin load" of a LAMMPS build with the PLUGIN package does, and the styles it registers
// work. Debian's LAMMPS has no PLUGIN package, so the registration callback here does what
// PLUGIN/plugin.cpp's plugin_register does: insert the creator into the style map.

#include "atom.h"
#include "compute.h"
#include "fix.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"
#include "version.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <array>
#include <map>
#include <set>
#include <string>

using namespace LAMMPS_NS;

namespace {

std::set<std::string> registered;

void register_plugin(lammpsplugin_t *plugin, void *ptr)
{
  auto *lmp = static_cast<LAMMPS *>(ptr);
  const std::string style = plugin->style;
  EXPECT_STREQ(plugin->version, LAMMPS_VERSION) << plugin->name;
  EXPECT_NE(plugin->handle, nullptr);
  registered.insert(style + " " + plugin->name);
  if (style == "pair")
    (*lmp->force->pair_map)[plugin->name] = (Force::PairCreator) plugin->creator.v1;
  else if (style == "fix")
    (*lmp->modify->fix_map)[plugin->name] = (Modify::FixCreator) plugin->creator.v2;
  else if (style == "compute")
    (*lmp->modify->compute_map)[plugin->name] = (Modify::ComputeCreator) plugin->creator.v2;
  else
    ADD_FAILURE() << "unexpected plugin style " << style;
}

}    // namespace

TEST(Plugin, RegistersEveryStyleAndTheyRun)
{
  const char *args[] = {"test_plugin", "-log", "none", "-screen", "none", "-nocite"};
  auto *lmp = new LAMMPS(6, const_cast<char **>(args), MPI_COMM_WORLD);
  ASSERT_EQ(lmp->force->pair_map->count("wet/stereo"), 0u) << "the host must not know the styles";

  void *handle = dlopen(WETLB_PLUGIN_PATH, RTLD_NOW | RTLD_GLOBAL);
  ASSERT_NE(handle, nullptr) << dlerror();
  auto init = reinterpret_cast<lammpsplugin_initfunc>(dlsym(handle, "lammpsplugin_init"));
  ASSERT_NE(init, nullptr) << "lammpsplugin_init is not exported";
  (*init)(lmp, handle, reinterpret_cast<void *>(&register_plugin));

  const std::set<std::string> expected = {"pair wet/stereo",         "fix wall/wet/stereo",
                                          "fix WET_STEREO_COLLIDE",  "compute wet/stereo",
                                          "compute wet/stereo/atom", "fix lb/ibm",
                                          "compute lb/spectrum"};
  EXPECT_EQ(registered, expected);

  // a steel sphere dropped on a wall in glycerine through the plugin's styles: one impact whose
  // rebound ratio is Eq. 2's e(St)
  for (const char *line :
       {"units si", "atom_style sphere", "boundary p p f", "region box block 0 0.1 0 0.1 0 0.1",
        "create_box 1 box", "create_atoms 1 single 0.05 0.05 0.01",
        "set atom 1 diameter 0.0127 density 7830 vz -0.5", "pair_style wet/stereo 0.05748 10.0",
        "pair_coeff 1 1 0.97 0.1", "fix wall all wall/wet/stereo 0.97 0.1 zplane 0.0 NULL",
        "fix integ all nve/sphere", "compute wet all wet/stereo",
        "thermo_style custom step c_wet[2]", "timestep 1e-5", "run 2000"})
    lmp->input->one(line);
  Compute *wet = lmp->modify->compute[lmp->modify->find_compute("wet")];
  wet->compute_vector();
  EXPECT_EQ(wet->vector[1], 1.0) << "cumulative impacts";
  const double pi = 3.14159265358979323846;
  const double d = 0.0127, mass = pi / 6 * d * d * d * 7830, mu = 0.05748;
  const double st = mass * 0.5 / (6 * pi * mu * (d / 2) * (d / 2));    // Eq. 3 with m* = m, R* = R
  const double e = 0.97 * (1 - 10.0 / st);                             // Eq. 2
  EXPECT_NEAR(lmp->atom->v[0][2], e * 0.5, 1e-13);

  // without a fluid nothing takes the impulses' velocity jumps, so none are kept (they would pile
  // up for the whole run): the map fix lb/ibm would read is empty after the impact
  const int icollide = lmp->modify->find_fix("WET_STEREO_COLLIDE");
  ASSERT_GE(icollide, 0);
  int dim = -1;
  auto *jumps = static_cast<std::map<tagint, std::array<double, 6>> *>(
      lmp->modify->fix[icollide]->extract("impulse_jumps", dim));
  ASSERT_NE(jumps, nullptr);
  EXPECT_EQ(jumps->size(), 0u) << "velocity jumps kept without a fluid";
  delete lmp;
}

// a plugin built for another LAMMPS release registers nothing (its classes would not match the
// host's) and says why in the log: the host here claims another version number
TEST(Plugin, RefusesAnotherLammpsRelease)
{
  const char *args[] = {"test_plugin", "-log", "none", "-screen", "none", "-nocite"};
  auto *lmp = new LAMMPS(6, const_cast<char **>(args), MPI_COMM_WORLD);
  void *handle = dlopen(WETLB_PLUGIN_PATH, RTLD_NOW | RTLD_GLOBAL);
  ASSERT_NE(handle, nullptr) << dlerror();
  auto init = reinterpret_cast<lammpsplugin_initfunc>(dlsym(handle, "lammpsplugin_init"));
  ASSERT_NE(init, nullptr);
  const int own_version = lmp->num_ver;
  lmp->num_ver = own_version + 1;
  registered.clear();
  (*init)(lmp, handle, reinterpret_cast<void *>(&register_plugin));
  EXPECT_TRUE(registered.empty()) << "styles registered into another LAMMPS release";
  EXPECT_EQ(lmp->force->pair_map->count("wet/stereo"), 0u);
  lmp->num_ver = own_version;
  (*init)(lmp, handle, reinterpret_cast<void *>(&register_plugin));
  EXPECT_EQ(registered.count("pair wet/stereo"), 1u) << "the same release must be accepted";
  delete lmp;
}

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int result = RUN_ALL_TESTS();
  MPI_Finalize();
  return result;
}
