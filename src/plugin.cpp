/* ----------------------------------------------------------------------
   WETLB - plugin entry point for LAMMPS builds with the PLUGIN package:
     plugin load wetlbplugin.so

   The styles are C++ classes derived from LAMMPS's own, compiled against one release's headers:
   loaded into another release (or one with other integer sizes) their objects would not match
   the host's and the first run would crash. So the plugin first asks the host, through LAMMPS's
   C library interface (the same in every release), for its version and integer sizes, and on a
   mismatch registers nothing and says why; the input then stops at the first WETLB style with
   LAMMPS's own "Unrecognized ... style" ERROR.
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "library.h"
#include "lmptype.h"
#include "version.h"
#include "wetlb_styles.h"

#include <string>

namespace {
// the LAMMPS this plugin was compiled for (yyyymmdd, from version.h by cmake/LAMMPSHeaders.cmake)
constexpr int kBuiltForVersion = WETLB_LAMMPS_VERSION;

// empty if the host is the LAMMPS this plugin was built for, else what differs
std::string mismatch(void *lmp)
{
  const int host_version = lammps_version(lmp);
  if (host_version != kBuiltForVersion)
    return "it was built for LAMMPS " + std::to_string(kBuiltForVersion) +
        " (" LAMMPS_VERSION "), this is LAMMPS " + std::to_string(host_version);
  const int host_tagint = lammps_extract_setting(lmp, "tagint");
  const int host_bigint = lammps_extract_setting(lmp, "bigint");
  if (host_tagint != static_cast<int>(sizeof(LAMMPS_NS::tagint)) ||
      host_bigint != static_cast<int>(sizeof(LAMMPS_NS::bigint)))
    return "it was built for tagint/bigint of " + std::to_string(sizeof(LAMMPS_NS::tagint)) + "/" +
        std::to_string(sizeof(LAMMPS_NS::bigint)) + " bytes, this LAMMPS has " +
        std::to_string(host_tagint) + "/" + std::to_string(host_bigint);
  return {};
}
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  const std::string why = mismatch(lmp);
  if (!why.empty()) {
    // LAMMPS's print command: on screen and in the log, from rank 0 (no quotes in the text)
    const std::string print =
        "print \"ERROR: wetlbplugin.so cannot be loaded into this LAMMPS: " + why +
        ". No WETLB style was registered; build WETLB against this "
        "LAMMPS (README, Building against your own LAMMPS).\"";
    lammps_command(lmp, print.c_str());
    return;
  }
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
