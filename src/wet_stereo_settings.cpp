/* ----------------------------------------------------------------------
   WETLB - keywords shared by pair_style wet/stereo and fix wall/wet/stereo
------------------------------------------------------------------------- */

#include "wet_stereo_settings.h"

#include "comm.h"
#include "error.h"
#include "finite_numeric.h"
#include "fix.h"
#include "modify.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using WETLB::Collision::ImpactModel;
using WETLB::Collision::LawSpec;

namespace {
// broadcast a string from rank 0
void bcast_string(LAMMPS *lmp, std::string &text)
{
  auto size = static_cast<long long>(text.size());
  MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, lmp->world);
  text.resize(static_cast<std::size_t>(size));
  // in pieces: an MPI count is an int
  constexpr long long kChunk = 1 << 30;
  for (long long begin = 0; begin < size; begin += kChunk)
    MPI_Bcast(&text[begin], static_cast<int>(std::min(kChunk, size - begin)), MPI_CHAR, 0,
              lmp->world);
}

// A restitution law's file, read by rank 0 only and broadcast: every rank then parses the same
// text and reports the same error, if any.
std::string read_on_rank0(LAMMPS *lmp, const char *style, const std::string &path,
                          std::string &text)
{
  std::string error;
  if (lmp->comm->me == 0) error = WETLB::Collision::read_whole_file(path, text);
  bcast_string(lmp, error);
  if (!error.empty()) return error;
  bcast_string(lmp, text);
  if (lmp->comm->me == 0)
    utils::logmesg(lmp, "{}: restitution law read from {} ({} bytes)\n", style, path, text.size());
  return "";
}
}    // namespace

int WetStereoSettings::parse(LAMMPS *lmp, const char *style, int narg, char **arg, int iarg,
                             bool allow_fluid)
{
  Error *error = lmp->error;
  const char *key = arg[iarg];
  auto need = [&](int n) {
    if (iarg + n >= narg)
      host::all(error, FLERR, "{}: keyword {} needs {} value(s)", style, key, n);
  };
  if (strcmp(key, "restitution") == 0) {
    need(1);
    // the law takes its own words (and reads its files through read_on_rank0)
    const std::vector<std::string> words(arg + iarg + 1, arg + narg);
    const auto parsed = WETLB::Collision::parse_law(
        words, [lmp, style](const std::string &path, std::string &text) {
          return read_on_rank0(lmp, style, path, text);
        });
    if (!parsed.error.empty()) host::all(error, FLERR, "{}: {}", style, parsed.error);
    law = parsed.spec;
    return 1 + parsed.used;
  }
  if (strcmp(key, "gap") == 0) {
    need(1);
    gap = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
    if (gap < 0.0) host::all(error, FLERR, "{}: gap must be >= 0 (got {})", style, gap);
    return 2;
  }
  if (strcmp(key, "approach") == 0) {
    need(1);
    const char *value = arg[iarg + 1];
    if (strcmp(value, "none") == 0)
      approach = 0.0;
    else if (strcmp(value, "radius") == 0)
      approach = -1.0;
    else {
      approach = utils::is_double(value) ? WetlbInput::finite_numeric(FLERR, value, lmp) : -1.0;
      if (!(approach > 0.0))
        host::all(error, FLERR, "{}: approach must be none, radius or a gap > 0 (got {})", style,
                  value);
    }
    return 2;
  }
  if (strcmp(key, "rebound") == 0) {
    need(1);
    const char *value = arg[iarg + 1];
    if (strcmp(value, "none") == 0)
      rebound = 0.0;
    else {
      rebound = utils::is_double(value) ? WetlbInput::finite_numeric(FLERR, value, lmp) : -1.0;
      if (!(rebound >= 0.0 && rebound <= 1.0))
        host::all(error, FLERR, "{}: rebound must be none or a rise 0 <= w <= 1 (diameters; got {})",
                  style, value);
    }
    return 2;
  }
  if (strcmp(key, "iterations") == 0) {
    need(1);
    iterations = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
    if (iterations < 1)
      host::all(error, FLERR, "{}: iterations must be >= 1 (got {})", style, iterations);
    return 2;
  }
  if (allow_fluid && strcmp(key, "mu") == 0) {
    need(1);
    if (strcmp(arg[iarg + 1], "fluid") == 0) {
      mu_from_fluid = true;
      return 2;
    }
    mu = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
    if (mu <= 0.0) host::all(error, FLERR, "{}: mu must be > 0 (got {})", style, mu);
    return 2;
  }
  if (allow_fluid && strcmp(key, "stc") == 0) {
    need(1);
    critical_stokes = WetlbInput::finite_numeric(FLERR, arg[iarg + 1], lmp);
    if (critical_stokes < 0.0)
      host::all(error, FLERR, "{}: St_c must be >= 0 (got {})", style, critical_stokes);
    return 2;
  }
  return 0;
}

