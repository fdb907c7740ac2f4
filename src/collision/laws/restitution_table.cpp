/* ----------------------------------------------------------------------
   WETLB - restitution table FILE: e = e_dry r(St), r interpolated from a user's table
   File: two columns St, r = e/e_dry per line; '#' starts a comment, blank lines are skipped; at
   least 2 rows, St > 0 strictly increasing, 0 <= r <= 1.
   Interpolation: linear in log St between the rows, constant beyond the first and the last row.
   Measured e(St) spans decades (St ~ 1 to 1e4) and is tabulated at about geometric steps; a law of
   St/St_c (Eq. 2, exp(-k/St)) is then interpolated with the same error at every St scale. For Eq. 2
   sampled at St_i = St_c q^i the error between rows i and i+1 is at most
   e_dry (ln q)^2/8 * St_c/St_i (|d^2 r/d(ln St)^2| = St_c/St): 1.56e-3 e_dry at worst for 20 rows
   a decade, half of what linear interpolation in St at the same rows gives (3.13e-3 e_dry; unit
   test WetRestitution.TableSampledFromEquation2ReproducesIt, regression case wall_rebound_table).
------------------------------------------------------------------------- */

#include "law_style.h"

#include <algorithm>
#include <cmath>

namespace WETLB {
namespace Collision {

  namespace {
    class Table final : public RestitutionLawImpl {
     public:
      Table(std::vector<double> stokes, std::vector<double> ratio) :
          st_(std::move(stokes)), ratio_(std::move(ratio))
      {
        log_st_.reserve(st_.size());
        for (double st : st_) log_st_.push_back(std::log(st));
      }
      std::string name() const override { return "table"; }
      double restitution(double e_dry, double stokes) const override
      {
        // constant beyond the ends (also St <= 0 and NaN: the first row)
        if (!(stokes > st_.front())) return e_dry * ratio_.front();
        if (stokes >= st_.back()) return e_dry * ratio_.back();
        // st_[i] <= St < st_[i + 1]; t = 0 and so r = ratio_[i] exactly at a row
        const auto i = static_cast<std::size_t>(std::upper_bound(st_.begin(), st_.end(), stokes) -
                                                st_.begin() - 1);
        const double t = (std::log(stokes) - log_st_[i]) / (log_st_[i + 1] - log_st_[i]);
        return e_dry * (ratio_[i] + t * (ratio_[i + 1] - ratio_[i]));
      }
      std::string describe() const override
      {
        return "table (" + std::to_string(st_.size()) + " rows, St " + format_number(st_.front()) +
            " to " + format_number(st_.back()) + ", e/e_dry " + format_number(ratio_.front()) +
            " to " + format_number(ratio_.back()) + "; linear in log St, constant beyond)";
      }
      // the rows: St_1, r_1, St_2, r_2, ...
      std::vector<double> coefficients() const override
      {
        std::vector<double> out;
        out.reserve(2 * st_.size());
        for (std::size_t k = 0; k < st_.size(); k++) {
          out.push_back(st_[k]);
          out.push_back(ratio_[k]);
        }
        return out;
      }

     private:
      std::vector<double> st_, ratio_, log_st_;
    };

    // one row against the one before it; "" or what is wrong with it
    std::string check_row(double st, double ratio, bool first, double previous_st,
                          const std::string &previous_where)
    {
      if (!(st > 0.0)) return "St must be > 0 (got " + format_number(st) + ")";
      if (!first && !(st > previous_st))
        return "St must increase strictly (got " + format_number(st) + " after " +
            format_number(previous_st) + previous_where + ")";
      if (!(ratio >= 0.0 && ratio <= 1.0))
        return "e/e_dry must be between 0 and 1 (got " + format_number(ratio) + ")";
      return "";
    }

    constexpr const char *kTooFew = "needs at least 2 rows of St and e/e_dry";

    std::string parse_text(const std::string &text, const std::string &file,
                           std::vector<double> &coeffs)
    {
      const std::string where = "restitution table " + file;
      coeffs.clear();
      std::size_t begin = 0;
      int line = 0;
      int previous_line = 0;
      while (begin <= text.size()) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string::npos) end = text.size();
        std::string content = text.substr(begin, end - begin);
        begin = end + 1;
        line++;
        const std::size_t hash = content.find('#');
        if (hash != std::string::npos) content.resize(hash);
        std::vector<std::string> words;
        std::size_t k = 0;
        const char *space = " \t\r\f\v";
        while ((k = content.find_first_not_of(space, k)) != std::string::npos) {
          const std::size_t stop = content.find_first_of(space, k);
          words.push_back(content.substr(k, stop == std::string::npos ? stop : stop - k));
          k = stop;
        }
        if (words.empty()) continue;
        const std::string at = where + ", line " + std::to_string(line) + ": ";
        if (words.size() != 2)
          return at + "expected two columns, St and e/e_dry (got " + std::to_string(words.size()) +
              ")";
        double value[2];
        for (int c = 0; c < 2; c++)
          if (!parse_number(words[c], value[c])) return at + "'" + words[c] + "' is not a number";
        const bool first = coeffs.empty();
        const std::string error =
            check_row(value[0], value[1], first, first ? 0.0 : coeffs[coeffs.size() - 2],
                      " on line " + std::to_string(previous_line));
        if (!error.empty()) return at + error;
        coeffs.push_back(value[0]);
        coeffs.push_back(value[1]);
        previous_line = line;
      }
      if (coeffs.size() < 4)
        return where + ": " + kTooFew + " (got " + std::to_string(coeffs.size() / 2) + ")";
      return "";
    }

    std::string parse(const std::vector<std::string> &words, const FileReader &read,
                      std::vector<double> &coeffs, int &used)
    {
      used = 0;
      if (words.empty()) return "restitution table needs a file name: restitution table FILE";
      used = 1;
      std::string text;
      const std::string error = read(words[0], text);
      if (!error.empty()) return "restitution table " + words[0] + ": " + error;
      return parse_text(text, words[0], coeffs);
    }

    std::string create(const std::vector<double> &coeffs, const LawContext &,
                       std::shared_ptr<const RestitutionLawImpl> &law)
    {
      if (coeffs.size() % 2 != 0 || coeffs.size() < 4)
        return std::string("restitution table ") + kTooFew + " (got " +
            std::to_string(coeffs.size()) + " numbers)";
      std::vector<double> st, ratio;
      for (std::size_t k = 0; k < coeffs.size(); k += 2) {
        const std::string error =
            check_row(coeffs[k], coeffs[k + 1], k == 0, k == 0 ? 0.0 : coeffs[k - 2],
                      " in row " + std::to_string(k / 2));
        if (!error.empty())
          return "restitution table, row " + std::to_string(k / 2 + 1) + ": " + error;
        st.push_back(coeffs[k]);
        ratio.push_back(coeffs[k + 1]);
      }
      law = std::make_shared<Table>(std::move(st), std::move(ratio));
      return "";
    }
  }    // namespace

  const LawStyle &law_table()
  {
    static const LawStyle style{"table", "table FILE", parse, create};
    return style;
  }

}    // namespace Collision
}    // namespace WETLB
