/* ----------------------------------------------------------------------
   WETLB - restitution dry: e = e_dry, whatever the Stokes number
------------------------------------------------------------------------- */

#include "law_style.h"

namespace WETLB {
namespace Collision {

  namespace {
    class Dry final : public RestitutionLawImpl {
     public:
      std::string name() const override { return "dry"; }
      double restitution(double e_dry, double) const override { return e_dry; }
      std::string describe() const override { return "dry"; }
      std::vector<double> coefficients() const override { return {}; }
    };

    std::string parse(const std::vector<std::string> &, const FileReader &,
                      std::vector<double> &coeffs, int &used)
    {
      coeffs.clear();
      used = 0;
      return "";
    }

    std::string create(const std::vector<double> &coeffs, const LawContext &,
                       std::shared_ptr<const RestitutionLawImpl> &law)
    {
      if (!coeffs.empty())
        return "restitution dry has no coefficients (got " + std::to_string(coeffs.size()) + ")";
      law = std::make_shared<Dry>();
      return "";
    }
  }    // namespace

  const LawStyle &law_dry()
  {
    static const LawStyle style{"dry", "dry", parse, create};
    return style;
  }

}    // namespace Collision
}    // namespace WETLB
