/* ----------------------------------------------------------------------
   WETLB - plugin entry point for LAMMPS builds with the PLUGIN package:
     plugin load wetlbplugin.so
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "version.h"
#include "wetlb_styles.h"

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  for (const WETLB::StyleEntry &s : WETLB::styles()) {
    lammpsplugin_t plugin;
    plugin.version = LAMMPS_VERSION;
    plugin.style = WETLB::kind_name(s.kind);
    plugin.name = s.name;
    plugin.info = s.info;
    plugin.author = "WETLB developers";
    if (s.kind == WETLB::StyleKind::Pair)
      plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1 *>(s.create_pair);
    else
      plugin.creator.v2 = reinterpret_cast<lammpsplugin_factory2 *>(s.create_other);
    plugin.handle = handle;
    (*reg)(&plugin, lmp);
  }
}
