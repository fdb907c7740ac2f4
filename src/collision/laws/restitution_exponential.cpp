/* ----------------------------------------------------------------------
   WETLB - restitution exponential [k]: e = e_dry exp(-k/St), Legendre, Zenit, Daniel & Guiraud
   2006 (Chem. Eng. Sci. 61), k = 35 by default
------------------------------------------------------------------------- */

#include "law_style.h"

#include <cmath>

namespace WETLB {
namespace Collision {

  namespace {
    class Exponential final : public RestitutionLawImpl {
     public:
      explicit Exponential(double k) : exponent_(k) {}
      std::string name() const override { return "exponential"; }
      double restitution(double e_dry, double stokes) const override
      {
        if (stokes <= 0.0) return 0.0;
        return e_dry * std::exp(-exponent_ / stokes);
      }
      std::string describe() const override
      {
        return "exponential (k = " + format_number(exponent_) + ")";
      }
      std::vector<double> coefficients() const override { return {exponent_}; }

     private:
      double exponent_;
    };

    std::string check(double k)
    {
      if (!(k > 0.0)) return "exponential restitution k must be > 0 (got " + format_number(k) + ")";
      return "";
    }

    // an optional k: the next word if it is a number
    std::string parse(const std::vector<std::string> &words, const FileReader &,
                      std::vector<double> &coeffs, int &used)
    {
      double k = kUnsetCoefficient;
      used = 0;
      if (!words.empty() && parse_number(words[0], k)) {
        used = 1;
        const std::string error = check(k);
        if (!error.empty()) return error;
      }
      coeffs = {k};
      return "";
    }

    std::string create(const std::vector<double> &coeffs, const LawContext &,
                       std::shared_ptr<const RestitutionLawImpl> &law)
    {
      if (coeffs.size() > 1)
        return "restitution exponential has one coefficient, k (got " +
            std::to_string(coeffs.size()) + ")";
      const double k = coeffs.empty() || std::isnan(coeffs[0]) ? RestitutionLaw::kLegendreExponent
                                                               : coeffs[0];
      const std::string error = check(k);
      if (!error.empty()) return error;
      law = std::make_shared<Exponential>(k);
      return "";
    }
  }    // namespace

  const LawStyle &law_exponential()
  {
    static const LawStyle style{"exponential", "exponential [k]", parse, create};
    return style;
  }

}    // namespace Collision
}    // namespace WETLB
