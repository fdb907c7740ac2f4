/* -*- c++ -*- ----------------------------------------------------------
   WETLB - wet stereomechanical collisions and lattice-Boltzmann fluid for LAMMPS
   Pure physics: no LAMMPS header may be included here.
------------------------------------------------------------------------- */

#ifndef WETLB_COLLISION_RESTITUTION_H
#define WETLB_COLLISION_RESTITUTION_H

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace WETLB {
namespace Collision {

  // Stokes number of an impact, Eq. 3 of the seed paper:
  //   St = m* C0 / (6 pi mu R*^2)
  // m* reduced mass, C0 > 0 normal approach velocity, R* reduced radius, mu dynamic viscosity.
  // For a wall m* and R* are the particle's own mass and radius (M = 0 limit).
  double stokes_number(double reduced_mass, double normal_approach_velocity, double reduced_radius,
                       double mu);

  // Stokes number from dimensionless groups, Eq. 4 of the seed paper:
  //   St = (1/9) Re U_n (rho_p/rho) (1 + R1/R2)^2 / (1 + m1/m2)
  // Re = rho U d1 / mu is the Reynolds number of particle 1 (diameter d1) at the velocity scale U,
  // U_n the normal approach velocity in units of U. radius_ratio = R1/R2, mass_ratio = m1/m2
  // (both 0 for a wall).
  double stokes_number_dimensionless(double reynolds, double normal_approach, double density_ratio,
                                     double radius_ratio, double mass_ratio);

  // 1/(1/a + 1/b), exact for b = +inf (a wall): the reduced mass and the reduced radius.
  double reduced(double a, double b);

  // ---------------------------------------------------------------------------------------------
  // Restitution laws e(e_dry, St) as sub-models (in the manner of LAMMPS GRANULAR's sub-models):
  // each law lives in its own file under laws/ with its name, the parsing of its own coefficients,
  // its evaluation, its description for the log and its coefficients for restart files; it is
  // registered by name in one list (restitution.cpp). The styles only look the name up, hand over
  // the words of the command and report the error messages (laws/law_style.h: adding a law).
  // ---------------------------------------------------------------------------------------------

  // One resolved law: every coefficient known. Immutable, shared between copies.
  class RestitutionLawImpl {
   public:
    virtual ~RestitutionLawImpl() = default;
    virtual std::string name() const = 0;
    // e for a pair whose dry coefficient is e_dry, at the impact Stokes number St (> 0 in an impact)
    virtual double restitution(double e_dry, double stokes) const = 0;
    // for the log: the name and the coefficients, e.g. "linear (St_c = 10)"
    virtual std::string describe() const = 0;
    // the coefficients that rebuild this law through its style's create() (restart files)
    virtual std::vector<double> coefficients() const = 0;
  };

  // The normal coefficient of restitution as a function of the impact Stokes number: a cheap,
  // copyable handle on an immutable law (copied into every SolverContact).
  class RestitutionLaw {
   public:
    // Legendre, Zenit, Daniel & Guiraud 2006 (Chem. Eng. Sci. 61): e/e_dry = exp(-35/St)
    static constexpr double kLegendreExponent = 35.0;

    RestitutionLaw();    // linear with St_c = 0
    explicit RestitutionLaw(std::shared_ptr<const RestitutionLawImpl> impl);
    // the registered laws with their coefficients (std::invalid_argument if they are invalid)
    static RestitutionLaw linear(double critical_stokes);    // Eq. 2
    static RestitutionLaw exponential(double k = kLegendreExponent);
    static RestitutionLaw dry();

    double operator()(double e_dry, double stokes) const
    {
      return impl_->restitution(e_dry, stokes);
    }
    std::string name() const { return impl_->name(); }
    std::string describe() const { return impl_->describe(); }
    std::vector<double> coefficients() const { return impl_->coefficients(); }

   private:
    std::shared_ptr<const RestitutionLawImpl> impl_;
  };

  // Reads the file at path into text; returns "" or why it could not (pure code cannot report
  // through LAMMPS; the styles pass one that reads on rank 0 and broadcasts).
  using FileReader = std::function<std::string(const std::string &path, std::string &text)>;
  std::string read_whole_file(const std::string &path, std::string &text);

  // What the styles give a law besides the words of its restitution keyword.
  struct LawContext {
    double critical_stokes = -1.0;    // St_c: pair_style's second argument or the stc keyword
  };

  // A law as the input (or a restart file) gives it, before the context and defaults are applied.
  struct LawSpec {
    std::string name;              // empty: not given
    std::vector<double> coeffs;    // the law's own coefficients; NaN where a default applies
  };

  struct ParsedLaw {
    LawSpec spec;
    int used = 0;         // words taken, the name included
    std::string error;    // "" if the words are valid
  };

  // words: the law's name, then the rest of the command (the law takes what it needs)
  ParsedLaw parse_law(const std::vector<std::string> &words,
                      const FileReader &read = read_whole_file);

  // The law of a spec completed from the context and the defaults; returns "" or the error.
  std::string make_law(const LawSpec &spec, const LawContext &context, RestitutionLaw &law);

  // spec, with what it does not give from fallback: the whole law if it names none, else, for the
  // same law, the coefficients it left at their default (NaN)
  LawSpec merge_law(const LawSpec &spec, const LawSpec &fallback);

  // true if a law of that name is registered
  bool is_law(const std::string &name);
  // the registered laws with their syntax, e.g. "linear, exponential [k], dry or table FILE"
  std::string law_usage();

}    // namespace Collision
}    // namespace WETLB

#endif
