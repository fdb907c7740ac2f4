/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions and lattice-Boltzmann fluid for LAMMPS
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_COLLISION_LAW_STYLE_H
#define WETLB_COLLISION_LAW_STYLE_H

#include "restitution.h"

#include <limits>

namespace WETLB {
namespace Collision {

  // Adding a restitution law: write laws/restitution_NAME.cpp with a class derived from
  // RestitutionLawImpl and a function `const LawStyle &law_NAME()` returning its style (see
  // restitution_exponential.cpp, the shortest with a coefficient of its own), add NAME to the list
  // WETLB_RESTITUTION_LAWS in restitution.cpp and the file to wetlb_kernels in CMakeLists.txt. The
  // keyword "restitution NAME ...", the log, restart files and the unit tests that go over every
  // registered law then take it without other changes.
  struct LawStyle {
    const char *name;      // the word after "restitution"
    const char *syntax;    // for the messages, e.g. "exponential [k]"
    // words: what follows the name, up to the end of the command. Sets coeffs (NaN where the
    // default or the context applies) and used (the number of words taken); returns "" or the error
    // message. May read files through read (never directly: the styles read on one rank).
    std::string (*parse)(const std::vector<std::string> &words, const FileReader &read,
                         std::vector<double> &coeffs, int &used);
    // The law of coeffs (as parse set them, merged with another style's, or read from a restart
    // file) completed from the context and the defaults. Validates coeffs (a restart file is input
    // too); returns "" or the error message.
    std::string (*create)(const std::vector<double> &coeffs, const LawContext &context,
                          std::shared_ptr<const RestitutionLawImpl> &law);
  };

  // a coefficient left to the default or the context
  constexpr double kUnsetCoefficient = std::numeric_limits<double>::quiet_NaN();

  // the whole word is a finite number (strtod); value set only then
  bool parse_number(const std::string &word, double &value);
  // the shortest decimal form that reads back as value (as fmt's "{}"), for messages and the log
  std::string format_number(double value);

}    // namespace Collision
}    // namespace WETLB

#endif