WetStereoSettings WetStereoSettings::merged(const WetStereoSettings &fallback) const
{
  WetStereoSettings out = *this;
  if (out.mu < 0.0 && !out.mu_from_fluid) {
    out.mu = fallback.mu;
    out.mu_from_fluid = fallback.mu_from_fluid;
  }
  if (out.critical_stokes < 0.0) out.critical_stokes = fallback.critical_stokes;
  if (out.gap < 0.0) out.gap = fallback.gap;
  out.law = WETLB::Collision::merge_law(law, fallback.law);
  if (out.iterations < 0) out.iterations = fallback.iterations;
  if (out.approach == kUnset) out.approach = fallback.approach;
  if (out.rebound == kUnset) out.rebound = fallback.rebound;
  return out;
}

namespace {
// lattice spacing and dynamic viscosity of the fluid
struct Fluid {
  double dx, mu;
  double lattice_spacing() const { return dx; }
  double viscosity() const { return mu; }
};

// the fluid, if a fix lb/ibm is defined, read through Fix::extract
std::optional<Fluid> find_fluid(LAMMPS *lmp)
{
  const int ifix = host::find_fix_by_style_prefix(lmp, "lb/ibm");
  if (ifix < 0) return std::nullopt;
  Fix *fix = lmp->modify->fix[ifix];
  int dim = -1;
  const auto *dx = static_cast<const double *>(fix->extract("dx", dim));
  const bool dx_ok = dx && dim == 0;
  const auto *mu = static_cast<const double *>(fix->extract("viscosity", dim));
  if (!dx_ok || !mu || dim != 0)
    host::all(lmp->error, FLERR, "Fix {} (style {}) does not provide dx and viscosity", fix->id,
              fix->style);
  return Fluid{*dx, *mu};
}
}    // namespace

ImpactModel WetStereoSettings::model(LAMMPS *lmp, const char *style) const
{
  ImpactModel m;
  const auto fluid = find_fluid(lmp);
  double mu = this->mu;
  if (mu_from_fluid) {
    if (!fluid)
      host::all(lmp->error, FLERR, "{}: mu = fluid needs a fix lb/ibm (define it before the run)",
                style);
    mu = fluid->viscosity();
  }
  if (mu <= 0.0)
    host::all(lmp->error, FLERR,
              "{}: the fluid viscosity mu is not set: define pair_style wet/stereo "
              "or use the keyword mu (must be > 0)",
              style);
  m.mu = mu;
  // the linear law (Eq. 2) unless the restitution keyword names another
  const LawSpec spec = law.name.empty() ? LawSpec{"linear", {}} : law;
  WETLB::Collision::LawContext context;
  context.critical_stokes = critical_stokes;
  const std::string error = WETLB::Collision::make_law(spec, context, m.law);
  if (!error.empty()) host::all(lmp->error, FLERR, "{}: {}", style, error);
  // Sec. 2.3: in a resolved fluid, a gap below one grid spacing triggers the collision correction
  m.gap_threshold = gap >= 0.0 ? gap : (fluid ? fluid->lattice_spacing() : 0.0);
  // in a resolved fluid the lattice slows the approach before the hand-off; the measured e(St) is
  // relative to the velocity before that (stereomechanical_impact), taken at a gap of one radius
  m.approach_gap = approach != kUnset ? approach : (fluid ? -1.0 : 0.0);
  // and over the first 0.05 d of rise after it, where experiments time the rebound, the lattice's
  // normal force on the pair is not counted a second time (ImpactModel::rebound)
  m.rebound = rebound != kUnset ? rebound : (fluid ? kDefaultRebound : 0.0);
  return m;
}

