/* ----------------------------------------------------------------------
   WETLB - restitution linear: Eq. 2 of the seed paper, e = e_dry (1 - St_c/St) for St > St_c
   St_c is the pair style's second argument (or the wall's keyword stc), not a word of its own.
------------------------------------------------------------------------- */

#include "law_style.h"

namespace WETLB {
namespace Collision {

  namespace {
    class Linear final : public RestitutionLawImpl {
     public:
      explicit Linear(double critical_stokes) : critical_stokes_(critical_stokes) {}
      std::string name() const override { return "linear"; }
      double restitution(double e_dry, double stokes) const override
      {
        // Eq. 2; St <= St_c (including St = St_c = 0) gives no rebound
        if (stokes <= critical_stokes_ || stokes <= 0.0) return 0.0;
        return e_dry * (1.0 - critical_stokes_ / stokes);
      }
      std::string describe() const override
      {
        return "linear (St_c = " + format_number(critical_stokes_) + ")";
      }
      std::vector<double> coefficients() const override { return {}; }

     private:
      double critical_stokes_;
    };

    std::string parse(const std::vector<std::string> &, const FileReader &,
                      std::vector<double> &coeffs, int &used)
    {
      coeffs.clear();
      used = 0;
      return "";
    }

    std::string create(const std::vector<double> &coeffs, const LawContext &context,
                       std::shared_ptr<const RestitutionLawImpl> &law)
    {
      if (!coeffs.empty())
        return "restitution linear has no coefficients of its own (got " +
            std::to_string(coeffs.size()) + ")";
      if (!(context.critical_stokes >= 0.0))
        return "the critical Stokes number is not set: define pair_style wet/stereo or use the "
               "keyword stc (must be >= 0)";
      law = std::make_shared<Linear>(context.critical_stokes);
      return "";
    }
  }    // namespace

  const LawStyle &law_linear()
  {
    static const LawStyle style{"linear", "linear", parse, create};
    return style;
  }

}    // namespace Collision
}    // namespace WETLB
