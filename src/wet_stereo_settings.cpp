/* ----------------------------------------------------------------------
   WETLB - keywords shared by pair_style wet/stereo and fix wall/wet/stereo
------------------------------------------------------------------------- */

#include "wet_stereo_settings.h"

#include "comm.h"
#include "error.h"
#include "fix.h"
#include "modify.h"
#include "utils.h"

#include <cstring>
#include <optional>

using namespace LAMMPS_NS;
using WETLB::Collision::ImpactModel;
using WETLB::Collision::RestitutionLaw;

int WetStereoSettings::parse(LAMMPS *lmp, const char *style, int narg, char **arg, int iarg,
                             bool allow_fluid)
{
  Error *error = lmp->error;
  const char *key = arg[iarg];
  auto need = [&](int n) {
    if (iarg + n >= narg) error->all(FLERR, "{}: keyword {} needs {} value(s)", style, key, n);
  };
  if (strcmp(key, "restitution") == 0) {
    need(1);
    const char *kind = arg[iarg + 1];
    if (strcmp(kind, "linear") == 0) {
      law = static_cast<int>(RestitutionLaw::Kind::Linear);
      return 2;
    }
    if (strcmp(kind, "dry") == 0) {
      law = static_cast<int>(RestitutionLaw::Kind::Dry);
      return 2;
    }
    if (strcmp(kind, "exponential") == 0) {
      law = static_cast<int>(RestitutionLaw::Kind::Exponential);
      // optional k, Legendre et al. 2006 value by default
      if (iarg + 2 < narg && utils::is_double(arg[iarg + 2])) {
        exponent = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        if (exponent <= 0.0)
          error->all(FLERR, "{}: exponential restitution k must be > 0 (got {})", style, exponent);
        return 3;
      }
      return 2;
    }
    error->all(FLERR, "{}: restitution must be linear, exponential [k] or dry (got {})", style,
               kind);
  }
  if (strcmp(key, "gap") == 0) {
    need(1);
    gap = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (gap < 0.0) error->all(FLERR, "{}: gap must be >= 0 (got {})", style, gap);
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
      approach = utils::is_double(value) ? utils::numeric(FLERR, value, false, lmp) : -1.0;
      if (!(approach > 0.0))
        error->all(FLERR, "{}: approach must be none, radius or a gap > 0 (got {})", style,
                   value);
    }
    return 2;
  }
  if (strcmp(key, "iterations") == 0) {
    need(1);
    iterations = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
    if (iterations < 1)
      error->all(FLERR, "{}: iterations must be >= 1 (got {})", style, iterations);
    return 2;
  }
  if (allow_fluid && strcmp(key, "mu") == 0) {
    need(1);
    if (strcmp(arg[iarg + 1], "fluid") == 0) {
      mu_from_fluid = true;
      return 2;
    }
    mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (mu <= 0.0) error->all(FLERR, "{}: mu must be > 0 (got {})", style, mu);
    return 2;
  }
  if (allow_fluid && strcmp(key, "stc") == 0) {
    need(1);
    critical_stokes = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (critical_stokes < 0.0)
      error->all(FLERR, "{}: St_c must be >= 0 (got {})", style, critical_stokes);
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
  if (out.exponent < 0.0) out.exponent = fallback.exponent;
  if (out.gap < 0.0) out.gap = fallback.gap;
  if (out.law < 0) out.law = fallback.law;
  if (out.iterations < 0) out.iterations = fallback.iterations;
  if (out.approach == kUnset) out.approach = fallback.approach;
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
  const int ifix = lmp->modify->find_fix_by_style("^lb/ibm");
  if (ifix < 0) return std::nullopt;
  Fix *fix = lmp->modify->fix[ifix];
  int dim = -1;
  const auto *dx = static_cast<const double *>(fix->extract("dx", dim));
  const bool dx_ok = dx && dim == 0;
  const auto *mu = static_cast<const double *>(fix->extract("viscosity", dim));
  if (!dx_ok || !mu || dim != 0)
    lmp->error->all(FLERR, "Fix {} (style {}) does not provide dx and viscosity", fix->id,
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
      lmp->error->all(FLERR, "{}: mu = fluid needs a fix lb/ibm (define it before the run)", style);
    mu = fluid->viscosity();
  }
  if (mu <= 0.0)
    lmp->error->all(FLERR,
                    "{}: the fluid viscosity mu is not set: define pair_style wet/stereo "
                    "or use the keyword mu (must be > 0)",
                    style);
  m.mu = mu;
  const auto kind = law < 0 ? RestitutionLaw::Kind::Linear : static_cast<RestitutionLaw::Kind>(law);
  switch (kind) {
    case RestitutionLaw::Kind::Linear:
      if (critical_stokes < 0.0)
        lmp->error->all(FLERR,
                        "{}: the critical Stokes number is not set: define pair_style "
                        "wet/stereo or use the keyword stc (must be >= 0)",
                        style);
      m.law = RestitutionLaw::linear(critical_stokes);
      break;
    case RestitutionLaw::Kind::Exponential:
      m.law = RestitutionLaw::exponential(exponent > 0.0 ? exponent
                                                         : RestitutionLaw::kLegendreExponent);
      break;
    case RestitutionLaw::Kind::Dry:
      m.law = RestitutionLaw::dry();
      break;
  }
  // Sec. 2.3: in a resolved fluid, a gap below one grid spacing triggers the collision correction
  m.gap_threshold = gap >= 0.0 ? gap : (fluid ? fluid->lattice_spacing() : 0.0);
  // in a resolved fluid the lattice slows the approach before the hand-off; the measured e(St) is
  // relative to the velocity before that (stereomechanical_impact), taken at a gap of one radius
  m.approach_gap = approach != kUnset ? approach : (fluid ? -1.0 : 0.0);
  return m;
}

void WetStereoSettings::write(FILE *fp) const
{
  const double values[8] = {mu,
                            critical_stokes,
                            exponent,
                            gap,
                            static_cast<double>(law),
                            static_cast<double>(iterations),
                            mu_from_fluid ? 1.0 : 0.0,
                            approach};
  fwrite(values, sizeof(double), 8, fp);
}

void WetStereoSettings::read(LAMMPS *lmp, FILE *fp)
{
  double values[8];
  if (lmp->comm->me == 0) utils::sfread(FLERR, values, sizeof(double), 8, fp, nullptr, lmp->error);
  MPI_Bcast(values, 8, MPI_DOUBLE, 0, lmp->world);
  mu = values[0];
  critical_stokes = values[1];
  exponent = values[2];
  gap = values[3];
  law = static_cast<int>(values[4]);
  iterations = static_cast<int>(values[5]);
  mu_from_fluid = values[6] != 0.0;
  approach = values[7];
}
