/* -*- c++ -*- ----------------------------------------------------------
   WETLB - the host layer: what differs between the LAMMPS releases (29 Sep 2021 to 4 Feb 2025)
   and LIGGGHTS (3.8.0)

   The collision styles are written once against this header. Built for LAMMPS (the default) every
   name here is LAMMPS's own (WetHostFix is Fix, host::all is Error::all, utils:: is LAMMPS's);
   where the LAMMPS API changed in 2022 (neighbor requests, forward communication of a fix), the
   configure step tests which one the headers have (cmake/LAMMPSHeaders.cmake defines
   WETLB_LAMMPS_ADD_REQUEST and WETLB_LAMMPS_FORWARD_COMM_FIX);
   built with WETLB_HOST_LIGGGHTS defined, the same names map onto LIGGGHTS, which forked from LAMMPS
   in 2012: no fmt, no utils::, Error::all(file, line, text) only, the older Fix communication and
   Pair restart signatures, a Compute constructor with an argument cursor, neighbor requests without
   an instance number, Modify::add_fix(narg, arg). Nothing else in the styles
   knows which host it is compiled for.
------------------------------------------------------------------------- */

#ifndef WETLB_HOST_H
#define WETLB_HOST_H

#include "comm.h"
#include "compute.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"
#include "pointers.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#ifndef WETLB_HOST_LIGGGHTS
/* =============================== LAMMPS =============================== */

#include "utils.h"

namespace LAMMPS_NS {

using WetHostFix = Fix;
using WetHostPair = Pair;
using WetHostCompute = Compute;

namespace host {

  constexpr const char *kName = "LAMMPS";

  template <class... Args> std::string format(const char *text, Args &&...args)
  {
    return fmt::format(text, std::forward<Args>(args)...);
  }

  // error->all / error->warning with fmt-style arguments
  template <class... Args>
  void all(Error *error, const std::string &file, int line, const char *text, Args &&...args)
  {
    error->all(file, line, text, std::forward<Args>(args)...);
  }
  template <class... Args>
  void warning(Error *error, const std::string &file, int line, const char *text, Args &&...args)
  {
    error->warning(file, line, text, std::forward<Args>(args)...);
  }

  // "ID group style args..." as the fix command would create it
  inline void add_fix(LAMMPS *lmp, const std::string &command)
  {
    lmp->modify->add_fix(command);
  }
  inline int find_fix(LAMMPS *lmp, const std::string &id)
  {
    return lmp->modify->find_fix(id);
  }
  // a fix whose per-atom values in Comm::exchange vary: at most n per atom from now on
  inline void exchange_size(Fix *fix, int n)
  {
    fix->maxexchange_dynamic = 1;
    fix->maxexchange = n;
  }
  // LIGGGHTS's material properties (fix property/global NAME peratomtypepair ...): none in LAMMPS
  constexpr bool kMaterialProperties = false;
  inline bool material_coefficient(LAMMPS *, const char *, int, int, double &, const char *)
  {
    return false;
  }

  // a full neighbor list for the pair style, radius-independent cutoff from init_one
  inline void request_full_list(LAMMPS *lmp, Pair *pair, int instance)
  {
#if WETLB_LAMMPS_ADD_REQUEST
    (void) instance;    // add_request takes the instance from the pair style
    lmp->neighbor->add_request(pair, NeighConst::REQ_FULL);
#else
    const int irequest = lmp->neighbor->request(pair, instance);
    lmp->neighbor->requests[irequest]->half = 0;
    lmp->neighbor->requests[irequest]->full = 1;
#endif
  }

  // the fix's pack_forward_comm / unpack_forward_comm to the ghosts of every owned atom
  inline void forward_comm(LAMMPS *lmp, Fix *fix)
  {
#if WETLB_LAMMPS_FORWARD_COMM_FIX
    lmp->comm->forward_comm_fix(fix);
#else
    lmp->comm->forward_comm(fix);
#endif
  }

  // LAMMPS's Comm sends what a fix's pack_forward_comm / pack_reverse_comm return (up to
  // comm_forward / comm_reverse values an atom): messages of variable length, which the
  // distributed contact solve of the collision styles uses. LIGGGHTS sends a fixed count an atom.
  constexpr bool kVariableFixComm = true;
  inline bool brick_comm(LAMMPS *lmp) { return lmp->comm->style == 0; }

  // the fix's pack_reverse_comm of every ghost to unpack_reverse_comm of its owner (renamed in the
  // same LAMMPS release as the forward call)
  inline void reverse_comm(LAMMPS *lmp, Fix *fix)
  {
#if WETLB_LAMMPS_FORWARD_COMM_FIX
    lmp->comm->reverse_comm_fix(fix);
#else
    lmp->comm->reverse_comm(fix);
#endif
  }

}    // namespace host
}    // namespace LAMMPS_NS

#else
/* ============================== LIGGGHTS ============================== */

#include "atom.h"
#include "fix_property_global.h"

#include <charconv>
#include <cstdlib>

