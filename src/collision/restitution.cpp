/* ----------------------------------------------------------------------
   WETLB - the impact Stokes number (seed paper Eqs. 3-4) and the registry of restitution laws
------------------------------------------------------------------------- */

#include "restitution.h"

#include "laws/law_style.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace WETLB {
namespace Collision {

  // Every restitution law: the NAME of the function `const LawStyle &law_NAME()` that its file
  // laws/restitution_NAME.cpp defines, in the order the messages list them.
#define WETLB_RESTITUTION_LAWS(LAW) LAW(linear) LAW(exponential) LAW(dry) LAW(table)

#define WETLB_DECLARE_LAW(NAME) const LawStyle &law_##NAME();
  WETLB_RESTITUTION_LAWS(WETLB_DECLARE_LAW)
#undef WETLB_DECLARE_LAW

  namespace {
    constexpr double kPi = 3.14159265358979323846;

    const std::vector<const LawStyle *> &styles()
    {
#define WETLB_LIST_LAW(NAME) &law_##NAME(),
      static const std::vector<const LawStyle *> list = {WETLB_RESTITUTION_LAWS(WETLB_LIST_LAW)};
#undef WETLB_LIST_LAW
      return list;
    }

    const LawStyle *find_style(const std::string &name)
    {
      for (const LawStyle *style : styles())
        if (name == style->name) return style;
      return nullptr;
    }

    // a registered law with the given coefficients and context, for the static constructors
    RestitutionLaw registered(const char *name, const std::vector<double> &coeffs,
                              const LawContext &context)
    {
      RestitutionLaw law;
      const std::string error = make_law(LawSpec{name, coeffs}, context, law);
      if (!error.empty()) throw std::invalid_argument(error);
      return law;
    }
  }    // namespace

  double stokes_number(double reduced_mass, double normal_approach_velocity, double reduced_radius,
                       double mu)
  {
    // Eq. 3
    return reduced_mass * normal_approach_velocity /
        (6.0 * kPi * mu * reduced_radius * reduced_radius);
  }

  double stokes_number_dimensionless(double reynolds, double normal_approach, double density_ratio,
                                     double radius_ratio, double mass_ratio)
  {
    // Eq. 4
    const double radius_factor = (1.0 + radius_ratio) * (1.0 + radius_ratio);
    return reynolds * normal_approach * density_ratio * radius_factor / (9.0 * (1.0 + mass_ratio));
  }

  double reduced(double a, double b)
  {
    return 1.0 / (1.0 / a + 1.0 / b);
  }

  RestitutionLaw::RestitutionLaw()
  {
    // one shared instance: a default-constructed SolverContact allocates nothing
    static const std::shared_ptr<const RestitutionLawImpl> linear_zero = [] {
      std::shared_ptr<const RestitutionLawImpl> impl;
      LawContext context;
      context.critical_stokes = 0.0;
      law_linear().create({}, context, impl);
      return impl;
    }();
    impl_ = linear_zero;
  }

  RestitutionLaw::RestitutionLaw(std::shared_ptr<const RestitutionLawImpl> impl) :
      impl_(std::move(impl))
  {
    if (!impl_) throw std::invalid_argument("RestitutionLaw: no law");
  }

  RestitutionLaw RestitutionLaw::linear(double critical_stokes)
  {
    LawContext context;
    context.critical_stokes = critical_stokes;
    return registered("linear", {}, context);
  }

  RestitutionLaw RestitutionLaw::exponential(double k)
  {
    return registered("exponential", {k}, LawContext());
  }

  RestitutionLaw RestitutionLaw::dry()
  {
    // shared: the shock-propagation pass asks for it at every impact
    static const RestitutionLaw law = registered("dry", {}, LawContext());
    return law;
  }

  std::string read_whole_file(const std::string &path, std::string &text)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::string("cannot open it: ") + std::strerror(errno);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) return std::string("cannot read it: ") + std::strerror(errno);
    text = buffer.str();
    return "";
  }

  ParsedLaw parse_law(const std::vector<std::string> &words, const FileReader &read)
  {
    ParsedLaw out;
    if (words.empty()) {
      out.error = "restitution needs a law: " + law_usage();
      return out;
    }
    const LawStyle *style = find_style(words[0]);
    if (!style) {
      out.error = "restitution must be " + law_usage() + " (got " + words[0] + ")";
      return out;
    }
    const std::vector<std::string> rest(words.begin() + 1, words.end());
    int used = 0;
    out.spec.name = style->name;
    out.error = style->parse(rest, read, out.spec.coeffs, used);
    out.used = 1 + used;
    return out;
  }

  std::string make_law(const LawSpec &spec, const LawContext &context, RestitutionLaw &law)
  {
    const LawStyle *style = find_style(spec.name);
    if (!style) return "unknown restitution law '" + spec.name + "' (known: " + law_usage() + ")";
    std::shared_ptr<const RestitutionLawImpl> impl;
    const std::string error = style->create(spec.coeffs, context, impl);
    if (!error.empty()) return error;
    if (!impl) return "restitution " + spec.name + ": no law was made";
    law = RestitutionLaw(std::move(impl));
    return "";
  }

  LawSpec merge_law(const LawSpec &spec, const LawSpec &fallback)
  {
    if (spec.name.empty()) return fallback;
    LawSpec out = spec;
    if (spec.name == fallback.name && spec.coeffs.size() == fallback.coeffs.size())
      for (std::size_t k = 0; k < out.coeffs.size(); k++)
        if (std::isnan(out.coeffs[k])) out.coeffs[k] = fallback.coeffs[k];
    return out;
  }

  bool is_law(const std::string &name)
  {
    return find_style(name) != nullptr;
  }

  std::string law_usage()
  {
    const auto &list = styles();
    std::string out;
    for (std::size_t k = 0; k < list.size(); k++) {
      if (k > 0) out += k + 1 == list.size() ? " or " : ", ";
      out += list[k]->syntax;
    }
    return out;
  }

  bool parse_number(const std::string &word, double &value)
  {
    if (word.empty()) return false;
    const char *begin = word.c_str();
    char *end = nullptr;
    errno = 0;
    const double x = std::strtod(begin, &end);
    if (end != begin + word.size() || !std::isfinite(x)) return false;
    value = x;
    return true;
  }

  std::string format_number(double value)
  {
    if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
    if (value == 0.0) return std::signbit(value) ? "-0" : "0";
    // the fewest significant digits that read back, then fixed notation for decimal exponents in
    // [-4, 16) and exponential otherwise, as fmt's (and Python's) shortest representation
    char buffer[40];
    int digits = 1;
    for (; digits < 17; digits++) {
      std::snprintf(buffer, sizeof(buffer), "%.*e", digits - 1, value);
      if (std::strtod(buffer, nullptr) == value) break;
    }
    std::snprintf(buffer, sizeof(buffer), "%.*e", digits - 1, value);
    const int exponent = std::atoi(std::strchr(buffer, 'e') + 1);
    if (exponent >= -4 && exponent < 16)
      std::snprintf(buffer, sizeof(buffer), "%.*f", std::max(0, digits - 1 - exponent), value);
    return buffer;
  }

}    // namespace Collision
}    // namespace WETLB
