/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the table of styles, shared by the lmp executable and the plugin
------------------------------------------------------------------------- */

#ifndef WETLB_STYLES_H
#define WETLB_STYLES_H

#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace WETLB {

enum class StyleKind { Pair, Fix, Compute };

struct StyleEntry {
  StyleKind kind;
  const char *name;
  const char *info;
  void *(*create_pair)(LAMMPS_NS::LAMMPS *);                   // for pair styles
  void *(*create_other)(LAMMPS_NS::LAMMPS *, int, char **);    // for fixes and computes
};

// every style WETLB provides, one row each
const std::vector<StyleEntry> &styles();

// insert all styles into the style maps of a LAMMPS instance (no PLUGIN package needed)
void register_styles(LAMMPS_NS::LAMMPS *lmp);

const char *kind_name(StyleKind kind);

}    // namespace WETLB

#endif