#ifndef MIN
#define MIN(A, B) ((A) < (B) ? (A) : (B))
#endif
#ifndef MAX
#define MAX(A, B) ((A) > (B) ? (A) : (B))
#endif

namespace LAMMPS_NS {

// Fix with LAMMPS's names for the hooks LIGGGHTS calls by older names
class WetHostFix : public Fix {
 public:
  WetHostFix(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {}
  virtual void post_constructor() {}
  virtual int pack_forward_comm(int, int *, double *, int, int *) { return 0; }
  virtual void unpack_forward_comm(int, int, double *) {}

  void post_create() override { post_constructor(); }
  // LIGGGHTS's pack_comm returns the number of values per atom (LAMMPS's the total)
  int pack_comm(int n, int *list, double *buf, int pbc_flag, int *pbc) override
  {
    pack_forward_comm(n, list, buf, pbc_flag, pbc);
    return comm_forward;
  }
  void unpack_comm(int n, int first, double *buf) override { unpack_forward_comm(n, first, buf); }
};

// Pair with LAMMPS's restart signatures and ev_init
class WetHostPair : public Pair {
 public:
  explicit WetHostPair(LAMMPS *lmp) : Pair(lmp) {}
  virtual void read_restart(FILE *) {}
  virtual void read_restart_settings(FILE *) {}
  void read_restart(FILE *fp, const int, const int) override { read_restart(fp); }
  void read_restart_settings(FILE *fp, const int, const int) override { read_restart_settings(fp); }

 protected:
  int instance_me = 0;    // LAMMPS's instance number of a pair style (hybrid), one here
  void ev_init(int eflag, int vflag)
  {
    if (eflag || vflag)
      ev_setup(eflag, vflag);
    else
      evflag = eflag_either = eflag_global = eflag_atom = vflag_either = vflag_global = vflag_atom =
          vflag_fdotr = 0;
  }
};

// Compute with LAMMPS's constructor: LIGGGHTS's takes a cursor into the arguments (after its own
// keyword update_on_run_end), which the WETLB computes do not use
class WetHostCompute : public Compute {
 public:
  WetHostCompute(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, cursor(), narg, arg) {}

 private:
  static int &cursor()
  {
    static int iarg;
    iarg = 3;
    return iarg;
  }
};

namespace host {

  constexpr const char *kName = "LIGGGHTS";

  // fmt's "{}" and "{:spec}" (a printf conversion: "{:.3g}") for the argument types the styles use
  namespace detail {
    inline std::string text_of(const std::string &spec, double v)
    {
      if (spec.empty()) {
        char buf[64];
        const auto res = std::to_chars(buf, buf + sizeof(buf), v);
        return std::string(buf, res.ptr);
      }
      char buf[64];
      snprintf(buf, sizeof(buf), ("%" + spec).c_str(), v);
      return buf;
    }
    inline std::string text_of(const std::string &, const char *v)
    {
      return v ? v : "(null)";
    }
    inline std::string text_of(const std::string &, const std::string &v)
    {
      return v;
    }
    template <class T> std::string text_of(const std::string &spec, const T &v)
    {
      if constexpr (std::is_floating_point<T>::value)
        return text_of(spec, static_cast<double>(v));
      else if constexpr (std::is_integral<T>::value)
        return std::to_string(v);
      else
        return text_of(spec, std::string(v));
    }
  }    // namespace detail

  template <class... Args> std::string format(const char *text, Args &&...args)
  {
    std::vector<std::pair<const void *, std::string (*)(const std::string &, const void *)>> items;
    (items.emplace_back(static_cast<const void *>(&args),
                        [](const std::string &spec, const void *p) {
                          return detail::text_of(
                              spec, *static_cast<const std::remove_reference_t<Args> *>(p));
                        }),
     ...);
    std::string out;
    std::size_t next = 0;
    for (const char *c = text; *c; c++) {
      if (c[0] == '{' && c[1] == '{') {
        out += '{';
        c++;
      } else if (c[0] == '}' && c[1] == '}') {
        out += '}';
        c++;
      } else if (*c == '{') {
        const char *end = strchr(c, '}');
        if (!end) break;
        std::string spec(c + 1, end);
        if (!spec.empty() && spec[0] == ':') spec.erase(0, 1);
        if (next < items.size()) out += items[next].second(spec, items[next].first);
        next++;
        c = end;
      } else
        out += *c;
    }
    return out;
  }

  template <class... Args>
  void all(Error *error, const char *file, int line, const char *text, Args &&...args)
  {
    error->all(file, line, format(text, std::forward<Args>(args)...).c_str());
  }
  template <class... Args>
  void warning(Error *error, const char *file, int line, const char *text, Args &&...args)
  {
    error->warning(file, line, format(text, std::forward<Args>(args)...).c_str());
  }