namespace {
// first value of the settings in a restart file: a format other than this one is an error
constexpr double kRestartFormat = 3.0;
constexpr int kRestartFields = 10;
}    // namespace

void WetStereoSettings::write(FILE *fp) const
{
  const double values[kRestartFields] = {kRestartFormat,
                                         mu,
                                         critical_stokes,
                                         gap,
                                         static_cast<double>(iterations),
                                         mu_from_fluid ? 1.0 : 0.0,
                                         approach,
                                         static_cast<double>(law.name.size()),
                                         static_cast<double>(law.coeffs.size()),
                                         rebound};
  fwrite(values, sizeof(double), kRestartFields, fp);
  // (fwrite of no values may not be given the null data() of an empty vector)
  if (!law.name.empty()) fwrite(law.name.data(), sizeof(char), law.name.size(), fp);
  if (!law.coeffs.empty()) fwrite(law.coeffs.data(), sizeof(double), law.coeffs.size(), fp);
}

void WetStereoSettings::read(LAMMPS *lmp, FILE *fp)
{
  const bool me0 = lmp->comm->me == 0;
  double values[kRestartFields];
  if (me0) utils::sfread(FLERR, values, sizeof(double), 1, fp, nullptr, lmp->error);
  MPI_Bcast(values, 1, MPI_DOUBLE, 0, lmp->world);
  if (values[0] != kRestartFormat)
    host::all(lmp->error, FLERR,
              "The wet stereomechanical settings in the restart file are not in format {}: "
              "it was written by another version of WETLB, which this one cannot read",
              kRestartFormat);
  if (me0)
    utils::sfread(FLERR, values + 1, sizeof(double), kRestartFields - 1, fp, nullptr, lmp->error);
  MPI_Bcast(values, kRestartFields, MPI_DOUBLE, 0, lmp->world);
  mu = values[1];
  critical_stokes = values[2];
  gap = values[3];
  iterations = static_cast<int>(values[4]);
  mu_from_fluid = values[5] != 0.0;
  approach = values[6];
  law.name.assign(static_cast<std::size_t>(values[7]), ' ');
  law.coeffs.assign(static_cast<std::size_t>(values[8]), 0.0);
  rebound = values[9];
  if (me0) {
    if (!law.name.empty())
      utils::sfread(FLERR, &law.name[0], sizeof(char), law.name.size(), fp, nullptr, lmp->error);
    if (!law.coeffs.empty())
      utils::sfread(FLERR, law.coeffs.data(), sizeof(double), law.coeffs.size(), fp, nullptr,
                    lmp->error);
  }
  if (!law.name.empty())
    MPI_Bcast(&law.name[0], static_cast<int>(law.name.size()), MPI_CHAR, 0, lmp->world);
  if (!law.coeffs.empty())
    MPI_Bcast(law.coeffs.data(), static_cast<int>(law.coeffs.size()), MPI_DOUBLE, 0, lmp->world);
  if (!law.name.empty() && !WETLB::Collision::is_law(law.name))
    host::all(lmp->error, FLERR,
              "The restart file names restitution law {}, which this build does not "
              "have ({})",
              law.name, WETLB::Collision::law_usage());
}
