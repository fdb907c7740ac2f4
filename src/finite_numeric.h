/* -*- c++ -*- ----------------------------------------------------------
   WETLB - a finite floating-point argument of an input command
------------------------------------------------------------------------- */

#ifndef LMP_WETLB_FINITE_NUMERIC_H
#define LMP_WETLB_FINITE_NUMERIC_H

#include "error.h"
#include "lammps.h"
#include "wetlb_host.h"    // utils::numeric and host::all on LAMMPS and on LIGGGHTS

#include <cmath>

namespace LAMMPS_NS {
namespace WetlbInput {

  // utils::numeric, which rejects "nan" and "inf" but turns a number beyond the double range
  // ("1e999") into inf, and then the range checks of the styles (x > 0, x >= 0) let inf through
  inline double finite_numeric(const char *file, int line, const char *str, LAMMPS *lmp)
  {
    const double value = utils::numeric(file, line, str, false, lmp);
    if (!std::isfinite(value))
      host::all(lmp->error, file, line, "Expected a finite floating point number instead of '{}'",
                str);
    return value;
  }

}    // namespace WetlbInput
}    // namespace LAMMPS_NS

#endif