  inline void add_fix(LAMMPS *lmp, const std::string &command)
  {
    std::vector<std::string> words;
    std::size_t pos = 0;
    while ((pos = command.find_first_not_of(' ', pos)) != std::string::npos) {
      const std::size_t end = command.find(' ', pos);
      words.push_back(command.substr(pos, end - pos));
      pos = end;
    }
    std::vector<char *> args;
    for (auto &w : words) args.push_back(&w[0]);
    lmp->modify->add_fix(static_cast<int>(args.size()), args.data());
  }
  inline int find_fix(LAMMPS *lmp, const std::string &id)
  {
    return lmp->modify->find_fix(id.c_str());
  }
  // LIGGGHTS's Comm::exchange keeps a margin of BUFEXTRA (1000) values past the last atom packed
  // instead of asking the fixes: nothing to declare
  inline void exchange_size(Fix *, int) {}
  // the (itype, jtype) entry of fix property/global NAME peratomtypepair N ... (LIGGGHTS's material
  // properties, e.g. coefficientRestitution, coefficientFriction); false if there is none
  constexpr bool kMaterialProperties = true;
  inline bool material_coefficient(LAMMPS *lmp, const char *name, int itype, int jtype,
                                   double &value, const char *caller)
  {
    const int n = lmp->atom->ntypes;
    Fix *fix = lmp->modify->find_fix_property(name, "property/global", "peratomtypepair", n, n,
                                              caller, false);
    if (!fix) return false;
    value = static_cast<FixPropertyGlobal *>(fix)->compute_array(itype - 1, jtype - 1);
    return true;
  }

  inline void request_full_list(LAMMPS *lmp, Pair *pair, int /*instance*/)
  {
    const int irequest = lmp->neighbor->request(pair);
    lmp->neighbor->requests[irequest]->half = 0;
    lmp->neighbor->requests[irequest]->full = 1;
  }
  inline void forward_comm(LAMMPS *lmp, Fix *fix)
  {
    lmp->comm->forward_comm_fix(fix);
  }
  inline void reverse_comm(LAMMPS *lmp, Fix *fix)
  {
    lmp->comm->reverse_comm_fix(fix);
  }
  constexpr bool kVariableFixComm = false;
  inline bool brick_comm(LAMMPS *) { return true; }

}    // namespace host

// the part of LAMMPS's utils:: the styles use
namespace utils {
  inline double numeric(const char *file, int line, const char *str, bool, LAMMPS *lmp)
  {
    return lmp->force->numeric(file, line, str);
  }
  inline int inumeric(const char *file, int line, const char *str, bool, LAMMPS *lmp)
  {
    return lmp->force->inumeric(file, line, str);
  }
  inline bool is_double(const char *str)
  {
    if (!str || !*str) return false;
    char *end = nullptr;
    strtod(str, &end);
    return *end == '\0';
  }
  // "^prefix" (the only patterns the styles use) or a substring
  inline bool strmatch(const std::string &text, const std::string &pattern)
  {
    if (!pattern.empty() && pattern[0] == '^')
      return text.compare(0, pattern.size() - 1, pattern, 1, std::string::npos) == 0;
    return text.find(pattern) != std::string::npos;
  }
  // N, *, N*, *N, M*N within nmin..nmax
  inline void bounds(const char *file, int line, const char *str, int nmin, int nmax, int &nlo,
                     int &nhi, Error *error)
  {
    const char *star = strchr(str, '*');
    auto number = [&](const std::string &s, int fallback) {
      if (s.empty()) return fallback;
      char *end = nullptr;
      const long v = strtol(s.c_str(), &end, 10);
      if (*end != '\0') error->all(file, line, "Invalid range string");
      return static_cast<int>(v);
    };
    if (!star)
      nlo = nhi = number(str, -1);
    else {
      nlo = number(std::string(str, star), nmin);
      nhi = number(std::string(star + 1), nmax);
    }
    if (nlo < nmin || nhi > nmax || nlo > nhi)
      error->all(
          file, line,
          host::format("Numeric index {} is out of bounds ({}-{})", str, nmin, nmax).c_str());
  }
  template <class... Args> void logmesg(LAMMPS *lmp, const char *text, Args &&...args)
  {
    const std::string msg = host::format(text, std::forward<Args>(args)...);
    if (lmp->screen) fputs(msg.c_str(), lmp->screen);
    if (lmp->logfile) fputs(msg.c_str(), lmp->logfile);
  }
  inline void logmesg(LAMMPS *lmp, const std::string &msg)
  {
    logmesg(lmp, "{}", msg);
  }
  inline void sfread(const char *file, int line, void *ptr, size_t size, size_t num, FILE *fp,
                     const char *, Error *error)
  {
    if (fread(ptr, size, num, fp) != num) error->one(file, line, "Unexpected end of restart file");
  }
}    // namespace utils
}    // namespace LAMMPS_NS

#endif

namespace LAMMPS_NS {
namespace host {
  // index of the first fix whose style begins with prefix, -1 if none
  inline int find_fix_by_style_prefix(LAMMPS *lmp, const std::string &prefix)
  {
    for (int i = 0; i < lmp->modify->nfix; i++)
      if (strncmp(lmp->modify->fix[i]->style, prefix.c_str(), prefix.size()) == 0) return i;
    return -1;
  }
}    // namespace host
}    // namespace LAMMPS_NS

#endif
